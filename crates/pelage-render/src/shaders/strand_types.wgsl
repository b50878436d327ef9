// strand_types.wgsl: what StrandPass's compute step (strands_expand.wgsl) writes and its draw
// (strands.wgsl) reads. Mirrors passes/strands.rs.

struct StrandUniforms {
    params: vec4<f32>, // x points per strand, y width scale, z narrowest drawn width (pixels), w strand count
};

// Per point: centre (xyz, w coverage 0..1; 0 = culled), the ribbon's half-width vector (xyz,
// w height in the coat), the hair's direction (xyz), its lit colour (rgb).
struct StrandPoint {
    centre: vec4<f32>,
    across: vec4<f32>,
    dir: vec4<f32>,
    color: vec4<f32>,
};
