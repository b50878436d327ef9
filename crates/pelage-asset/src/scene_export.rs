//! One drawn frame as glTF 2.0 binary, for other tools (`pelage render --export-scene`): the
//! posed meshes in world space (skinning applied), the camera as a camera node, the light as a
//! KHR_lights_punctual directional light, and each fur's strands as a `LINES` primitive in world
//! space with a `COLOR_0` per vertex and the strand width at root and tip in the primitive's
//! `extras`. Written with [`crate::glb_writer`]'s accessors and container.

use crate::glb_writer::{GlbError, Writer, glb, idx};
use crate::output::write_atomic;
use glam::{Mat3, Quat, Vec3};
use gltf::json;
use gltf::json::validation::Checked;
use json::accessor::Type;
use json::buffer::Target;
use pelage_core::mesh::Mesh;
use std::path::Path;

/// The camera a frame was drawn with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneCamera {
    /// Where it is.
    pub eye: Vec3,
    /// What it looks at.
    pub target: Vec3,
    /// Its up direction.
    pub up: Vec3,
    /// Vertical field of view, radians.
    pub yfov: f32,
    /// Width over height.
    pub aspect: f32,
    /// Near and far planes.
    pub znear: f32,
    /// Far plane.
    pub zfar: f32,
}

/// One fur's strands as drawn: each a polyline in world space.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneStrands {
    /// Name of the primitive's mesh.
    pub name: String,
    /// Points of every strand, root first, `points` a strand.
    pub positions: Vec<Vec3>,
    /// Points per strand.
    pub points: usize,
    /// Linear RGBA colour of each point.
    pub colors: Vec<[f32; 4]>,
    /// Mean width at the root and at the tip, world units.
    pub root_width: f32,
    /// Mean width at the tip.
    pub tip_width: f32,
}

/// What one frame drew.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneExport {
    /// Triangle meshes in world space (positions, normals, colours, indices), named.
    pub meshes: Vec<(String, Mesh)>,
    /// The camera.
    pub camera: SceneCamera,
    /// Unit direction toward the light and its linear RGB colour.
    pub light: (Vec3, Vec3),
    /// The strands of each fur.
    pub strands: Vec<SceneStrands>,
}

/// glTF's node rotation that turns its -Z to `forward` with +Y as near `up` as it can be.
fn look_rotation(forward: Vec3, up: Vec3) -> Quat {
    let back = (-forward).normalize_or(Vec3::Z);
    let right = up.cross(back).normalize_or(Vec3::X);
    let up = back.cross(right);
    Quat::from_mat3(&Mat3::from_cols(right, up, back)).normalize()
}

