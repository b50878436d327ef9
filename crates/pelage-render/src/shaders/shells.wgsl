// shells.wgsl: ShellPass. One instanced draw: instance k = shell k, innermost first. Each vertex
// is pushed out along its (combed) normal by height_k * fur length * local length (vertex colour
// alpha); shell k samples the volume slice at its height. Needs common.wgsl, object.wgsl,
// vertex.wgsl + fur_common.wgsl.

struct ShellOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world_pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) tangent: vec4<f32>,
    @location(3) uv: vec2<f32>,
    @location(4) @interpolate(flat) slice: u32,
    @location(5) height: f32,
    @location(6) color: vec4<f32>,
    // How many of the look's shells this one stands for (its opacity is raised to it).
    @location(7) @interpolate(flat) stands_for: f32,
    // The light terms of shade_fur (fur_light_terms), per vertex.
    @location(8) light: vec2<f32>,
    // The height it reaches in look lengths (groom_coverage).
    @location(9) reach: f32,
    // Where it lies in the groom's UV set (fur_common.wgsl's GroomVertex).
    @location(10) groom_uv: vec2<f32>,
};

fn shell_height(k: u32) -> f32 {
    return pow((f32(k) + 1.0) / fur.shape.z, fur.shade.y);
}

// The level of detail (object.shells): drawn shell j is shell (j + 1) * step - 1 of the look's,
// standing for step * (2 - fine) shells where the next coarser level keeps it (j odd) and
// step * fine where it does not: the coat's optical depth is the same at every level and
// cross-fade, and the shells' heights never move. `height` is the shading height.
@vertex
fn vs_main(v: VertexIn, @builtin(instance_index) j: u32, @builtin(vertex_index) i: u32) -> ShellOut {
    if (object.shells.x <= 0.0) {
        return lit_shell_vertex(shell_vertex(v, j, fur_tips[i].xyz, fur_groom[i]), i, j);
    }
    let step = max(u32(object.shells.y), 1u);
    var out = shell_vertex(v, (j + 1u) * step - 1u, fur_tips[i].xyz, fur_groom[i]);
    let fine = clamp(object.shells.z, 0.0, 1.0);
    out.stands_for = f32(step) * select(fine, 2.0 - fine, (j + 1u) % 2u == 0u);
    // Lit as the middle of the shells it stands for (the top one is shell k, the others lie
    // under it): a drawn shell keeps its height, but its darkening, tip colour and occlusion
    // are those of the layers it replaces, so that dropping the inner shells does not
    // brighten the coat.
    let top = f32((j + 1u) * step);
    out.height = pow(max(top - 0.5 * (out.stands_for - 1.0), 0.5) / fur.shape.z, fur.shade.y);
    return lit_shell_vertex(out, i, j);
}

// `out` with its light terms: the body's soft shadow and the fur's optical depth toward the
// light vary slowly over the coat, so they are evaluated once a vertex instead of once a
// fragment where the mesh is fine enough (they cost 8 shadow-map taps and the deep opacity
// map's two reads).
fn lit_shell_vertex(out: ShellOut, i: u32, k: u32) -> ShellOut {
    var lit = out;
    if (LIGHT_PER_VERTEX) {
        lit.light = fur_light_terms(out.world_pos, normalize(out.normal), out.height, vec2<f32>(f32(i), f32(k) * 17.0));
    }
    return lit;
}

// Per vertex on meshes whose edges are no longer than the fur, with the two-lobe model (its
// body shadow is as soft as the fur is long); per fragment otherwise. A pipeline constant
// (ShellPass's vertex-lit pipelines): the software rasteriser runs both sides of a branch on a
// uniform, which cost more than the per-vertex terms save.
override LIGHT_PER_VERTEX: bool = false;

