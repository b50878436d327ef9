// dynamics.wgsl: DynamicsPass, once per frame per simulated fur, after skinning. One invocation
// per fur vertex: its hair tip is a damped spring toward the rest direction, kicked by the
// root's change of velocity, pulled by gravity and wind, kept at its length and above the skin.
// The specification, line for line, is pelage-core's dynamics/step.rs (the GPU test holds the
// two together); symbols as there: o tip offset from rest, u its velocity, d rest direction,
// L length, w angular frequency. Works in metres; writes the tip offset in world units, which the
// shells and fins bend toward (root + d L h + o h^2). Joined after vertex.wgsl only.

struct DynamicsUniforms {
    model: mat4x4<f32>,
    normal_matrix: mat4x4<f32>,
    comb: vec4<f32>,    // xyz comb direction, w strength (as FurUniforms.comb)
    shape: vec4<f32>,   // x fur length (world), y world units per metre, z time (s), w frame dt (s)
    spring: vec4<f32>,  // x w of a 5 cm hair (rad/s), y damping ratio, z inertia, w clearance
    gravity: vec4<f32>, // xyz gravity (m/s^2), w gust
    wind: vec4<f32>,    // xyz mean wind (m/s), w turbulence
    steps: vec4<u32>,   // x sub-steps, y reset, z vertex count, w settle steps
    groom: vec4<f32>,   // x grooming strength (as FurUniforms.groom)
};

struct HairState {
    offset: vec4<f32>,
    velocity: vec4<f32>,
    prev_tip: vec4<f32>, // w = 1 once the rest tip's velocity is known
    prev_velocity: vec4<f32>,
};

@group(0) @binding(0) var<uniform> sim: DynamicsUniforms;
@group(0) @binding(1) var<storage, read> vertices: array<SkinVertex>;
// uv.xy + colour.rgba, 6 floats a vertex (GpuAttributes).
@group(0) @binding(2) var<storage, read> attributes: array<f32>;
@group(0) @binding(3) var<storage, read_write> hairs: array<HairState>;
@group(0) @binding(4) var<storage, read_write> tips: array<vec4<f32>>;
// The groom per vertex (fur_common.wgsl's fur_groom: two vec4 a vertex, its GroomVertex):
// groom[2 i] = comb along T and B, length, 1; groom[2 i + 1] its groom UV (unused here).
@group(0) @binding(5) var<storage, read> groom: array<vec4<f32>>;

const STEP: f32 = 1.0 / 120.0;
const REFERENCE_LENGTH: f32 = 0.05;
const MAX_OMEGA: f32 = 180.0;
const WIND_DRAG: f32 = 3.0;
const GUST_RATE: f32 = 0.35;
const TURBULENCE_SCALE: f32 = 1.0;
const MAX_SPEED: f32 = 200.0;

fn hash_u32(x: u32) -> u32 {
    var h = x;
    h = (h ^ (h >> 16u)) * 0x7feb352du;
    h = (h ^ (h >> 15u)) * 0x846ca68bu;
    return h ^ (h >> 16u);
}

fn lattice(h: u32) -> f32 {
    return f32(h >> 8u) * (2.0 / 16777216.0) - 1.0;
}

