//! `#[repr(C)]` mirrors of the WGSL uniform structs in `shaders/common.wgsl`. Each size is
//! checked against naga's layout of the WGSL struct by a test, so the two cannot drift apart.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec4};
use pelage_core::fur_look::{ShellLod, StrandLod};

/// Group 0, binding 0: per-view data. Mirrors WGSL `FrameUniforms`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct FrameUniforms {
    /// World to clip space of the camera (WebGPU depth 0..1).
    pub view_proj: Mat4,
    /// World to view space of the camera (right-handed, looking down -Z).
    pub view: Mat4,
    /// World to the shadow map's clip space (x, y in -1..1, z in 0..1).
    pub light_view_proj: Mat4,
    /// x 1 = shadows on, y one shadow-map texel in uv, z normal-offset bias (world units),
    /// w shadow-map uv per world unit (the fur's soft-shadow radius is its length times this).
    pub shadow: Vec4,
    /// xyz eye position in world space, w time in seconds.
    pub camera_pos: Vec4,
    /// xyz unit vector toward the light, w unused.
    pub light_dir: Vec4,
    /// rgb light colour (linear), w unused.
    pub light_color: Vec4,
    /// rgb ambient from above, w unused.
    pub sky_color: Vec4,
    /// rgb ambient from below, w unused.
    pub ground_color: Vec4,
    /// rgb fog colour, w fog density per unit distance (0 = no fog).
    pub fog: Vec4,
    /// width, height, 1/width, 1/height of the target in pixels.
    pub viewport: Vec4,
    /// x 1 = the deep opacity map is on, y its layer spacing (light clip depth of the longest
    /// fur), z one texel of it in uv, w 0.
    pub fur_shadow: Vec4,
    /// The key light as a lamp (`light_dir.w` = 1, `light_dir.xyz` its position): xyz the
    /// axis its cone points along, w the cosine of the cone's outer half-angle (-2 = no cone).
    pub key_spot: Vec4,
    /// x the key lamp's range (0 = none), y the cosine of its cone's inner half-angle, z the
    /// number of [`FrameUniforms::lamps`] in use, w the shadow map's light clip depth per world
    /// unit at the subject (for the deep opacity map's layers).
    pub key_range: Vec4,
    /// The unshadowed lights besides the key light (the first `key_range.z`).
    pub lamps: [LampUniform; MAX_LAMPS],
}

/// Most unshadowed lamps a frame lights with (besides the shadowed key light).
pub const MAX_LAMPS: usize = 4;

/// One light of [`FrameUniforms::lamps`]. Mirrors WGSL `Lamp`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable, PartialEq)]
pub struct LampUniform {
    /// xyz position (w = 1), or the unit direction toward a directional light (w = 0).
    pub position: Vec4,
    /// rgb irradiance at one world unit (a directional light's: everywhere), w range (0 =
    /// none).
    pub color: Vec4,
    /// xyz the axis a spot points along, w the cosine of its outer half-angle (-2 = no cone).
    pub spot: Vec4,
    /// x the cosine of the cone's inner half-angle, yzw 0.
    pub cone: Vec4,
}

impl LampUniform {
    /// A lamp's uniform.
    pub fn spot(l: &pelage_core::camera::SpotLight) -> LampUniform {
        let (spot, cone) = spot_cone(l);
        LampUniform {
            position: l.position.extend(1.0),
            color: l.color.extend(l.range.max(0.0)),
            spot,
            cone: Vec4::new(cone, 0.0, 0.0, 0.0),
        }
    }

    /// A directional light's uniform.
    pub fn directional(l: &pelage_core::camera::DirectionalLight) -> LampUniform {
        LampUniform {
            position: l.direction.normalize_or(glam::Vec3::Y).extend(0.0),
            color: l.color.extend(0.0),
            spot: Vec4::new(0.0, -1.0, 0.0, -2.0),
            cone: Vec4::ZERO,
        }
    }
}

/// A lamp's cone as the shaders read it: (axis, cosine of the outer half-angle or -2 for none)
/// and the cosine of the inner half-angle.
fn spot_cone(l: &pelage_core::camera::SpotLight) -> (Vec4, f32) {
    if l.is_spot() {
        let axis = l.direction.normalize_or(glam::Vec3::NEG_Y);
        let outer = l.outer.max(1e-3);
        (
            axis.extend(outer.cos()),
            l.inner.clamp(0.0, outer * 0.999).cos(),
        )
    } else {
        (Vec4::new(0.0, -1.0, 0.0, -2.0), -1.0)
    }
}

impl FrameUniforms {
    /// Sets the frame's lights: the key light (the one the shadow maps are of) is `key_lamp`
    /// when there is one, else the directional `key`; then `lamps`, unshadowed (the first
    /// [`MAX_LAMPS`]). `depth_per_world` is the shadow map's light clip depth per world unit at
    /// the subject (0 without shadows).
    pub fn set_lights(
        &mut self,
        key: &pelage_core::camera::DirectionalLight,
        key_lamp: Option<&pelage_core::camera::SpotLight>,
        lamps: &[LampUniform],
        depth_per_world: f32,
    ) {
        // The key light is a lamp's uniform in the frame's own fields.
        let k = match key_lamp {
            Some(l) => LampUniform::spot(l),
            None => LampUniform::directional(key),
        };
        let n = lamps.len().min(MAX_LAMPS);
        self.light_dir = k.position;
        self.light_color = k.color.truncate().extend(0.0);
        self.key_spot = k.spot;
        self.key_range = Vec4::new(k.color.w, k.cone.x, n as f32, depth_per_world);
        self.lamps = [LampUniform::zeroed(); MAX_LAMPS];
        self.lamps[..n].copy_from_slice(&lamps[..n]);
    }
}