// Shell k's vertex of `v`, bent toward the simulated `tip` offset (fur_common.wgsl), combed and
// lengthened by its groom `groom` (fur_groom).
fn shell_vertex(v: VertexIn, k: u32, tip: vec3<f32>, groom: GroomVertex) -> ShellOut {
    let g = groom.lay;
    var out: ShellOut;
    let world = (object.model * vec4<f32>(v.position.xyz, 1.0)).xyz;
    let n0 = normalize((object.normal_matrix * vec4<f32>(v.normal.xyz, 0.0)).xyz);
    let t = normalize((object.model * vec4<f32>(v.tangent.xyz, 0.0)).xyz);
    let dir = groomed_direction(n0, t, v.tangent.w, fur.comb, fur.groom.x, g.xy);
    let h = shell_height(k);
    let len = fur.shape.x * v.color.a * g.z;
    let p = world + dir * (h * len) + tip * (h * h);
    let n = bent_normal(n0, tip, h, len);
    out.clip = frame.view_proj * vec4<f32>(p, 1.0);
    out.world_pos = p;
    out.normal = n;
    out.tangent = vec4<f32>(t, v.tangent.w);
    out.uv = v.uv;
    out.groom_uv = groom.uv.xy;
    let slices = u32(fur.shape.w);
    let mid = pow((f32(k) + 0.5) / fur.shape.z, fur.shade.y);
    out.slice = min(u32(mid * f32(slices)), slices - 1u);
    out.height = h;
    out.reach = h * g.z;
    out.color = v.color;
    out.stands_for = 1.0;
    return out;
}

@fragment
fn fs_main(in: ShellOut) -> @location(0) vec4<f32> {
    let texel = textureSample(fur_volume, fur_sampler, in.uv * fur.shape.y, in.slice);
    // Where strands are drawn (object.fur.x, toward the silhouette), they are the outer coat:
    // the outer shells fade out, the inner ones stay for fullness (StrandPass).
    var strands = 1.0;
    if (object.fur.y > 0.0) {
        let w = object.fur.y * strand_silhouette(normalize(in.normal), in.world_pos);
        strands = 1.0 - w * smoothstep(0.35, 0.85, in.height);
    }
    let groom = groom_coverage(textureSample(groom_shape, fur_sampler, in.groom_uv), in.reach);
    let a = clamp(texel.a * fur.color.a * strands * groom, 0.0, 1.0);
    // A shell standing for itself keeps its alpha exactly (pow is exp2(log2) on GPUs).
    let alpha = select(1.0 - pow(1.0 - min(a, 0.9999), in.stands_for), a, in.stands_for == 1.0);
    if (alpha < 0.004) {
        discard;
    }
    let n = normalize(in.normal);
    let tw = normalize(in.tangent.xyz - n * dot(in.tangent.xyz, n));
    let bw = cross(n, tw) * in.tangent.w;
    var s: HairSample;
    s.t = decode_tangent(texel.rgb, tw, bw, n);
    s.albedo = fur.color.rgb * in.color.rgb * textureSample(fur_color_map, fur_sampler, in.uv).rgb
        * textureSample(groom_tint, fur_sampler, in.groom_uv).rgb;
    s.n = n;
    s.h = in.height;
    s.random = decode_random(texel.rgb);
    var light = in.light;
    if (!LIGHT_PER_VERTEX) {
        light = fur_light_terms(in.world_pos, n, in.height, in.clip.xy);
    }
    return vec4<f32>(shade_fur_lit(s, in.world_pos, light), alpha);
}

// Shadow casting (ShellPass::shadow_pipeline): `shadow_layers` of the shells are drawn into the
// light's depth map, spread evenly so that the outermost is among them. Each stands for
// n / m shells, so its opacity is 1 - (1 - a)^(n/m), and it is alpha tested against a hash of
// its position in the volume (hashed alpha testing, Wyman & McGuire 2017): the 3x3 PCF of the
// receivers then averages the kept texels into a fractional shadow about as dense as the fur.
// The hash follows the surface, not the map, so the pattern does not crawl as the map moves.
override shadow_layers: u32 = 8u;

struct ShellShadowOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) @interpolate(flat) slice: u32,
    @location(2) @interpolate(flat) stands_for: f32,
    @location(3) reach: f32,
    @location(4) groom_uv: vec2<f32>,
};

