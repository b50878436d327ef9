// mesh.wgsl: opaque lit surfaces (MeshPass). Needs common.wgsl.

struct MaterialUniforms {
    base_color: vec4<f32>,
    specular: vec4<f32>, // rgb colour, w exponent
};

struct ObjectUniforms {
    model: mat4x4<f32>,
    normal_matrix: mat4x4<f32>,
};

@group(1) @binding(0) var<uniform> material: MaterialUniforms;
@group(1) @binding(1) var base_color_tex: texture_2d<f32>;
@group(1) @binding(2) var base_color_sampler: sampler;
@group(2) @binding(0) var<uniform> object: ObjectUniforms;

struct VertexIn {
    @location(0) position: vec4<f32>,
    @location(1) normal: vec4<f32>,
    @location(2) tangent: vec4<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) color: vec4<f32>,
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
    out.uv = v.uv;
    out.color = v.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    var n = normalize(in.normal);
    if (!front) {
        n = -n;
    }
    let l = normalize(frame.light_dir.xyz);
    let v = normalize(frame.camera_pos.xyz - in.world_pos);
    let albedo = material.base_color * textureSample(base_color_tex, base_color_sampler, in.uv) * in.color;
    let shadow = shadow_factor(in.world_pos, n);
    let diffuse = max(dot(n, l), 0.0) * shadow;
    let spec = blinn_phong(n, l, v, material.specular.w) * shadow;
    var c = albedo.rgb * (hemisphere_ambient(n) + frame.light_color.rgb * diffuse)
        + material.specular.rgb * frame.light_color.rgb * spec;
    c = apply_fog(c, in.world_pos);
    return vec4<f32>(c, 1.0);
}
