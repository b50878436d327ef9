//! WGSL sources. Each pass's shader is its own file joined after the common prelude; [`all`]
//! lists every composed shader so that a test can validate each one with naga, no GPU needed.

/// The prelude: frame uniforms, lighting helpers, fog.
pub const COMMON: &str = include_str!("shaders/common.wgsl");

fn compose(body: &str) -> String {
    format!("{COMMON}\n{body}")
}

/// MeshPass: opaque lit surfaces.
pub fn mesh() -> String {
    compose(include_str!("shaders/mesh.wgsl"))
}

/// Every composed shader by name, for validation.
pub fn all() -> Vec<(&'static str, String)> {
    vec![("mesh", mesh())]
}
