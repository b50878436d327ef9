// skin.wgsl: SkinPass, once per frame per skinned primitive. Writes world-space skinned
// vertices that every later pass (shadow, opaque, fins, all shells) reads. Standalone (no
// prelude). glTF 2.0 §3.7.3.3: p' = sum_k w_k * J_k * p with J_k = jointWorld_k * inverseBind_k,
// weights renormalised when they do not sum to 1; normals by the cofactor (inverse transpose up
// to a positive factor), tangents by the blended matrix, bitangent sign kept.

struct Vertex {
    position: vec4<f32>,
    normal: vec4<f32>,
    tangent: vec4<f32>,
};

struct Influence {
    joints: vec4<u32>,
    weights: vec4<f32>,
};

struct SkinParams {
    vertex_count: u32,
    joint_count: u32,
    pad0: u32,
    pad1: u32,
};

@group(0) @binding(0) var<uniform> params: SkinParams;
@group(0) @binding(1) var<storage, read> rest: array<Vertex>;
@group(0) @binding(2) var<storage, read> influences: array<Influence>;
// A storage buffer, not a uniform array: any number of joints fits.
@group(0) @binding(3) var<storage, read> joints: array<mat4x4<f32>>;
@group(0) @binding(4) var<storage, read_write> skinned: array<Vertex>;

fn cofactor(m: mat3x3<f32>) -> mat3x3<f32> {
    let c = mat3x3<f32>(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
    // Keep normals outward under mirroring (negative determinant).
    return c * sign(dot(m[0], cross(m[1], m[2])));
}

@compute @workgroup_size(64)
fn cs_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= params.vertex_count) {
        return;
    }
    let v = rest[i];
    let inf = influences[i];
    var m = mat4x4<f32>(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
    var sum = 0.0;
    for (var k = 0u; k < 4u; k = k + 1u) {
        let w = inf.weights[k];
        let j = inf.joints[k];
        if (w != 0.0 && j < params.joint_count) {
            m = m + joints[j] * w;
            sum = sum + w;
        }
    }
    if (sum > 0.0) {
        m = m * (1.0 / sum);
    } else {
        m = mat4x4<f32>(vec4<f32>(1.0, 0.0, 0.0, 0.0), vec4<f32>(0.0, 1.0, 0.0, 0.0),
                        vec4<f32>(0.0, 0.0, 1.0, 0.0), vec4<f32>(0.0, 0.0, 0.0, 1.0));
    }
    let m3 = mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz);
    var out: Vertex;
    out.position = vec4<f32>((m * vec4<f32>(v.position.xyz, 1.0)).xyz, 1.0);
    let n = cofactor(m3) * v.normal.xyz;
    out.normal = vec4<f32>(n * inverseSqrt(max(dot(n, n), 1e-30)), 0.0);
    let t = m3 * v.tangent.xyz;
    out.tangent = vec4<f32>(t * inverseSqrt(max(dot(t, t), 1e-30)), v.tangent.w);
    skinned[i] = out;
}
