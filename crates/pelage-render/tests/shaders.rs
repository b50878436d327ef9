//! Shader tier: every composed shader parses and validates with naga (no GPU needed), every
//! `#[repr(C)]` struct shared with WGSL has the size and member offsets naga computes for its
//! WGSL twin, every storage array's stride matches the Rust element it holds, and every vertex
//! buffer layout feeds exactly the vertex inputs of the entry points that read it.

use glam::Mat4;
use naga::valid::{Capabilities, ValidationFlags, Validator};
use pelage_core::dynamics::HairState;
use pelage_core::edges::FinEdge;
use pelage_render::LineVertex;
use pelage_render::gpu_types::{
    DynamicsUniforms, FrameUniforms, FurUniforms, LampUniform, MaterialUniforms, ObjectUniforms,
    ShadowUniforms,
};
use pelage_render::gpu_types::{GpuAttributes, GpuVertex};
use pelage_render::gpu_types::{GpuInfluence, SkinParams};
use std::collections::BTreeMap;
use std::mem::offset_of;

fn parse(name: &str, src: &str) -> naga::Module {
    naga::front::wgsl::parse_str(src)
        .unwrap_or_else(|e| panic!("shader '{name}' does not parse:\n{}", e.emit_to_string(src)))
}

/// Every composed shader, parsed, with naga's layout of its types.
fn modules() -> Vec<(&'static str, naga::Module, naga::proc::Layouter)> {
    pelage_render::shaders::all()
        .into_iter()
        .map(|(name, src)| {
            let module = parse(name, &src);
            let mut layouter = naga::proc::Layouter::default();
            layouter.update(module.to_ctx()).expect("layout");
            (name, module, layouter)
        })
        .collect()
}

fn module<'a>(
    all: &'a [(&'static str, naga::Module, naga::proc::Layouter)],
    shader: &str,
) -> &'a (&'static str, naga::Module, naga::proc::Layouter) {
    all.iter()
        .find(|(n, ..)| *n == shader)
        .unwrap_or_else(|| panic!("no composed shader '{shader}'"))
}

#[test]
fn every_shader_validates() {
    let all = pelage_render::shaders::all();
    assert!(!all.is_empty());
    for (name, src) in all {
        let module = parse(name, &src);
        Validator::new(ValidationFlags::all(), Capabilities::empty())
            .validate(&module)
            .unwrap_or_else(|e| panic!("shader '{name}' is invalid:\n{}", e.emit_to_string(&src)));
    }
}

/// A WGSL struct as naga lays it out: size and (name, offset) of each member.
#[derive(Debug, PartialEq)]
struct Layout {
    size: u32,
    members: Vec<(String, u32)>,
}

/// The layout of WGSL struct `name` in every composed shader that declares it (at least one);
/// all of them must agree.
fn wgsl_struct(name: &str) -> Layout {
    let mut found: Vec<(&str, Layout)> = Vec::new();
    for (shader, module, layouter) in &modules() {
        for (handle, ty) in module.types.iter() {
            if ty.name.as_deref() != Some(name) {
                continue;
            }
            let naga::TypeInner::Struct { members, .. } = &ty.inner else {
                panic!("{name} in '{shader}' is not a struct");
            };
            let layout = Layout {
                size: layouter[handle].size,
                members: members
                    .iter()
                    .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                    .collect(),
            };
            found.push((shader, layout));
        }
    }
    let Some((_, first)) = found.first() else {
        panic!("no shader declares struct {name}");
    };
    for (shader, other) in &found[1..] {
        assert_eq!(
            other, first,
            "struct {name} is laid out differently in '{shader}' and '{}'",
            found[0].0
        );
    }
    found.swap_remove(0).1
}

/// Checks the Rust struct of `size` bytes with `members` (WGSL member name, Rust offset) against
/// WGSL struct `wgsl`: same size, same members in the same order at the same offsets.
fn check_struct(rust: &str, size: usize, wgsl: &str, members: &[(&str, usize)]) {
    let w = wgsl_struct(wgsl);
    assert_eq!(
        size as u32, w.size,
        "{rust} is {size} bytes, WGSL {wgsl} is {} ({w:?})",
        w.size
    );
    let rust_members: Vec<(String, u32)> = members
        .iter()
        .map(|&(n, o)| (n.to_owned(), o as u32))
        .collect();
    assert_eq!(
        rust_members, w.members,
        "{rust} members (left) and WGSL {wgsl} members (right) differ"
    );
}

/// `same_names!(T, "Wgsl", [a, b])`: T's fields a, b are the WGSL struct's members a, b.
macro_rules! same_names {
    ($t:ty, $wgsl:literal, [$($f:ident),+ $(,)?]) => {
        check_struct(
            stringify!($t),
            size_of::<$t>(),
            $wgsl,
            &[$((stringify!($f), offset_of!($t, $f))),+],
        )
    };
}

