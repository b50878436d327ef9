// lines.wgsl: LinePass, world-space line lists with a colour per vertex (hair preview strands,
// wireframe, skeleton). Unlit; depth-tested against the frame's depth, or drawn over it by the
// on-top pipeline. Joined after common.wgsl.

struct LineIn {
    @location(0) position: vec3<f32>,
    @location(1) on_top: u32, // chooses the pipeline (LinePass::prepare), unused here
    @location(2) color: vec4<f32>,
};

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

// Fraction of the distance to the eye a line is pulled forward, so that lines lying on a
// surface (the wireframe) win the depth test against it without a polygon offset (which
// Vulkan applies to triangles only).
const LINE_PULL: f32 = 0.002;

@vertex
fn vs_main(v: LineIn) -> LineOut {
    let p = mix(v.position, frame.camera_pos.xyz, LINE_PULL);
    var out: LineOut;
    out.clip = frame.view_proj * vec4<f32>(p, 1.0);
    out.color = v.color;
    return out;
}

@fragment
fn fs_main(v: LineOut) -> @location(0) vec4<f32> {
    return v.color;
}
