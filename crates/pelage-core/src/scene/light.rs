//! Lights (KHR_lights_punctual) and cameras (glTF 2.0 §3.10) as they sit in a scene: plain
//! parameters, placed by the node that refers to them. A light shines down its node's local -Z;
//! a camera looks down its node's local -Z with +Y up.

use glam::Vec3;

/// The kind of a punctual light, with its cone for spots (radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightKind {
    /// Parallel light shining down the node's local -Z.
    Directional,
    /// Light from the node's origin in every direction.
    Point,
    /// Light from the node's origin in a cone around its local -Z.
    Spot {
        /// Angle from the axis where the falloff starts, radians, `0..outer_cone_angle`.
        inner_cone_angle: f32,
        /// Angle from the axis where the light ends, radians, up to pi/2.
        outer_cone_angle: f32,
    },
}

/// A punctual light (KHR_lights_punctual): colour (linear RGB), intensity (lux for
/// directional, candela otherwise) and an optional range (None = infinite).
#[derive(Debug, Clone, PartialEq)]
pub struct Light {
    /// Name from the source file, if any.
    pub name: Option<String>,
    /// Directional, point or spot.
    pub kind: LightKind,
    /// Linear RGB colour, each component 0..=1.
    pub color: Vec3,
    /// Brightness: lux for directional lights, candela for point and spot lights.
    pub intensity: f32,
    /// Distance (scene units) where the light reaches zero; None = infinite.
    pub range: Option<f32>,
}

/// A camera projection (glTF 2.0 §3.10.1, §3.10.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// `zfar: None` is an infinite projection.
    Perspective {
        /// Vertical field of view, radians.
        yfov: f32,
        /// Width over height; None = the viewport's aspect ratio.
        aspect_ratio: Option<f32>,
        /// Distance to the near plane, > 0.
        znear: f32,
        /// Distance to the far plane.
        zfar: Option<f32>,
    },
    /// A parallel projection.
    Orthographic {
        /// Half the width of the view volume.
        xmag: f32,
        /// Half the height of the view volume.
        ymag: f32,
        /// Distance to the near plane.
        znear: f32,
        /// Distance to the far plane.
        zfar: f32,
    },
}

/// A camera defined by a file or a scene, placed by the node that refers to it.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneCamera {
    /// Name from the source file, if any.
    pub name: Option<String>,
    /// How the camera projects the scene.
    pub projection: Projection,
}
