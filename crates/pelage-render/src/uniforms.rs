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
    /// (the lighting model is a pipeline constant, [`crate::passes::fur::ShadeVariant`]).
    pub hair2: Vec4,
    /// rgb tip colour over root colour, w ambient occlusion depth of the whole coat.
    pub tip: Vec4,
    /// x optical depth of the coat along the normal (analytic light without a deep opacity
    /// map), y shadow density, z and w the sines of the transmission's and the secondary's
    /// shifts (-1/2 and -3/2 of the primary's).
    pub coat: Vec4,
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
}
