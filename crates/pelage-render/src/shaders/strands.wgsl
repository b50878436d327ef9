// strands.wgsl: StrandPass's draw. One instanced triangle strip per fur: instance = strand, two
// vertices per point, read from what strands_expand.wgsl computed this frame (each point's
// centre, the ribbon's half-width vector and coverage, the hair's direction; each strand's
// normal, tip offset, uv and colour). A culled strand (coverage 0) is moved outside the clip
// volume whole. Lit by shade_fur, as the shells, with the shading normal bent as theirs.
// Needs common.wgsl, object.wgsl, vertex.wgsl, fur_common.wgsl + strand_types.wgsl.

@group(3) @binding(0) var<uniform> strand: StrandUniforms;
@group(3) @binding(1) var<storage, read> points: array<StrandPoint>;
@group(3) @binding(2) var<storage, read> shading: array<StrandShading>;

struct StrandOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) hair: vec3<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) height: f32,
    @location(5) coverage: f32,
    @location(6) color: vec4<f32>,
    @location(7) @interpolate(flat) random: f32,
};

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, @builtin(instance_index) si: u32) -> StrandOut {
    var out: StrandOut;
    let np = max(u32(strand.params.x), 2u);
    let pt = points[si * np + min(vi / 2u, np - 1u)];
    if (pt.centre.w <= 0.0) {
        out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        return out;
    }
    let sh = shading[si];
    let side = f32(vi % 2u) * 2.0 - 1.0;
    let p = pt.centre.xyz + pt.across.xyz * side;
    out.clip = frame.view_proj * vec4<f32>(p, 1.0);
    out.world_pos = p;
    out.normal = bent_normal(sh.normal.xyz, sh.tip.xyz, pt.across.w, sh.tip.w);
    out.hair = pt.dir.xyz;
    out.uv = sh.uv.xy;
    out.height = pt.across.w;
    out.coverage = pt.centre.w;
    out.color = sh.color;
    out.random = sh.normal.w;
    return out;
}

@fragment
fn fs_main(in: StrandOut) -> @location(0) vec4<f32> {
    let alpha = clamp(in.coverage, 0.0, 1.0);
    if (alpha < 0.004) {
        discard;
    }
    var s: HairSample;
    s.t = normalize(in.hair);
    s.albedo = fur.color.rgb * in.color.rgb * textureSample(fur_color_map, fur_sampler, in.uv).rgb;
    s.n = normalize(in.normal);
    s.h = clamp(in.height, 0.0, 1.0);
    s.random = in.random;
    return vec4<f32>(shade_fur(s, in.world_pos, in.clip.xy), alpha);
}
