//! GPU resources of shell-and-fin fur: the baked textures ([`GpuFurTextures`], shared by every
//! furry object that uses one bake) and a furry object's own state ([`GpuFur`]: fur uniforms
//! from a [`FurLook`], colour map, fin edges and the bind groups of the shell and fin passes).

use crate::gpu::layouts::Layouts;
use crate::gpu::uniforms::FurUniforms;
use crate::resources::groom::GpuGroom;
use crate::resources::material::ImageRef;
use crate::resources::material::upload_srgb_image;
use crate::resources::mesh::GpuMesh;
use glam::{Vec3, Vec4};
use pelage_core::edges::{FinEdge, fin_edges};
use pelage_core::fur::FurBake;
use pelage_core::fur_look::FurLook;
use pelage_core::mesh::Mesh;
use wgpu::util::DeviceExt;

/// The fur volume (2D array, one layer per slice, full mip chain) and the fin texture.
#[derive(Debug)]
pub struct GpuFurTextures {
    /// The volume as a `D2Array` view (linear `Rgba8Unorm`: density and tangents), bound at
    /// fur group 1 binding 1.
    pub volume_view: wgpu::TextureView,
    /// The fin texture (linear `Rgba8Unorm`), bound at fur group 1 binding 2.
    pub fin_view: wgpu::TextureView,
    /// Trilinear sampler repeating in u and v; fur group 1 binding 4.
    pub sampler: wgpu::Sampler,
    /// Number of volume layers (slices from root to tip).
    pub slices: u32,
    /// How many texels of the volume's level 0 hold each alpha byte ([`AlphaHistogram::coat_depth`]).
    pub alpha: AlphaHistogram,
}

/// How many texels of a fur volume hold each alpha value (byte): enough to know the optical depth
/// of the coat at any density without reading the volume again.
#[derive(Debug, Clone, PartialEq)]
pub struct AlphaHistogram(pub Box<[u64; 256]>);

impl AlphaHistogram {
    /// Counts the alpha bytes of `volume`'s level 0 (every slice).
    pub fn of(volume: &pelage_core::fur::FurVolume) -> AlphaHistogram {
        let mut h = Box::new([0u64; 256]);
        for px in volume.levels[0].chunks_exact(4) {
            h[px[3] as usize] += 1;
        }
        AlphaHistogram(h)
    }

    /// Mean optical depth -ln(1 - alpha) of one texel at `density` (the look's multiplier on
    /// alpha): what one shell adds, on average, to the coat between a point and the sky.
    pub fn coat_depth(&self, density: f32) -> f32 {
        let total: u64 = self.0.iter().sum();
        if total == 0 {
            return 0.0;
        }
        let sum: f64 = (self.0.iter().enumerate())
            .map(|(b, &n)| {
                let a = (b as f64 / 255.0 * density as f64).min(0.995);
                -(1.0 - a).ln() * n as f64
            })
            .sum();
        (sum / total as f64) as f32
    }
}

impl GpuFurTextures {
    /// Uploads a bake: the volume with every mip level it holds, and the fin texture.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, bake: &FurBake) -> GpuFurTextures {
        let v = &bake.volume;
        // Texel data: density and tangents, not colours, so a linear (non-sRGB) format.
        let volume = device.create_texture_with_data(
            queue,
            &wgpu::TextureDescriptor {
                label: Some("GpuFurTextures::volume"),
                size: wgpu::Extent3d {
                    width: v.width,
                    height: v.height,
                    depth_or_array_layers: v.slices,
                },
                mip_level_count: v.levels.len() as u32,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba8Unorm,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            },
            // `levels` is mip by mip, each holding every slice.
            wgpu::util::TextureDataOrder::MipMajor,
            &v.levels.concat(),
        );
        let fin = device.create_texture_with_data(
            queue,
            &wgpu::TextureDescriptor {
                label: Some("GpuFurTextures::fin"),
                size: wgpu::Extent3d {
                    width: bake.fin.width,
                    height: bake.fin.height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba8Unorm,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            &bake.fin.pixels,
        );
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("GpuFurTextures::sampler"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            address_mode_w: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            mipmap_filter: wgpu::MipmapFilterMode::Linear,
            ..Default::default()
        });
        GpuFurTextures {
            volume_view: volume.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                ..Default::default()
            }),
            fin_view: fin.create_view(&Default::default()),
            sampler,
            slices: v.slices,
            alpha: AlphaHistogram::of(v),
        }
    }
}

