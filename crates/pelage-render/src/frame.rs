//! What one frame draws: camera, light, environment and a list of objects. Plain data built by
//! the caller each frame; the renderer owns every GPU resource.

use crate::gpu_mesh::GpuMesh;
use crate::material::GpuMaterial;
use glam::{Mat4, Vec3};
use pelage_core::camera::{Camera, DirectionalLight};

/// One mesh instance to draw.
#[derive(Debug, Clone, Copy)]
pub struct SceneObject<'a> {
    pub mesh: &'a GpuMesh,
    /// The renderer's default material when `None`.
    pub material: Option<&'a GpuMaterial>,
    pub transform: Mat4,
}

/// Everything one frame needs besides GPU resources.
#[derive(Debug, Clone)]
pub struct FrameScene<'a> {
    pub camera: Camera,
    pub light: DirectionalLight,
    /// Ambient light from above and below (hemisphere), linear RGB.
    pub sky: Vec3,
    pub ground: Vec3,
    /// Background, linear RGB.
    pub clear: Vec3,
    pub time: f32,
    pub objects: Vec<SceneObject<'a>>,
}

impl<'a> FrameScene<'a> {
    /// A scene with a default light and environment and no objects.
    pub fn new(camera: Camera) -> FrameScene<'a> {
        FrameScene {
            camera,
            light: DirectionalLight::default(),
            sky: Vec3::new(0.20, 0.22, 0.26),
            ground: Vec3::new(0.08, 0.07, 0.06),
            clear: Vec3::new(0.045, 0.05, 0.06),
            time: 0.0,
            objects: Vec::new(),
        }
    }
}
