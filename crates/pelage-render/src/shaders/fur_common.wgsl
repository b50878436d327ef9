// fur_common.wgsl: what the shell and fin shaders share (after common.wgsl and object.wgsl). Fur material in
// group 1, object in group 2. Symbols as in common.wgsl; T unit hair tangent root -> tip.

struct FurUniforms {
    color: vec4<f32>,    // rgb tint times base colour factor, a density multiplier
    shape: vec4<f32>,    // x length (world units), y tiling, z shell count, w volume slices
    comb: vec4<f32>,     // xyz comb direction (world), w strength
    shade: vec4<f32>,    // x root darkening, y spacing exponent, z fin opacity, w fin fade |N.V|
    lighting: vec4<f32>, // ka, kd, ks, exponent
    hair: vec4<f32>,     // sin(R shift), R width (rad), primary (R), secondary (TRT)
    hair2: vec4<f32>,    // transmission (TT), secondary noise, per-hair variation, w ray-march quality (KAJIYA_KAY is a pipeline constant)
    tip: vec4<f32>,      // rgb tip colour over root colour, w ambient occlusion depth of the coat
    coat: vec4<f32>,     // x optical depth of the coat along the normal, y shadow density, z sin(TT shift), w sin(TRT shift)
    groom: vec4<f32>,    // x grooming strength along the bitangent (groomed_direction), y the groom's length_max (1 without a length map), z 1 when the groom's maps are in UV set 0 (the ray march follows its ray through them) and 0 in set 1 (sampled where the ray enters), w 0
};

@group(1) @binding(0) var<uniform> fur: FurUniforms;
@group(1) @binding(1) var fur_volume: texture_2d_array<f32>;
@group(1) @binding(2) var fin_texture: texture_2d<f32>;
@group(1) @binding(3) var fur_color_map: texture_2d<f32>;
@group(1) @binding(4) var fur_sampler: sampler;
// Each vertex's simulated hair-tip offset, world units (DynamicsPass; zero when the fur does not
// move). A point at height h (0..1) of the hair moves by tip * h^2: the curve
// root + d L h + tip h^2 leaves the root along the rest direction d, so the root never moves.
@group(1) @binding(5) var<storage, read> fur_tips: array<vec4<f32>>;
// The groom (pelage-core groom.rs; resources/groom.rs), neutral where there is none. Per vertex:
// lay = the comb along T and B (groomed_direction's `lay`), the length in look lengths, 1; uv =
// where the vertex lies in the groom's UV set (set 0 or 1: Groom::tex_coord), 0, 0.
struct GroomVertex {
    lay: vec4<f32>,
    uv: vec4<f32>,
};
@group(1) @binding(6) var<storage, read> fur_groom: array<GroomVertex>;
// Per pixel, in the groom's UV set (GroomVertex.uv interpolated): r length over groom.y, g
// density, b clump; and the tint (sRGB map).
@group(1) @binding(7) var groom_shape: texture_2d<f32>;
@group(1) @binding(8) var groom_tint: texture_2d<f32>;

// What the groom's shape texel `shape` leaves of the fur at `reach`, the height a fragment
// lies at in look lengths (its height in the coat times its vertices' groomed length): the
// density, cut where the painted length ends (over one shell's height). 1 exactly for the
// neutral groom (shape 1, reach at most 1).
fn groom_coverage(shape: vec4<f32>, reach: f32) -> f32 {
    let lp = shape.r * fur.groom.y;
    return shape.g * (1.0 - smoothstep(lp, lp + 1.0 / max(fur.shape.z, 1.0), reach));
}

// Where strands are drawn: toward the silhouette, where single hairs show against what is behind
// them (1 where the surface is seen edge-on, 0 where it faces the eye, |N.V| from 0.65 up).
// Inside that, the shells are the coat; the strand pass skips those strands whole.
fn strand_silhouette(n: vec3<f32>, p: vec3<f32>) -> f32 {
    let facing = abs(dot(n, normalize(frame.camera_pos.xyz - p)));
    return 1.0 - smoothstep(0.35, 0.65, facing);
}

// The surface normal turned as the hair bends at height h (the curve's direction
// d + 2 h tip / L, applied to the normal for small bends); `len` is the hair's length.
fn bent_normal(n: vec3<f32>, tip: vec3<f32>, h: f32, len: f32) -> vec3<f32> {
    return normalize(n + tip * (2.0 * h / max(len, 1e-6)));
}
@group(2) @binding(0) var<uniform> object: ObjectUniforms;

