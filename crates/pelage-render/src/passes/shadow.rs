//! ShadowPass: the directional light's depth map, drawn after skinning and before anything
//! else, from the same skinned vertex buffers. Sampled with 3x3 PCF by the opaque, fin and shell
//! shaders (`shadow_factor` in common.wgsl); the shells sample it at their own height, which is
//! how the fur self-shadows (see ARCHITECTURE.md).
//!
//! The map is an orthographic box looking down the light ([`fit_shadow`]): around the part of
//! the scene the camera sees (a sphere around the view frustum, cut off where the scene's bounds
//! end) when that is smaller than the scene, else around the scene's bounds. The box's size
//! depends only on the frustum's shape and the bounds, not on where the camera looks, and its
//! centre is snapped to whole texels in light space: moving or turning the camera does not make
//! shadow edges shimmer. Depth always spans the whole scene, so casters outside the view still
//! cast into it.

use crate::frame::context::FrameContext;
use crate::gpu::layouts::Layouts;
use crate::gpu::samplers::caster_depth_state;
use crate::gpu::target::DEPTH_FORMAT;
use crate::gpu::uniforms::ShadowUniforms;
use glam::{Mat4, Vec3};
use pelage_core::camera::Camera;
use pelage_core::mesh::Aabb;
use pelage_core::scene_graph::FrameStats;

/// Side of the square shadow map, in texels.
pub const SHADOW_MAP_SIZE: u32 = 2048;

/// The light's depth maps and the pipeline that draws opaque casters into them.
#[derive(Debug)]
pub struct ShadowPass {
    /// Opaque casters (depth only).
    pub pipeline: wgpu::RenderPipeline,
    /// Everything casts: opaque objects and the fur's shells.
    pub view: wgpu::TextureView,
    /// Opaque casters only, read by the fur itself (see common.wgsl, `body_shadow_factor`).
    pub body_view: wgpu::TextureView,
    /// The light's view-projection ([`ShadowUniforms`]), group 0 of the caster pipeline.
    pub uniforms: wgpu::Buffer,
    /// Group 0 of the caster pipeline.
    pub bind_group: wgpu::BindGroup,
    /// Side of the maps in texels.
    pub size: u32,
}

/// A fitted shadow map: world to shadow clip space, and the size of one texel in world units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadowFit {
    /// World to the shadow map's clip space (x, y in -1..1, z 0 nearest the light to 1).
    pub light_view_proj: Mat4,
    /// Side of one shadow-map texel in world units.
    pub texel: f32,
    /// True when the map covers the camera's view rather than the whole of the bounds.
    pub fitted_to_view: bool,
    /// Shadow-map uv per world unit across the light's view at the subject (the fur's soft
    /// shadow radius is its length times this).
    pub uv_per_world: f32,
    /// Light clip depth per world unit along the light's view at the subject (the deep
    /// opacity map's layers are fur lengths in it). Exact for a directional light; for a lamp,
    /// true at the bounds' centre and off by the square of the distance ratio elsewhere.
    pub depth_per_world: f32,
}

/// Fits a perspective shadow map of a lamp at `position` around `bounds` (all casters and
/// receivers): the lamp looks at the bounds' centre with a square frustum that holds their
/// sphere (at most 160 degrees wide when the lamp is inside it), depth 0 at the sphere's near
/// side to 1 at its far side. The sphere's radius is rounded up as [`fit_shadow`]'s is, so
/// that a character's changing bounds keep the map's texel size.
pub fn fit_spot_shadow(position: Vec3, bounds: &Aabb, size: u32) -> ShadowFit {
    let center = if bounds.is_empty() {
        Vec3::ZERO
    } else {
        bounds.center()
    };
    let r = quantised_radius(bounds.diagonal() * 0.5);
    let to = center - position;
    let d = to.length().max(1e-4);
    let dir = to / d;
    let max_half = 80f32.to_radians();
    let half = if d > r * 1.02 {
        (r / d).asin().min(max_half)
    } else {
        max_half
    };
    let near = (d - r).max(0.02 * d).max(1e-4);
    let far = (d + r).max(near * 1.01);
    let up = if dir.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
    let view_m = glam::camera::rh::view::look_at_mat4(position, center, up);
    let proj = glam::camera::rh::proj::directx::perspective(2.0 * half, 1.0, near, far);
    let m = proj * view_m;
    let extent = d * half.tan();
    let step = 1e-3 * r.max(1e-4);
    let z0 = m.project_point3(center).z;
    let z1 = m.project_point3(center + dir * step).z;
    ShadowFit {
        light_view_proj: m,
        texel: 2.0 * extent / size as f32,
        fitted_to_view: false,
        uv_per_world: 0.5 / extent,
        depth_per_world: ((z1 - z0) / step).abs(),
    }
}

