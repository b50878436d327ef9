//! What the fur draws in one frame: the view it is seen and lit with ([`FurView`]), each furry
//! object and its level of detail ([`FurInstance`]), and the frame's list of them
//! ([`FurDraws`]).

use crate::gpu::uniforms::FrameUniforms;
use crate::resources::fur::GpuFur;
use glam::Mat4;
use glam::Vec3;
use glam::Vec4;
use pelage_core::camera::Camera;
use pelage_core::camera::DirectionalLight;
use pelage_core::fur_look::ShellLod;
use pelage_core::fur_look::StrandLod;
/// How the world maps into the host's shadow map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FurShadow {
    /// World to the map's clip space (x, y in -1..1, z in 0..1 with smaller = nearer the light).
    pub light_view_proj: Mat4,
    /// One texel of the map, in uv units (1 / map size): the 3x3 PCF footprint.
    pub texel: f32,
    /// Normal offset at lookup, in world units (about 1.5 texels of the map in world units).
    pub normal_offset: f32,
}

/// The camera, light and environment the fur is lit and seen with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FurView {
    /// World to clip space (WebGPU depth 0..1).
    pub view_proj: Mat4,
    /// World to view space.
    pub view: Mat4,
    /// Eye position, world space.
    pub eye: Vec3,
    /// Target size in pixels.
    pub viewport: (u32, u32),
    /// Seconds, for time-varying effects.
    pub time: f32,
    /// Unit vector toward the light, and its linear RGB colour.
    pub light: DirectionalLight,
    /// Hemisphere ambient from above and below, linear RGB.
    pub sky: Vec3,
    /// Ambient from below.
    pub ground: Vec3,
    /// Fog colour (linear RGB) and density per world unit; density 0 = no fog.
    pub fog: Vec4,
    /// The host's shadow map, when [`FurRenderer::set_shadow_map`](crate::fur::FurRenderer::set_shadow_map) bound one.
    pub shadow: Option<FurShadow>,
}

impl FurView {
    /// A view through `camera` into a `width` x `height` target, with pelage's default light
    /// and ambient, no fog, no shadow.
    pub fn new(camera: &Camera, width: u32, height: u32) -> FurView {
        let aspect = width.max(1) as f32 / height.max(1) as f32;
        FurView {
            view_proj: camera.view_projection(aspect),
            view: camera.view(),
            eye: camera.eye,
            viewport: (width.max(1), height.max(1)),
            time: 0.0,
            light: DirectionalLight::default(),
            sky: crate::frame::scene::DEFAULT_SKY,
            ground: crate::frame::scene::DEFAULT_GROUND,
            fog: Vec4::ZERO,
            shadow: None,
        }
    }

    /// The frame uniforms of this view (what the fur shaders read at group 0).
    pub fn uniforms(&self) -> FrameUniforms {
        let (w, h) = (self.viewport.0 as f32, self.viewport.1 as f32);
        let (light_view_proj, shadow) = match self.shadow {
            Some(s) => (
                s.light_view_proj,
                Vec4::new(
                    1.0,
                    s.texel,
                    s.normal_offset,
                    uv_per_world(&s.light_view_proj),
                ),
            ),
            None => (Mat4::IDENTITY, Vec4::ZERO),
        };
        let mut u = FrameUniforms {
            view_proj: self.view_proj,
            view: self.view,
            light_view_proj,
            shadow,
            camera_pos: self.eye.extend(self.time),
            light_dir: Vec4::ZERO,
            light_color: Vec4::ZERO,
            sky_color: self.sky.extend(0.0),
            ground_color: self.ground.extend(0.0),
            fog: self.fog,
            viewport: Vec4::new(w, h, 1.0 / w, 1.0 / h),
            fur_shadow: Vec4::ZERO,
            key_spot: Vec4::ZERO,
            key_range: Vec4::ZERO,
            lamps: [bytemuck::Zeroable::zeroed(); crate::gpu::uniforms::MAX_LAMPS],
        };
        // The host's map is orthographic: its depth per world unit is the matrix's.
        let depth_per_world =
            (self.shadow).map_or(0.0, |s| s.light_view_proj.row(2).truncate().length());
        u.set_lights(&self.light, None, &[], depth_per_world);
        u
    }
}

