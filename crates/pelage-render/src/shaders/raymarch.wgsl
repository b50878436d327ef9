// raymarch.wgsl: RaymarchPass. Fur traced per pixel instead of sliced into shells: the fur
// layer's outer boundary (the surface pushed out to the hair tips, as the outermost shell) is
// drawn once, and each of its fragments marches the view ray down through the layer in shell
// space (u, v, h: the surface's uv and the height in the coat, the coordinates the shells sample
// the volume in), front to back, until the ray is opaque, reaches the skin or leaves the layer.
//
// Shell space is linearised per pixel from the interpolated frame: world = R(uv) + a(h) with
// columns T s, B s (s: world units per uv, per vertex) and the hair axis d L + tip (the shells'
// bent curve's mean slope), inverted once per pixel. The surface curves away under a ray that
// crosses it at a slant: h gains k t_s^2 / 2 along a path of tangential length t_s (k the
// vertex curvature), so rays near the silhouette leave the fur instead of marching on along a
// flat tangent plane (the quadric silhouettes of Oliveira and Policarpo 2005, one curvature
// here). Every term is interpolated from the vertices, so neighbouring triangles agree along
// their edge: no seams. Each step samples the volume slice at its height (density in alpha,
// tangent in rgb) and is as opaque as the converged reference's 64 shells crossing the same
// height: 1 - (1 - a)^(64 |dh|). Lit per sample where there is hair (shade_fur: the shells' hair
// model, shadows from the deep opacity map or the shadow map). Blended over the skin and the
// scene behind as the shells are; the depth test is at the boundary. Needs common.wgsl,
// object.wgsl, vertex.wgsl + fur_common.wgsl.

// Per vertex: x, y world units per unit of u and of v, z curvature (1 / mesh units).
@group(3) @binding(0) var<storage, read> march_terms: array<vec4<f32>>;
// Per pixel: distance from the eye to the nearest back face of a ray-marched boundary, in two
// parts (r a half-float, g the remainder; the exit pass, fs_exit; 0 where there is none). Not
// bound in the exit pass itself.
@group(3) @binding(1) var march_exit: texture_2d<f32>;

struct MarchOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) tangent: vec4<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) color: vec4<f32>,
    // The hair axis of shell space: d L + tip (world).
    @location(5) axis: vec3<f32>,
    // x, y world units per u and v, z curvature (1 / world units), w world size of a pixel.
    @location(6) terms: vec4<f32>,
    // The simulated tip offset (world), for the bent shading normal.
    @location(7) tip: vec3<f32>,
    // The groom's length at the vertices, look lengths (fur_groom).
    @location(8) groom_length: f32,
    // Where it lies in the groom's UV set (fur_common.wgsl's GroomVertex).
    @location(9) groom_uv: vec2<f32>,
};

// Most steps a ray takes.
const MAX_STEPS: u32 = 96u;
// Layers of the converged reference (FurLook::MAX_SHELLS): the density of the march.
const LAYERS: f32 = 64.0;

@vertex
fn vs_main(v: VertexIn, @builtin(vertex_index) i: u32) -> MarchOut {
    var out: MarchOut;
    let world = (object.model * vec4<f32>(v.position.xyz, 1.0)).xyz;
    let n0 = normalize((object.normal_matrix * vec4<f32>(v.normal.xyz, 0.0)).xyz);
    let t = normalize((object.model * vec4<f32>(v.tangent.xyz, 0.0)).xyz);
    let g = fur_groom[i].lay;
    let dir = groomed_direction(n0, t, v.tangent.w, fur.comb, fur.groom.x, g.xy);
    let len = fur.shape.x * v.color.a * g.z;
    let tip = fur_tips[i].xyz;
    let p = world + dir * len + tip;
    out.clip = frame.view_proj * vec4<f32>(p, 1.0);
    out.world_pos = p;
    out.normal = n0;
    out.tangent = vec4<f32>(t, v.tangent.w);
    out.uv = v.uv;
    out.groom_uv = fur_groom[i].uv.xy;
    out.color = v.color;
    out.axis = dir * len + tip;
    out.tip = tip;
    out.groom_length = g.z;
    let scale = length(object.model[0].xyz);
    let terms = march_terms[i];
    // A pixel's size in the world at this depth: view_proj's second row is the projection's
    // vertical scale times the view's (unit) up row.
    let p11 = length(vec3<f32>(frame.view_proj[0][1], frame.view_proj[1][1], frame.view_proj[2][1]));
    let pixel = 2.0 * out.clip.w / max(p11 * frame.viewport.y, 1e-6);
    out.terms = vec4<f32>(terms.xy * scale, terms.z / max(scale, 1e-12), pixel);
    return out;
}