#[test]
fn uniform_structs_match_their_wgsl_layout() {
    same_names!(
        FrameUniforms,
        "FrameUniforms",
        [
            view_proj,
            view,
            light_view_proj,
            shadow,
            camera_pos,
            light_dir,
            light_color,
            sky_color,
            ground_color,
            fog,
            viewport,
            fur_shadow,
            key_spot,
            key_range,
            lamps,
        ]
    );
    same_names!(LampUniform, "Lamp", [position, color, spot, cone]);
    same_names!(
        MaterialUniforms,
        "MaterialUniforms",
        [base_color, specular, params, pbr, emissive]
    );
    same_names!(
        ObjectUniforms,
        "ObjectUniforms",
        [model, normal_matrix, fur, shells]
    );
    same_names!(
        FurUniforms,
        "FurUniforms",
        [
            color, shape, comb, shade, lighting, hair, hair2, tip, coat, groom
        ]
    );
    same_names!(ShadowUniforms, "ShadowUniforms", [light_view_proj]);
    same_names!(
        DynamicsUniforms,
        "DynamicsUniforms",
        [
            model,
            normal_matrix,
            comb,
            shape,
            spring,
            gravity,
            wind,
            steps,
            groom
        ]
    );
    // Rust's `pad: [u32; 2]` is WGSL's pad0 and pad1.
    check_struct(
        "SkinParams",
        size_of::<SkinParams>(),
        "SkinParams",
        &[
            ("vertex_count", offset_of!(SkinParams, vertex_count)),
            ("joint_count", offset_of!(SkinParams, joint_count)),
            ("pad0", offset_of!(SkinParams, pad)),
            ("pad1", offset_of!(SkinParams, pad) + 4),
        ],
    );
}

#[test]
fn storage_structs_match_their_wgsl_layout() {
    same_names!(GpuVertex, "SkinVertex", [position, normal, tangent]);
    same_names!(GpuInfluence, "Influence", [joints, weights]);
    same_names!(FinEdge, "FinEdge", [v0, v1, o0, o1]);
    same_names!(
        HairState,
        "HairState",
        [offset, velocity, prev_tip, prev_velocity]
    );
}

/// The array stride of storage variable `var` in `shader`.
fn storage_stride(shader: &str, var: &str) -> u32 {
    let all = modules();
    let (_, module, _) = module(&all, shader);
    let (_, global) = module
        .global_variables
        .iter()
        .find(|(_, g)| g.name.as_deref() == Some(var))
        .unwrap_or_else(|| panic!("'{shader}' has no variable {var}"));
    assert!(
        matches!(global.space, naga::AddressSpace::Storage { .. }),
        "{var} in '{shader}' is not a storage buffer"
    );
    match module.types[global.ty].inner {
        naga::TypeInner::Array { stride, .. } => stride,
        ref other => panic!("{var} in '{shader}' is not an array: {other:?}"),
    }
}

/// Every storage buffer a pass fills from Rust: its WGSL array's stride is the Rust element's
/// size, so element i is where the shader reads it.
#[test]
fn storage_arrays_have_the_rust_element_stride() {
    let vertex = size_of::<GpuVertex>() as u32;
    let influence = size_of::<GpuInfluence>() as u32;
    let joint = size_of::<Mat4>() as u32;
    for (shader, var, stride) in [
        ("skin", "rest", vertex),
        ("skin", "skinned", vertex),
        ("skin", "influences", influence),
        ("skin", "joints", joint),
        ("fins", "vertices", vertex),
        ("fins", "edges", size_of::<FinEdge>() as u32),
        ("fins", "fur_tips", 16),
        ("shells", "fur_tips", 16),
        ("dynamics", "vertices", vertex),
        ("dynamics", "hairs", size_of::<HairState>() as u32),
        ("dynamics", "tips", 16),
        ("dynamics", "attributes", 4),
        ("legacy_mesh", "legacy_rest", vertex),
        ("legacy_mesh", "legacy_influences", influence),
        ("legacy_mesh", "legacy_joints", joint),
        ("legacy_shells", "legacy_rest", vertex),
        ("legacy_shells", "legacy_influences", influence),
        ("legacy_shells", "legacy_joints", joint),
    ] {
        assert_eq!(
            storage_stride(shader, var),
            stride,
            "stride of {var} in '{shader}'"
        );
    }
}