fn fade(t: f32) -> f32 {
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

fn noise1(x: f32) -> f32 {
    let f = floor(x);
    let i = bitcast<u32>(i32(f));
    let a = lattice(hash_u32(i));
    let b = lattice(hash_u32(i + 1u));
    return a + (b - a) * fade(x - f);
}

fn corner(i: vec3<u32>, dx: u32, dy: u32, dz: u32) -> f32 {
    return lattice(hash_u32((i.x + dx) ^ hash_u32((i.y + dy) ^ hash_u32(i.z + dz))));
}

fn noise3(p: vec3<f32>) -> f32 {
    let f = floor(p);
    let i = bitcast<vec3<u32>>(vec3<i32>(f));
    let r = p - f;
    let u = vec3<f32>(fade(r.x), fade(r.y), fade(r.z));
    let x00 = mix(corner(i, 0u, 0u, 0u), corner(i, 1u, 0u, 0u), u.x);
    let x10 = mix(corner(i, 0u, 1u, 0u), corner(i, 1u, 1u, 0u), u.x);
    let x01 = mix(corner(i, 0u, 0u, 1u), corner(i, 1u, 0u, 1u), u.x);
    let x11 = mix(corner(i, 0u, 1u, 1u), corner(i, 1u, 1u, 1u), u.x);
    return mix(mix(x00, x10, u.y), mix(x01, x11, u.y), u.z);
}

fn wind_at(p: vec3<f32>, t: f32) -> vec3<f32> {
    let w = sim.wind.xyz;
    let speed = length(w);
    if (speed < 1e-4) {
        return vec3<f32>(0.0);
    }
    let dir = w / speed;
    let g = noise1((t - dot(p, dir) / speed) * GUST_RATE);
    let q = (p - w * t) / TURBULENCE_SCALE;
    let turb = vec3<f32>(
        noise3(q),
        noise3(q + vec3<f32>(31.4, 17.1, 5.3)),
        noise3(q + vec3<f32>(-11.7, 43.9, 27.2)),
    );
    return w * max(1.0 + sim.gravity.w * g, 0.0) + turb * (speed * sim.wind.w);
}

fn constrain_tip(q_in: vec3<f32>, n: vec3<f32>, d: vec3<f32>, len: f32, clearance: f32) -> vec3<f32> {
    let ql = length(q_in);
    var q = d * len;
    if (ql > 1e-6 * len) {
        q = q_in * (len / ql);
    }
    let c = min(clearance, dot(d, n));
    let h = dot(q, n);
    if (h < c * len) {
        let t = q - n * h;
        let tl = length(t);
        if (tl > 1e-6 * len) {
            q = t * (len * sqrt(max(1.0 - c * c, 0.0)) / tl) + n * (c * len);
        } else {
            q = d * len;
        }
    }
    return q;
}

struct Hair {
    root: vec3<f32>,
    n: vec3<f32>,
    d: vec3<f32>,
    len: f32,
};

fn substep(s: ptr<function, HairState>, hair: Hair, omega: f32, t: f32) {
    let h = STEP;
    let o = (*s).offset.xyz;
    let force = sim.gravity.xyz + wind_at(hair.root, t) * WIND_DRAG;
    let k = omega * omega;
    let u1 = ((*s).velocity.xyz + (force - o * k) * h) / (1.0 + 2.0 * sim.spring.y * omega * h);
    let o1 = o + u1 * h;
    let rest = hair.d * hair.len;
    let q = constrain_tip(rest + o1, hair.n, hair.d, hair.len, sim.spring.w);
    let o2 = q - rest;
    (*s).velocity = vec4<f32>((o2 - o) / h, 0.0);
    (*s).offset = vec4<f32>(o2, 0.0);
}

fn is_finite3(v: vec3<f32>) -> bool {
    // NaN fails every comparison; infinities exceed the largest finite float.
    let a = abs(v);
    return all(a <= vec3<f32>(3.0e38));
}

@compute @workgroup_size(64)
fn cs_main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= sim.steps.z) {
        return;
    }
    let upm = sim.shape.y;
    let v = vertices[i];
    let world = (sim.model * vec4<f32>(v.position.xyz, 1.0)).xyz;
    var hair: Hair;
    hair.n = normalize((sim.normal_matrix * vec4<f32>(v.normal.xyz, 0.0)).xyz);
    let t = normalize((sim.model * vec4<f32>(v.tangent.xyz, 0.0)).xyz);
    let g = groom[2u * i];
    hair.d = groomed_direction(hair.n, t, v.tangent.w, sim.comb, sim.groom.x, g.xy);
    hair.root = world / upm;
    hair.len = sim.shape.x * attributes[i * 6u + 5u] * g.z / upm;
    let tip = hair.root + hair.d * hair.len;
    var s = hairs[i];
    if (!(hair.len > 1e-6 && is_finite3(tip))) {
        hairs[i] = HairState(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
        tips[i] = vec4<f32>(0.0);
        return;
    }
    let omega = min(sim.spring.x * (REFERENCE_LENGTH / max(hair.len, 0.001)), MAX_OMEGA);
    let time = sim.shape.z;
    if (sim.steps.y != 0u) {
        s = HairState(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(tip, 0.0), vec4<f32>(0.0));
        let settle = sim.steps.w;
        for (var k = 0u; k < settle; k = k + 1u) {
            substep(&s, hair, omega, time - f32(settle - k) * STEP);
        }
        s.velocity = vec4<f32>(0.0);
    } else {
        var kick = vec3<f32>(0.0);
        let dt = sim.shape.w;
        if (dt > 0.0) {
            let vel = (tip - s.prev_tip.xyz) / dt;
            if (s.prev_tip.w > 0.5) {
                kick = (vel - s.prev_velocity.xyz) * sim.spring.z;
            }
            s.prev_velocity = vec4<f32>(vel, 0.0);
            s.prev_tip = vec4<f32>(tip, 1.0);
        }
        s.velocity = vec4<f32>(s.velocity.xyz - kick, 0.0);
        let n = sim.steps.x;
        for (var k = 0u; k < n; k = k + 1u) {
            substep(&s, hair, omega, time - f32(n - 1u - k) * STEP);
        }
    }
    let o = s.offset.xyz;
    let u = s.velocity.xyz;
    if (!(is_finite3(o) && is_finite3(u) && is_finite3(s.prev_velocity.xyz))) {
        s = HairState(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(tip, 0.0), vec4<f32>(0.0));
    } else {
        let max_speed = MAX_SPEED * hair.len;
        let speed = length(u);
        if (speed > max_speed) {
            s.velocity = vec4<f32>(u * (max_speed / speed), 0.0);
        }
    }
    hairs[i] = s;
    tips[i] = vec4<f32>(s.offset.xyz * upm, 0.0);
}
