// skin.wgsl: SkinPass, once per frame per skinned primitive. Writes world-space skinned
// vertices that every later pass (opaque, fins, all shells) reads. Joined after
// skin_common.wgsl, with no other prelude.

struct SkinParams {
    vertex_count: u32,
    joint_count: u32,
    pad0: u32,
    pad1: u32,
};

@group(0) @binding(0) var<uniform> params: SkinParams;
@group(0) @binding(1) var<storage, read> rest: array<SkinVertex>;
@group(0) @binding(2) var<storage, read> influences: array<Influence>;
// A storage buffer, not a uniform array: any number of joints fits.
@group(0) @binding(3) var<storage, read> joints: array<mat4x4<f32>>;
@group(0) @binding(4) var<storage, read_write> skinned: array<SkinVertex>;

fn joint_matrix(j: u32) -> mat4x4<f32> {
    return joints[j];
}

@compute @workgroup_size(64)
fn cs_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= params.vertex_count) {
        return;
    }
    skinned[i] = skin_vertex(rest[i], influences[i], params.joint_count);
}