/// Shadow-map uv per world unit of an orthographic light (`light_view_proj` maps x to -1..1).
pub fn uv_per_world(light_view_proj: &Mat4) -> f32 {
    0.5 * light_view_proj.row(0).truncate().length()
}

/// One furry object of a frame: its fur and where it stands (identity for vertices skinned into
/// world space).
#[derive(Debug, Clone, Copy)]
pub struct FurInstance<'a> {
    /// The fur.
    pub fur: &'a GpuFur,
    /// Model to world.
    pub transform: Mat4,
    /// How its strands are drawn (its level of detail): the weight (0..1, the share of
    /// strands drawn before thinning; the outer shells and the fins fade by it times the look's
    /// `strand_replace`), the thinning of sub-pixel hairs and the segments; see
    /// [`FurLook::strand_lod`](pelage_core::fur_look::FurLook::strand_lod) and [`fur_pixels`].
    /// [`StrandLod::NONE`] draws none.
    pub strands: StrandLod,
    /// Which of its shells are drawn (the look's `shell_lod`; every shell when it is 0); see
    /// [`FurLook::shell_lod`](pelage_core::fur_look::FurLook::shell_lod). Its shadow casters
    /// follow it: at most as many caster layers as shells drawn.
    pub shells: ShellLod,
    /// Whether its fins are drawn ([`FurLook::fins_at`](pelage_core::fur_look::FurLook::fins_at)).
    pub fins: bool,
}

impl<'a> FurInstance<'a> {
    /// `fur` placed by `transform`, its strands drawn as its look says when the fur is `pixels`
    /// long on screen ([`fur_pixels`]).
    pub fn new(fur: &'a GpuFur, transform: Mat4, pixels: f32) -> FurInstance<'a> {
        let strands = match fur.strands.as_ref() {
            Some(s) => fur.look.strand_lod(pixels, s.hair_width),
            None => StrandLod::NONE,
        };
        FurInstance {
            fur,
            transform,
            strands,
            shells: fur.look.shell_lod(pixels),
            fins: fur.look.fins_at(pixels),
        }
    }
}

/// How long fur `length` world units long looks on screen, pixels, seen `distance` away through
/// `view_proj` (its vertical scale) into a target `height` pixels high.
pub fn fur_pixels(view_proj: &Mat4, view: &Mat4, length: f32, distance: f32, height: u32) -> f32 {
    // The projection's vertical scale (1 / tan(fov / 2) for a perspective camera): view_proj
    // = P V, so P = view_proj V^-1.
    let p = *view_proj * view.inverse();
    let scale = p.y_axis.y.abs();
    length * scale * height as f32 * 0.5 / distance.max(1e-6)
}

/// What [`FurRenderer`](crate::fur::FurRenderer) draws in one frame: every furry object (all of them cast shadows), the
/// ones in view in drawing order (back to front), and which parts are on.
#[derive(Debug, Clone, Default)]
pub struct FurDraws<'a> {
    /// Every furry object; slot i holds `instances[i]`'s transform.
    pub instances: Vec<FurInstance<'a>>,
    /// Indices into `instances` of the objects to draw, back to front.
    pub visible: Vec<u32>,
    /// Draw the shells.
    pub shells: bool,
    /// Draw the fins.
    pub fins: bool,
    /// Draw the strands (of instances that have them, as their strand weight says).
    pub strands: bool,
    /// Draw shadow casters in [`FurRenderer::record_shadow_casters`](crate::fur::FurRenderer::record_shadow_casters) and
    /// [`FurRenderer::record_pre_passes`](crate::fur::FurRenderer::record_pre_passes).
    pub cast_shadows: bool,
    /// Shadow the fur (and what is under it) by the deep opacity map, where the renderer has one
    /// ([`FurRenderer::enable_deep_opacity`](crate::fur::FurRenderer::enable_deep_opacity)); off = by the shadow map alone.
    pub deep_shadows: bool,
}

impl<'a> FurDraws<'a> {
    /// Every instance visible, in the order given (give them back to front), all parts on.
    pub fn new(instances: Vec<FurInstance<'a>>) -> FurDraws<'a> {
        let visible = (0..instances.len() as u32).collect();
        FurDraws {
            instances,
            visible,
            shells: true,
            fins: true,
            strands: true,
            cast_shadows: true,
            deep_shadows: true,
        }
    }
}