/// The buffers fur is drawn from: the skinned vertices ([`GpuVertex`](crate::resources::mesh::GpuVertex) layout,
/// `VERTEX | STORAGE`), the static attributes ([`GpuAttributes`](crate::resources::mesh::GpuAttributes),
/// `VERTEX | STORAGE`) and the `u32` triangle list (`INDEX`). Cloned handles of the same buffers.
#[derive(Debug, Clone)]
pub struct FurGeometry {
    /// Skinned (or static) positions, normals and tangents, written by whoever skins the mesh.
    pub vertices: wgpu::Buffer,
    /// UV and vertex colour (alpha = local fur length).
    pub attributes: wgpu::Buffer,
    /// Triangle list indices.
    pub indices: wgpu::Buffer,
    /// Number of indices.
    pub index_count: u32,
}

impl FurGeometry {
    /// The buffers of a pelage [`GpuMesh`].
    pub fn of(mesh: &GpuMesh) -> FurGeometry {
        FurGeometry {
            vertices: mesh.vertices.clone(),
            attributes: mesh.attributes.clone(),
            indices: mesh.indices.clone(),
            index_count: mesh.index_count,
        }
    }
}

/// Fur on one mesh: look, colour map, geometry and fin edges.
#[derive(Debug)]
pub struct GpuFur {
    /// How it is drawn (shell count, lighting, fins...).
    pub look: FurLook,
    /// The buffers the shells and fins read.
    pub geometry: FurGeometry,
    /// The fur's uniform buffer (group 1, binding 0).
    pub uniforms: wgpu::Buffer,
    /// Group 1 of the shell and fin passes.
    pub bind_group: wgpu::BindGroup,
    /// Group 3 of the fin pass: vertices, attributes and edges as storage.
    pub fin_bind_group: wgpu::BindGroup,
    /// Fin quads (mesh edges); 0 for a mesh without triangles.
    pub fin_count: u32,
    /// Fur length in world units.
    pub length: f32,
    /// Number of vertices of the mesh it grows on.
    pub vertex_count: u32,
    /// Each vertex's simulated hair-tip offset, world units (`vec4<f32>`, w unused; `STORAGE |
    /// COPY_DST`, fur group 1 binding 5): all zero (fur frozen to the skin) until a
    /// [`GpuFurSim`](crate::resources::sim::GpuFurSim) writes it. The shells and fins bend
    /// toward it: a point at height h of the hair moves by `tip * h^2`.
    pub tips: wgpu::Buffer,
    /// Strands grown on it ([`GpuFur::set_strands`]); none by default.
    pub strands: Option<crate::resources::strands::GpuStrands>,
    /// Group 3 of the ray-marched fur: each vertex's uv scales and curvature
    /// ([`pelage_core::fur::raymarch::march_terms`] of the rest mesh).
    pub march_bind_group: wgpu::BindGroup,
    /// The march terms (`vec4<f32>` a vertex: uv scales, curvature).
    pub(crate) march_terms: wgpu::Buffer,
    base_color: Vec4,
    slices: u32,
    alpha: AlphaHistogram,
    /// The colour map and the fin edges, kept for [`GpuFur::instance`].
    color_view: wgpu::TextureView,
    edges: wgpu::Buffer,
    /// The mesh's mean edge over its bounding-box diagonal.
    mean_edge: f32,
    /// The groom every technique samples (neutral until [`GpuFur::set_groom`]).
    groom: GpuGroom,
}

/// What fur is made from, besides its geometry: the baked textures, the look, the length, the
/// CPU mesh (for the fin edges, UVs and colours) and the colour map.
#[derive(Debug, Clone, Copy)]
pub struct FurDesc<'a> {
    /// The bake's volume and fin textures.
    pub textures: &'a GpuFurTextures,
    /// How it is drawn.
    pub look: &'a FurLook,
    /// Fur length at full length (vertex colour alpha 1), in world units.
    pub length: f32,
    /// The mesh it grows on, in the vertex order of the geometry.
    pub mesh: &'a Mesh,
    /// Colour map (sRGB RGBA8); white when None.
    pub color_map: Option<ImageRef<'a>>,
    /// Linear RGBA factor on the colour map.
    pub base_color: Vec4,
}

