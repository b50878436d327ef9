// strands.wgsl: StrandPass. One instanced triangle strip per fur: instance = strand, two
// vertices per point. A strand is rooted at a triangle and barycentric coordinates of the
// skinned vertices (read as storage), shaped by one of the bake's hairs (in fur lengths, in the
// tangent frame, stacked up the combed normal as the shells are), bent by the simulated tips as
// the shells are (tip * h^2), and expanded into a camera-facing ribbon as wide as the hair,
// tapered to the tip. A ribbon under a pixel wide is drawn a pixel wide with its coverage in
// alpha (alpha-to-coverage on multisampled targets). Lit by shade_fur, as the shells.
// Needs common.wgsl, object.wgsl, vertex.wgsl (SkinVertex) + fur_common.wgsl.

struct StrandRoot {
    v0: u32,
    v1: u32,
    v2: u32,
    shape: u32,
    b1: f32,
    b2: f32,
    random: f32,
    pad: f32,
};

struct StrandUniforms {
    params: vec4<f32>, // x points per strand, y width scale, z narrowest drawn width (pixels), w unused
};

@group(3) @binding(0) var<uniform> strand: StrandUniforms;
@group(3) @binding(1) var<storage, read> roots: array<StrandRoot>;
// x, y, z in fur lengths (tangent, bitangent, up the combed normal), w radius in fur lengths.
@group(3) @binding(2) var<storage, read> shapes: array<vec4<f32>>;
@group(3) @binding(3) var<storage, read> vertices: array<SkinVertex>;
// uv.xy + colour.rgba, 6 floats a vertex (GpuAttributes).
@group(3) @binding(4) var<storage, read> attributes: array<f32>;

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

fn strand_attr(i: u32, k: u32) -> f32 {
    return attributes[i * 6u + k];
}

// Where the root is and its frame, from the three vertices of its triangle.
struct Root {
    p: vec3<f32>,
    n: vec3<f32>,
    t: vec3<f32>,
    b: vec3<f32>,
    dir: vec3<f32>,
    tip: vec3<f32>,
    uv: vec2<f32>,
    color: vec4<f32>,
};

fn strand_root(r: StrandRoot) -> Root {
    let w = vec3<f32>(1.0 - r.b1 - r.b2, r.b1, r.b2);
    let a = vertices[r.v0];
    let b = vertices[r.v1];
    let c = vertices[r.v2];
    var out: Root;
    let p = a.position.xyz * w.x + b.position.xyz * w.y + c.position.xyz * w.z;
    out.p = (object.model * vec4<f32>(p, 1.0)).xyz;
    let n = a.normal.xyz * w.x + b.normal.xyz * w.y + c.normal.xyz * w.z;
    out.n = normalize((object.normal_matrix * vec4<f32>(n, 0.0)).xyz);
    let t = a.tangent.xyz * w.x + b.tangent.xyz * w.y + c.tangent.xyz * w.z;
    let tw = (object.model * vec4<f32>(t, 0.0)).xyz;
    out.t = normalize(tw - out.n * dot(tw, out.n) + vec3<f32>(1e-7, 0.0, 0.0));
    out.b = cross(out.n, out.t) * select(1.0, -1.0, a.tangent.w < 0.0);
    out.dir = normalize(out.n + fur.comb.w * fur.comb.xyz);
    out.tip = fur_tips[r.v0].xyz * w.x + fur_tips[r.v1].xyz * w.y + fur_tips[r.v2].xyz * w.z;
    for (var k = 0u; k < 2u; k = k + 1u) {
        out.uv[k] = strand_attr(r.v0, k) * w.x + strand_attr(r.v1, k) * w.y + strand_attr(r.v2, k) * w.z;
    }
    for (var k = 0u; k < 4u; k = k + 1u) {
        out.color[k] = strand_attr(r.v0, 2u + k) * w.x + strand_attr(r.v1, 2u + k) * w.y
            + strand_attr(r.v2, 2u + k) * w.z;
    }
    return out;
}

// Point `s` of a shape (fur lengths) placed on `root` with fur `len` long: the tangent-plane
// offsets in the surface frame, the height up the combed normal, bent toward the tip.
fn strand_point(root: Root, s: vec4<f32>, len: f32) -> vec3<f32> {
    return root.p + (root.t * s.x + root.b * s.y) * len + root.dir * (s.z * len)
        + root.tip * (s.z * s.z);
}

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, @builtin(instance_index) si: u32) -> StrandOut {
    var out: StrandOut;
    let r = roots[si];
    let root = strand_root(r);
    let len = fur.shape.x * root.color.a;
    let np = max(u32(strand.params.x), 2u);
    let k = min(vi / 2u, np - 1u);
    let side = f32(vi % 2u) * 2.0 - 1.0;
    let base = r.shape * np;
    let s = shapes[base + k];
    let q = strand_point(root, s, len);
    let q_prev = strand_point(root, shapes[base + max(k, 1u) - 1u], len);
    let q_next = strand_point(root, shapes[base + min(k + 1u, np - 1u)], len);
    var d = q_next - q_prev;
    if (dot(d, d) < 1e-20) {
        d = root.dir;
    }
    d = normalize(d);
    let v = normalize(frame.camera_pos.xyz - q);
    var across = cross(d, v);
    if (dot(across, across) < 1e-12) {
        across = root.t;
    }
    across = normalize(across);
    // Half the hair's width, and what it covers on screen: a ribbon narrower than the narrowest
    // drawn width is drawn that wide, its coverage in alpha.
    let half = s.w * len * strand.params.y;
    let c0 = frame.view_proj * vec4<f32>(q, 1.0);
    let c1 = frame.view_proj * vec4<f32>(q + across * half, 1.0);
    let px = length((c1.xy / c1.w - c0.xy / c0.w) * frame.viewport.xy) * 0.5;
    let least = 0.5 * strand.params.z;
    var grow = 1.0;
    out.coverage = 1.0;
    if (px < least) {
        grow = least / max(px, 1e-6);
        out.coverage = px / least;
    }
    let p = q + across * (side * half * grow);
    out.clip = frame.view_proj * vec4<f32>(p, 1.0);
    out.world_pos = p;
    // The shading normal turns with the hair's bend, as the shells' does.
    out.normal = bent_normal(root.n, root.tip, s.z, len);
    out.hair = d;
    out.uv = root.uv;
    out.height = s.z;
    out.color = root.color;
    out.random = r.random;
    return out;
}

@fragment
fn fs_main(in: StrandOut) -> @location(0) vec4<f32> {
    let alpha = clamp(in.coverage * object.fur.x, 0.0, 1.0);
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