/// Group 1, binding 0: surface material. Mirrors WGSL `MaterialUniforms`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct MaterialUniforms {
    /// Linear RGBA multiplied with the base colour texture.
    pub base_color: Vec4,
    /// rgb specular colour, w Blinn-Phong exponent.
    pub specular: Vec4,
    /// x normal-map scale (0 = no normal map), y gloss in the colour map's alpha (0/1),
    /// z specular model (0 Blinn-Phong, 1 metallic-roughness).
    pub params: Vec4,
    /// Metallic-roughness: x metalness, y roughness.
    pub pbr: Vec4,
    /// rgb emitted light (linear), w 0.
    pub emissive: Vec4,
}

/// Group 2, binding 0 (dynamic offset): per-object data. Mirrors WGSL `ObjectUniforms`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct ObjectUniforms {
    /// Model to world.
    pub model: Mat4,
    /// Inverse transpose of `model` (only the upper 3x3 is used).
    pub normal_matrix: Mat4,
    /// The object's fur level of detail: x how much of it is drawn as strands (0..1, the strand
    /// weight), y how far the outer shells and the fins fade out for them, z what the drawn
    /// strands' coverage is multiplied by (thinning), w points drawn a strand.
    pub fur: Vec4,
    /// The shells' level of detail ([`ShellLod`]): x shells drawn, y every y-th of the look's,
    /// z the cross-fade toward this level, w unused; x = 0: every shell.
    pub shells: Vec4,
}

impl ObjectUniforms {
    /// The uniforms of an object placed by `model`, its normal matrix computed, no strands.
    pub fn new(model: Mat4) -> ObjectUniforms {
        Self::with_strands(model, &StrandLod::NONE, 0.0)
    }

    /// [`ObjectUniforms::new`] with fur drawn as strands as `lod` says (its weight, coverage
    /// scale and segments), which replace `replace` (0..1) of its outer shells and fins.
    pub fn with_strands(model: Mat4, lod: &StrandLod, replace: f32) -> ObjectUniforms {
        ObjectUniforms {
            model,
            normal_matrix: model.inverse().transpose(),
            fur: Vec4::new(
                lod.weight,
                replace,
                lod.coverage_scale,
                (lod.segments + 1) as f32,
            ),
            shells: Vec4::ZERO,
        }
    }

    /// These uniforms with the shells drawn as `lod` says.
    pub fn with_shells(self, lod: &ShellLod) -> ObjectUniforms {
        ObjectUniforms {
            shells: Vec4::new(lod.drawn as f32, lod.step as f32, lod.fine, 0.0),
            ..self
        }
    }
}

/// Group 1, binding 0 of the fur passes. Mirrors WGSL `FurUniforms` (fur_common.wgsl).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct FurUniforms {
    /// rgb tint times base colour factor, a density multiplier.
    pub color: Vec4,
    /// x length (world units), y tiling, z shell count, w volume slices.
    pub shape: Vec4,
    /// xyz comb direction (world), w strength.
    pub comb: Vec4,
    /// x root darkening, y spacing exponent, z fin opacity, w fin fade.
    pub shade: Vec4,
    /// ka, kd, ks, exponent.
    pub lighting: Vec4,
    /// x sine of the primary highlight's shift, y its width (radians), z primary strength,
    /// w secondary strength.
    pub hair: Vec4,
    /// x transmission strength, y secondary noise, z per-hair variation, w ray-march quality
    /// (the lighting model is a pipeline constant, [`crate::gpu::pipelines::ShadeVariant`]).
    pub hair2: Vec4,
    /// rgb tip colour over root colour, w ambient occlusion depth of the whole coat.
    pub tip: Vec4,
    /// x optical depth of the coat along the normal (analytic light without a deep opacity
    /// map), y shadow density, z and w the sines of the transmission's and the secondary's
    /// shifts (-1/2 and -3/2 of the primary's).
    pub coat: Vec4,
    /// x how strongly the hairs lie along the surface's bitangent (the UV v direction;
    /// [`pelage_core::fur_look::FurLook::groom`]), yzw 0.
    pub groom: Vec4,
}

/// Group 0 of ShadowPass. Mirrors WGSL `ShadowUniforms` (shadow.wgsl).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct ShadowUniforms {
    /// World to the shadow map's clip space (x, y in -1..1, z in 0..1).
    pub light_view_proj: Mat4,
}

/// Group 0, binding 0 of DynamicsPass. Mirrors WGSL `DynamicsUniforms` (dynamics.wgsl).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct DynamicsUniforms {
    /// Model to world of the fur's vertices this frame.
    pub model: Mat4,
    /// Inverse transpose of `model`'s upper 3x3, for normals.
    pub normal_matrix: Mat4,
    /// xyz comb direction, w strength (as [`FurUniforms::comb`]).
    pub comb: Vec4,
    /// x fur length (world units), y world units per metre, z time at the frame's end (s),
    /// w seconds since the last frame.
    pub shape: Vec4,
    /// x angular frequency of a 5 cm hair (rad/s), y damping ratio, z inertia scale,
    /// w clearance (hair lengths).
    pub spring: Vec4,
    /// xyz gravity (m/s^2), w gust amplitude.
    pub gravity: Vec4,
    /// xyz mean wind (m/s), w turbulence amplitude.
    pub wind: Vec4,
    /// x sub-steps, y reset (0 or 1), z vertex count, w sub-steps that settle a reset.
    pub steps: [u32; 4],
    /// x grooming strength (as [`FurUniforms::groom`]), yzw 0.
    pub groom: Vec4,
}

/// Group 3 of the strand pass, binding 0. Mirrors WGSL `StrandUniforms`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct StrandUniforms {
    /// x points per strand, y width scale, z narrowest drawn width (pixels), w unused.
    pub params: Vec4,
}
