// skin_common.wgsl: the skinning arithmetic, shared by SkinPass (compute, once per frame) and
// the 2002-style comparison passes (re-skinning in the vertex shader for every shell).
// glTF 2.0 §3.7.3.3: p' = sum_k w_k * J_k * p with J_k = jointWorld_k * inverseBind_k, weights
// renormalised when they do not sum to 1; normals by the cofactor (the inverse transpose up to a
// positive factor), tangents by the blended matrix, bitangent sign kept.
// Needs vertex.wgsl (SkinVertex) in front; the including file defines `joint_matrix(j)`, the
// access to its joint matrices.

struct Influence {
    joints: vec4<u32>,
    weights: vec4<f32>,
};

fn cofactor(m: mat3x3<f32>) -> mat3x3<f32> {
    let c = mat3x3<f32>(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
    // Keep normals outward under mirroring (negative determinant).
    return c * sign(dot(m[0], cross(m[1], m[2])));
}

// The normalised blend of the influences' joint matrices (identity when no weight counts).
fn blend_joints(inf: Influence, joint_count: u32) -> mat4x4<f32> {
    var m = mat4x4<f32>(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
    var sum = 0.0;
    for (var k = 0u; k < 4u; k = k + 1u) {
        let w = inf.weights[k];
        let j = inf.joints[k];
        if (w != 0.0 && j < joint_count) {
            m = m + joint_matrix(j) * w;
            sum = sum + w;
        }
    }
    if (sum > 0.0) {
        return m * (1.0 / sum);
    }
    return mat4x4<f32>(vec4<f32>(1.0, 0.0, 0.0, 0.0), vec4<f32>(0.0, 1.0, 0.0, 0.0),
                       vec4<f32>(0.0, 0.0, 1.0, 0.0), vec4<f32>(0.0, 0.0, 0.0, 1.0));
}

fn skin_vertex(v: SkinVertex, inf: Influence, joint_count: u32) -> SkinVertex {
    let m = blend_joints(inf, joint_count);
    let m3 = mat3x3<f32>(m[0].xyz, m[1].xyz, m[2].xyz);
    var out: SkinVertex;
    out.position = vec4<f32>((m * vec4<f32>(v.position.xyz, 1.0)).xyz, 1.0);
    let n = cofactor(m3) * v.normal.xyz;
    out.normal = vec4<f32>(n * inverseSqrt(max(dot(n, n), 1e-30)), 0.0);
    let t = m3 * v.tangent.xyz;
    out.tangent = vec4<f32>(t * inverseSqrt(max(dot(t, t), 1e-30)), v.tangent.w);
    return out;
}