// Kajiya-Kay 1989 with L and V both pointing away from the surface (CPU mirror and the unit
// test pinning the sign: pelage-core hair_lighting.rs). Returns (diffuse, specular).
fn kajiya_kay(t: vec3<f32>, l: vec3<f32>, v: vec3<f32>, exponent: f32) -> vec2<f32> {
    let tl = dot(t, l);
    let tv = dot(t, v);
    let sin_tl = sqrt(max(1.0 - tl * tl, 0.0));
    let sin_tv = sqrt(max(1.0 - tv * tv, 0.0));
    let spec = pow(max(sin_tl * sin_tv - tl * tv, 0.0), exponent);
    return vec2<f32>(sin_tl, spec);
}

// Inner-layer darkening: root_darkening at the root, 1 at the tip (h in 0..1).
fn fur_darkening(h: f32) -> f32 {
    return mix(fur.shade.x, 1.0, h);
}

// The longitudinal lobe M of Marschner et al. 2003: a Gaussian of width `b` (radians), in
// sin(theta_h) here, normalised over theta_v (hence 0.5; see hair_lighting.rs).
fn hair_gauss(b: f32, x: f32) -> f32 {
    return 0.5 * exp(-0.5 * x * x / (b * b)) / (b * 2.5066283);
}

// Schlick's Fresnel for hair (index 1.55, F0 = 0.046).
fn hair_fresnel(cos_t: f32) -> f32 {
    let f0 = 0.046;
    let x = 1.0 - clamp(cos_t, 0.0, 1.0);
    let x2 = x * x;
    return f0 + (1.0 - f0) * x2 * x2 * x;
}

// The three lobes of Marschner et al. 2003 with the azimuthal fits of Karis 2016 (CPU mirror and
// its tests: pelage-core hair_lighting.rs, `marschner`). L and V point away from the hair. The
// longitudinal lobes are Gaussians in sin(theta_h) (theta_h the half angle, whose sine is
// (sin theta_l + sin theta_v) / (2 cos theta_d): no inverse trigonometry), centred on the sine of
// the lobe's shift: R at the highlight shift alpha, TT at -alpha/2, TRT at -3 alpha/2; as wide as
// beta (R), beta/2 (TT), 2 beta (TRT). Returns (R, TT, TRT) before colours: TT and TRT are then tinted by the
// absorption of the hair.
struct HairLobes {
    r: f32,
    tt: f32,
    trt: f32,
};

// `centers`: sin of the R, TT and TRT shifts (fur.hair.x, fur.coat.z, fur.coat.w).
fn marschner(t: vec3<f32>, l: vec3<f32>, v: vec3<f32>, centers: vec3<f32>, width: f32) -> HairLobes {
    let sin_l = clamp(dot(t, l), -1.0, 1.0);
    let sin_v = clamp(dot(t, v), -1.0, 1.0);
    let cos_l = sqrt(max(1.0 - sin_l * sin_l, 0.0));
    let cos_v = sqrt(max(1.0 - sin_v * sin_v, 0.0));
    // cos(theta_v - theta_l) and the half-angle identities.
    let cos_diff = cos_v * cos_l + sin_v * sin_l;
    let cos_d = max(sqrt(max(0.5 + 0.5 * cos_diff, 0.0)), 1e-3);
    let sin_h = clamp((sin_l + sin_v) / (2.0 * cos_d), -1.0, 1.0);
    // Azimuth between L and V projected on the plane normal to T.
    let lp = l - sin_l * t;
    let vp = v - sin_v * t;
    let cos_phi = dot(lp, vp) * inverseSqrt(max(dot(lp, lp) * dot(vp, vp), 1e-8));
    let cos_half_phi = sqrt(clamp(0.5 + 0.5 * cos_phi, 0.0, 1.0));
    var out: HairLobes;
    // R: reflection off the surface of the hair, white, toward the root.
    let m_r = hair_gauss(width, sin_h - centers.x);
    out.r = m_r * 0.25 * cos_half_phi * hair_fresnel(sqrt(clamp(0.5 + 0.5 * dot(l, v), 0.0, 1.0)));
    // TT: through the hair, forward-scattered (strong when the light is behind it).
    let f = hair_fresnel(cos_d * 0.5);
    let m_tt = hair_gauss(width * 0.5, sin_h - centers.y);
    out.tt = m_tt * exp(-3.65 * cos_phi - 3.98) * (1.0 - f) * (1.0 - f);
    // TRT: in, reflected inside, out: the secondary, coloured highlight, toward the tip.
    let m_trt = hair_gauss(width * 2.0, sin_h - centers.z);
    out.trt = m_trt * exp(17.0 * cos_phi - 16.78) * (1.0 - f) * (1.0 - f) * f;
    return out;
}

// One hair's look at a fragment: its tangent, colour and place in the coat.
struct HairSample {
    t: vec3<f32>,     // unit tangent, root -> tip
    albedo: vec3<f32>,
    n: vec3<f32>,     // surface normal
    h: f32,           // height in the coat, 0 root .. 1 tip
    random: f32,      // the hair's random value in 0..1 (0.5 where there is none)
};