/// World to shadow clip space for light direction `to_light` (toward the light) covering
/// `bounds`, snapped to texels of a `size` map. Depth runs 0 (nearest the light) to 1.
#[cfg(test)]
fn light_view_proj(to_light: Vec3, bounds: &Aabb, size: u32) -> Mat4 {
    fit_shadow(to_light, bounds, size, None).light_view_proj
}

/// Where the shadow map is fitted: the camera, its aspect ratio and the farthest distance from
/// the eye at which receivers need shadows.
#[derive(Debug, Clone, Copy)]
pub struct ShadowView<'a> {
    /// The camera the frame is drawn from.
    pub camera: &'a Camera,
    /// Width over height of the frame.
    pub aspect: f32,
    /// Farthest distance from the eye (world units) at which receivers need shadows; may be
    /// infinite.
    pub distance: f32,
}

/// The sphere around the part of the view frustum that can hold shadowed receivers in the
/// bounds' sphere: from the near plane to the nearest of the farthest point of that sphere,
/// the far plane and the shadow distance. Its radius is rounded up to a power of 2^(1/8) so
/// that small camera moves keep the same texel size.
fn view_sphere(view: &ShadowView<'_>, bounds_center: Vec3, bounds_radius: f32) -> (Vec3, f32) {
    let (camera, aspect) = (view.camera, view.aspect);
    let forward = (camera.target - camera.eye).normalize_or(Vec3::NEG_Z);
    let far = (camera.eye.distance(bounds_center) + bounds_radius)
        .min(camera.far)
        .min(view.distance)
        .max(camera.near * 2.0);
    let near = camera.near;
    // Half-diagonal of the frustum slice at distance d, per unit distance.
    let t = (camera.fov_y * 0.5).tan();
    let k2 = t * t * (1.0 + aspect * aspect);
    // Centre on the axis at distance c minimising the larger distance to the near and far
    // corners: |c - near|^2 + near^2 k2 = |far - c|^2 + far^2 k2.
    let c = ((far * far - near * near) * (1.0 + k2) / (2.0 * (far - near))).clamp(near, far);
    let radius = ((far - c).powi(2) + far * far * k2).sqrt();
    (camera.eye + forward * c, quantised_radius(radius))
}

/// `r` rounded up to a power of 2^(1/8): a box whose size changes a little (a character's posed
/// bounds, a camera's reach) keeps its texel size, and so its shadow edges, until it changes by
/// more than 9%.
fn quantised_radius(r: f32) -> f32 {
    let steps = (r.max(1e-3).log2() * 8.0).ceil();
    2f32.powf(steps / 8.0)
}

/// Fits the shadow map of light direction `to_light` to `bounds` (all casters and receivers),
/// or, when `view` sees less than that, to the view. Snapped to texels of a `size` map.
pub fn fit_shadow(
    to_light: Vec3,
    bounds: &Aabb,
    size: u32,
    view: Option<ShadowView<'_>>,
) -> ShadowFit {
    let dir = to_light.normalize_or(Vec3::Y);
    let center = if bounds.is_empty() {
        Vec3::ZERO
    } else {
        bounds.center()
    };
    let scene_radius = quantised_radius(bounds.diagonal() * 0.5);
    let (xy_center, radius, fitted_to_view) = match view {
        Some(v) => {
            let (c, r) = view_sphere(&v, center, scene_radius);
            if r < scene_radius {
                (c, r, true)
            } else {
                (center, scene_radius, false)
            }
        }
        None => (center, scene_radius, false),
    };
    let up = if dir.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
    // Light space with its origin at the world origin, so snapping is relative to a fixed grid.
    let view_m = glam::camera::rh::view::look_at_mat4(Vec3::ZERO, -dir, up);
    let texel = 2.0 * radius / size as f32;
    let c = view_m.transform_point3(xy_center);
    let z = view_m.transform_point3(center).z;
    let snapped = Vec3::new(
        (c.x / texel).round() * texel,
        (c.y / texel).round() * texel,
        z,
    );
    // Right-handed view looks down -z: the box spans z in [z - r, z + r] of the whole scene.
    let proj = glam::camera::rh::proj::directx::orthographic(
        snapped.x - radius,
        snapped.x + radius,
        snapped.y - radius,
        snapped.y + radius,
        -(snapped.z + scene_radius),
        -(snapped.z - scene_radius),
    );
    let light_view_proj = proj * view_m;
    ShadowFit {
        light_view_proj,
        texel,
        fitted_to_view,
        uv_per_world: crate::frame::draws::uv_per_world(&light_view_proj),
        depth_per_world: light_view_proj.row(2).truncate().length(),
    }
}

