// shadow.wgsl: ShadowPass, depth only, from the directional light. Reads the skinned vertex
// buffer like every other pass. Joined after object.wgsl only.

struct ShadowUniforms {
    light_view_proj: mat4x4<f32>,
};

@group(0) @binding(0) var<uniform> shadow: ShadowUniforms;
@group(1) @binding(0) var<uniform> object: ObjectUniforms;

@vertex
fn vs_main(@location(0) position: vec4<f32>) -> @builtin(position) vec4<f32> {
    return shadow.light_view_proj * object.model * vec4<f32>(position.xyz, 1.0);
}