// Light reaching a point in the fur: x the body's shadow, softened over a disc as wide as the
// fur (the coat scatters the edge of a shadow), y the optical depth of the fur between the point
// and the light (deep opacity map; without one, the coat above the point, analytically).
fn fur_light(world_pos: vec3<f32>, n: vec3<f32>, l: vec3<f32>, h: f32, rotation: vec2<f32>) -> vec2<f32> {
    let body = soft_shadow(body_shadow_map, world_pos, n, fur.shape.x * frame.shadow.w, rotation);
    var tau = 0.0;
    if (DEEP_SHADOWS) {
        tau = fur_optical_depth(world_pos);
    } else {
        tau = fur.coat.x * fur.coat.y * (1.0 - h) / max(dot(n, l), 0.25);
    }
    return vec2<f32>(mix(0.15, 1.0, body), tau);
}

// The light terms of shade_fur at a point of the coat (normal `n`, height `h`): x the light
// that reaches it past the body (its soft shadow; with Kajiya-Kay the 3x3 PCF shadow), y the
// optical depth of the fur toward the light (0 with Kajiya-Kay and no deep opacity map). Both
// vary slowly over the coat (the body's shadow is softened over a disc as wide as the fur, the
// deep opacity map is coarse and filtered), so shells evaluate them per vertex and interpolate.
// `seed` turns the soft shadow's taps (a pixel position, or any per-vertex value).
fn fur_light_terms(world_pos: vec3<f32>, n: vec3<f32>, h: f32, seed: vec2<f32>) -> vec2<f32> {
    let l = key_light(world_pos).l;
    if (KAJIYA_KAY) {
        var tau = 0.0;
        if (DEEP_SHADOWS) {
            tau = fur_optical_depth(world_pos);
        }
        return vec2<f32>(mix(0.2, 1.0, body_shadow_factor(world_pos, n)), tau);
    }
    // A rotation of the soft shadow's taps from a hash (its cosine, and the sine from it: one
    // sin() in the hash, none per tap).
    let hx = fract(sin(dot(seed, vec2<f32>(12.9898, 78.233)) + h * 7.0) * 43758.547) * 2.0 - 1.0;
    let rotation = vec2<f32>(hx, sqrt(max(1.0 - hx * hx, 0.0)));
    return fur_light(world_pos, n, l, h, rotation);
}

// Shaded fur colour at a fragment. The two-lobe model (default) or Kajiya-Kay (the 2002 look,
// which does none of the newer work). `pixel` seeds the rotation of the soft-shadow taps.
fn shade_fur(s: HairSample, world_pos: vec3<f32>, pixel: vec2<f32>) -> vec3<f32> {
    return shade_fur_lit(s, world_pos, fur_light_terms(world_pos, s.n, s.h, pixel));
}

// shade_fur with its light terms (fur_light_terms) given: the key light through them, then the
// unshadowed lamps through the coat's analytic self-shadowing (its optical depth above the point
// along the lamp's direction, as the key light has without a deep opacity map).
fn shade_fur_lit(s: HairSample, world_pos: vec3<f32>, shadow: vec2<f32>) -> vec3<f32> {
    let key = key_light(world_pos);
    let v = normalize(frame.camera_pos.xyz - world_pos);
    let n = s.n;
    if (KAJIYA_KAY) {
        let dark = fur_darkening(s.h);
        let ambient = fur.lighting.x * hemisphere_ambient(n);
        var lit = kajiya_kay_light(s, key.l, v, shadow.x * exp(-shadow.y) * key.color);
        for (var i = 0u; i < lamp_count(); i = i + 1u) {
            let lamp = lamp_light(i, world_pos);
            lit = lit + kajiya_kay_light(s, lamp.l, v, lamp.color * exp(-coat_depth_toward(n, lamp.l, s.h)));
        }
        return apply_fog(s.albedo * dark * ambient + lit * dark, world_pos);
    }
    // Per-hair colour: a random brightness per hair, and the root-to-tip colour.
    let variation = 1.0 + fur.hair2.z * (s.random * 2.0 - 1.0) * 0.5;
    let albedo = s.albedo * variation * mix(vec3<f32>(1.0), fur.tip.rgb, s.h);
    // Light scattered forward by a hair goes on into the coat: through the coat, diffuse light
    // falls off as exp(-tau (1 - a_f)), a_f the forward-scattered fraction (Zinke et al. 2008);
    // a hair scatters more than the coat's colour suggests (the colour is what is left after
    // many bounces), so a_f = sqrt(luminance of the albedo). The highlights are single
    // scattering and fall off as exp(-tau).
    let forward = clamp(sqrt(dot(albedo, vec3<f32>(0.3, 0.59, 0.11))), 0.0, 0.95);
    // Ambient light falls off with the fur above the point, the same way.
    let occlusion = exp(-fur.tip.w * (1.0 - s.h) * (1.0 - forward));
    // Ambient and diffuse at full weight, as the skin takes them: the look's ka and kd are the
    // 2002 model's split of one light (NVIDIA's 0.3 and 0.7), which left the coat at about half
    // the brightness Cycles gives the same hairs (scripts/fidelity: FLIP 0.144 to 0.122).
    let ambient = hemisphere_ambient(n) * occlusion;
    var c = albedo * ambient + hair_light(s, albedo, v, key.l, key.color * shadow.x, shadow.y, forward);
    for (var i = 0u; i < lamp_count(); i = i + 1u) {
        let lamp = lamp_light(i, world_pos);
        if (max(lamp.color.r, max(lamp.color.g, lamp.color.b)) > 0.0) {
            c = c + hair_light(s, albedo, v, lamp.l, lamp.color, coat_depth_toward(n, lamp.l, s.h), forward);
        }
    }
    return apply_fog(c, world_pos);
}

