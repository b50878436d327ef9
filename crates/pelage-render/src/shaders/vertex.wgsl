// vertex.wgsl: a mesh vertex as the passes read it (see shaders.rs). `VertexIn` is the two vertex
// buffers (`GpuVertex::LAYOUT`, locations 0-2, and `GpuAttributes::LAYOUT`, locations 3-4);
// `SkinVertex` is `GpuVertex` read or written as storage (skinning, fins, the 2002 passes).

struct VertexIn {
    @location(0) position: vec4<f32>,
    @location(1) normal: vec4<f32>,
    @location(2) tangent: vec4<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) color: vec4<f32>,
};

struct SkinVertex {
    position: vec4<f32>, // xyz, w = 1
    normal: vec4<f32>,   // xyz unit, w = 0
    tangent: vec4<f32>,  // xyz unit, w = bitangent sign
};
