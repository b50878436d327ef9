// probe.wgsl: FillProbe. Full-screen triangles, instanced, blended, with a trivial shader: the
// blended fill rate of the target, against which the fur's fill efficiency is measured.
// Standalone.

struct ProbeOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) shade: f32,
};

@vertex
fn vs_main(@builtin(vertex_index) vi: u32, @builtin(instance_index) layer: u32) -> ProbeOut {
    // One triangle covering the viewport: (-1,-1) (3,-1) (-1,3).
    let x = f32((vi << 1u) & 2u) * 2.0 - 1.0;
    let y = f32(vi & 2u) * 2.0 - 1.0;
    var out: ProbeOut;
    out.clip = vec4<f32>(x, y, 0.5, 1.0);
    out.shade = f32(layer % 7u) / 7.0;
    return out;
}

@fragment
fn fs_main(in: ProbeOut) -> @location(0) vec4<f32> {
    return vec4<f32>(in.shade, 0.5, 1.0 - in.shade, 0.1);
}
