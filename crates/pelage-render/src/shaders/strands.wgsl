// strands.wgsl: StrandPass's draw. One triangle list per fur, no instancing (a real GPU packs
// the strands' few vertices the better): a quad of six vertices per drawn segment (the strand's
// `object.fur.w` drawn points, every k-th of its own), read from what strands_expand.wgsl
// computed this frame (each point's centre, the ribbon's half-width vector and coverage, its lit colour). A culled strand
// (coverage 0) is moved outside the clip volume whole. The colour is interpolated along the
// ribbon: the compute step lit each point.
// Needs common.wgsl, object.wgsl, vertex.wgsl, fur_common.wgsl + strand_types.wgsl.

@group(3) @binding(0) var<uniform> strand: StrandUniforms;
@group(3) @binding(1) var<storage, read> points: array<StrandPoint>;

struct StrandOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
    @location(1) coverage: f32,
};

@vertex
fn vs_main(@builtin(vertex_index) vi: u32) -> StrandOut {
    var out: StrandOut;
    let np = max(u32(strand.params.x), 2u);
    // The level of detail draws `nd` of the strand's points, evenly spread from root to tip:
    // nd - 1 quads of two triangles, six vertices each.
    let nd = clamp(u32(object.fur.w), 2u, np);
    let per = (nd - 1u) * 6u;
    let si = vi / per;
    let corner = vi % 6u;
    let j = (vi % per) / 6u + select(0u, 1u, corner == 2u || corner == 3u || corner == 5u);
    let k = (j * (np - 1u) + (nd - 1u) / 2u) / (nd - 1u);
    let pt = points[si * np + k];
    if (pt.centre.w <= 0.0) {
        out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        return out;
    }
    let side = select(-1.0, 1.0, corner == 1u || corner == 4u || corner == 5u);
    out.clip = frame.view_proj * vec4<f32>(pt.centre.xyz + pt.across.xyz * side, 1.0);
    out.color = pt.color.rgb;
    out.coverage = pt.centre.w;
    return out;
}

@fragment
fn fs_main(in: StrandOut) -> @location(0) vec4<f32> {
    let alpha = clamp(in.coverage, 0.0, 1.0);
    if (alpha < 0.004) {
        discard;
    }
    return vec4<f32>(in.color, alpha);
}