// The exit pass: the boundary's back faces, their distance from the eye, split so that a
// half-float target keeps it to about 1e-7 of itself.
@fragment
fn fs_exit(in: MarchOut) -> @location(0) vec4<f32> {
    // Up to 60000 world units (a half-float's range); hi keeps the top 10 of the 23 mantissa
    // bits, exact as a half-float, and the remainder is small enough to be one too.
    let d = min(distance(in.world_pos, frame.camera_pos.xyz), 60000.0);
    let hi = bitcast<f32>(bitcast<u32>(d) & 0xffffe000u);
    return vec4<f32>(hi, d - hi, 0.0, 0.0);
}

// Interleaved gradient noise (Jimenez 2014): a per-pixel offset of the first step, so that the
// steps' banding becomes fine noise.
fn step_jitter(pixel: vec2<f32>) -> f32 {
    return fract(52.982919 * fract(dot(floor(pixel), vec2<f32>(0.06711056, 0.00583715))));
}

// The ray's length through the layer from the boundary (h = 1), world units: where
// h(t) = 1 + b t + c t^2 first reaches 0 (the skin) or comes back to 1 (out of the fur);
// `far` when neither happens sooner. x the length, y 1 when it ends at the skin.
fn march_length(b: f32, c: f32, far: f32) -> vec2<f32> {
    var t = far;
    var skin = 0.0;
    if (abs(c) < 1e-12) {
        if (b < 0.0) {
            t = min(far, -1.0 / b);
            skin = select(0.0, 1.0, -1.0 / b <= far);
        }
        return vec2<f32>(t, skin);
    }
    // Out of the fur again: h = 1 at t = -b / c (c > 0, b < 0).
    if (c > 0.0 && b < 0.0) {
        t = min(t, -b / c);
    }
    // The skin: the smallest positive root of c t^2 + b t + 1, in the stable form (q / c and
    // 1 / q, q = -(b + sign(b) sqrt(disc)) / 2: no cancellation when c is tiny).
    let disc = b * b - 4.0 * c;
    if (disc >= 0.0) {
        let q = -0.5 * (b + select(-1.0, 1.0, b >= 0.0) * sqrt(disc));
        var r = 1e30;
        if (abs(q) > 1e-30) {
            let r0 = q / c;
            let r1 = 1.0 / q;
            if (r0 > 0.0) {
                r = r0;
            }
            if (r1 > 0.0) {
                r = min(r, r1);
            }
        }
        if (r <= t) {
            t = r;
            skin = 1.0;
        }
    }
    return vec2<f32>(t, skin);
}