@vertex
fn vs_shadow(
    v: VertexIn,
    @builtin(instance_index) j: u32,
    @builtin(vertex_index) i: u32,
) -> ShellShadowOut {
    let n = max(u32(fur.shape.z), 1u);
    // No more caster layers than the level of detail draws shells (object.shells.x; 0 when
    // the object has no level of detail: ShellPass::record_casters draws the same count).
    var layers = shadow_layers;
    if (object.shells.x > 0.0) {
        layers = min(layers, max(u32(object.shells.x), 1u));
    }
    let m = clamp(layers, 1u, n);
    let k = ((j + 1u) * n) / m - 1u;
    let s = shell_vertex(v, k, fur_tips[i].xyz, fur_groom[i]);
    var out: ShellShadowOut;
    out.clip = frame.light_view_proj * vec4<f32>(s.world_pos, 1.0);
    out.uv = s.uv;
    out.groom_uv = s.groom_uv;
    out.reach = s.reach;
    out.slice = s.slice;
    out.stands_for = f32(n) / f32(m);
    return out;
}

fn hash_u32(x: u32) -> u32 {
    var h = x;
    h = (h ^ (h >> 16u)) * 0x7feb352du;
    h = (h ^ (h >> 15u)) * 0x846ca68bu;
    return h ^ (h >> 16u);
}

@fragment
fn fs_shadow(in: ShellShadowOut) {
    let uv = in.uv * fur.shape.y;
    let groom = groom_coverage(textureSample(groom_shape, fur_sampler, in.groom_uv), in.reach);
    let a = clamp(textureSample(fur_volume, fur_sampler, uv, in.slice).a * fur.color.a * groom, 0.0, 1.0);
    let alpha = 1.0 - pow(1.0 - a, in.stands_for);
    let cell = vec2<u32>(vec2<i32>(floor(uv * 256.0)) & vec2<i32>(0xffff));
    let h = hash_u32(cell.x ^ hash_u32(cell.y ^ hash_u32(in.slice)));
    if (alpha <= f32(h >> 8u) / 16777216.0) {
        discard;
    }
}

// The deep opacity map (ShellPass::outer_pipeline, opacity_pipeline). First the fur's nearest
// surface from the light: the outermost shell, depth only. Then every caster layer adds its
// optical depth -ln(1 - alpha) (raised to the shells it stands for, times the look's shadow
// density) to each layer of the map whose far end lies behind it, and to the last layer always:
// additive blending, so the order of fragments does not matter (Yuksel & Keyser 2008, with
// optical depth instead of opacity so that transmittance multiplies exactly).
@vertex
fn vs_outer(v: VertexIn, @builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let n = max(u32(fur.shape.z), 1u);
    let s = shell_vertex(v, n - 1u, fur_tips[i].xyz, fur_groom[i]);
    return frame.light_view_proj * vec4<f32>(s.world_pos, 1.0);
}

// The nearest surface's depth, kept by the depth test, written as a colour the receivers load.
@fragment
fn fs_outer(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(p.z, 0.0, 0.0, 1.0);
}

@fragment
fn fs_opacity(in: ShellShadowOut) -> @location(0) vec4<f32> {
    let uv = in.uv * fur.shape.y;
    let groom = groom_coverage(textureSample(groom_shape, fur_sampler, in.groom_uv), in.reach);
    let a = clamp(textureSample(fur_volume, fur_sampler, uv, in.slice).a * fur.color.a * groom, 0.0, 0.995);
    let sigma = -log(1.0 - a) * in.stands_for * fur.coat.y;
    let z0 = textureLoad(fur_depth_map, vec2<i32>(in.clip.xy), 0).r;
    let rel = in.clip.z - z0;
    let d = deep_opacity_layers();
    let inside = select(vec3<f32>(0.0), vec3<f32>(1.0), vec3<f32>(rel) < d);
    return vec4<f32>(sigma * inside, sigma);
}
