// legacy_mesh.wgsl: Entry point for the 2002-style comparison (legacy.wgsl joined after this file).
@vertex
fn vs_legacy(v: VertexIn, @builtin(vertex_index) i: u32) -> VertexOut {
    return mesh_vertex(legacy_vertex(i, v));
}
