// object.wgsl: the per-object uniforms, joined in front of every pass that draws objects (see
// shaders.rs). Bound by each pass (group 2 in the colour passes, group 1 in the shadow pass).
// Mirrors `uniforms::ObjectUniforms`.

struct ObjectUniforms {
    model: mat4x4<f32>,
    normal_matrix: mat4x4<f32>, // inverse transpose of model (upper 3x3 used)
    fur: vec4<f32>,             // x strand weight (0..1), y how far strands replace the outer shells and fins, z strand coverage scale (thinning), w strand points drawn
    shells: vec4<f32>,          // shell level of detail: x shells drawn (0 = all), y every y-th shell, z cross-fade toward this level
};
