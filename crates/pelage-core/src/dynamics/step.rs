//! One hair, one frame: the arithmetic `dynamics.wgsl` repeats line for line.
//!
//! State: the tip's offset `o` from its rest position `x = r + d L` (root `r`, rest direction
//! `d`, length `L`) and its velocity `u = o'`, both relative to the moving rest tip. Per frame:
//!
//! 1. Inertia: the rest tip's velocity over the frame, `v = (x - x_prev) / dt`; the change
//!    from the last frame's `v` is an acceleration of the frame the hair hangs in, felt as a
//!    kick `u -= inertia (v - v_prev)` (the fur lags a start and swings past a stop).
//! 2. Fixed steps of [`STEP`]: `u' = F - w^2 o - 2 z w u` with `F` gravity plus wind drag,
//!    `w` the hair's angular frequency ([`hair_frequency`]) and `z` the damping ratio,
//!    integrated by semi-implicit (symplectic) Euler with the damping taken implicitly: no
//!    numerical damping of the swing (implicit Euler took a quarter off the rebound), stable
//!    for any damping and up to [`MAX_OMEGA`]; then the tip is
//!    projected back to length `L` from the root and above the skin's tangent plane
//!    ([`constrain_tip`]) and the velocity taken from the projected motion (position-based
//!    dynamics, Mueller et al. 2007), so the constraint removes motion into the skin.

use super::noise::{noise1, noise3};
use super::{Advance, FurDynamics, GRAVITY, REFERENCE_LENGTH, SETTLE_STEPS, STEP, WIND_DRAG};
use bytemuck::{Pod, Zeroable};
use glam::Vec3;

/// Gusts pass at about this rate, Hz.
pub const GUST_RATE: f32 = 0.35;
/// Size of the turbulence's eddies, metres.
pub const TURBULENCE_SCALE: f32 = 1.0;
/// Fastest a tip may move relative to its rest position, hair lengths per second.
pub const MAX_SPEED: f32 = 200.0;
/// Offsets of the three turbulence components in the noise's domain.
const TURBULENCE_OFFSETS: [Vec3; 3] = [
    Vec3::ZERO,
    Vec3::new(31.4, 17.1, 5.3),
    Vec3::new(-11.7, 43.9, 27.2),
];

/// One hair's state: the GPU's layout (four `vec4<f32>`, 64 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct HairState {
    /// Tip offset from its rest position, metres (w unused).
    pub offset: [f32; 4],
    /// Its velocity, m/s (w unused).
    pub velocity: [f32; 4],
    /// The rest tip last frame, metres; w = 1 once its velocity is known.
    pub prev_tip: [f32; 4],
    /// The rest tip's velocity last frame, m/s (w unused).
    pub prev_velocity: [f32; 4],
}

fn v3(a: [f32; 4]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

fn v4(v: Vec3, w: f32) -> [f32; 4] {
    [v.x, v.y, v.z, w]
}

impl HairState {
    /// The tip offset, metres.
    pub fn offset(&self) -> Vec3 {
        v3(self.offset)
    }

    /// The tip's velocity relative to its rest position, m/s.
    pub fn velocity(&self) -> Vec3 {
        v3(self.velocity)
    }
}

/// One hair's inputs for a frame, metres and world directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HairInput {
    /// Where the hair grows.
    pub root: Vec3,
    /// The skin's unit normal there.
    pub normal: Vec3,
    /// The unit direction the hair points at rest (the combed normal).
    pub rest_dir: Vec3,
    /// Hair length (0 = no fur here).
    pub length: f32,
}

/// One frame's constants, the same for every hair (the GPU's uniforms).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimFrame {
    /// Angular frequency of a [`REFERENCE_LENGTH`] hair, rad/s.
    pub omega: f32,
    /// Damping ratio.
    pub damping: f32,
    /// Gravity, m/s^2.
    pub gravity: Vec3,
    /// Inertia scale.
    pub inertia: f32,
    /// Mean wind, m/s.
    pub wind: Vec3,
    /// Gust amplitude.
    pub gust: f32,
    /// Turbulence amplitude.
    pub turbulence: f32,
    /// Tip clearance above the tangent plane, hair lengths.
    pub clearance: f32,
    /// Scene time at the end of the frame, seconds.
    pub time: f32,
    /// What the clock decided.
    pub advance: Advance,
}

impl SimFrame {
    /// The frame of `params` that ends at `time` and does what `advance` says.
    pub fn new(params: &FurDynamics, advance: Advance, time: f32) -> SimFrame {
        SimFrame {
            omega: params.omega(),
            damping: params.damping,
            gravity: Vec3::new(0.0, -GRAVITY * params.gravity, 0.0),
            inertia: params.inertia,
            wind: Vec3::from(params.wind),
            gust: params.gust,
            turbulence: params.turbulence,
            clearance: params.clearance,
            time,
            advance,
        }
    }
}

/// Angular frequency of a hair `length` metres long, from that of a [`REFERENCE_LENGTH`] one:
/// inversely proportional to the length (a compromise between a pendulum's 1/sqrt(L) and a
/// uniform cantilever's 1/L^2), so the static droop angle g L / (w_ref^2 L_ref^2) grows with
/// length. Hairs under a millimetre count as a millimetre.
pub fn hair_frequency(omega_ref: f32, length: f32) -> f32 {
    (omega_ref * (REFERENCE_LENGTH / length.max(0.001))).min(MAX_OMEGA)
}

/// The highest angular frequency the fixed step integrates stably (1.5 / [`STEP`], 29 Hz):
/// stiffer hairs follow their root quasi-statically anyway, so they are taken as this stiff.
pub const MAX_OMEGA: f32 = 1.5 / STEP;

