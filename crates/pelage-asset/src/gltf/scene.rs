//! glTF nodes, scenes, skins, cameras and KHR_lights_punctual lights (glTF 2.0 §3.5, §3.7.3,
//! §3.10) to pelage-core's hierarchy types. Lights of a type pelage does not know are dropped
//! (their nodes keep no light); a rotation that is not unit length is normalised.

use glam::{Mat4, Quat, Vec3};
use gltf::json::{self, accessor::Type as Dimensions, validation::Checked};
use pelage_core::scene::{Hierarchy, Light, LightKind, Node, Projection, Scene, SceneCamera};
use pelage_core::skeleton::Skin;
use pelage_core::transform::{LocalTransform, Transform};

use super::accessor::read_f32;
use super::{Context, Log, Problem};

pub(super) struct Converted {
    pub hierarchy: Hierarchy,
    pub scenes: Vec<Scene>,
    pub skins: Vec<Skin>,
    pub cameras: Vec<SceneCamera>,
    pub lights: Vec<Light>,
}

fn transform(i: usize, n: &json::Node, log: &mut Log) -> Result<LocalTransform, Problem> {
    let invalid = |reason: &str| Problem::Invalid {
        place: format!("node {i}"),
        reason: reason.into(),
    };
    let trs = n.translation.is_some() || n.rotation.is_some() || n.scale.is_some();
    if let Some(matrix) = n.matrix {
        if trs {
            log.repair(format!(
                "node {i}: has both matrix and translation/rotation/scale (glTF allows one); \
                 matrix used"
            ));
        }
        let m = Mat4::from_cols_array(&matrix);
        if !m.is_finite() {
            return Err(invalid("matrix is not finite"));
        }
        return Ok(LocalTransform::Matrix(m));
    }
    let t = Transform {
        translation: Vec3::from(n.translation.unwrap_or([0.0; 3])),
        rotation: Quat::from_array(n.rotation.map_or([0.0, 0.0, 0.0, 1.0], |r| r.0)),
        scale: Vec3::from(n.scale.unwrap_or([1.0; 3])),
    };
    if !(t.translation.is_finite() && t.rotation.is_finite() && t.scale.is_finite()) {
        return Err(invalid("translation, rotation or scale is not finite"));
    }
    let mut t = t;
    let len = t.rotation.length();
    if (len - 1.0).abs() > 1e-3 {
        if len < 1e-6 {
            log.repair(format!(
                "node {i}: rotation is the zero quaternion; identity used"
            ));
            t.rotation = Quat::IDENTITY;
        } else {
            log.repair(format!(
                "node {i}: rotation has length {len}, not 1; normalised"
            ));
            t.rotation = t.rotation.normalize();
        }
    }
    Ok(LocalTransform::Trs(t))
}

