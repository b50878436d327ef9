// common.wgsl: the prelude joined in front of every pass's shader (see shaders.rs).
// Frame uniforms (group 0), lighting helpers and fog. Symbols: N normal, L unit vector toward
// the light, V unit vector toward the eye, H = normalize(L + V).

// An unshadowed light (uniforms.rs LampUniform): a lamp at position.xyz (w = 1), or a
// directional light toward position.xyz (w = 0).
struct Lamp {
    position: vec4<f32>, // xyz position (w 1) or unit direction toward the light (w 0)
    color: vec4<f32>,    // rgb irradiance at one world unit, w range (0 = none)
    spot: vec4<f32>,     // xyz the cone's axis, w cos(outer half-angle) (-2 = no cone)
    cone: vec4<f32>,     // x cos(inner half-angle)
};

struct FrameUniforms {
    view_proj: mat4x4<f32>,
    view: mat4x4<f32>,
    light_view_proj: mat4x4<f32>,
    shadow: vec4<f32>,       // x on, y texel (uv), z normal-offset bias (world units), w uv per world unit
    camera_pos: vec4<f32>,   // xyz eye, w time (s)
    light_dir: vec4<f32>,    // xyz toward the light (w 0), or the key lamp's position (w 1)
    light_color: vec4<f32>,  // rgb linear
    sky_color: vec4<f32>,    // rgb ambient from above
    ground_color: vec4<f32>, // rgb ambient from below
    fog: vec4<f32>,          // rgb colour, w density (0 = off)
    viewport: vec4<f32>,     // w, h, 1/w, 1/h
    fur_shadow: vec4<f32>,   // x deep opacity map on, y layer spacing (light depth), z opacity-map texel (uv)
    key_spot: vec4<f32>,     // the key lamp's cone: xyz axis, w cos(outer) (-2 = none)
    key_range: vec4<f32>,    // x key lamp range, y cos(inner), z lamps in use, w shadow depth per world unit
    lamps: array<Lamp, 4>,   // unshadowed lights besides the key light
};

// Pipeline variants (passes::fur::ShadeVariant): the software rasterisers run both sides of a
// branch on a uniform, so what a frame does not use must not be in its shaders at all.
// Fur and the surfaces read the deep opacity map (else the hashed casters' map).
override DEEP_SHADOWS: bool = false;
// Fur is lit the 2002 way (Kajiya-Kay, root darkening, 3x3 PCF) instead of the two-lobe model.
override KAJIYA_KAY: bool = false;

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var shadow_map: texture_depth_2d;
@group(0) @binding(2) var shadow_sampler: sampler_comparison;
@group(0) @binding(3) var body_shadow_map: texture_depth_2d;
// The deep opacity map (Yuksel & Keyser 2008): optical depth of fur accumulated from the light in
// four layers behind the fur's nearest surface (`fur_depth_map`); see deep_opacity_layers().
@group(0) @binding(4) var fur_opacity_map: texture_2d<f32>;
// Light depth of the fur's nearest surface, in r (a colour target, not a depth texture: GLSL
// cannot read a depth texture by texel).
@group(0) @binding(5) var fur_depth_map: texture_2d<f32>;
@group(0) @binding(6) var linear_sampler: sampler;

// A light as it arrives at a point: the unit vector toward it and its colour there (before any
// shadow).
struct LightAt {
    l: vec3<f32>,
    color: vec3<f32>,
};

// A light at `p`: directional (position.w 0) or a lamp, whose irradiance falls off as the
// inverse square of the distance, windowed to 0 at `range` ((1 - (d/range)^4)^2, Karis 2013),
// and inside its cone (smoothstep from the outer to the inner half-angle's cosine).
fn light_at(position: vec4<f32>, color: vec3<f32>, range: f32, spot: vec4<f32>, cos_inner: f32, p: vec3<f32>) -> LightAt {
    var out: LightAt;
    if (position.w < 0.5) {
        out.l = normalize(position.xyz);
        out.color = color;
        return out;
    }
    let d = position.xyz - p;
    let dist2 = max(dot(d, d), 1e-8);
    out.l = d * inverseSqrt(dist2);
    var k = 1.0 / dist2;
    if (range > 0.0) {
        let x = dist2 / (range * range);
        let w = clamp(1.0 - x * x, 0.0, 1.0);
        k = k * w * w;
    }
    if (spot.w > -1.5) {
        k = k * smoothstep(spot.w, cos_inner, dot(-out.l, spot.xyz));
    }
    out.color = color * k;
    return out;
}