/// The wind at `p` (metres) and time `t`: the mean `wind` with gusts (its strength times
/// 1 + gust g, g a smooth noise of the time a gust front takes to arrive, so gusts travel
/// downwind) and turbulence (a smooth noise vector of the position carried along with the wind,
/// Taylor's frozen turbulence, times turbulence x speed).
pub fn wind_at(frame: &SimFrame, p: Vec3, t: f32) -> Vec3 {
    let speed = frame.wind.length();
    if speed < 1e-4 {
        return Vec3::ZERO;
    }
    let dir = frame.wind / speed;
    let g = noise1((t - p.dot(dir) / speed) * GUST_RATE);
    let q = (p - frame.wind * t) / TURBULENCE_SCALE;
    let n = |o: Vec3| noise3((q + o).to_array());
    let turb = Vec3::new(
        n(TURBULENCE_OFFSETS[0]),
        n(TURBULENCE_OFFSETS[1]),
        n(TURBULENCE_OFFSETS[2]),
    );
    frame.wind * (1.0 + frame.gust * g).max(0.0) + turb * (speed * frame.turbulence)
}

/// The tip `q` (relative to the root) moved to length `length` from the root and at least
/// `clearance` lengths above the tangent plane of `normal` (or as high as the rest direction
/// `rest_dir`, if that is lower), keeping its direction along the skin.
pub fn constrain_tip(q: Vec3, normal: Vec3, rest_dir: Vec3, length: f32, clearance: f32) -> Vec3 {
    let len = q.length();
    let mut q = if len > 1e-6 * length {
        q * (length / len)
    } else {
        rest_dir * length
    };
    let c = clearance.min(rest_dir.dot(normal));
    let h = q.dot(normal);
    if h < c * length {
        let t = q - normal * h;
        let tl = t.length();
        if tl > 1e-6 * length {
            q = t * (length * (1.0 - c * c).max(0.0).sqrt() / tl) + normal * (c * length);
        } else {
            q = rest_dir * length;
        }
    }
    q
}

/// One fixed step of one hair.
fn substep(s: &mut HairState, input: &HairInput, frame: &SimFrame, omega: f32, t: f32) {
    let h = STEP;
    let o = s.offset();
    let force = frame.gravity + wind_at(frame, input.root, t) * WIND_DRAG;
    let k = omega * omega;
    let u1 = (s.velocity() + (force - o * k) * h) / (1.0 + 2.0 * frame.damping * omega * h);
    let o1 = o + u1 * h;
    let rest = input.rest_dir * input.length;
    let q = constrain_tip(
        rest + o1,
        input.normal,
        input.rest_dir,
        input.length,
        frame.clearance,
    );
    let o2 = q - rest;
    s.velocity = v4((o2 - o) / h, 0.0);
    s.offset = v4(o2, 0.0);
}

/// Advances one hair by one frame (see the module docs).
pub fn step_hair(s: &mut HairState, input: &HairInput, frame: &SimFrame) {
    let length = input.length;
    let tip = input.root + input.rest_dir * length;
    if !(length > 1e-6 && tip.is_finite()) {
        *s = HairState::default();
        return;
    }
    let omega = hair_frequency(frame.omega, length);
    let a = frame.advance;
    if a.reset {
        *s = HairState {
            prev_tip: v4(tip, 0.0),
            ..HairState::default()
        };
        for k in 0..SETTLE_STEPS {
            let t = frame.time - (SETTLE_STEPS - k) as f32 * STEP;
            substep(s, input, frame, omega, t);
        }
        s.velocity = [0.0; 4];
    } else {
        let mut kick = Vec3::ZERO;
        if a.frame_dt > 0.0 {
            let v = (tip - v3(s.prev_tip)) / a.frame_dt;
            if s.prev_tip[3] > 0.5 {
                kick = (v - v3(s.prev_velocity)) * frame.inertia;
            }
            s.prev_velocity = v4(v, 0.0);
            s.prev_tip = v4(tip, 1.0);
        }
        // All at once, before the frame's steps: the velocity changed about the frame's start
        // (spreading the kick over the steps delays it by half a frame and made 24 fps differ
        // from 60 by three times as much).
        s.velocity = v4(s.velocity() - kick, 0.0);
        for k in 0..a.substeps {
            let t = frame.time - (a.substeps - 1 - k) as f32 * STEP;
            substep(s, input, frame, omega, t);
        }
    }
    // Never NaN, never runaway: a broken state starts again at rest, speed is bounded.
    let (o, u) = (s.offset(), s.velocity());
    if !(o.is_finite() && u.is_finite() && v3(s.prev_velocity).is_finite()) {
        *s = HairState {
            prev_tip: v4(tip, 0.0),
            ..HairState::default()
        };
        return;
    }
    let max = MAX_SPEED * length;
    if u.length() > max {
        s.velocity = v4(u * (max / u.length()), 0.0);
    }
}

/// A fur vertex as the simulation sees it (what `dynamics.wgsl` computes from the vertex
/// buffers): `position` and unit `normal` in world units, the fur's full `length` in world
/// units times the vertex's `local_length` (colour alpha), combed by `comb` with `strength` as
/// the shells are, converted to metres at `units_per_metre`.
pub fn hair_input(
    position: Vec3,
    normal: Vec3,
    local_length: f32,
    comb: Vec3,
    strength: f32,
    length: f32,
    units_per_metre: f32,
) -> HairInput {
    let n = normal.normalize();
    HairInput {
        root: position / units_per_metre,
        normal: n,
        rest_dir: (n + comb * strength).normalize(),
        length: length * local_length / units_per_metre,
    }
}
