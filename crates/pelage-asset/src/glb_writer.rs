//! glTF 2.0 binary (.glb) output of a [`Model`]: nodes, scenes, meshes (POSITION, NORMAL,
//! TANGENT, TEXCOORD_0, TEXCOORD_1, COLOR_0, JOINTS_0, WEIGHTS_0, indices), skins with inverse bind
//! matrices, animations and untextured metallic-roughness materials. Written by hand because
//! the `gltf` crate only reads; its `gltf::json` types describe the JSON (serialised with the
//! serde_json it re-exports), so field names and enum spellings come from the crate.
//!
//! Layout (glTF 2.0 §4.4): a 12-byte header, a JSON chunk padded with spaces and one BIN
//! chunk padded with zeros, every chunk 4-byte aligned; one buffer, one buffer view per
//! accessor, every view starting on a 4-byte boundary. Identical key-time arrays are written
//! once and shared by the samplers that use them. Textures, images, cameras and lights are not
//! written yet: a model that has any is refused with [`GlbError::Unsupported`] rather than
//! written incompletely. The output is a pure function of the model (same model, same bytes).

use std::collections::HashMap;
use std::path::Path;

use gltf::json;
use gltf::json::validation::{Checked, USize64};
use json::accessor::{ComponentType, GenericComponentType, Type};
use json::buffer::Target;
use json::{Index, Value};
use pelage_core::animation::{Interpolation, Property, Values};
use pelage_core::material::AlphaMode;
use pelage_core::mesh::Mesh;
use pelage_core::model::{Model, ModelError};
use pelage_core::transform::LocalTransform;

use crate::output::{OutputError, write_atomic};

