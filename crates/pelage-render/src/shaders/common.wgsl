// common.wgsl: the prelude joined in front of every pass's shader (see shaders.rs).
// Frame uniforms (group 0), lighting helpers and fog. Symbols: N normal, L unit vector toward
// the light, V unit vector toward the eye, H = normalize(L + V).

struct FrameUniforms {
    view_proj: mat4x4<f32>,
    view: mat4x4<f32>,
    camera_pos: vec4<f32>,   // xyz eye, w time (s)
    light_dir: vec4<f32>,    // xyz toward the light
    light_color: vec4<f32>,  // rgb linear
    sky_color: vec4<f32>,    // rgb ambient from above
    ground_color: vec4<f32>, // rgb ambient from below
    fog: vec4<f32>,          // rgb colour, w density (0 = off)
    viewport: vec4<f32>,     // w, h, 1/w, 1/h
};

@group(0) @binding(0) var<uniform> frame: FrameUniforms;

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