impl ShadowPass {
    /// The maps (at most [`SHADOW_MAP_SIZE`], within the device's limit) and caster pipeline.
    pub fn new(device: &wgpu::Device, layouts: &Layouts) -> ShadowPass {
        let size = SHADOW_MAP_SIZE.min(device.limits().max_texture_dimension_2d);
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING;
        let map = |label| crate::gpu::target::square_view(device, label, size, DEPTH_FORMAT, usage);
        let view = map("ShadowPass::map");
        let body_view = map("ShadowPass::body_map");
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("ShadowPass::layout"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(size_of::<ShadowUniforms>() as u64),
                },
                count: None,
            }],
        });
        let uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("ShadowPass::uniforms"),
            size: size_of::<ShadowUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("ShadowPass::bind_group"),
            layout: &layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniforms.as_entire_binding(),
            }],
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("ShadowPass::shader"),
            source: wgpu::ShaderSource::Wgsl(crate::gpu::shaders::shadow().into()),
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("ShadowPass::pipeline_layout"),
            bind_group_layouts: &[Some(&layout), Some(&layouts.object)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("ShadowPass::pipeline"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(crate::resources::mesh::GpuVertex::LAYOUT)],
            },
            fragment: None,
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(caster_depth_state()),
            multisample: Default::default(),
            multiview_mask: None,
            cache: None,
        });
        ShadowPass {
            pipeline,
            view,
            body_view,
            uniforms,
            bind_group,
            size,
        }
    }
}

impl ShadowPass {
    /// The maps a frame draws, in order, each with whether the fur's hashed casters go into it
    /// (the caller records them: the renderer sequences the fur's shadow work). Without fur,
    /// the full map alone; with fur, the body's map (opaque casters only, read by the fur and
    /// the skin under it), then, unless the deep opacity map takes the fur's part, the full
    /// one (the fur's shells cast too, read by every other opaque surface).
    pub fn maps(&self, furry: bool, deep: bool) -> Vec<(&wgpu::TextureView, bool)> {
        if !furry {
            vec![(&self.view, false)]
        } else if deep {
            vec![(&self.body_view, false)]
        } else {
            vec![(&self.body_view, false), (&self.view, true)]
        }
    }