/// Shell layers a fur's density stands for: its shells, or for ray-marched fur the converged
/// reference's [`FurLook::MAX_SHELLS`] (a ray sees the volume's opacity once per 1 / 64 of the
/// coat's height it crosses, as through 64 shells).
pub fn coat_layers(look: &FurLook) -> u32 {
    if look.raymarch {
        FurLook::MAX_SHELLS
    } else {
        look.shells
    }
}

/// Fur uniforms for `look` with fur `length` in world units and a base colour factor;
/// `coat_depth` is the mean optical depth of one shell ([`AlphaHistogram::coat_depth`]);
/// `groom` the groom's uniform terms ([`GpuGroom::terms`]: length_max, whether its maps are in
/// UV set 0).
pub fn fur_uniforms(
    look: &FurLook,
    length: f32,
    slices: u32,
    base_color: Vec4,
    coat_depth: f32,
    (length_max, in_set0): (f32, f32),
) -> FurUniforms {
    // The coat's optical depth along the normal: what every shell draws, through all of them
    // (the ray march is as dense as the converged reference's shells).
    let tau = coat_depth * coat_layers(look) as f32;
    let shift = look.highlight_shift.to_radians();
    let tint = Vec3::from(look.tint) * base_color.truncate();
    let comb = Vec3::from(look.comb).normalize_or_zero();
    FurUniforms {
        color: tint.extend(look.density),
        // Shadow casters and the deep opacity map stand for as many shells as the fur is dense.
        shape: Vec4::new(length, look.tiling, coat_layers(look) as f32, slices as f32),
        comb: comb.extend(look.comb_strength),
        shade: Vec4::new(
            look.root_darkening,
            look.spacing,
            look.fin_opacity,
            look.fin_fade,
        ),
        lighting: Vec4::new(look.ka, look.kd, look.ks, look.exponent),
        hair: Vec4::new(
            shift.sin(),
            look.highlight_width.to_radians(),
            look.primary,
            look.secondary,
        ),
        hair2: Vec4::new(
            look.transmission,
            look.secondary_noise,
            look.hair_variation,
            // The lighting model is a pipeline constant (passes::fur::ShadeVariant).
            look.raymarch_quality,
        ),
        tip: Vec3::from(look.tip_color).extend(look.occlusion * tau),
        coat: Vec4::new(
            tau,
            look.shadow_density,
            (-0.5 * shift).sin(),
            (-1.5 * shift).sin(),
        ),
        // y: what the groom's shape map means by length 1 (GpuGroom::length_max; 1 neutral);
        // z: 1 when its maps are in UV set 0 (the ray march follows its ray through them).
        groom: Vec4::new(look.groom, length_max, in_set0, 0.0),
    }
}

/// Group 1 of the shell and fin passes.
fn fur_bind_group(
    device: &wgpu::Device,
    layouts: &Layouts,
    uniforms: &wgpu::Buffer,
    textures: &GpuFurTextures,
    color_view: &wgpu::TextureView,
    tips: &wgpu::Buffer,
    groom: &GpuGroom,
) -> wgpu::BindGroup {
    crate::gpu::layouts::bind_in_order(
        device,
        "GpuFur::bind_group",
        &layouts.fur,
        &[
            uniforms.as_entire_binding(),
            wgpu::BindingResource::TextureView(&textures.volume_view),
            wgpu::BindingResource::TextureView(&textures.fin_view),
            wgpu::BindingResource::TextureView(color_view),
            wgpu::BindingResource::Sampler(&textures.sampler),
            tips.as_entire_binding(),
            groom.vertices.as_entire_binding(),
            wgpu::BindingResource::TextureView(&groom.shape),
            wgpu::BindingResource::TextureView(&groom.tint),
        ],
    )
}

/// Group 3 of the fin pass: the vertices, attributes and fin edges as storage.
fn fin_bind_group(
    device: &wgpu::Device,
    layouts: &Layouts,
    geometry: &FurGeometry,
    edges: &wgpu::Buffer,
) -> wgpu::BindGroup {
    crate::gpu::layouts::bind_in_order(
        device,
        "GpuFur::fin_bind_group",
        &layouts.fin_geometry,
        &[
            geometry.vertices.as_entire_binding(),
            geometry.attributes.as_entire_binding(),
            edges.as_entire_binding(),
        ],
    )
}