// The key light (the one the shadow maps are of) at `p`.
fn key_light(p: vec3<f32>) -> LightAt {
    return light_at(frame.light_dir, frame.light_color.rgb, frame.key_range.x, frame.key_spot, frame.key_range.y, p);
}

// How many unshadowed lamps light the frame.
fn lamp_count() -> u32 {
    return min(u32(frame.key_range.z), 4u);
}

// Unshadowed lamp `i` at `p`.
fn lamp_light(i: u32, p: vec3<f32>) -> LightAt {
    let m = frame.lamps[i];
    return light_at(m.position, m.color.rgb, m.color.w, m.spot, m.cone.x, p);
}

// `world_pos` in the light's maps: uv (x, y) and depth (z); none of it is in a map when
// light_outside() says so.
fn light_coords(world_pos: vec3<f32>) -> vec3<f32> {
    let p = frame.light_view_proj * vec4<f32>(world_pos, 1.0);
    let ndc = p.xyz / p.w;
    return vec3<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5, ndc.z);
}

fn light_outside(c: vec3<f32>) -> bool {
    return any(c.xy < vec2<f32>(0.0)) || any(c.xy > vec2<f32>(1.0)) || c.z > 1.0;
}

// `world_pos` pushed along `n` by the normal-offset bias, in the shadow maps: (uv, depth, 1);
// w = 0 where shadows are off or the point lies outside the map.
fn shadow_coords(world_pos: vec3<f32>, n: vec3<f32>) -> vec4<f32> {
    if (frame.shadow.x < 0.5) {
        return vec4<f32>(0.0);
    }
    let c = light_coords(world_pos + n * frame.shadow.z);
    if (light_outside(c)) {
        return vec4<f32>(0.0);
    }
    return vec4<f32>(c, 1.0);
}

// Fraction of the directional light reaching `world_pos` (normal `n`) by the shadow map `map`,
// compared with 3x3 PCF, after pushing the point along the normal by the bias (normal-offset
// shadows, against acne on surfaces at grazing angles). 1 outside the map and with shadows off.
fn pcf_shadow(map: texture_depth_2d, world_pos: vec3<f32>, n: vec3<f32>) -> f32 {
    let c = shadow_coords(world_pos, n);
    if (c.w == 0.0) {
        return 1.0;
    }
    let uv = c.xy;
    var lit = 0.0;
    for (var y = -1; y <= 1; y = y + 1) {
        for (var x = -1; x <= 1; x = x + 1) {
            let o = vec2<f32>(f32(x), f32(y)) * frame.shadow.y;
            lit = lit + textureSampleCompareLevel(map, shadow_sampler, uv + o, c.z);
        }
    }
    return lit / 9.0;
}

// Light reaching a surface point, shadowed by everything: opaque objects and the fur (by the
// deep opacity map where there is one, else by the fur's hashed casters in `shadow_map`).
fn shadow_factor(world_pos: vec3<f32>, n: vec3<f32>) -> f32 {
    if (DEEP_SHADOWS) {
        return pcf_shadow(body_shadow_map, world_pos, n) * exp(-fur_optical_depth(world_pos));
    }
    return pcf_shadow(shadow_map, world_pos, n);
}

// Depth (light clip z) of the far end of each of the four layers of the deep opacity map,
// relative to the fur's nearest surface: 0.5, 1 and 2 fur lengths, then everything.
fn deep_opacity_layers() -> vec3<f32> {
    return frame.fur_shadow.y * vec3<f32>(0.5, 1.0, 2.0);
}

