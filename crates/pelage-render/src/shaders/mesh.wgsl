// mesh.wgsl: opaque lit surfaces (MeshPass). Needs common.wgsl, object.wgsl and vertex.wgsl.

struct MaterialUniforms {
    base_color: vec4<f32>,
    specular: vec4<f32>, // rgb colour, w exponent
    params: vec4<f32>,   // x normal-map scale (0 = none), y gloss in colour alpha, z model
    pbr: vec4<f32>,      // metallic-roughness: x metalness, y roughness
    emissive: vec4<f32>, // rgb emitted light
};

@group(1) @binding(0) var<uniform> material: MaterialUniforms;
@group(1) @binding(1) var base_color_tex: texture_2d<f32>;
@group(1) @binding(2) var base_color_sampler: sampler;
@group(1) @binding(3) var normal_tex: texture_2d<f32>;
@group(1) @binding(4) var specular_tex: texture_2d<f32>;
@group(2) @binding(0) var<uniform> object: ObjectUniforms;

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) color: vec4<f32>,
    @location(4) tangent: vec4<f32>, // xyz world, w handedness
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    return mesh_vertex(v);
}

fn mesh_vertex(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    let world = object.model * vec4<f32>(v.position.xyz, 1.0);
    out.clip = frame.view_proj * world;
    out.world_pos = world.xyz;
    out.normal = (object.normal_matrix * vec4<f32>(v.normal.xyz, 0.0)).xyz;
    out.tangent = vec4<f32>((object.model * vec4<f32>(v.tangent.xyz, 0.0)).xyz, v.tangent.w);
    out.uv = v.uv;
    out.color = v.color;
    return out;
}

// The shading normal: the interpolated normal tilted by the tangent-space normal map (glTF 2.0
// section 3.9.3: B = cross(N, T) * w; the map's X and Y scaled by `scale`). With no usable
// tangent (a mesh without UVs) or a scale of 0 the geometric normal is kept.
// The map is sampled before any branch: an implicit-derivative sample must stay in uniform
// control flow (WGSL's uniformity rule, which browsers' compilers enforce).
fn perturbed_normal(n: vec3<f32>, t: vec4<f32>, uv: vec2<f32>) -> vec3<f32> {
    let sampled = textureSample(normal_tex, base_color_sampler, uv).xyz;
    let scale = material.params.x;
    let tn = t.xyz - n * dot(n, t.xyz); // Gram-Schmidt against the interpolated normal
    if (scale == 0.0 || dot(tn, tn) < 1e-10) {
        return n;
    }
    let tt = normalize(tn);
    let b = cross(n, tt) * select(1.0, -1.0, t.w < 0.0);
    var m = sampled * 2.0 - 1.0;
    m = vec3<f32>(m.xy * scale, m.z);
    return normalize(tt * m.x + b * m.y + n * m.z);
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    return shade_mesh(in, front, false);
}

// The skin under fur reads the body's shadow map: the stippled casters of its own fur right
// above it would speckle it (the fur's root darkening stands for that occlusion).
@fragment
fn fs_under_fur(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    return shade_mesh(in, front, true);
}

fn shade_mesh(in: VertexOut, front: bool, under_fur: bool) -> vec4<f32> {
    var n = normalize(in.normal);
    if (!front) {
        n = -n;
    }
    var t = in.tangent;
    if (!front) {
        t = vec4<f32>(-t.xyz, t.w);
    }
    let geometric = n;
    n = perturbed_normal(n, t, in.uv);
    let key = key_light(in.world_pos);
    let l = key.l;
    let v = normalize(frame.camera_pos.xyz - in.world_pos);
    let texel = textureSample(base_color_tex, base_color_sampler, in.uv);
    var albedo = material.base_color.rgb * texel.rgb * in.color.rgb;
    let spec_texel = textureSample(specular_tex, base_color_sampler, in.uv);
    var spec_color = material.specular.rgb * spec_texel.rgb;
    var exponent = material.specular.w;
    if (material.params.z > 0.5) {
        // Metallic-roughness onto Blinn-Phong (see SpecularModel::MetallicRoughness).
        let metal = clamp(material.pbr.x * spec_texel.b, 0.0, 1.0);
        let rough = clamp(material.pbr.y * spec_texel.g, 0.03, 1.0);
        let a = rough * rough;
        exponent = clamp(2.0 / (a * a) - 2.0, 1.0, 2048.0);
        spec_color = mix(vec3<f32>(0.04), albedo, metal);
        albedo = albedo * (1.0 - 0.7 * metal);
    }
    var gloss = 1.0;
    if (material.params.y > 0.5) {
        gloss = texel.a;
    }
    // The shadow lookup uses the geometric normal: the bias must follow the real surface.
    var shadow = 0.0;
    if (under_fur) {
        // The skin under the coat: the body's shadow and the fur between it and the light.
        shadow = body_shadow_factor(in.world_pos, geometric);
        if (DEEP_SHADOWS) {
            shadow = shadow * exp(-fur_optical_depth(in.world_pos));
        }
    } else {
        shadow = shadow_factor(in.world_pos, geometric);
    }
    // A bumped normal can face the light where the surface does not: keep the light from
    // reaching surfaces turned away from it.
    let facing = select(1.0, smoothstep(0.0, 0.1, dot(geometric, l)), material.params.x != 0.0);
    let diffuse = max(dot(n, l), 0.0) * shadow * facing;
    let spec = blinn_phong(n, l, v, exponent) * shadow * facing * gloss;
    var c = albedo * (hemisphere_ambient(n) + key.color * diffuse)
        + spec_color * key.color * spec;
    // The unshadowed lamps.
    for (var i = 0u; i < lamp_count(); i = i + 1u) {
        let lamp = lamp_light(i, in.world_pos);
        let lf = select(1.0, smoothstep(0.0, 0.1, dot(geometric, lamp.l)), material.params.x != 0.0);
        let ld = max(dot(n, lamp.l), 0.0) * lf;
        let ls = blinn_phong(n, lamp.l, v, exponent) * lf * gloss;
        c = c + (albedo * ld + spec_color * ls) * lamp.color;
    }
    c = c + material.emissive.rgb;
    c = apply_fog(c, in.world_pos);
    return vec4<f32>(c, 1.0);
}