/// The frame as GLB bytes.
// The extension structs' `..Default::default()` fills fields that only exist when another crate
// in the build (Bevy) turns on the gltf crate's `extensions` feature.
#[allow(clippy::needless_update)]
pub fn to_glb(scene: &SceneExport) -> Result<Vec<u8>, GlbError> {
    let mut w = Writer::default();
    let mut root = json::Root {
        asset: json::Asset {
            generator: Some(format!("pelage {}", env!("CARGO_PKG_VERSION"))),
            ..Default::default()
        },
        ..Default::default()
    };
    let mut nodes = Vec::new();
    for (name, mesh) in &scene.meshes {
        let primitive = w.primitive(mesh, None);
        root.meshes.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(name.clone()),
            primitives: vec![primitive],
            weights: None,
        });
        nodes.push(json::Node {
            name: Some(name.clone()),
            mesh: Some(idx(root.meshes.len() - 1)),
            ..Default::default()
        });
    }
    for s in scene
        .strands
        .iter()
        .filter(|s| s.points >= 2 && !s.positions.is_empty())
    {
        // LINES: each segment of each strand as a pair of vertices.
        let mut pos = Vec::new();
        let mut col = Vec::new();
        for (strand, colors) in s.positions.chunks(s.points).zip(s.colors.chunks(s.points)) {
            for k in 0..strand.len().saturating_sub(1) {
                pos.extend([strand[k].to_array(), strand[k + 1].to_array()]);
                // COLOR_0 is 0..1 (glTF 2.0 §3.7.2.1): brighter-than-white tips are clamped.
                let clamp = |c: [f32; 4]| {
                    c.map(|x| {
                        if x.is_finite() {
                            x.clamp(0.0, 1.0)
                        } else {
                            0.0
                        }
                    })
                };
                col.extend([clamp(colors[k]), clamp(colors[k + 1])]);
            }
        }
        let vertex = Some(Target::ArrayBuffer);
        let mut attributes = std::collections::BTreeMap::new();
        attributes.insert(
            Checked::Valid(json::mesh::Semantic::Positions),
            w.floats(&pos, Type::Vec3, vertex, true),
        );
        attributes.insert(
            Checked::Valid(json::mesh::Semantic::Colors(0)),
            w.floats(&col, Type::Vec4, vertex, false),
        );
        let extras = serde_json::json!({
            "pelage_strands": s.positions.len() / s.points,
            "root_width": s.root_width,
            "tip_width": s.tip_width,
        });
        root.meshes.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(s.name.clone()),
            primitives: vec![json::mesh::Primitive {
                attributes,
                extensions: None,
                extras: Some(serde_json::value::to_raw_value(&extras)?),
                indices: None,
                material: None,
                mode: Checked::Valid(json::mesh::Mode::Lines),
                targets: None,
            }],
            weights: None,
        });
        nodes.push(json::Node {
            name: Some(s.name.clone()),
            mesh: Some(idx(root.meshes.len() - 1)),
            ..Default::default()
        });
    }
    let c = &scene.camera;
    root.cameras.push(json::Camera {
        name: Some("camera".into()),
        orthographic: None,
        perspective: Some(json::camera::Perspective {
            aspect_ratio: Some(c.aspect),
            yfov: c.yfov,
            zfar: Some(c.zfar),
            znear: c.znear,
            extensions: None,
            extras: Default::default(),
        }),
        type_: Checked::Valid(json::camera::Type::Perspective),
        extensions: None,
        extras: Default::default(),
    });
    let q = look_rotation(c.target - c.eye, c.up);
    nodes.push(json::Node {
        name: Some("camera".into()),
        camera: Some(idx(0)),
        translation: Some(c.eye.to_array()),
        rotation: Some(json::scene::UnitQuaternion(q.to_array())),
        ..Default::default()
    });
    // A directional light shines down its node's -Z: away from the direction toward it.
    use json::extensions::scene::khr_lights_punctual as lights;
    let (to_light, color) = scene.light;
    let brightest = color.max_element().max(1e-6);
    root.extensions = Some(json::extensions::Root {
        khr_lights_punctual: Some(json::extensions::root::KhrLightsPunctual {
            lights: vec![lights::Light {
                color: (color / brightest).to_array(),
                extensions: None,
                extras: Default::default(),
                intensity: brightest,
                name: Some("light".into()),
                range: None,
                spot: None,
                type_: Checked::Valid(lights::Type::Directional),
            }],
        }),
        ..Default::default()
    });
    root.extensions_used.push("KHR_lights_punctual".into());
    let up = if to_light.normalize_or(Vec3::Y).y.abs() > 0.99 {
        Vec3::Z
    } else {
        Vec3::Y
    };
    nodes.push(json::Node {
        name: Some("light".into()),
        rotation: Some(json::scene::UnitQuaternion(
            look_rotation(-to_light, up).to_array(),
        )),
        extensions: Some(json::extensions::scene::Node {
            khr_lights_punctual: Some(lights::KhrLightsPunctual { light: idx(0) }),
            ..Default::default()
        }),
        ..Default::default()
    });
    root.scenes.push(json::Scene {
        extensions: None,
        extras: Default::default(),
        name: Some("frame".into()),
        nodes: (0..nodes.len()).map(idx).collect(),
    });
    root.scene = Some(idx(0));
    root.nodes = nodes;
    root.accessors = std::mem::take(&mut w.accessors);
    root.buffer_views = std::mem::take(&mut w.views);
    if !w.bin.is_empty() {
        root.buffers = vec![json::Buffer {
            byte_length: json::validation::USize64::from(w.bin.len()),
            name: None,
            uri: None,
            extensions: None,
            extras: Default::default(),
        }];
    }
    let json_bytes = json::serialize::to_vec(&root)?;
    glb(&json_bytes, &w.bin)
}

/// Writes the frame to `path` as GLB, atomically.
pub fn write_glb(path: &Path, scene: &SceneExport) -> Result<(), GlbError> {
    let bytes = to_glb(scene)?;
    write_atomic(path, &bytes)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gltf::{ImportOptions, import_slice};

    #[test]
    fn a_frame_round_trips_with_its_camera_light_and_strands() {
        let mesh = pelage_core::procedural::uv_sphere(1.0, 8, 4);
        let strands = SceneStrands {
            name: "strands".into(),
            positions: (0..30).map(|i| Vec3::new(i as f32, 1.0, 0.0)).collect(),
            points: 3,
            colors: vec![[0.5, 0.4, 0.3, 1.0]; 30],
            root_width: 0.01,
            tip_width: 0.002,
        };
        let scene = SceneExport {
            meshes: vec![("body".into(), mesh.clone())],
            camera: SceneCamera {
                eye: Vec3::new(0.0, 1.0, 5.0),
                target: Vec3::ZERO,
                up: Vec3::Y,
                yfov: 0.7,
                aspect: 1.5,
                znear: 0.1,
                zfar: 100.0,
            },
            light: (Vec3::new(-0.4, 0.8, 0.4).normalize(), Vec3::splat(1.1)),
            strands: vec![strands],
        };
        let bytes = to_glb(&scene).unwrap();
        let back = import_slice(&bytes, Path::new("."), &ImportOptions::default()).unwrap();
        assert_eq!(back.cameras.len(), 1);
        match back.cameras[0].projection {
            pelage_core::scene::Projection::Perspective {
                yfov, aspect_ratio, ..
            } => {
                assert!((yfov - 0.7).abs() < 1e-6 && aspect_ratio == Some(1.5));
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(back.lights.len(), 1);
        // The body, and the strands' lines kept as vertices: 10 strands of 2 segments, 2 a segment.
        let vertices: Vec<usize> = (back.meshes.iter())
            .map(|m| m.primitives[0].mesh.vertex_count())
            .collect();
        assert_eq!(vertices, vec![mesh.vertex_count(), 40]);
        // The same frame gives the same bytes.
        assert_eq!(bytes, to_glb(&scene).unwrap());
    }
}
