// common.wgsl: the prelude joined in front of every pass's shader (see shaders.rs).
// Frame uniforms (group 0), lighting helpers and fog. Symbols: N normal, L unit vector toward
// the light, V unit vector toward the eye, H = normalize(L + V).

struct FrameUniforms {
    view_proj: mat4x4<f32>,
    view: mat4x4<f32>,
    light_view_proj: mat4x4<f32>,
    shadow: vec4<f32>,       // x on, y texel (uv), z normal-offset bias (world units)
    camera_pos: vec4<f32>,   // xyz eye, w time (s)
    light_dir: vec4<f32>,    // xyz toward the light
    light_color: vec4<f32>,  // rgb linear
    sky_color: vec4<f32>,    // rgb ambient from above
    ground_color: vec4<f32>, // rgb ambient from below
    fog: vec4<f32>,          // rgb colour, w density (0 = off)
    viewport: vec4<f32>,     // w, h, 1/w, 1/h
};

@group(0) @binding(0) var<uniform> frame: FrameUniforms;
@group(0) @binding(1) var shadow_map: texture_depth_2d;
@group(0) @binding(2) var shadow_sampler: sampler_comparison;
@group(0) @binding(3) var body_shadow_map: texture_depth_2d;

// Fraction of the directional light reaching `world_pos` (normal `n`) by the shadow map `map`,
// compared with 3x3 PCF, after pushing the point along the normal by the bias (normal-offset
// shadows, against acne on surfaces at grazing angles). 1 outside the map and with shadows off.
fn pcf_shadow(map: texture_depth_2d, world_pos: vec3<f32>, n: vec3<f32>) -> f32 {
    if (frame.shadow.x < 0.5) {
        return 1.0;
    }
    let p = frame.light_view_proj * vec4<f32>(world_pos + n * frame.shadow.z, 1.0);
    let ndc = p.xyz / p.w;
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    if (any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) || ndc.z > 1.0) {
        return 1.0;
    }
    var lit = 0.0;
    for (var y = -1; y <= 1; y = y + 1) {
        for (var x = -1; x <= 1; x = x + 1) {
            let o = vec2<f32>(f32(x), f32(y)) * frame.shadow.y;
            lit = lit + textureSampleCompareLevel(map, shadow_sampler, uv + o, ndc.z);
        }
    }
    return lit / 9.0;
}

// Light reaching a surface point, shadowed by everything: opaque objects and the fur's shells.
fn shadow_factor(world_pos: vec3<f32>, n: vec3<f32>) -> f32 {
    return pcf_shadow(shadow_map, world_pos, n);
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