@fragment
fn fs_main(in: MarchOut) -> @location(0) vec4<f32> {
    let base = textureSample(fur_color_map, fur_sampler, in.uv).rgb
        * textureSample(groom_tint, fur_sampler, in.groom_uv).rgb;
    // The boundary triangle's own normal (screen derivatives: flat across the triangle).
    let facet = cross(dpdx(in.world_pos), dpdy(in.world_pos));
    let len = fur.shape.x * in.color.a * in.groom_length;
    let n = normalize(in.normal);
    let tw = normalize(in.tangent.xyz - n * dot(in.tangent.xyz, n));
    let bw = cross(n, tw) * in.tangent.w;
    let s_uv = max(in.terms.xy, vec2<f32>(1e-9));
    // Shell space's columns, and the rows of its inverse.
    let ju = tw * s_uv.x;
    let jv = bw * s_uv.y;
    let jh = in.axis;
    let det = dot(ju, cross(jv, jh));
    if (len <= 1e-7 || abs(det) < 1e-24) {
        discard;
    }
    let r0 = cross(jv, jh) / det;
    let r1 = cross(jh, ju) / det;
    let r2 = cross(ju, jv) / det;
    let rd = normalize(in.world_pos - frame.camera_pos.xyz);
    // Shell-space change per world unit along the ray.
    let d = vec3<f32>(dot(r0, rd), dot(r1, rd), dot(r2, rd));
    let height = max(dot(jh, n), 1e-9);
    // The ray's descent through the coat, per world unit, from the interpolated frame; but the
    // triangle the ray enters through has its own slope, and on a low-polygon mesh the two part
    // far near the outline: the frame can say the ray climbs (through a triangle that faces the
    // eye) or dives (through one seen edge-on, where only the hair tips should show). So the
    // descent is kept within a factor of two of the triangle's own.
    let nf = facet * inverseSqrt(max(dot(facet, facet), 1e-30));
    let entering = -abs(dot(rd, nf)) / height;
    let b = clamp(d.z, 2.0 * entering, 0.5 * entering);
    let slant = length(rd - n * dot(rd, n));
    let c = in.terms.z * slant * slant / (2.0 * height);
    // At most 8 fur lengths of path, however grazing, and no further than the nearest back face
    // of the boundary behind this point: there the ray leaves the fur (the curvature alone does
    // not see a low-polygon limb's far side).
    let parts = textureLoad(march_exit, vec2<i32>(in.clip.xy), 0).rg;
    var exit = -1.0;
    if (parts.x > 0.0) {
        exit = parts.x + parts.y - distance(in.world_pos, frame.camera_pos.xyz);
    }
    var far = 8.0 * len;
    var bend = c;
    if (exit > 0.0) {
        far = min(far, exit);
        // The ray enters the coat at its top (h = 1) and, unless it meets the skin first,
        // leaves it at the top again at the exit: the path's curve through the coat bends at
        // least enough to come back up there. Near the fur's outline the exit is close, so the
        // ray stays among the tips (a soft edge), as it does through the real layer.
        bend = max(c, -b / exit);
    }
    let path = march_length(b, bend, far);
    // Steps: one per slice along a ray straight down, more for a longer path (up to 4 times),
    // fewer for fur small on screen (two per pixel of fur length), times the quality.
    let slices = fur.shape.w;
    let along = clamp(path.x / height, 1.0, 4.0);
    let fur_px = height / max(in.terms.w, 1e-9);
    let wanted = fur.hair2.w * along * min(slices, max(4.0, 2.0 * fur_px));
    let steps = u32(clamp(ceil(wanted), 2.0, f32(MAX_STEPS)));
    let dt = path.x / f32(steps);
    // The volume's mip level: texels a pixel spans (the tile is `tiling` times per uv) along
    // the less squeezed of u and v (the steps along the ray filter the other).
    let size = vec2<f32>(textureDimensions(fur_volume, 0));
    let texels = in.terms.w * fur.shape.y * size.x / max(s_uv.x, s_uv.y);
    let level = clamp(log2(max(texels, 1.0)), 0.0, f32(textureNumLevels(fur_volume) - 1u));
    let albedo = fur.color.rgb * in.color.rgb * base;
    var t = dt * step_jitter(in.clip.xy);
    var h_prev = 1.0;
    var transmit = 1.0;
    var color = vec3<f32>(0.0);
    for (var k = 0u; k < steps; k = k + 1u) {
        let h = 1.0 + b * t + bend * t * t;
        let uv = in.uv + d.xy * t;
        let slice = u32(clamp(h, 0.0, 0.9999) * slices);
        let texel = textureSampleLevel(fur_volume, fur_sampler, uv * fur.shape.y, slice, level);
        // The groom where the ray is: its density, and its length (the ray's height in look
        // lengths against the painted one). In UV set 1 (groom.z 0) the ray's path in set 0
        // says nothing of its path there: sampled where the ray enters.
        let guv = in.groom_uv + d.xy * (t * fur.groom.z);
        let shape = textureSampleLevel(groom_shape, fur_sampler, guv, 0.0);
        // (The height clamped as the slice is: a ray above the top samples the top slice.)
        let reach = clamp(h, 0.0, 1.0) * in.groom_length;
        let a = clamp(texel.a * fur.color.a * groom_coverage(shape, reach), 0.0, 0.995);
        let crossed = abs(h - h_prev);
        h_prev = h;
        let alpha = 1.0 - pow(1.0 - a, LAYERS * crossed);
        if (alpha > 0.002) {
            let p = in.world_pos + rd * t;
            let hc = clamp(h, 0.0, 1.0);
            var s: HairSample;
            s.n = bent_normal(n, in.tip, hc, len);
            s.t = decode_tangent(texel.rgb, tw, bw, n);
            s.albedo = albedo;
            s.h = hc;
            s.random = decode_random(texel.rgb);
            color = color + transmit * alpha * shade_fur(s, p, in.clip.xy);
            transmit = transmit * (1.0 - alpha);
            if (transmit < 0.01) {
                break;
            }
        }
        t = t + dt;
    }
    let coverage = 1.0 - transmit;
    if (coverage < 0.004) {
        discard;
    }
    return vec4<f32>(color / coverage, coverage);
}