/// Why a model could not be written as GLB.
#[derive(Debug, thiserror::Error)]
pub enum GlbError {
    /// The model failed [`Model::validate`].
    #[error("the model is inconsistent: {0}")]
    Model(#[from] ModelError),
    /// The model has parts this writer does not write yet.
    #[error("the GLB writer does not write {what} yet (the model has {count})")]
    Unsupported {
        /// Which: `textures`, `images`, `cameras` or `lights`.
        what: &'static str,
        /// How many the model has.
        count: usize,
    },
    /// The file would exceed the 4 GiB that the GLB header's 32-bit length can state.
    #[error("the binary chunk would be {bytes} bytes, more than GLB's 4 GiB limit")]
    TooLarge {
        /// The whole file's size, header and chunks with padding, in bytes.
        bytes: usize,
    },
    /// The JSON chunk could not be serialised.
    #[error("JSON serialisation failed: {0}")]
    Json(#[from] json::Error),
    /// The container could not be assembled.
    #[error("writing the GLB container failed: {0}")]
    Container(String),
    /// The file could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// The model as GLB bytes.
pub fn to_glb(model: &Model) -> Result<Vec<u8>, GlbError> {
    model.validate()?;
    for (what, count) in [
        ("textures", model.textures.len()),
        ("images", model.images.len()),
        ("cameras", model.cameras.len()),
        ("lights", model.lights.len()),
    ] {
        if count > 0 {
            return Err(GlbError::Unsupported { what, count });
        }
    }
    let mut w = Writer::default();
    let root = w.root(model);
    let json_bytes = json::serialize::to_vec(&root)?;
    glb(&json_bytes, &w.bin)
}

/// Writes the model to `path` as GLB, atomically (temporary file, then rename).
pub fn write_glb(path: &Path, model: &Model) -> Result<(), GlbError> {
    let bytes = to_glb(model)?;
    write_atomic(path, &bytes)?;
    Ok(())
}

/// The GLB container (`gltf::Glb`: header, JSON chunk padded with spaces, BIN chunk padded
/// with zeros), refused when it would not fit the header's 32-bit length.
pub(crate) fn glb(json_bytes: &[u8], bin: &[u8]) -> Result<Vec<u8>, GlbError> {
    let pad = |n: usize| n.div_ceil(4) * 4;
    let total = 12
        + 8
        + pad(json_bytes.len())
        + if bin.is_empty() {
            0
        } else {
            8 + pad(bin.len())
        };
    u32::try_from(total).map_err(|_| GlbError::TooLarge { bytes: total })?;
    let container = gltf::Glb {
        header: gltf::binary::Header {
            magic: *b"glTF",
            version: 2,
            length: total as u32,
        },
        json: std::borrow::Cow::Borrowed(json_bytes),
        bin: (!bin.is_empty()).then_some(std::borrow::Cow::Borrowed(bin)),
    };
    container
        .to_vec()
        .map_err(|e| GlbError::Container(e.to_string()))
}

#[derive(Default)]
pub(crate) struct Writer {
    pub(crate) bin: Vec<u8>,
    pub(crate) views: Vec<json::buffer::View>,
    pub(crate) accessors: Vec<json::Accessor>,
    /// Key-time arrays already written (their f32 bits) and their accessor.
    times: HashMap<Vec<u32>, Index<json::Accessor>>,
}

fn f32s<const N: usize>(items: impl Iterator<Item = [f32; N]>) -> (Vec<u8>, usize) {
    let mut bytes = Vec::new();
    let mut count = 0;
    for item in items {
        for c in item {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
        count += 1;
    }
    (bytes, count)
}

fn min_max<const N: usize>(items: &[[f32; N]]) -> (Value, Value) {
    let mut lo = [f32::INFINITY; N];
    let mut hi = [f32::NEG_INFINITY; N];
    for it in items {
        for k in 0..N {
            lo[k] = lo[k].min(it[k]);
            hi[k] = hi[k].max(it[k]);
        }
    }
    (Value::from(lo.to_vec()), Value::from(hi.to_vec()))
}

pub(crate) fn idx<T>(i: usize) -> Index<T> {
    Index::new(i as u32)
}

impl Writer {
    fn view(&mut self, data: &[u8], target: Option<Target>) -> Index<json::buffer::View> {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(data);
        self.views.push(json::buffer::View {
            buffer: Index::new(0),
            byte_length: USize64::from(data.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: None,
            target: target.map(Checked::Valid),
            extensions: None,
            extras: Default::default(),
        });
        idx(self.views.len() - 1)
    }

    #[allow(clippy::too_many_arguments)]
    fn accessor(
        &mut self,
        data: &[u8],
        count: usize,
        component: ComponentType,
        type_: Type,
        target: Option<Target>,
        bounds: Option<(Value, Value)>,
    ) -> Index<json::Accessor> {
        let view = self.view(data, target);
        let (min, max) = match bounds {
            Some((a, b)) => (Some(a), Some(b)),
            None => (None, None),
        };
        self.accessors.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(count),
            component_type: Checked::Valid(GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Checked::Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        });
        idx(self.accessors.len() - 1)
    }

    pub(crate) fn floats<const N: usize>(
        &mut self,
        items: &[[f32; N]],
        type_: Type,
        target: Option<Target>,
        bounds: bool,
    ) -> Index<json::Accessor> {
        let (bytes, count) = f32s(items.iter().copied());
        let b = bounds.then(|| min_max(items));
        self.accessor(&bytes, count, ComponentType::F32, type_, target, b)
    }

    pub(crate) fn primitive(
        &mut self,
        mesh: &Mesh,
        material: Option<usize>,
    ) -> json::mesh::Primitive {
        use json::mesh::Semantic;
        let vertex = Some(Target::ArrayBuffer);
        let mut attributes = std::collections::BTreeMap::new();
        let pos: Vec<[f32; 3]> = mesh.positions.iter().map(|p| p.to_array()).collect();
        // POSITION must carry min and max (glTF 2.0 §3.7.2.1).
        attributes.insert(
            Checked::Valid(Semantic::Positions),
            self.floats(&pos, Type::Vec3, vertex, true),
        );
        if !mesh.normals.is_empty() {
            let v: Vec<[f32; 3]> = mesh.normals.iter().map(|p| p.to_array()).collect();
            attributes.insert(
                Checked::Valid(Semantic::Normals),
                self.floats(&v, Type::Vec3, vertex, false),
            );
        }
        if !mesh.tangents.is_empty() {
            let v: Vec<[f32; 4]> = mesh.tangents.iter().map(|p| p.to_array()).collect();
            attributes.insert(
                Checked::Valid(Semantic::Tangents),
                self.floats(&v, Type::Vec4, vertex, false),
            );
        }
        if !mesh.uvs.is_empty() {
            let v: Vec<[f32; 2]> = mesh.uvs.iter().map(|p| p.to_array()).collect();
            attributes.insert(
                Checked::Valid(Semantic::TexCoords(0)),
                self.floats(&v, Type::Vec2, vertex, false),
            );
        }
        if !mesh.uvs1.is_empty() {
            let v: Vec<[f32; 2]> = mesh.uvs1.iter().map(|p| p.to_array()).collect();
            attributes.insert(
                Checked::Valid(Semantic::TexCoords(1)),
                self.floats(&v, Type::Vec2, vertex, false),
            );
        }
        if !mesh.colors.is_empty() {
            let v: Vec<[f32; 4]> = mesh.colors.iter().map(|p| p.to_array()).collect();
            attributes.insert(
                Checked::Valid(Semantic::Colors(0)),
                self.floats(&v, Type::Vec4, vertex, false),
            );
        }
        if !mesh.joints.is_empty() && !mesh.weights.is_empty() {
            let bytes: Vec<u8> = mesh
                .joints
                .iter()
                .flatten()
                .flat_map(|j| j.to_le_bytes())
                .collect();
            let j = self.accessor(
                &bytes,
                mesh.joints.len(),
                ComponentType::U16,
                Type::Vec4,
                vertex,
                None,
            );
            attributes.insert(Checked::Valid(Semantic::Joints(0)), j);
            let w = self.floats(&mesh.weights, Type::Vec4, vertex, false);
            attributes.insert(Checked::Valid(Semantic::Weights(0)), w);
        }
        let indices = (!mesh.indices.is_empty()).then(|| {
            let target = Some(Target::ElementArrayBuffer);
            if mesh.vertex_count() <= usize::from(u16::MAX) {
                let bytes: Vec<u8> = mesh
                    .indices
                    .iter()
                    .flat_map(|&i| (i as u16).to_le_bytes())
                    .collect();
                self.accessor(
                    &bytes,
                    mesh.indices.len(),
                    ComponentType::U16,
                    Type::Scalar,
                    target,
                    None,
                )
            } else {
                let bytes: Vec<u8> = mesh.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
                self.accessor(
                    &bytes,
                    mesh.indices.len(),
                    ComponentType::U32,
                    Type::Scalar,
                    target,
                    None,
                )
            }
        });
        json::mesh::Primitive {
            attributes,
            extensions: None,
            extras: Default::default(),
            indices,
            material: material.map(idx),
            mode: Checked::Valid(json::mesh::Mode::Triangles),
            targets: None,
        }
    }

    fn times(&mut self, times: &[f32]) -> Index<json::Accessor> {
        let key: Vec<u32> = times.iter().map(|t| t.to_bits()).collect();
        if let Some(&i) = self.times.get(&key) {
            return i;
        }
        let items: Vec<[f32; 1]> = times.iter().map(|&t| [t]).collect();
        // Sampler inputs must carry min and max (glTF 2.0 §3.11).
        let i = self.floats(&items, Type::Scalar, None, true);
        self.times.insert(key, i);
        i
    }

    fn root(&mut self, model: &Model) -> json::Root {
        let mut root = json::Root {
            asset: json::Asset {
                generator: Some(format!("pelage {}", env!("CARGO_PKG_VERSION"))),
                ..Default::default()
            },
            ..Default::default()
        };
        root.meshes = model
            .meshes
            .iter()
            .map(|m| json::Mesh {
                extensions: None,
                extras: Default::default(),
                name: m.name.clone(),
                primitives: m
                    .primitives
                    .iter()
                    .map(|p| self.primitive(&p.mesh, p.material))
                    .collect(),
                weights: None,
            })
            .collect();
        root.nodes = model
            .hierarchy
            .nodes()
            .iter()
            .map(|n| {
                let mut node = json::Node {
                    name: n.name.clone(),
                    children: (!n.children.is_empty())
                        .then(|| n.children.iter().map(|&c| idx(c)).collect()),
                    mesh: n.mesh.map(idx),
                    skin: n.skin.map(idx),
                    ..Default::default()
                };
                match n.transform {
                    LocalTransform::Trs(t) => {
                        node.translation = Some(t.translation.to_array());
                        node.rotation = Some(json::scene::UnitQuaternion(t.rotation.to_array()));
                        node.scale = Some(t.scale.to_array());
                    }
                    LocalTransform::Matrix(m) => node.matrix = Some(m.to_cols_array()),
                }
                node
            })
            .collect();
        root.scenes = model
            .scenes
            .iter()
            .map(|s| json::Scene {
                extensions: None,
                extras: Default::default(),
                name: s.name.clone(),
                nodes: s.roots.iter().map(|&r| idx(r)).collect(),
            })
            .collect();
        root.scene = model.default_scene.map(idx);
        root.skins = model
            .skins
            .iter()
            .map(|s| {
                let m: Vec<[f32; 16]> = s.inverse_bind.iter().map(|m| m.to_cols_array()).collect();
                let ibm = (!m.is_empty()).then(|| self.floats(&m, Type::Mat4, None, false));
                json::Skin {
                    extensions: None,
                    extras: Default::default(),
                    inverse_bind_matrices: ibm,
                    joints: s.joints.iter().map(|&j| idx(j)).collect(),
                    name: s.name.clone(),
                    skeleton: s.skeleton.map(idx),
                }
            })
            .collect();
        root.animations = model
            .clips
            .iter()
            .map(|clip| {
                let mut samplers = Vec::new();
                let mut channels = Vec::new();
                for c in &clip.channels {
                    let input = self.times(&c.sampler.times);
                    let output = match &c.sampler.values {
                        Values::Translation(v) | Values::Scale(v) => {
                            let v: Vec<[f32; 3]> = v.iter().map(|x| x.to_array()).collect();
                            self.floats(&v, Type::Vec3, None, false)
                        }
                        Values::Rotation(v) => {
                            let v: Vec<[f32; 4]> = v.iter().map(|x| x.to_array()).collect();
                            self.floats(&v, Type::Vec4, None, false)
                        }
                    };
                    samplers.push(json::animation::Sampler {
                        extensions: None,
                        extras: Default::default(),
                        input,
                        interpolation: Checked::Valid(match c.sampler.interpolation {
                            Interpolation::Step => json::animation::Interpolation::Step,
                            Interpolation::Linear => json::animation::Interpolation::Linear,
                            Interpolation::CubicSpline => {
                                json::animation::Interpolation::CubicSpline
                            }
                        }),
                        output,
                    });
                    channels.push(json::animation::Channel {
                        sampler: idx(samplers.len() - 1),
                        target: json::animation::Target {
                            extensions: None,
                            extras: Default::default(),
                            node: idx(c.node),
                            path: Checked::Valid(match c.property() {
                                Property::Translation => json::animation::Property::Translation,
                                Property::Rotation => json::animation::Property::Rotation,
                                Property::Scale => json::animation::Property::Scale,
                            }),
                        },
                        extensions: None,
                        extras: Default::default(),
                    });
                }
                json::Animation {
                    extensions: None,
                    extras: Default::default(),
                    channels,
                    name: clip.name.clone(),
                    samplers,
                }
            })
            .collect();
        root.materials = model
            .materials
            .iter()
            .map(|m| json::Material {
                name: m.name.clone(),
                pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                    base_color_factor: json::material::PbrBaseColorFactor(
                        m.base_color_factor.to_array(),
                    ),
                    metallic_factor: json::material::StrengthFactor(m.metallic_factor),
                    roughness_factor: json::material::StrengthFactor(m.roughness_factor),
                    ..Default::default()
                },
                emissive_factor: json::material::EmissiveFactor(m.emissive_factor.to_array()),
                alpha_mode: Checked::Valid(match m.alpha_mode {
                    AlphaMode::Opaque => json::material::AlphaMode::Opaque,
                    AlphaMode::Mask { .. } => json::material::AlphaMode::Mask,
                    AlphaMode::Blend => json::material::AlphaMode::Blend,
                }),
                alpha_cutoff: match m.alpha_mode {
                    AlphaMode::Mask { cutoff } => Some(json::material::AlphaCutoff(cutoff)),
                    _ => None,
                },
                double_sided: m.double_sided,
                ..Default::default()
            })
            .collect();
        root.accessors = std::mem::take(&mut self.accessors);
        root.buffer_views = std::mem::take(&mut self.views);
        if !self.bin.is_empty() {
            root.buffers = vec![json::Buffer {
                byte_length: USize64::from(self.bin.len()),
                name: None,
                uri: None,
                extensions: None,
                extras: Default::default(),
            }];
        }
        root
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gltf::{ImportOptions, import_slice};
    use pelage_core::creature::{self, CreatureParams};
    use pelage_core::material::Texture;

    fn roundtrip(model: &Model) -> Model {
        let bytes = to_glb(model).expect("writes");
        import_slice(&bytes, Path::new("."), &ImportOptions::default()).expect("reads back")
    }

    fn max_diff(a: &[glam::Vec3], b: &[glam::Vec3]) -> f32 {
        assert_eq!(a.len(), b.len());
        a.iter()
            .zip(b)
            .map(|(x, y)| (*x - *y).abs().max_element())
            .fold(0.0, f32::max)
    }

    #[test]
    fn creature_round_trips_through_the_importer() {
        let model = creature::build(&CreatureParams::default()).unwrap();
        let back = roundtrip(&model);
        assert!(back.warnings.is_empty(), "{:?}", back.warnings);
        assert_eq!(back.hierarchy.len(), model.hierarchy.len());
        assert_eq!(back.triangle_count(), model.triangle_count());
        assert_eq!(back.skins[0].joints, model.skins[0].joints);
        let (m0, m1) = (
            &model.meshes[0].primitives[0].mesh,
            &back.meshes[0].primitives[0].mesh,
        );
        assert_eq!(m0.colors, m1.colors);
        assert_eq!(m0.uvs, m1.uvs);
        assert_eq!(m0.uvs1, m1.uvs1);
        assert_eq!(m0.joints, m1.joints);
        assert_eq!(m0.tangents, m1.tangents);
        let names = |m: &Model| m.clips.iter().map(|c| c.name.clone()).collect::<Vec<_>>();
        assert_eq!(names(&back), names(&model));
        let node = creature::mesh_node(&model).unwrap();
        let mut poses = vec![(None, 0.0)];
        for (c, clip) in model.clips.iter().enumerate() {
            let d = clip.duration();
            poses.extend([0.0, 0.37 * d, 0.81 * d, d].map(|t| (Some(c), t)));
        }
        for (clip, t) in poses {
            let a = model.pose_node(node, &model.evaluate(&model.pose(clip, t)));
            let b = back.pose_node(node, &back.evaluate(&back.pose(clip, t)));
            let dp = max_diff(&a[0].positions, &b[0].positions);
            let dn = max_diff(&a[0].normals, &b[0].normals);
            assert!(
                dp <= 1e-5 && dn <= 1e-5,
                "clip {clip:?} t {t}: positions {dp}, normals {dn}"
            );
        }
    }

    #[test]
    fn output_is_deterministic_and_well_framed() {
        let p = CreatureParams {
            detail: 0.3,
            seed: 11,
            ..Default::default()
        };
        let a = to_glb(&creature::build(&p).unwrap()).unwrap();
        let b = to_glb(&creature::build(&p).unwrap()).unwrap();
        assert!(a == b, "same seed, different bytes");
        assert_eq!(&a[0..4], b"glTF");
        assert_eq!(u32::from_le_bytes(a[4..8].try_into().unwrap()), 2);
        assert_eq!(
            u32::from_le_bytes(a[8..12].try_into().unwrap()) as usize,
            a.len()
        );
        let jl = u32::from_le_bytes(a[12..16].try_into().unwrap()) as usize;
        assert_eq!(&a[16..20], b"JSON");
        assert_eq!(jl % 4, 0);
        let bl = u32::from_le_bytes(a[20 + jl..24 + jl].try_into().unwrap()) as usize;
        assert_eq!(&a[24 + jl..28 + jl], b"BIN\0");
        assert_eq!(28 + jl + bl, a.len());
        let text = std::str::from_utf8(&a[20..20 + jl]).unwrap();
        for needle in [
            "\"COLOR_0\"",
            "\"JOINTS_0\"",
            "\"inverseBindMatrices\"",
            "\"walk\"",
            "\"LINEAR\"",
        ] {
            assert!(text.contains(needle), "{needle} missing");
        }
    }

    #[test]
    fn matrix_nodes_and_masked_materials_survive_and_textures_are_refused() {
        let mut model = creature::build(&CreatureParams {
            detail: 0.3,
            ..Default::default()
        })
        .unwrap();
        model.materials[0].alpha_mode = AlphaMode::Mask { cutoff: 0.25 };
        model.materials[0].double_sided = true;
        let mut nodes = model.hierarchy.nodes().to_vec();
        let m = glam::Mat4::from_cols_array(&[
            1.0, 0.0, 0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 2.0, 0.0, 0.0, 1.0,
        ]);
        let last = nodes.len() - 1;
        nodes[last].transform = LocalTransform::Matrix(m);
        model.hierarchy = pelage_core::scene::Hierarchy::new(nodes).unwrap();
        let back = roundtrip(&model);
        assert_eq!(
            back.hierarchy.nodes()[last].transform,
            LocalTransform::Matrix(m)
        );
        assert_eq!(
            back.materials[0].alpha_mode,
            AlphaMode::Mask { cutoff: 0.25 }
        );
        assert!(back.materials[0].double_sided);
        assert_eq!(
            back.materials[0].base_color_factor,
            model.materials[0].base_color_factor
        );
        model.textures.push(Texture {
            name: None,
            image: None,
            sampler: Default::default(),
        });
        assert!(matches!(
            to_glb(&model),
            Err(GlbError::Unsupported {
                what: "textures",
                count: 1
            })
        ));
    }
}
