//! A character's groom on the GPU ([`GpuGroom`]): what every fur technique samples of
//! [`pelage_core::groom::Groom`]. Per pixel, two maps in the groom's UV set (0 or 1): the shape
//! (r length in look lengths over `length_max`, g density, b clump) and the tint (sRGB). Per
//! vertex, the comb in the tangent frame and the length, sampled from the maps at the vertex's
//! groom UV, and that UV, which the shells, fins, strands and ray march interpolate to sample the
//! maps per pixel (they bend and stretch the hair per vertex, and cut, thin and tint it per
//! pixel). Without a groom, 1x1 neutral maps and neutral vertices at UV set 0: every product and
//! sum they enter is exact, so the picture does not change by a bit.

use pelage_core::groom::{Groom, GroomMap, MapKind};
use pelage_core::mesh::Mesh;
use wgpu::util::DeviceExt;

/// The groom of one fur: the per-pixel maps and the per-vertex values.
#[derive(Debug, Clone)]
pub struct GpuGroom {
    /// Rgba8Unorm: r length / `length_max`, g density, b clump, a 1 (fur group 1 binding 7).
    pub shape: wgpu::TextureView,
    /// Rgba8UnormSrgb tint (fur group 1 binding 8).
    pub tint: wgpu::TextureView,
    /// Per vertex two `vec4<f32>` ([`vertex_groom`]): comb along T and B, length in look
    /// lengths, 1; the vertex's groom UV (binding 6; the simulation's binding 5).
    pub vertices: wgpu::Buffer,
    /// What r = 1 of the shape map means, in look lengths (the uniform's `groom.y`).
    pub length_max: f32,
    /// Whether any map is set (false: the neutral groom).
    pub painted: bool,
    /// The UV set its maps are in ([`Groom::tex_coord`]; 0 for the neutral groom).
    pub tex_coord: u32,
}

/// One vertex's groom as the shaders read it (fur_common.wgsl's `GroomVertex`): comb x (along
/// T), comb y (along B), length in look lengths, 1; then where the vertex lies in the groom's
/// UV set, 0, 0. Neutral (and at UV set 0) without a groom or where the mesh lacks its UV set.
pub fn vertex_groom(groom: Option<&Groom>, mesh: &Mesh) -> Vec<[f32; 8]> {
    let n = mesh.vertex_count().max(1);
    let uv0 = |i: usize| mesh.uvs.get(i).copied().unwrap_or_default();
    match groom {
        Some(g) if !g.is_empty() && !g.uvs(mesh).is_empty() => (g.uvs(mesh).iter())
            .map(|&uv| {
                let s = g.at(uv);
                [s.comb.x, s.comb.y, s.length, 1.0, uv.x, uv.y, 0.0, 0.0]
            })
            .collect(),
        _ => (0..n)
            .map(|i| {
                let uv = uv0(i);
                [0.0, 0.0, 1.0, 1.0, uv.x, uv.y, 0.0, 0.0]
            })
            .collect(),
    }
}

/// The shape map's texels: length, density and clump packed into one RGBA8 map at the size of
/// the largest of them (the others resampled to it); `None` when none is set.
pub fn shape_texels(groom: &Groom) -> Option<GroomMap> {
    let kinds = [MapKind::Length, MapKind::Density, MapKind::Clump];
    let (w, h) =
        (kinds.iter())
            .filter_map(|&k| groom.map(k))
            .fold(None, |acc: Option<(u32, u32)>, m| match acc {
                None => Some((m.width, m.height)),
                Some((w, h)) => Some((w.max(m.width), h.max(m.height))),
            })?;
    let channel = |k: MapKind| -> Vec<u8> {
        match groom.map(k) {
            Some(m) => (m.resampled(w, h).texels.chunks_exact(4))
                .map(|t| t[0])
                .collect(),
            None => vec![groom.neutral_texel(k)[0]; (w * h) as usize],
        }
    };
    let (l, d, c) = (
        channel(MapKind::Length),
        channel(MapKind::Density),
        channel(MapKind::Clump),
    );
    let mut texels = Vec::with_capacity((w * h * 4) as usize);
    for i in 0..(w * h) as usize {
        texels.extend([l[i], d[i], c[i], 255]);
    }
    Some(GroomMap {
        width: w,
        height: h,
        texels,
    })
}

fn upload(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    label: &str,
    map: Option<&GroomMap>,
    format: wgpu::TextureFormat,
    neutral: [u8; 4],
) -> wgpu::TextureView {
    let one = GroomMap::filled(1, 1, neutral);
    let map = map.unwrap_or(&one);
    // A full mip chain (box filter): fur far from the eye samples a coarse level instead of
    // scattering over a large map (on a CPU rasteriser, cache misses are most of its cost).
    let levels = pelage_core::fur::mips::full_chain_levels(map.width, map.height);
    let mut data = map.texels.clone();
    let (mut w, mut h, mut level) = (map.width, map.height, map.texels.clone());
    for _ in 1..levels {
        level = pelage_core::fur::mips::downsample(&level, w, h, 1);
        (w, h) = ((w / 2).max(1), (h / 2).max(1));
        data.extend_from_slice(&level);
    }
    device
        .create_texture_with_data(
            queue,
            &wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width: map.width,
                    height: map.height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: levels,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::MipMajor,
            &data,
        )
        .create_view(&Default::default())
}

