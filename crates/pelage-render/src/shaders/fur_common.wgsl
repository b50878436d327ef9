// fur_common.wgsl: what the shell and fin shaders share (after common.wgsl and object.wgsl). Fur material in
// group 1, object in group 2. Symbols as in common.wgsl; T unit hair tangent root -> tip.

struct FurUniforms {
    color: vec4<f32>,    // rgb tint times base colour factor, a density multiplier
    shape: vec4<f32>,    // x length (world units), y tiling, z shell count, w volume slices
    comb: vec4<f32>,     // xyz comb direction (world), w strength
    shade: vec4<f32>,    // x root darkening, y spacing exponent, z fin opacity, w fin fade |N.V|
    lighting: vec4<f32>, // ka, kd, ks, exponent
};

@group(1) @binding(0) var<uniform> fur: FurUniforms;
@group(1) @binding(1) var fur_volume: texture_2d_array<f32>;
@group(1) @binding(2) var fin_texture: texture_2d<f32>;
@group(1) @binding(3) var fur_color_map: texture_2d<f32>;
@group(1) @binding(4) var fur_sampler: sampler;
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

// Shaded fur colour at a fragment. `n` is the surface normal: hair lit from behind the surface
// is dimmed by a wrapped N.L term (as in Scheuermann 2004), which keeps the unlit side dark.
fn shade_fur(albedo: vec3<f32>, t: vec3<f32>, n: vec3<f32>, world_pos: vec3<f32>, h: f32) -> vec3<f32> {
    let l = normalize(frame.light_dir.xyz);
    let v = normalize(frame.camera_pos.xyz - world_pos);
    let kk = kajiya_kay(t, l, v, fur.lighting.w);
    // The body's shadow map (opaque casters only) is sampled at each shell's own position, so
    // fur on the far side of the body, or under another part, darkens: self-shadowing. (The
    // map with the fur's own stippled casters would read as noise here; see common.wgsl.)
    let wrap = mix(0.25, 1.0, clamp(dot(n, l), 0.0, 1.0)) * mix(0.2, 1.0, body_shadow_factor(world_pos, n));
    let dark = fur_darkening(h);
    let ambient = fur.lighting.x * hemisphere_ambient(n);
    let diffuse = fur.lighting.y * kk.x * wrap * frame.light_color.rgb;
    let specular = fur.lighting.z * kk.y * wrap * frame.light_color.rgb;
    let c = albedo * dark * (ambient + diffuse) + specular * dark;
    return apply_fog(c, world_pos);
}

// Hair tangent decoded from a texel (t * 0.5 + 0.5) in the frame (tangent, bitangent, normal).
fn decode_tangent(texel: vec3<f32>, tw: vec3<f32>, bw: vec3<f32>, nw: vec3<f32>) -> vec3<f32> {
    let t = texel * 2.0 - 1.0;
    let w = t.x * tw + t.y * bw + t.z * nw;
    return w * inverseSqrt(max(dot(w, w), 1e-12));
}
