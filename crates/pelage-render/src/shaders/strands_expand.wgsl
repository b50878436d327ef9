// strands_expand.wgsl: StrandPass's compute step, once a frame per fur with strands drawn, after
// skinning and the dynamics. One invocation per strand: its root placed at a triangle and
// barycentric coordinates of the skinned vertices, its frame (normal, tangent, combed
// direction), its simulated tip offset; then each point of its shape (fur lengths in the tangent
// frame, stacked up the combed normal as the shells are, bent by tip * h^2), and the
// camera-facing half-width vector of the ribbon there (the hair's width, tapered; a ribbon
// under a pixel wide is widened to a pixel, its coverage kept in alpha, times the thinning's
// scale `object.fur.z` when only a share of the strands is drawn). Strands facing the eye
// (away from the silhouette, where the shells are the coat) are marked culled. Each point is lit
// here (shade_fur, the shells' hair model and shadows), once, not once per fragment: a strand's
// fragments are few pixels per point and thin triangles shade whole pixel blocks on a CPU
// rasteriser. The draw (strands.wgsl) only reads what this writes: each root and point is
// computed once, not once per ribbon vertex. Needs common.wgsl, object.wgsl, vertex.wgsl (SkinVertex), fur_common.wgsl +
// strand_types.wgsl.

struct StrandRoot {
    v0: u32,
    v1: u32,
    v2: u32,
    shape: u32,
    b1: f32,
    b2: f32,
    random: f32,
    // The clump centre's strand (low 24 bits) and the pull at the tip (high 8 bits, /255).
    clump: u32,
};

@group(3) @binding(0) var<uniform> strand: StrandUniforms;
@group(3) @binding(1) var<storage, read> roots: array<StrandRoot>;
// x, y, z in fur lengths (tangent, bitangent, up the combed normal), w radius in fur lengths.
@group(3) @binding(2) var<storage, read> shapes: array<vec4<f32>>;
@group(3) @binding(3) var<storage, read> vertices: array<SkinVertex>;
// uv.xy + colour.rgba, 6 floats a vertex (GpuAttributes).
@group(3) @binding(4) var<storage, read> attributes: array<f32>;
@group(3) @binding(5) var<storage, read_write> points: array<StrandPoint>;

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
    // The groom's length there, look lengths.
    groom_length: f32,
    // Where it lies in the groom's UV set (fur_common.wgsl's GroomVertex).
    groom_uv: vec2<f32>,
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
    let lay = fur_groom[r.v0].lay.xy * w.x + fur_groom[r.v1].lay.xy * w.y + fur_groom[r.v2].lay.xy * w.z;
    out.dir = groomed_direction(out.n, out.t, a.tangent.w, fur.comb, fur.groom.x, lay);
    out.groom_length = fur_groom[r.v0].lay.z * w.x + fur_groom[r.v1].lay.z * w.y + fur_groom[r.v2].lay.z * w.z;
    out.groom_uv = fur_groom[r.v0].uv.xy * w.x + fur_groom[r.v1].uv.xy * w.y + fur_groom[r.v2].uv.xy * w.z;
    out.tip = fur_tips[r.v0].xyz * w.x + fur_tips[r.v1].xyz * w.y + fur_tips[r.v2].xyz * w.z;
    out.uv = vec2<f32>(
        strand_attr(r.v0, 0u) * w.x + strand_attr(r.v1, 0u) * w.y + strand_attr(r.v2, 0u) * w.z,
        strand_attr(r.v0, 1u) * w.x + strand_attr(r.v1, 1u) * w.y + strand_attr(r.v2, 1u) * w.z,
    );
    for (var k = 0u; k < 4u; k = k + 1u) {
        out.color[k] = strand_attr(r.v0, 2u + k) * w.x + strand_attr(r.v1, 2u + k) * w.y
            + strand_attr(r.v2, 2u + k) * w.z;
    }
    return out;
}

// Where a strand's root is now (world), from the skinned vertices.
fn root_position(r: StrandRoot) -> vec3<f32> {
    let w = vec3<f32>(1.0 - r.b1 - r.b2, r.b1, r.b2);
    let p = vertices[r.v0].position.xyz * w.x + vertices[r.v1].position.xyz * w.y
        + vertices[r.v2].position.xyz * w.z;
    return (object.model * vec4<f32>(p, 1.0)).xyz;
}

