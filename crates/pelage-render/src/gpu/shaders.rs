//! WGSL sources. Each pass's shader is its own file joined after the common prelude and the
//! small includes it needs, each declaring what several shaders share exactly once; [`all`]
//! lists every composed shader so that a test can validate each one with naga, no GPU needed.

/// The prelude: frame uniforms, lighting helpers, fog.
pub const COMMON: &str = include_str!("../shaders/common.wgsl");

/// `ObjectUniforms` (mirrors [`crate::gpu::uniforms::ObjectUniforms`]), for every pass that draws
/// objects; each pass binds it in its own group.
pub const OBJECT: &str = include_str!("../shaders/object.wgsl");

/// `VertexIn` (the vertex buffers of [`crate::resources::mesh::GpuVertex`] and
/// [`crate::resources::mesh::GpuAttributes`]) and `SkinVertex` (a `GpuVertex` as storage).
pub const VERTEX: &str = include_str!("../shaders/vertex.wgsl");

fn join(parts: &[&str]) -> String {
    parts.join("\n")
}

fn compose(body: &str) -> String {
    join(&[COMMON, body])
}

/// MeshPass: opaque lit surfaces.
pub fn mesh() -> String {
    join(&[COMMON, OBJECT, VERTEX, include_str!("../shaders/mesh.wgsl")])
}

/// What the fur passes share, after the prelude.
pub const FUR_COMMON: &str = include_str!("../shaders/fur_common.wgsl");

/// ShellPass: instanced fur shells.
pub fn shells() -> String {
    join(&[
        COMMON,
        OBJECT,
        VERTEX,
        FUR_COMMON,
        include_str!("../shaders/shells.wgsl"),
    ])
}

/// FinPass: silhouette fins.
pub fn fins() -> String {
    join(&[
        COMMON,
        OBJECT,
        VERTEX,
        FUR_COMMON,
        include_str!("../shaders/fins.wgsl"),
    ])
}

/// RaymarchPass: the fur volume traced per pixel through the fur layer.
pub fn raymarch() -> String {
    join(&[
        COMMON,
        OBJECT,
        VERTEX,
        FUR_COMMON,
        include_str!("../shaders/raymarch.wgsl"),
    ])
}

/// What the strands' compute step writes and their draw reads.
const STRAND_TYPES: &str = include_str!("../shaders/strand_types.wgsl");

/// StrandPass: single hairs as camera-facing ribbons.
pub fn strands() -> String {
    join(&[
        COMMON,
        OBJECT,
        VERTEX,
        FUR_COMMON,
        STRAND_TYPES,
        include_str!("../shaders/strands.wgsl"),
    ])
}

/// StrandPass's compute step: strand roots, points and ribbon widths.
pub fn strands_expand() -> String {
    join(&[
        COMMON,
        OBJECT,
        VERTEX,
        FUR_COMMON,
        STRAND_TYPES,
        include_str!("../shaders/strands_expand.wgsl"),
    ])
}

/// The skinning arithmetic shared by compute skinning and the 2002-style passes.
pub const SKIN_COMMON: &str = include_str!("../shaders/skin_common.wgsl");
const LEGACY: &str = include_str!("../shaders/legacy.wgsl");

/// SkinPass: compute skinning (no frame prelude).
pub fn skin() -> String {
    join(&[VERTEX, SKIN_COMMON, include_str!("../shaders/skin.wgsl")])
}

/// MeshPass re-skinning in the vertex shader (entry `vs_legacy`), for comparison benchmarks.
pub fn legacy_mesh() -> String {
    format!(
        "{}\n{SKIN_COMMON}\n{LEGACY}\n{}",
        mesh(),
        include_str!("../shaders/legacy_mesh.wgsl")
    )
}

/// ShellPass re-skinning in the vertex shader (entry `vs_legacy`), for comparison benchmarks.
pub fn legacy_shells() -> String {
    format!(
        "{}\n{SKIN_COMMON}\n{LEGACY}\n{}",
        shells(),
        include_str!("../shaders/legacy_shells.wgsl")
    )
}

/// DynamicsPass: the fur simulation (compute; no frame prelude).
pub fn dynamics() -> String {
    join(&[VERTEX, include_str!("../shaders/dynamics.wgsl")])
}

/// ShadowPass: depth from the light (no frame prelude).
pub fn shadow() -> String {
    join(&[OBJECT, include_str!("../shaders/shadow.wgsl")])
}

/// FillProbe: blended full-screen triangles (standalone).
pub fn probe() -> String {
    include_str!("../shaders/probe.wgsl").to_owned()
}

/// LinePass: world-space coloured line lists (after the prelude, for the frame uniforms).
pub fn lines() -> String {
    compose(include_str!("../shaders/lines.wgsl"))
}

/// Every composed shader by name, for validation.
pub fn all() -> Vec<(&'static str, String)> {
    vec![
        ("mesh", mesh()),
        ("skin", skin()),
        ("dynamics", dynamics()),
        ("shells", shells()),
        ("fins", fins()),
        ("raymarch", raymarch()),
        ("strands", strands()),
        ("strands_expand", strands_expand()),
        ("legacy_mesh", legacy_mesh()),
        ("legacy_shells", legacy_shells()),
        ("probe", probe()),
        ("shadow", shadow()),
        ("lines", lines()),
    ]
}
