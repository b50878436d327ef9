// legacy_shells.wgsl: Entry point for the 2002-style comparison (legacy.wgsl joined after this file).
@vertex
fn vs_legacy(v: VertexIn, @builtin(instance_index) k: u32, @builtin(vertex_index) i: u32) -> ShellOut {
    // The 2002 way had no dynamics (the tips stay on the skin) and no groom (neutral).
    let neutral = GroomVertex(vec4<f32>(0.0, 0.0, 1.0, 1.0), vec4<f32>(v.uv, 0.0, 0.0));
    return shell_vertex(legacy_vertex(i, v), k, vec3<f32>(0.0), neutral);
}