/// The fins read `GpuAttributes` as a flat `array<f32>` (a WGSL struct of vec2 + vec4 would be
/// 32 bytes, the Rust one is 24): the indexing in fins.wgsl must match the Rust layout.
#[test]
fn fins_index_the_attributes_as_rust_lays_them_out() {
    assert_eq!(storage_stride("fins", "attributes"), 4);
    let floats = size_of::<GpuAttributes>() / 4;
    let uv = offset_of!(GpuAttributes, uv) / 4;
    let color = offset_of!(GpuAttributes, color) / 4;
    assert_eq!(
        (floats, uv, color),
        (6, 0, 2),
        "update fins.wgsl's attr_uv / attr_color"
    );
    let src = pelage_render::shaders::fins();
    for needle in [
        format!("attributes[i * {floats}u]"),
        format!("attributes[i * {floats}u + 1u]"),
        format!("let b = i * {floats}u + {color}u;"),
    ] {
        assert!(src.contains(&needle), "fins.wgsl no longer reads {needle}");
    }
    // The simulation reads the colour's alpha (the local fur length) the same way.
    let alpha = format!("attributes[i * {floats}u + {}u]", color + 3);
    assert!(
        pelage_render::shaders::dynamics().contains(&alpha),
        "dynamics.wgsl no longer reads {alpha}"
    );
}

/// (component count, scalar kind) of a vertex format.
fn format_shape(f: wgpu::VertexFormat) -> (u8, naga::ScalarKind) {
    use naga::ScalarKind::{Float, Sint, Uint};
    use wgpu::VertexFormat as V;
    match f {
        V::Float32 => (1, Float),
        V::Float32x2 => (2, Float),
        V::Float32x3 => (3, Float),
        V::Float32x4 => (4, Float),
        V::Uint32 => (1, Uint),
        V::Uint32x2 => (2, Uint),
        V::Uint32x3 => (3, Uint),
        V::Uint32x4 => (4, Uint),
        V::Sint32 => (1, Sint),
        V::Sint32x4 => (4, Sint),
        other => panic!("add {other:?} to format_shape"),
    }
}

fn type_shape(module: &naga::Module, ty: naga::Handle<naga::Type>) -> (u8, naga::ScalarKind) {
    match module.types[ty].inner {
        naga::TypeInner::Scalar(s) => (1, s.kind),
        naga::TypeInner::Vector { size, scalar } => (size as u8, scalar.kind),
        ref other => panic!("vertex input of type {other:?}"),
    }
}

/// location -> shape of the vertex inputs of entry point `entry` in `shader` (arguments, and
/// members of struct arguments, with a `@location`).
fn vertex_inputs(shader: &str, entry: &str) -> BTreeMap<u32, (u8, naga::ScalarKind)> {
    let all = modules();
    let (_, module, _) = module(&all, shader);
    let ep = module
        .entry_points
        .iter()
        .find(|e| e.name == entry)
        .unwrap_or_else(|| panic!("'{shader}' has no entry point {entry}"));
    assert_eq!(ep.stage, naga::ShaderStage::Vertex);
    let mut out = BTreeMap::new();
    let mut add = |binding: &Option<naga::Binding>, ty| {
        if let Some(naga::Binding::Location { location, .. }) = binding {
            assert!(
                out.insert(*location, type_shape(module, ty)).is_none(),
                "location {location} twice in {entry}"
            );
        }
    };
    for arg in &ep.function.arguments {
        match &module.types[arg.ty].inner {
            naga::TypeInner::Struct { members, .. } => {
                for m in members {
                    add(&m.binding, m.ty);
                }
            }
            _ => add(&arg.binding, arg.ty),
        }
    }
    out
}

/// A vertex buffer layout with the Rust offset of the field behind each attribute.
struct Buffer {
    name: &'static str,
    size: usize,
    layout: wgpu::VertexBufferLayout<'static>,
    /// (shader location, offset of the Rust field it reads)
    fields: Vec<(u32, usize)>,
}

fn gpu_vertex() -> Buffer {
    Buffer {
        name: "GpuVertex",
        size: size_of::<GpuVertex>(),
        layout: GpuVertex::LAYOUT,
        fields: vec![
            (0, offset_of!(GpuVertex, position)),
            (1, offset_of!(GpuVertex, normal)),
            (2, offset_of!(GpuVertex, tangent)),
        ],
    }
}

fn gpu_attributes() -> Buffer {
    Buffer {
        name: "GpuAttributes",
        size: size_of::<GpuAttributes>(),
        layout: GpuAttributes::LAYOUT,
        fields: vec![
            (3, offset_of!(GpuAttributes, uv)),
            (4, offset_of!(GpuAttributes, color)),
        ],
    }
}

fn line_vertex() -> Buffer {
    Buffer {
        name: "LineVertex",
        size: size_of::<LineVertex>(),
        layout: LineVertex::LAYOUT,
        fields: vec![
            (0, offset_of!(LineVertex, position)),
            (1, offset_of!(LineVertex, on_top)),
            (2, offset_of!(LineVertex, color)),
        ],
    }
}