impl GpuGroom {
    /// `groom` (validated: a map that fails [`Groom::validate`] is left out) on the fur of
    /// `mesh`; `None`, or a groom without maps, is the neutral groom.
    pub fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        groom: Option<&Groom>,
        mesh: &Mesh,
    ) -> GpuGroom {
        let groom = groom.filter(|g| g.validate().is_ok() && !g.is_empty());
        let shape = groom.and_then(shape_texels);
        let length_max = match (groom, &shape) {
            (Some(g), Some(_)) => g.length_max,
            // A neutral shape map holds 255: length 1.
            _ => 1.0,
        };
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("GpuGroom::vertices"),
            contents: bytemuck::cast_slice(&vertex_groom(groom, mesh)),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        });
        GpuGroom {
            shape: upload(
                device,
                queue,
                "GpuGroom::shape",
                shape.as_ref(),
                wgpu::TextureFormat::Rgba8Unorm,
                // Length 1 (over a length_max of 1), density 1, no clumping.
                [255, 255, 0, 255],
            ),
            tint: upload(
                device,
                queue,
                "GpuGroom::tint",
                groom.and_then(|g| g.color.as_ref()),
                wgpu::TextureFormat::Rgba8UnormSrgb,
                [255; 4],
            ),
            vertices,
            length_max,
            painted: groom.is_some(),
            tex_coord: groom.map_or(0, |g| g.tex_coord),
        }
    }

    /// The fur uniform's groom terms: `length_max`, and 1 when the maps are in UV set 0 (the
    /// ray march follows its ray through them), 0 in set 1.
    pub fn terms(&self) -> (f32, f32) {
        (self.length_max, if self.tex_coord == 0 { 1.0 } else { 0.0 })
    }
}

impl GpuGroom {
    /// Changes it to `groom`: new maps, the per-vertex values written into the same buffer
    /// (so that the simulation's bind group, which names it, stays valid).
    pub fn update(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        groom: Option<&Groom>,
        mesh: &Mesh,
    ) {
        let fresh = GpuGroom::new(device, queue, groom, mesh);
        let valid = groom.filter(|g| g.validate().is_ok() && !g.is_empty());
        queue.write_buffer(
            &self.vertices,
            0,
            bytemuck::cast_slice(&vertex_groom(valid, mesh)),
        );
        *self = GpuGroom {
            vertices: self.vertices.clone(),
            ..fresh
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shape_map_packs_length_density_and_clump_at_the_largest_size() {
        let g = Groom {
            length: Some(GroomMap::filled(2, 2, [100, 0, 0, 255])),
            density: Some(GroomMap::filled(4, 1, [50, 0, 0, 255])),
            ..Groom::default()
        };
        let s = shape_texels(&g).unwrap();
        assert_eq!((s.width, s.height), (4, 2));
        assert!(s.texels.chunks_exact(4).all(|t| t == [100, 50, 0, 255]));
        assert!(shape_texels(&Groom::default()).is_none());
    }

    #[test]
    fn neutral_vertices_without_a_groom() {
        let mesh = pelage_core::procedural::uv_sphere(1.0, 8, 4);
        let v = vertex_groom(None, &mesh);
        assert_eq!(v.len(), mesh.vertex_count());
        assert!(v.iter().all(|g| g[..4] == [0.0, 0.0, 1.0, 1.0]));
        assert!((v.iter().zip(&mesh.uvs)).all(|(g, uv)| g[4..] == [uv.x, uv.y, 0.0, 0.0]));
    }

    #[test]
    fn a_groom_in_uv_set_1_samples_its_maps_there() {
        let mut mesh = pelage_core::procedural::uv_sphere(1.0, 8, 4);
        // Set 1: every vertex at u = 0.75, the right texel of a 2 x 1 length map (0).
        mesh.uvs1 = vec![glam::Vec2::new(0.75, 0.5); mesh.vertex_count()];
        let g = Groom {
            tex_coord: 1,
            length: Some(GroomMap {
                width: 2,
                height: 1,
                texels: vec![255, 0, 0, 255, 0, 0, 0, 255],
            }),
            ..Groom::default()
        };
        let v = vertex_groom(Some(&g), &mesh);
        assert!(
            v.iter().all(|g| g[2] == 0.0 && g[4..6] == [0.75, 0.5]),
            "{:?}",
            v[0]
        );
        // Without set 1 the mesh takes the neutral groom.
        mesh.uvs1.clear();
        assert!(vertex_groom(Some(&g), &mesh).iter().all(|g| g[2] == 1.0));
    }
}
