//! Lights (KHR_lights_punctual) and cameras (glTF 2.0 §3.10) as they sit in a scene: plain
//! parameters, placed by the node that refers to them. A light shines down its node's local -Z;
//! a camera looks down its node's local -Z with +Y up.

use glam::Vec3;

/// The kind of a punctual light, with its cone for spots (radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightKind {
    Directional,
    Point,
    Spot {
        inner_cone_angle: f32,
        outer_cone_angle: f32,
    },
}

/// A punctual light (KHR_lights_punctual): colour (linear RGB), intensity (lux for
/// directional, candela otherwise) and an optional range (None = infinite).
#[derive(Debug, Clone, PartialEq)]
pub struct Light {
    pub name: Option<String>,
    pub kind: LightKind,
    pub color: Vec3,
    pub intensity: f32,
    pub range: Option<f32>,
}

/// A camera projection (glTF 2.0 §3.10.1, §3.10.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// `zfar: None` is an infinite projection.
    Perspective {
        yfov: f32,
        aspect_ratio: Option<f32>,
        znear: f32,
        zfar: Option<f32>,
    },
    Orthographic {
        xmag: f32,
        ymag: f32,
        znear: f32,
        zfar: f32,
    },
}

/// A camera defined by a file or a scene, placed by the node that refers to it.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneCamera {
    pub name: Option<String>,
    pub projection: Projection,
}