    /// Begins a depth pass into `view` (one of [`ShadowPass::maps`]), cleared, with the opaque
    /// casters' pipeline and group 0 set.
    pub fn begin_pass<'e>(
        &self,
        enc: &'e mut wgpu::CommandEncoder,
        view: &wgpu::TextureView,
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) -> wgpu::RenderPass<'e> {
        let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("ShadowPass::render_pass"),
            color_attachments: &[],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass
    }

    /// Every object of the frame as an opaque caster (culled or not: things out of view cast
    /// into the map), into a pass from [`ShadowPass::begin_pass`].
    pub fn record_casters(
        &self,
        pass: &mut wgpu::RenderPass<'_>,
        frame: &FrameContext<'_, '_>,
        stats: &mut FrameStats,
    ) {
        for (i, o) in frame.scene.objects.iter().enumerate() {
            frame.objects.bind(pass, 1, i);
            pass.set_vertex_buffer(0, o.mesh.vertices.slice(..));
            pass.set_index_buffer(o.mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..o.mesh.index_count, 0, 0..1);
            stats.draw_calls += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bounds() -> Aabb {
        Aabb {
            min: Vec3::new(-2.0, 0.0, -1.0),
            max: Vec3::new(2.0, 3.0, 1.0),
        }
    }

    /// The eight corners of `b`.
    fn corners(b: &Aabb) -> [Vec3; 8] {
        std::array::from_fn(|i| {
            Vec3::new(
                if i & 1 == 0 { b.min.x } else { b.max.x },
                if i & 2 == 0 { b.min.y } else { b.max.y },
                if i & 4 == 0 { b.min.z } else { b.max.z },
            )
        })
    }

    #[test]
    fn a_lamps_map_holds_the_bounds_and_measures_at_their_centre() {
        let lamp = Vec3::new(3.0, 6.0, 2.0);
        let fit = fit_spot_shadow(lamp, &bounds(), 1024);
        let b = bounds();
        for p in corners(&b) {
            let c = fit.light_view_proj.project_point3(p);
            assert!(c.x.abs() <= 1.0 && c.y.abs() <= 1.0, "{p} at {c}");
            assert!((0.0..=1.0).contains(&c.z), "{p} at depth {}", c.z);
        }
        // The centre is in the middle; nearer the lamp is shallower.
        let c = fit.light_view_proj.project_point3(b.center());
        assert!(c.x.abs() < 1e-4 && c.y.abs() < 1e-4, "{c}");
        let toward = b.center() + (lamp - b.center()).normalize() * 0.1;
        assert!(fit.light_view_proj.project_point3(toward).z < c.z);
        // One world unit across at the centre is uv_per_world of the map; one along the view
        // is depth_per_world of depth, both to a few percent for small steps.
        let dir = (b.center() - lamp).normalize();
        let side = dir.cross(Vec3::Y).normalize();
        let h = 0.01;
        let du = (fit
            .light_view_proj
            .project_point3(b.center() + side * h)
            .truncate()
            - c.truncate())
        .length()
            * 0.5
            / h;
        assert!(
            (du / fit.uv_per_world - 1.0).abs() < 0.03,
            "{du} against {}",
            fit.uv_per_world
        );
        let dz = (fit.light_view_proj.project_point3(b.center() + dir * h).z - c.z) / h;
        assert!(
            (dz / fit.depth_per_world - 1.0).abs() < 0.03,
            "{dz} against {}",
            fit.depth_per_world
        );
        // The directional fit measures the same way (exactly: it is linear).
        let o = fit_shadow(Vec3::new(-0.4, 0.8, 0.6), &b, 1024, None);
        let z = |p: Vec3| o.light_view_proj.project_point3(p).z;
        let l = Vec3::new(-0.4, 0.8, 0.6).normalize();
        let dz = (z(b.center() - l * h) - z(b.center())) / h;
        assert!(
            (dz / o.depth_per_world - 1.0).abs() < 1e-3,
            "{dz} against {}",
            o.depth_per_world
        );
    }

    #[test]
    fn the_bounds_fit_inside_the_map() {
        let m = light_view_proj(Vec3::new(-0.4, 0.8, 0.6), &bounds(), 2048);
        let b = bounds();
        for p in corners(&b) {
            let c = m.project_point3(p);
            assert!(
                c.x.abs() <= 1.0 && c.y.abs() <= 1.0 && (0.0..=1.0).contains(&c.z),
                "{p} -> {c}"
            );
        }
    }

    #[test]
    fn a_sub_texel_move_keeps_the_texel_grid() {
        let dir = Vec3::new(-0.4, 0.8, 0.6);
        let a = light_view_proj(dir, &bounds(), 2048);
        let shifted = Aabb {
            min: bounds().min + Vec3::splat(1e-4),
            max: bounds().max + Vec3::splat(1e-4),
        };
        let b = light_view_proj(dir, &shifted, 2048);
        // A fixed world point lands on the same shadow-map position: no shimmer.
        let p = Vec3::new(0.3, 1.0, 0.2);
        let (pa, pb) = (a.project_point3(p), b.project_point3(p));
        assert!(
            (pa.x - pb.x).abs() < 1e-6 && (pa.y - pb.y).abs() < 1e-6,
            "{pa} {pb}"
        );
    }

    fn sv(camera: &Camera, aspect: f32) -> ShadowView<'_> {
        ShadowView {
            camera,
            aspect,
            distance: f32::INFINITY,
        }
    }

    fn street() -> Aabb {
        Aabb {
            min: Vec3::new(-40.0, 0.0, -40.0),
            max: Vec3::new(40.0, 6.0, 40.0),
        }
    }

    fn close_camera(eye: Vec3, target: Vec3) -> Camera {
        Camera {
            near: 0.1,
            far: 20.0,
            ..Camera::look_at(eye, target)
        }
    }

    #[test]
    fn a_close_camera_gets_finer_texels_and_sees_all_it_can() {
        let dir = Vec3::new(-0.4, 0.8, 0.6);
        let whole = fit_shadow(dir, &street(), 2048, None);
        let cam = close_camera(Vec3::new(3.0, 2.0, 5.0), Vec3::new(0.0, 0.5, 0.0));
        let fit = fit_shadow(dir, &street(), 2048, Some(sv(&cam, 16.0 / 9.0)));
        assert!(fit.fitted_to_view);
        assert!(
            fit.texel < whole.texel * 0.5,
            "{} vs {}",
            fit.texel,
            whole.texel
        );
        // Every point the camera can see (inside the frustum, within the street) is in the map.
        let vp = cam.view_projection(16.0 / 9.0).inverse();
        for i in 0..200 {
            let f = i as f32 / 200.0;
            let ndc = Vec3::new(
                (f * 7.3).fract() * 2.0 - 1.0,
                (f * 3.1).fract() * 2.0 - 1.0,
                (f * 5.7).fract(),
            );
            let p = vp.project_point3(ndc);
            if !street().contains(p) {
                continue;
            }
            let c = fit.light_view_proj.project_point3(p);
            assert!(
                c.x.abs() <= 1.0 && c.y.abs() <= 1.0 && (0.0..=1.0).contains(&c.z),
                "{p} -> {c}"
            );
        }
        // Casters anywhere in the street, even out of view, stay inside the depth range.
        let c = fit
            .light_view_proj
            .project_point3(Vec3::new(-40.0, 6.0, 40.0));
        assert!((0.0..=1.0).contains(&c.z), "{c}");
    }

    #[test]
    fn turning_and_moving_the_camera_keeps_texel_size_and_grid() {
        let dir = Vec3::new(-0.4, 0.8, 0.6);
        let a = close_camera(Vec3::new(3.0, 2.0, 5.0), Vec3::new(0.0, 0.5, 0.0));
        let b = close_camera(Vec3::new(3.01, 2.0, 5.003), Vec3::new(-1.0, 0.7, 0.3));
        let fa = fit_shadow(dir, &street(), 2048, Some(sv(&a, 1.5)));
        let fb = fit_shadow(dir, &street(), 2048, Some(sv(&b, 1.5)));
        assert_eq!(fa.texel, fb.texel);
        // A fixed world point moves by a whole number of texels between the two maps.
        let p = Vec3::new(0.3, 0.0, 0.2);
        let (pa, pb) = (
            fa.light_view_proj.project_point3(p),
            fb.light_view_proj.project_point3(p),
        );
        let texels = (pa.truncate() - pb.truncate()) * 2048.0 * 0.5;
        assert!(
            (texels.x - texels.x.round()).abs() < 1e-2
                && (texels.y - texels.y.round()).abs() < 1e-2,
            "{texels}"
        );
    }

    #[test]
    fn a_camera_that_sees_everything_falls_back_to_the_bounds() {
        let dir = Vec3::new(-0.4, 0.8, 0.6);
        let far = Camera::look_at(Vec3::new(0.0, 30.0, 60.0), Vec3::ZERO);
        let fit = fit_shadow(dir, &bounds(), 2048, Some(sv(&far, 1.0)));
        assert!(!fit.fitted_to_view);
        assert_eq!(fit.light_view_proj, light_view_proj(dir, &bounds(), 2048));
    }

    #[test]
    fn nearer_the_light_is_smaller_depth() {
        let dir = Vec3::Y;
        let m = light_view_proj(dir, &bounds(), 1024);
        assert!(
            m.project_point3(Vec3::new(0.0, 2.5, 0.0)).z
                < m.project_point3(Vec3::new(0.0, 0.5, 0.0)).z
        );
    }
}
