// vertex.wgsl: a mesh vertex as the passes read it (see shaders.rs). `VertexIn` is the two vertex
// buffers (`GpuVertex::LAYOUT`, locations 0-2, and `GpuAttributes::LAYOUT`, locations 3-4);
// `SkinVertex` is `GpuVertex` read or written as storage (skinning, fins, the 2002 passes).

struct VertexIn {
    @location(0) position: vec4<f32>,
    @location(1) normal: vec4<f32>,
    @location(2) tangent: vec4<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) color: vec4<f32>,
};

// The direction a hair leaves the skin: the normal `n` bent by the look's comb (`comb` xyz a
// world direction, w its strength), by the grooming (`groom`, a strength along the surface's
// bitangent B = cross(N, T) * handedness, glTF 2.0 section 3.7.2.1: the UV v direction, which
// a groomed mesh lays along the hair; `t` the tangent, `w` its handedness) and by the groom's
// comb `lay` (x along T, y along the unit B; pelage-core groom.rs, laid COMB_LAY = 2 times:
// the per-vertex groom, fur_common.wgsl's fur_groom). A zero `lay` adds an exact zero.
fn groomed_direction(n: vec3<f32>, t: vec3<f32>, w: f32, comb: vec4<f32>, groom: f32, lay: vec2<f32>) -> vec3<f32> {
    let b = cross(n, t) * select(1.0, -1.0, w < 0.0);
    let bl = dot(b, b);
    var along = vec3<f32>(0.0);
    var laid = vec3<f32>(0.0);
    // (bl is NaN where the tangent is degenerate, as at a sphere's poles: no frame, no lay.)
    if (bl > 1e-12) {
        along = b * (groom * inverseSqrt(bl));
        if (dot(lay, lay) > 0.0) {
            laid = (t * lay.x + b * (lay.y * inverseSqrt(bl))) * 2.0;
        }
    }
    return normalize(n + comb.w * comb.xyz + along + laid);
}

struct SkinVertex {
    position: vec4<f32>, // xyz, w = 1
    normal: vec4<f32>,   // xyz unit, w = 0
    tangent: vec4<f32>,  // xyz unit, w = bitangent sign
};