/// The buffers feed `entry` exactly: each attribute sits at its Rust field's offset, inside the
/// stride, with the shape the shader declares at its location; every location the shader reads
/// is fed. Attributes the entry point does not read are allowed (the shadow pass reads only
/// the position of `GpuVertex`).
fn check_vertex_buffers(shader: &str, entry: &str, buffers: &[Buffer]) {
    let inputs = vertex_inputs(shader, entry);
    let mut fed = BTreeMap::new();
    for b in buffers {
        assert_eq!(b.layout.array_stride, b.size as u64, "{} stride", b.name);
        assert_eq!(
            b.layout.attributes.len(),
            b.fields.len(),
            "{} attributes",
            b.name
        );
        for a in b.layout.attributes {
            let (_, field) = b
                .fields
                .iter()
                .find(|(l, _)| *l == a.shader_location)
                .unwrap_or_else(|| {
                    panic!(
                        "{}: no Rust field for location {}",
                        b.name, a.shader_location
                    )
                });
            assert_eq!(
                a.offset, *field as u64,
                "{} location {}",
                b.name, a.shader_location
            );
            assert!(
                a.offset + a.format.size() <= b.layout.array_stride,
                "{}",
                b.name
            );
            assert!(
                fed.insert(a.shader_location, b.name).is_none(),
                "location {} fed twice",
                a.shader_location
            );
            if let Some(shape) = inputs.get(&a.shader_location) {
                assert_eq!(
                    format_shape(a.format),
                    *shape,
                    "{shader}::{entry} location {} ({}: {:?})",
                    a.shader_location,
                    b.name,
                    a.format
                );
            }
        }
    }
    for location in inputs.keys() {
        assert!(
            fed.contains_key(location),
            "{shader}::{entry} reads location {location}, no buffer feeds it"
        );
    }
}

#[test]
fn vertex_buffers_feed_every_vertex_entry_point() {
    let mesh = || [gpu_vertex(), gpu_attributes()];
    check_vertex_buffers("mesh", "vs_main", &mesh());
    check_vertex_buffers("shells", "vs_main", &mesh());
    check_vertex_buffers("shells", "vs_shadow", &mesh());
    check_vertex_buffers("legacy_mesh", "vs_legacy", &mesh());
    check_vertex_buffers("legacy_shells", "vs_legacy", &mesh());
    check_vertex_buffers("shadow", "vs_main", &[gpu_vertex()]);
    check_vertex_buffers("lines", "vs_main", &[line_vertex()]);
    // VertexIn, the struct behind most of these, declares the locations the two mesh buffers
    // fill: position, normal, tangent (GpuVertex), uv, colour (GpuAttributes).
    let w = wgsl_struct("VertexIn");
    let names: Vec<&str> = w.members.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["position", "normal", "tangent", "uv", "color"]);
}

/// What several shaders share is declared once: no struct name appears in two WGSL files.
#[test]
fn each_wgsl_struct_is_declared_in_one_file() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/shaders");
    let mut seen: BTreeMap<String, String> = BTreeMap::new();
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "wgsl"))
        .collect();
    files.sort();
    assert!(files.len() > 5, "{files:?}");
    for path in files {
        let file = path.file_name().unwrap().to_string_lossy().into_owned();
        for line in std::fs::read_to_string(&path).unwrap().lines() {
            let Some(rest) = line.trim_start().strip_prefix("struct ") else {
                continue;
            };
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if let Some(before) = seen.insert(name.clone(), file.clone()) {
                panic!("struct {name} is declared in both {before} and {file}");
            }
        }
    }
    for shared in ["ObjectUniforms", "VertexIn", "SkinVertex"] {
        assert!(seen.contains_key(shared), "no file declares {shared}");
    }
}

#[test]
fn a_broken_shader_is_caught() {
    // The check above must be able to fail: a typo in the prelude makes validation fail.
    let broken =
        pelage_render::shaders::mesh().replace("frame.light_dir,", "frame.light_dir.xyzw.q,");
    assert!(naga::front::wgsl::parse_str(&broken).is_err());
}

/// The layout checks must be able to fail: a Rust mirror that lost a member, one with a member
/// moved, and a vertex buffer set that leaves a shader input unfed are all refused.
#[test]
fn a_layout_mismatch_is_caught() {
    let fails = |f: fn()| std::panic::catch_unwind(f).is_err();
    assert!(fails(|| check_struct(
        "lost a member",
        64,
        "ObjectUniforms",
        &[("model", 0)]
    )));
    assert!(fails(|| check_struct(
        "moved a member",
        128,
        "ObjectUniforms",
        &[("model", 0), ("normal_matrix", 48)]
    )));
    assert!(fails(|| check_vertex_buffers(
        "mesh",
        "vs_main",
        &[gpu_vertex()]
    )));
}