// Optical depth of the fur between the light and `world_pos` (0 without a deep opacity map),
// interpolated linearly between the layers' ends; exp(-depth) of the light gets through.
fn fur_optical_depth(world_pos: vec3<f32>) -> f32 {
    if (frame.fur_shadow.x < 0.5) {
        return 0.0;
    }
    let c = light_coords(world_pos);
    if (light_outside(c)) {
        return 0.0;
    }
    let uv = c.xy;
    let size = vec2<f32>(textureDimensions(fur_depth_map));
    let texel = vec2<i32>(clamp(uv * size, vec2<f32>(0.0), size - 1.0));
    let z0 = textureLoad(fur_depth_map, texel, 0).r;
    let rel = c.z - z0;
    if (rel <= 0.0) {
        return 0.0;
    }
    let o = textureSampleLevel(fur_opacity_map, linear_sampler, uv, 0.0);
    let d = deep_opacity_layers();
    var tau = 0.0;
    if (rel < d.x) {
        tau = o.x * rel / d.x;
    } else if (rel < d.y) {
        tau = mix(o.x, o.y, (rel - d.x) / (d.y - d.x));
    } else if (rel < d.z) {
        tau = mix(o.y, o.z, (rel - d.y) / (d.z - d.y));
    } else {
        tau = mix(o.z, o.w, clamp((rel - d.z) / d.z, 0.0, 1.0));
    }
    return tau;
}

// The 8 taps of a Vogel spiral of radius 1: tap i at angle i x 137.5 degrees, radius
// sqrt((i + 0.5) / 8).
const VOGEL8 = array<vec2<f32>, 8>(
    vec2<f32>(0.25, 0.0),
    vec2<f32>(-0.3266, 0.2993),
    vec2<f32>(0.0543, -0.5564),
    vec2<f32>(0.3929, 0.5222),
    vec2<f32>(-0.7332, -0.1264),
    vec2<f32>(0.6621, -0.4525),
    vec2<f32>(-0.1917, 0.8635),
    vec2<f32>(-0.4959, -0.8339),
);

// Like pcf_shadow, but over a disc of `radius` (uv) in 8 taps of a Vogel spiral turned by
// `rotation` (cos, sin of the angle): a soft shadow whose penumbra is as wide as the fur, for
// receivers inside a coat.
fn soft_shadow(map: texture_depth_2d, world_pos: vec3<f32>, n: vec3<f32>, radius: f32, rotation: vec2<f32>) -> f32 {
    let c = shadow_coords(world_pos, n);
    if (c.w == 0.0) {
        return 1.0;
    }
    let uv = c.xy;
    let r = max(radius, frame.shadow.y * 1.5);
    // The spiral turned by `rotation` (cos, sin) and scaled to r.
    let m = mat2x2<f32>(rotation.x, rotation.y, -rotation.y, rotation.x) * r;
    var lit = 0.0;
    for (var i = 0; i < 8; i = i + 1) {
        lit = lit + textureSampleCompareLevel(map, shadow_sampler, uv + m * VOGEL8[i], c.z);
    }
    return lit / 8.0;
}

// Light reaching a point in the fur, shadowed by opaque objects only (the fur's own casters are
// hashed stipple, which PCF over 9 texels cannot smooth inside the fur).
fn body_shadow_factor(world_pos: vec3<f32>, n: vec3<f32>) -> f32 {
    return pcf_shadow(body_shadow_map, world_pos, n);
}

// Hemisphere ambient: sky above, ground below, blended by the normal's height.
fn hemisphere_ambient(n: vec3<f32>) -> vec3<f32> {
    return mix(frame.ground_color.rgb, frame.sky_color.rgb, n.y * 0.5 + 0.5);
}

// Blinn-Phong specular term with energy-ish normalisation (exponent + 8) / 8pi kept simple.
fn blinn_phong(n: vec3<f32>, l: vec3<f32>, v: vec3<f32>, exponent: f32) -> f32 {
    let h = normalize(l + v);
    return pow(max(dot(n, h), 0.0), exponent) * step(0.0, dot(n, l));
}

// Exponential-squared fog by distance from the eye.
fn apply_fog(color: vec3<f32>, world_pos: vec3<f32>) -> vec3<f32> {
    let density = frame.fog.w;
    if (density <= 0.0) {
        return color;
    }
    let d = distance(world_pos, frame.camera_pos.xyz) * density;
    let f = exp(-d * d);
    return mix(frame.fog.rgb, color, f);
}