impl GpuFur {
    /// Fur for `gpu_mesh` (uploaded from `mesh`, whose edges become fins), `length` in world
    /// units, coloured by `color_map` (sRGB; white when None) times `base_color`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        textures: &GpuFurTextures,
        look: &FurLook,
        length: f32,
        mesh: &Mesh,
        gpu_mesh: &GpuMesh,
        color_map: Option<ImageRef<'_>>,
        base_color: Vec4,
    ) -> GpuFur {
        let desc = FurDesc {
            textures,
            look,
            length,
            mesh,
            color_map,
            base_color,
        };
        Self::with_geometry(device, queue, layouts, &desc, FurGeometry::of(gpu_mesh))
    }

    /// Fur described by `desc`, drawn from `geometry` (whose vertex order is `desc.mesh`'s).
    pub fn with_geometry(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        desc: &FurDesc<'_>,
        geometry: FurGeometry,
    ) -> GpuFur {
        let FurDesc {
            textures,
            look,
            length,
            mesh,
            base_color,
            ..
        } = *desc;
        let mean_edge = mesh.mean_edge_length() / mesh.bounds().diagonal().max(1e-9);
        let groom = GpuGroom::new(device, queue, None, mesh);
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuFur::uniforms"),
            contents: bytemuck::bytes_of(&fur_uniforms(
                look,
                length,
                textures.slices,
                base_color,
                textures.alpha.coat_depth(look.density),
                groom.terms(),
            )),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let vertex_count = mesh.vertex_count() as u32;
        // Zero-initialised by wgpu; at least one element, as a storage binding may not be empty.
        let tips = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("GpuFur::tips"),
            size: u64::from(vertex_count.max(1)) * 16,
            usage: wgpu::BufferUsages::STORAGE
                | wgpu::BufferUsages::COPY_DST
                | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let color = upload_srgb_image(device, queue, "GpuFur::color_map", desc.color_map);
        let color_view = color.create_view(&Default::default());
        let bind_group = fur_bind_group(
            device,
            layouts,
            &uniforms,
            textures,
            &color_view,
            &tips,
            &groom,
        );
        let mut edges = fin_edges(mesh);
        if edges.is_empty() {
            // A storage binding may not be empty; one degenerate edge is never visible.
            edges.push(FinEdge {
                v0: 0,
                v1: 0,
                o0: 0,
                o1: FinEdge::NONE,
            });
        }
        let fin_count = if mesh.triangle_count() == 0 {
            0
        } else {
            edges.len() as u32
        };
        let edge_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuFur::fin_edges"),
            contents: bytemuck::cast_slice(&edges),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let fin_bind_group = fin_bind_group(device, layouts, &geometry, &edge_buffer);
        let mut terms: Vec<[f32; 4]> = (pelage_core::fur::raymarch::march_terms(mesh).iter())
            .map(|t| [t.uv_scale[0], t.uv_scale[1], t.curvature, 0.0])
            .collect();
        if terms.is_empty() {
            terms.push([1.0, 1.0, 0.0, 0.0]);
        }
        let terms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuFur::march_terms"),
            contents: bytemuck::cast_slice(&terms),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let march_bind_group = crate::gpu::layouts::bind_in_order(
            device,
            "GpuFur::march_bind_group",
            &layouts.raymarch,
            &[terms.as_entire_binding()],
        );
        GpuFur {
            march_bind_group,
            march_terms: terms,
            look: look.clone(),
            geometry,
            uniforms,
            bind_group,
            fin_bind_group,
            fin_count,
            length,
            vertex_count,
            tips,
            strands: None,
            base_color,
            slices: textures.slices,
            alpha: textures.alpha.clone(),
            color_view,
            edges: edge_buffer,
            mean_edge,
            groom,
        }
    }

    /// The same fur on another copy of its mesh, `geometry` (same vertex order and indices;
    /// `textures` the ones this fur was made with): the colour map, fin edges and march terms
    /// are shared, the uniforms (the look), the simulated tips and the bind groups that name
    /// the vertices are its own. No strands. For herds of one creature skinned apart.
    pub fn instance(
        &self,
        device: &wgpu::Device,
        layouts: &Layouts,
        textures: &GpuFurTextures,
        geometry: FurGeometry,
    ) -> GpuFur {
        let uniforms = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuFur::uniforms"),
            contents: bytemuck::bytes_of(&fur_uniforms(
                &self.look,
                self.length,
                self.slices,
                self.base_color,
                self.alpha.coat_depth(self.look.density),
                self.groom.terms(),
            )),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let tips = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("GpuFur::tips"),
            size: self.tips.size(),
            usage: self.tips.usage(),
            mapped_at_creation: false,
        });
        let bind_group = fur_bind_group(
            device,
            layouts,
            &uniforms,
            textures,
            &self.color_view,
            &tips,
            &self.groom,
        );
        let fin_bind_group = fin_bind_group(device, layouts, &geometry, &self.edges);
        GpuFur {
            look: self.look.clone(),
            geometry,
            uniforms,
            bind_group,
            fin_bind_group,
            fin_count: self.fin_count,
            length: self.length,
            vertex_count: self.vertex_count,
            tips,
            strands: None,
            march_bind_group: self.march_bind_group.clone(),
            march_terms: self.march_terms.clone(),
            base_color: self.base_color,
            slices: self.slices,
            alpha: self.alpha.clone(),
            color_view: self.color_view.clone(),
            edges: self.edges.clone(),
            mean_edge: self.mean_edge,
            groom: self.groom.clone(),
        }
    }

    /// Grows `strands` (made on `mesh`, this fur's mesh) on this fur, drawn as wide as its look's
    /// `strand_width` says; `None` removes them.
    pub fn set_strands(
        &mut self,
        device: &wgpu::Device,
        layouts: &Layouts,
        mesh: &Mesh,
        strands: Option<&pelage_core::fur::strands::Strands>,
    ) {
        self.strands = strands.map(|s| {
            crate::resources::strands::GpuStrands::new(
                device,
                layouts,
                (&self.geometry.vertices, &self.geometry.attributes),
                mesh,
                s,
                self.look.strand_width,
            )
        });
    }

    /// The linear RGBA factor on the colour map it was made with.
    pub fn base_color(&self) -> Vec4 {
        self.base_color
    }

    /// Whether its shells evaluate their light terms once a vertex
    /// ([`FurLook::light_per_vertex`] of its look and mesh).
    pub fn light_per_vertex(&self) -> bool {
        self.look.light_per_vertex(self.mean_edge)
    }

    /// Triangles of the mesh the fur grows on.
    pub fn triangle_count(&self) -> u64 {
        self.geometry.index_count as u64 / 3
    }

    /// Changes the shell count (and the rest of the look) keeping the colour factor it was made
    /// with; for benchmarks and the viewer.
    pub fn set_shells(&mut self, queue: &wgpu::Queue, look: &FurLook) {
        let base = self.base_color;
        self.set_look(queue, look, self.slices, base);
    }

    /// Changes the look (shell count, colours, ...) without rebuilding anything else.
    pub fn set_look(&mut self, queue: &wgpu::Queue, look: &FurLook, slices: u32, base_color: Vec4) {
        self.look = look.clone();
        if let Some(s) = &self.strands {
            s.set_width(queue, look.strand_width);
        }
        queue.write_buffer(
            &self.uniforms,
            0,
            bytemuck::bytes_of(&fur_uniforms(
                look,
                self.length,
                slices,
                base_color,
                self.alpha.coat_depth(look.density),
                self.groom.terms(),
            )),
        );
    }

    /// Grooms this fur with `groom` (its maps in its UV set of `mesh`, this fur's mesh; `None`
    /// or a groom without maps: the neutral groom). `textures` are the ones it was made with.
    /// Strands grown before keep their roots: grow them again to follow a new density.
    pub fn set_groom(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        textures: &GpuFurTextures,
        groom: Option<&pelage_core::groom::Groom>,
        mesh: &Mesh,
    ) {
        self.groom.update(device, queue, groom, mesh);
        self.bind_group = fur_bind_group(
            device,
            layouts,
            &self.uniforms,
            textures,
            &self.color_view,
            &self.tips,
            &self.groom,
        );
        let look = self.look.clone();
        self.set_look(queue, &look, self.slices, self.base_color);
    }

    /// Its groom on the GPU.
    pub fn groom(&self) -> &GpuGroom {
        &self.groom
    }
}
