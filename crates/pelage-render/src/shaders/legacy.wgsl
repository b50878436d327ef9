// legacy.wgsl: the 2002 way, for comparison benchmarks only. The vertex shader re-skins every
// vertex for every draw (opaque skin and each shell, one draw call per shell), as Wolfman's
// vertex program did, instead of reading the once-per-frame compute result. Joined after the
// pass's own shader (mesh.wgsl or shells.wgsl) and skin_common.wgsl; group 3 is the skin.

@group(3) @binding(0) var<storage, read> legacy_rest: array<SkinVertex>;
@group(3) @binding(1) var<storage, read> legacy_influences: array<Influence>;
@group(3) @binding(2) var<storage, read> legacy_joints: array<mat4x4<f32>>;

fn joint_matrix(j: u32) -> mat4x4<f32> {
    return legacy_joints[j];
}

fn legacy_vertex(i: u32, attributes: VertexIn) -> VertexIn {
    let s = skin_vertex(legacy_rest[i], legacy_influences[i], arrayLength(&legacy_joints));
    var v = attributes;
    v.position = s.position;
    v.normal = s.normal;
    v.tangent = s.tangent;
    return v;
}
