//! What one frame draws: camera, light, environment and a list of objects. Plain data built by
//! the caller each frame; the renderer owns every GPU resource.

use crate::resources::fur::GpuFur;
use crate::resources::material::GpuMaterial;
use crate::resources::mesh::GpuMesh;
use crate::resources::sim::GpuFurSim;
use crate::resources::skin::GpuSkin;
use glam::{Mat4, Vec3};
use pelage_core::camera::{Camera, DirectionalLight, SpotLight};

/// One mesh instance to draw.
#[derive(Debug, Clone, Copy)]
pub struct SceneObject<'a> {
    /// Its buffers (skinned vertices for a skinned mesh).
    pub mesh: &'a GpuMesh,
    /// The renderer's default material when `None`.
    pub material: Option<&'a GpuMaterial>,
    /// Model to world (identity for vertices skinned into world space).
    pub transform: Mat4,
    /// Shell-and-fin fur grown on this mesh.
    pub fur: Option<&'a GpuFur>,
    /// World-space bounds, for culling and sorting; None = the mesh's rest bounds moved by
    /// `transform` (right for rigid objects; skinned ones should give their posed bounds).
    pub bounds: Option<pelage_core::mesh::Aabb>,
}

impl<'a> SceneObject<'a> {
    /// A bare object (default material, no fur).
    pub fn new(mesh: &'a GpuMesh, transform: Mat4) -> SceneObject<'a> {
        SceneObject {
            mesh,
            material: None,
            transform,
            fur: None,
            bounds: None,
        }
    }
}

/// Which fur parts a frame draws (for inspection and tests; both on by default).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FurToggles {
    /// The shell layers (the fur's body).
    pub shells: bool,
    /// The fins along silhouette edges.
    pub fins: bool,
    /// The strands, of fur that has them (as each object's strand weight says).
    pub strands: bool,
    /// The opaque surface under the fur.
    pub skin: bool,
    /// The fur casts shadows, so it shadows the ground, the skin and other fur; off = only
    /// opaque surfaces cast.
    pub cast_shadows: bool,
    /// Fur shadows through the deep opacity map (smooth falloff through the coat), where the
    /// adapter can draw one; off = the shells cast into the shadow map as hashed alpha-tested
    /// layers (the fallback, and the method before deep opacity maps).
    pub deep_shadows: bool,
}

impl Default for FurToggles {
    fn default() -> Self {
        FurToggles {
            shells: true,
            fins: true,
            strands: true,
            skin: true,
            cast_shadows: true,
            deep_shadows: true,
        }
    }
}

/// Default hemisphere ambient from above (linear RGB), for scenes and embedded fur alike.
pub const DEFAULT_SKY: Vec3 = Vec3::new(0.20, 0.22, 0.26);
/// Default hemisphere ambient from below (linear RGB).
pub const DEFAULT_GROUND: Vec3 = Vec3::new(0.08, 0.07, 0.06);

/// Everything one frame needs besides GPU resources.
#[derive(Debug, Clone)]
pub struct FrameScene<'a> {
    /// The view: eye, target, up, vertical field of view and near/far planes; projected to
    /// WebGPU depth 0..1.
    pub camera: Camera,
    /// The directional light (sun, moon): the key light, which casts the shadows, unless
    /// `key_lamp` takes that part; then it lights unshadowed.
    pub light: DirectionalLight,
    /// A lamp as the key light: it casts the shadows (a perspective shadow map fitted around
    /// `shadows`' bounds, the fur's deep opacity map with it) in place of `light`.
    pub key_lamp: Option<SpotLight>,
    /// Unshadowed lamps besides the key light: at most [`crate::gpu::uniforms::MAX_LAMPS`] lights
    /// in all with `light` when a key lamp displaces it; the rest are not drawn.
    pub lamps: Vec<SpotLight>,
    /// Ambient light from above and below (hemisphere), linear RGB.
    pub sky: Vec3,
    /// Ambient light from below (hemisphere), linear RGB.
    pub ground: Vec3,
    /// Background, linear RGB.
    pub clear: Vec3,
    /// Scene time in seconds, passed to the shaders (`FrameUniforms::camera_pos.w`).
    pub time: f32,
    /// Fog colour (linear RGB) and density per unit distance; density 0 = no fog.
    pub fog: glam::Vec4,
    /// Which fur parts are drawn.
    pub fur: FurToggles,
    /// Shadow-map the directional light over these bounds (world space); None = no shadows.
    /// The map is fitted to the part of them the camera sees (see `passes::shadow::fit_shadow`).
    pub shadows: Option<pelage_core::mesh::Aabb>,
    /// Receivers farther than this from the eye may go unshadowed: a shorter distance buys a
    /// sharper map near the camera. Infinite by default (the whole of `shadows` is covered
    /// whenever the camera can see it).
    pub shadow_distance: f32,
    /// Skinning to run (compute, once) before anything is drawn.
    pub skins: Vec<&'a GpuSkin>,
    /// Fur simulations to step (compute, after skinning), each advanced by its owner
    /// ([`GpuFurSim::advance`]) before the frame.
    pub fur_sims: Vec<&'a GpuFurSim>,
    /// The meshes to draw; the renderer culls and orders them.
    pub objects: Vec<SceneObject<'a>>,
    /// World-space line list drawn last, depth-tested, unlit (inspection overlays).
    pub lines: &'a [crate::resources::lines::LineVertex],
}

impl<'a> FrameScene<'a> {
    /// A scene with a default light and environment and no objects.
    pub fn new(camera: Camera) -> FrameScene<'a> {
        FrameScene {
            camera,
            light: DirectionalLight::default(),
            key_lamp: None,
            lamps: Vec::new(),
            sky: DEFAULT_SKY,
            ground: DEFAULT_GROUND,
            clear: Vec3::new(0.045, 0.05, 0.06),
            time: 0.0,
            fog: glam::Vec4::ZERO,
            fur: FurToggles::default(),
            shadows: None,
            shadow_distance: f32::INFINITY,
            skins: Vec::new(),
            fur_sims: Vec::new(),
            objects: Vec::new(),
            lines: &[],
        }
    }
}
