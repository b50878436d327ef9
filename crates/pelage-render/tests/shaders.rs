//! Shader tier: every composed shader parses and validates with naga (no GPU needed), and every
//! `#[repr(C)]` uniform struct has the size naga computes for its WGSL twin.

use naga::valid::{Capabilities, ValidationFlags, Validator};
use pelage_render::uniforms::{FrameUniforms, MaterialUniforms, ObjectUniforms};

fn parse(name: &str, src: &str) -> naga::Module {
    naga::front::wgsl::parse_str(src)
        .unwrap_or_else(|e| panic!("shader '{name}' does not parse:\n{}", e.emit_to_string(src)))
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

/// Size of the WGSL struct `name` in any composed shader that declares it.
fn wgsl_struct_size(name: &str) -> u32 {
    for (shader, src) in pelage_render::shaders::all() {
        let module = parse(shader, &src);
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).expect("layout");
        for (handle, ty) in module.types.iter() {
            if ty.name.as_deref() == Some(name) {
                return layouter[handle].size;
            }
        }
    }
    panic!("no shader declares struct {name}");
}

#[test]
fn uniform_structs_match_their_wgsl_layout() {
    assert_eq!(
        size_of::<FrameUniforms>() as u32,
        wgsl_struct_size("FrameUniforms")
    );
    assert_eq!(
        size_of::<MaterialUniforms>() as u32,
        wgsl_struct_size("MaterialUniforms")
    );
    assert_eq!(
        size_of::<ObjectUniforms>() as u32,
        wgsl_struct_size("ObjectUniforms")
    );
}

#[test]
fn a_broken_shader_is_caught() {
    // The check above must be able to fail: a typo in the prelude makes validation fail.
    let broken =
        pelage_render::shaders::mesh().replace("frame.light_dir.xyz", "frame.light_dir.xyzw.q");
    assert!(naga::front::wgsl::parse_str(&broken).is_err());
}