// How a strand gathers into its clump (pelage-core strands.rs, grow_groomed): toward the root
// of the clump's centre strand, by the bake's clumping plus the groom's clump map at the root
// (clamped to 1), linearly up the hair as the bake pulls its hairs; never by more than a fur
// length (a centre across a fold of the skin). World units at the tip.
fn clump_pull(r: StrandRoot, root: Root, len: f32) -> vec3<f32> {
    let strength = f32(r.clump >> 24u) / 255.0
        + textureSampleLevel(groom_shape, fur_sampler, root.groom_uv, 0.0).b;
    let to_centre = root_position(roots[r.clump & 0xffffffu]) - root.p;
    let d = length(to_centre);
    if (d <= 1e-9 * len || strength <= 0.0) {
        return vec3<f32>(0.0);
    }
    return to_centre * (min(strength, 1.0) * min(1.0, len / d));
}

// Point `s` of a shape (fur lengths) placed on `root` with fur `len` long: the tangent-plane
// offsets in the surface frame, the height up the combed normal, bent toward the tip, gathered
// toward the clump's centre by `pull` at the tip.
fn strand_point(root: Root, s: vec4<f32>, len: f32, pull: vec3<f32>) -> vec3<f32> {
    return root.p + (root.t * s.x + root.b * s.y) * len + root.dir * (s.z * len)
        + root.tip * (s.z * s.z) + pull * s.z;
}

// Most points a strand may have (segments 1..=32).
const MAX_POINTS: u32 = 33u;

@compute @workgroup_size(64)
fn cs_expand(@builtin(global_invocation_id) id: vec3<u32>) {
    let si = id.x;
    if (si >= u32(strand.params.w)) {
        return;
    }
    let np = clamp(u32(strand.params.x), 2u, MAX_POINTS);
    let r = roots[si];
    let root = strand_root(r);
    let len = fur.shape.x * root.color.a * root.groom_length;
    let first = si * np;
    // Only toward the silhouette (fur_common.wgsl), and only where there is fur. (The strand
    // weight sets how many are drawn, not how opaque: StrandPass::record.)
    let silhouette = strand_silhouette(root.n, root.p);
    if (silhouette <= 0.0 || len <= 0.0) {
        for (var k = 0u; k < np; k = k + 1u) {
            points[first + k].centre = vec4<f32>(0.0);
        }
        return;
    }
    let base = r.shape * np;
    var q_prev = root.p;
    var q = root.p;
    let pull = clump_pull(r, root, len);
    var q_next = strand_point(root, shapes[base], len, pull);
    let least = 0.5 * strand.params.z;
    let albedo = fur.color.rgb * root.color.rgb
        * textureSampleLevel(fur_color_map, fur_sampler, root.uv, 0.0).rgb
        * textureSampleLevel(groom_tint, fur_sampler, root.groom_uv, 0.0).rgb;
    for (var k = 0u; k < np; k = k + 1u) {
        q_prev = q;
        q = q_next;
        let s = shapes[base + k];
        q_next = strand_point(root, shapes[base + min(k + 1u, np - 1u)], len, pull);
        var d = select(q_next - q_prev, q - q_prev, k + 1u == np);
        if (k == 0u) {
            d = q_next - q;
        }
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
        // Half the hair's width, and what it covers on screen.
        let half = s.w * len * strand.params.y;
        let c0 = frame.view_proj * vec4<f32>(q, 1.0);
        let c1 = frame.view_proj * vec4<f32>(q + across * half, 1.0);
        let px = length((c1.xy / c1.w - c0.xy / c0.w) * frame.viewport.xy) * 0.5;
        var grow = 1.0;
        var coverage = silhouette;
        if (px < least) {
            grow = least / max(px, 1e-6);
            // Thinned (object.fur.z): fewer strands drawn, each the more opaque.
            coverage = silhouette * min(px / least * max(object.fur.z, 1.0), 1.0);
        }
        // Lit here, once a point (the draw interpolates along the ribbon): the hair model
        // and shadows of the shells, the normal bent with the hair as theirs.
        var hs: HairSample;
        hs.t = d;
        hs.albedo = albedo;
        hs.n = bent_normal(root.n, root.tip, s.z, len);
        hs.h = clamp(s.z, 0.0, 1.0);
        hs.random = r.random;
        let pixel = (c0.xy / c0.w * vec2<f32>(0.5, -0.5) + 0.5) * frame.viewport.xy;
        points[first + k] = StrandPoint(
            vec4<f32>(q, max(coverage, 1e-6)),
            vec4<f32>(across * (half * grow), s.z),
            vec4<f32>(d, 0.0),
            vec4<f32>(shade_fur(hs, q, pixel), 1.0),
        );
    }
}
