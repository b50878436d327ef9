// fins.wgsl: FinPass. One quad (6 vertices) per mesh edge, instance = edge, built from the
// skinned vertex buffer read as storage. Opacity: 1 on a true silhouette (the edge's two faces
// face opposite ways from the eye), else fading from 1 at |N.V| = 0 to 0 at |N.V| = fin fade
// (0.25), N the edge normal. Fully faded fins collapse outside the clip volume. Needs
// common.wgsl, object.wgsl, vertex.wgsl (SkinVertex) + fur_common.wgsl.

struct FinEdge {
    v0: u32,
    v1: u32,
    o0: u32,
    o1: u32,
};

@group(3) @binding(0) var<storage, read> vertices: array<SkinVertex>;
// uv.xy + colour.rgba, 6 floats a vertex (GpuAttributes).
@group(3) @binding(1) var<storage, read> attributes: array<f32>;
@group(3) @binding(2) var<storage, read> edges: array<FinEdge>;

const NONE: u32 = 0xffffffffu;

struct FinOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) edge_dir: vec3<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) fin_uv: vec2<f32>,
    @location(5) alpha: f32,
    @location(6) color: vec4<f32>,
    // Where it lies in the groom's UV set (fur_common.wgsl's GroomVertex).
    @location(7) groom_uv: vec2<f32>,
};

fn world_position(i: u32) -> vec3<f32> {
    return (object.model * vec4<f32>(vertices[i].position.xyz, 1.0)).xyz;
}

fn world_normal(i: u32) -> vec3<f32> {
    return normalize((object.normal_matrix * vec4<f32>(vertices[i].normal.xyz, 0.0)).xyz);
}

fn attr_uv(i: u32) -> vec2<f32> {
    return vec2<f32>(attributes[i * 6u], attributes[i * 6u + 1u]);
}

fn attr_color(i: u32) -> vec4<f32> {
    let b = i * 6u + 2u;
    return vec4<f32>(attributes[b], attributes[b + 1u], attributes[b + 2u], attributes[b + 3u]);
}

// Opacity of a fin from the two face normals and the edge normal.
fn fin_alpha(n1: vec3<f32>, n2: vec3<f32>, has_second: bool, ne: vec3<f32>, v: vec3<f32>) -> f32 {
    if (has_second && dot(n1, v) * dot(n2, v) < 0.0) {
        return fur.shade.z;
    }
    return fur.shade.z * clamp(1.0 - abs(dot(ne, v)) / fur.shade.w, 0.0, 1.0);
}

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, @builtin(instance_index) ei: u32) -> FinOut {
    var out: FinOut;
    let e = edges[ei];
    // Two triangles: (0,0) (1,0) (1,1) / (0,0) (1,1) (0,1) as (corner along edge, height).
    let corner = array<u32, 6>(0u, 1u, 1u, 0u, 1u, 0u)[vi];
    let up = array<f32, 6>(0.0, 0.0, 1.0, 0.0, 1.0, 1.0)[vi];
    let p0 = world_position(e.v0);
    let p1 = world_position(e.v1);
    let n1 = cross(p1 - p0, world_position(e.o0) - p0);
    let has_second = e.o1 != NONE;
    var n2 = n1;
    if (has_second) {
        n2 = cross(p0 - p1, world_position(e.o1) - p1);
    }
    let nv0 = world_normal(e.v0);
    let nv1 = world_normal(e.v1);
    let ne = normalize(nv0 + nv1 + 1e-6 * normalize(n1 + n2));
    let mid = (p0 + p1) * 0.5;
    let v = normalize(frame.camera_pos.xyz - mid);
    let alpha = fin_alpha(normalize(n1), normalize(n2), has_second, ne, v);
    if (alpha <= 0.0) {
        out.clip = vec4<f32>(2.0, 2.0, 2.0, 1.0);
        return out;
    }
    let i = select(e.v0, e.v1, corner == 1u);
    let p = select(p0, p1, corner == 1u);
    let n0 = select(nv0, nv1, corner == 1u);
    let tv = vertices[i].tangent;
    let g = fur_groom[i].lay;
    let dir = groomed_direction(n0, normalize((object.model * vec4<f32>(tv.xyz, 0.0)).xyz), tv.w, fur.comb, fur.groom.x, g.xy);
    let c = attr_color(i);
    // The fin's top edge is the hairs' tips: bent as the shells are (fur_common.wgsl).
    let tip = fur_tips[i].xyz;
    let len = fur.shape.x * c.a * g.z;
    let world = p + dir * (up * len) + tip * (up * up);
    let n = bent_normal(n0, tip, up, len);
    out.clip = frame.view_proj * vec4<f32>(world, 1.0);
    out.world_pos = world;
    out.normal = n;
    out.edge_dir = normalize(p1 - p0);
    out.uv = attr_uv(i);
    out.groom_uv = fur_groom[i].uv.xy;
    // Along the edge the fin texture advances by the edge's length in tiles.
    let uv_len = length(attr_uv(e.v1) - attr_uv(e.v0)) * fur.shape.y;
    out.fin_uv = vec2<f32>(f32(corner) * uv_len, 1.0 - up);
    out.alpha = alpha;
    out.color = c;
    return out;
}

@fragment
fn fs_main(in: FinOut) -> @location(0) vec4<f32> {
    let texel = textureSample(fin_texture, fur_sampler, in.fin_uv);
    // Strands draw the silhouette where they are drawn: the fins fade out as they fade in.
    // The groom's density per pixel; its length is the fin's height, per vertex.
    let groom = textureSample(groom_shape, fur_sampler, in.groom_uv).g;
    let alpha = clamp(texel.a * in.alpha * fur.color.a * (1.0 - object.fur.y) * groom, 0.0, 1.0);
    if (alpha < 0.004) {
        discard;
    }
    let n = normalize(in.normal);
    let e = normalize(in.edge_dir - n * dot(in.edge_dir, n));
    // Fin texels hold tangents with x along the fin, z up the hair; y across the fin.
    var s: HairSample;
    s.t = decode_tangent(texel.rgb, e, cross(n, e), n);
    s.albedo = fur.color.rgb * in.color.rgb * textureSample(fur_color_map, fur_sampler, in.uv).rgb
        * textureSample(groom_tint, fur_sampler, in.groom_uv).rgb;
    s.n = n;
    s.h = 1.0 - in.fin_uv.y;
    s.random = 0.5;
    return vec4<f32>(shade_fur(s, in.world_pos, in.clip.xy), alpha);
}