pub(super) fn convert(cx: &Context, log: &mut Log) -> Result<Converted, Problem> {
    let root = cx.root;
    // Lights pelage can represent, and where each glTF light went.
    let mut lights = Vec::new();
    let mut light_slot = Vec::new();
    let gltf_lights = root
        .extensions
        .as_ref()
        .and_then(|e| e.khr_lights_punctual.as_ref())
        .map_or(&[][..], |l| &l.lights[..]);
    for (i, l) in gltf_lights.iter().enumerate() {
        use json::extensions::scene::khr_lights_punctual::Type;
        let kind = match l.type_ {
            Checked::Valid(Type::Directional) => LightKind::Directional,
            Checked::Valid(Type::Point) => LightKind::Point,
            Checked::Valid(Type::Spot) => {
                let (inner, outer) = match &l.spot {
                    Some(s) => (s.inner_cone_angle, s.outer_cone_angle),
                    None => {
                        log.repair(format!(
                            "KHR_lights_punctual light {i}: spot light without \"spot\"; \
                             default cone angles used"
                        ));
                        (0.0, std::f32::consts::FRAC_PI_4)
                    }
                };
                LightKind::Spot {
                    inner_cone_angle: inner,
                    outer_cone_angle: outer,
                }
            }
            Checked::Invalid => {
                log.warn(format!(
                    "KHR_lights_punctual light {i}: unknown light type; light ignored"
                ));
                light_slot.push(None);
                continue;
            }
        };
        light_slot.push(Some(lights.len()));
        lights.push(Light {
            name: l.name.clone(),
            kind,
            color: Vec3::from(l.color),
            intensity: l.intensity,
            range: l.range,
        });
    }
    let mut nodes = Vec::with_capacity(root.nodes.len());
    for (i, n) in root.nodes.iter().enumerate() {
        if n.skin.is_some() && n.mesh.is_none() {
            log.warn(format!(
                "node {i} has a skin but no mesh; the skin is unused there"
            ));
        }
        let light = n
            .extensions
            .as_ref()
            .and_then(|e| e.khr_lights_punctual.as_ref())
            .and_then(|l| light_slot.get(l.light.value()).copied().flatten());
        nodes.push(Node {
            name: n.name.clone(),
            transform: transform(i, n, log)?,
            children: n.children.iter().flatten().map(|c| c.value()).collect(),
            mesh: n.mesh.map(|m| m.value()),
            skin: n.skin.map(|s| s.value()),
            camera: n.camera.map(|c| c.value()),
            light,
        });
    }
    let hierarchy = Hierarchy::new(nodes).map_err(|e| Problem::Invalid {
        place: "node hierarchy".into(),
        reason: e.to_string(),
    })?;
    // §3.5.2: a scene lists root nodes, each once. Repeats and non-roots would draw a subtree
    // twice (and let a small file expand a traversal without bound): they are dropped.
    let mut scenes = Vec::with_capacity(root.scenes.len());
    for (si, s) in root.scenes.iter().enumerate() {
        let mut seen = vec![false; hierarchy.len()];
        let mut roots = Vec::with_capacity(s.nodes.len().min(hierarchy.len()));
        for n in s.nodes.iter().map(|n| n.value()) {
            let fresh = seen.get(n).is_some_and(|s| !s);
            if fresh && hierarchy.parent(n).is_none() {
                seen[n] = true;
                roots.push(n);
            }
        }
        if roots.len() != s.nodes.len() {
            log.repair(format!(
                "scenes[{si}]: {} of its nodes repeat or are not root nodes; dropped",
                s.nodes.len() - roots.len()
            ));
        }
        scenes.push(Scene {
            name: s.name.clone(),
            roots,
        });
    }
    let mut skins = Vec::with_capacity(root.skins.len());
    for (si, s) in root.skins.iter().enumerate() {
        let joints: Vec<usize> = s.joints.iter().map(|j| j.value()).collect();
        let inverse_bind = match s.inverse_bind_matrices {
            None => vec![Mat4::IDENTITY; joints.len()],
            Some(a) => {
                let place = format!("skin {si} inverseBindMatrices");
                let m = read_f32::<16>(cx, a.value(), &place, &[Dimensions::Mat4], 0.0)?;
                if m.len() < joints.len() {
                    return Err(Problem::Invalid {
                        place: format!("skin {si}"),
                        reason: format!(
                            "{} joints but only {} inverse bind matrices",
                            joints.len(),
                            m.len()
                        ),
                    });
                }
                if m.len() > joints.len() {
                    log.warn(format!(
                        "skin {si}: {} inverse bind matrices for {} joints",
                        m.len(),
                        joints.len()
                    ));
                }
                m.iter()
                    .take(joints.len())
                    .map(Mat4::from_cols_array)
                    .collect()
            }
        };
        skins.push(Skin {
            name: s.name.clone(),
            joints,
            inverse_bind,
            skeleton: s.skeleton.map(|n| n.value()),
        });
    }
    let mut cameras = Vec::with_capacity(root.cameras.len());
    for (ci, c) in root.cameras.iter().enumerate() {
        let missing = |what: &str| Problem::Invalid {
            place: format!("cameras[{ci}]"),
            reason: format!("type is {what} but there is no \"{what}\" object"),
        };
        let projection = match c.type_ {
            Checked::Valid(json::camera::Type::Perspective) => {
                let p = c
                    .perspective
                    .as_ref()
                    .ok_or_else(|| missing("perspective"))?;
                Projection::Perspective {
                    yfov: p.yfov,
                    aspect_ratio: p.aspect_ratio,
                    znear: p.znear,
                    zfar: p.zfar,
                }
            }
            Checked::Valid(json::camera::Type::Orthographic) => {
                let o = c
                    .orthographic
                    .as_ref()
                    .ok_or_else(|| missing("orthographic"))?;
                Projection::Orthographic {
                    xmag: o.xmag,
                    ymag: o.ymag,
                    znear: o.znear,
                    zfar: o.zfar,
                }
            }
            Checked::Invalid => {
                return Err(Problem::Invalid {
                    place: format!("cameras[{ci}].type"),
                    reason: "not a valid camera type".into(),
                });
            }
        };
        cameras.push(SceneCamera {
            name: c.name.clone(),
            projection,
        });
    }
    Ok(Converted {
        hierarchy,
        scenes,
        skins,
        cameras,
        lights,
    })
}