// The coat's optical depth above height `h` toward a light along `l`, analytically (the key
// light's without a deep opacity map; the unshadowed lamps' always).
fn coat_depth_toward(n: vec3<f32>, l: vec3<f32>, h: f32) -> f32 {
    return fur.coat.x * fur.coat.y * (1.0 - h) / max(dot(n, l), 0.25);
}

// One light's Kajiya-Kay diffuse and specular on hair `s` (the 2002 look), `light` its colour
// after shadowing.
fn kajiya_kay_light(s: HairSample, l: vec3<f32>, v: vec3<f32>, light: vec3<f32>) -> vec3<f32> {
    // Hair lit from behind the surface is dimmed by a wrapped N.L (Scheuermann 2004).
    let wrap = mix(0.25, 1.0, clamp(dot(s.n, l), 0.0, 1.0));
    let kk = kajiya_kay(s.t, l, v, fur.lighting.w);
    return (s.albedo * fur.lighting.y * kk.x + vec3<f32>(fur.lighting.z * kk.y)) * wrap * light;
}

// One light's diffuse, highlights and transmission on hair `s` of colour `albedo` (the
// two-lobe model): `light` its colour past the body's shadow, `tau` the optical depth of fur
// toward it, `forward` the forward-scattered fraction (see shade_fur_lit).
fn hair_light(s: HairSample, albedo: vec3<f32>, v: vec3<f32>, l: vec3<f32>, light: vec3<f32>, tau: f32, forward: f32) -> vec3<f32> {
    let nl = dot(s.n, l);
    let wrap = mix(0.25, 1.0, clamp(nl, 0.0, 1.0));
    let direct = exp(-tau) * light;
    let scattered = exp(-tau * (1.0 - forward)) * light;
    let sin_tl = sqrt(max(1.0 - dot(s.t, l) * dot(s.t, l), 0.0));
    let diffuse = sin_tl * wrap;
    let lobes = marschner(s.t, l, v, vec3<f32>(fur.hair.x, fur.coat.zw), fur.hair.y);
    // The highlights need the light on the near side of the surface; transmission reaches
    // through the coat's edge, where N.L is about 0, but not through the body.
    let front = smoothstep(-0.1, 0.3, nl);
    let through = smoothstep(-0.6, 0.0, nl);
    let noise = 1.0 - fur.hair2.y * (1.0 - s.random);
    // Absorption along the paths through the hair: about one diameter for TT, two for TRT
    // (Marschner's albedo^(k / cos theta_d) at cos theta_d = 1, k 0.5 and 0.8 rounded).
    let spec = vec3<f32>(fur.hair.z * lobes.r * front)
        + fur.hair.w * lobes.trt * noise * front * albedo;
    // Transmitted light is light scattered forward: it reaches the rim through the coat as the
    // diffuse does, not as the single-scattered highlights.
    let transmitted = fur.hair2.x * lobes.tt * through * sqrt(albedo);
    return albedo * diffuse * scattered + spec * direct + transmitted * scattered;
}

// Hair tangent decoded from a texel (t * 0.5 + 0.5) in the frame (tangent, bitangent, normal).
fn decode_tangent(texel: vec3<f32>, tw: vec3<f32>, bw: vec3<f32>, nw: vec3<f32>) -> vec3<f32> {
    let t = texel * 2.0 - 1.0;
    let w = t.x * tw + t.y * bw + t.z * nw;
    return w * inverseSqrt(max(dot(w, w), 1e-12));
}

// The hair's random value stored in the length of the volume's tangent (the bake writes
// t * (0.5 + 0.5 random); see pelage-core fur/volume.rs), in 0..1.
fn decode_random(texel: vec3<f32>) -> f32 {
    return clamp(length(texel * 2.0 - 1.0) * 2.0 - 1.0, 0.0, 1.0);
}
