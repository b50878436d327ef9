//! Fur dynamics: every fur vertex's hair tip is a damped spring toward its rest direction,
//! pushed by the motion of its root (inertia), gravity and wind, and kept above the skin.
//!
//! This module is the specification of the GPU simulation (`pelage-render`'s `DynamicsPass`,
//! `dynamics.wgsl`), written so that the two run the same arithmetic in the same order:
//! [`FurDynamics`] (the `[dynamics]` table of a fur preset, validated from one field table),
//! [`SimClock`] (fixed sub-steps, resets on jumps in time), [`step_hair`] (one hair, one frame)
//! and [`wind_at`] (gusts and turbulence). The shells, fins (and any later representation) bend
//! along the curve `root + d L h + o h^2` from the fixed root (rest direction `d`, length `L`,
//! height `h` in 0..1) to the simulated tip offset `o`, so the root never moves.
//!
//! Units: the simulation works in metres and seconds. Models come in any unit (the Khronos Fox
//! is about 150 units long), so the caller gives the world units per metre; pelage's CLI takes
//! it from the subject's size ([`FurDynamics::body_size`]), as it takes the fur length.
//! Must not depend on any GPU or file crate.

pub mod noise;
mod step;
#[cfg(test)]
mod tests;

pub use noise::{noise1, noise3};
pub use step::{
    HairInput, HairState, MAX_OMEGA, SimFrame, constrain_tip, hair_frequency, hair_input,
    step_hair, wind_at,
};

use crate::field_table::{FieldSpec, Hint, Notation, field};
use serde::{Deserialize, Serialize};

/// The fixed simulation step, seconds: 120 Hz, so 24, 30 and 60 fps take whole numbers of steps.
pub const STEP: f32 = 1.0 / 120.0;
/// Most sub-steps one frame may take (a quarter of a second); a longer gap is a jump.
pub const MAX_SUBSTEPS: u32 = 30;
/// Sub-steps run after a reset to settle the fur under gravity and the wind of that moment
/// (half a second, without inertia), so a reset never shows fur springing up.
pub const SETTLE_STEPS: u32 = 60;
/// Length of the hair that [`FurDynamics::stiffness`] is the natural frequency of, metres.
pub const REFERENCE_LENGTH: f32 = 0.05;
/// Acceleration of a hair per metre per second of wind, 1/s (linear drag).
pub const WIND_DRAG: f32 = 3.0;
/// Standard gravity, m/s^2, along -Y.
pub const GRAVITY: f32 = 9.81;

/// How fur moves: the `[dynamics]` table of a fur preset. Every field has a default and a
/// validated range, written once in [`FurDynamics::FIELDS`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FurDynamics {
    /// Simulate at all (off: the fur is frozen to the skin).
    pub enabled: bool,
    /// Natural frequency of a 5 cm hair, Hz. Shorter hairs are stiffer (frequency goes as
    /// 1 / length), so long fur swings slower and droops more.
    pub stiffness: f32,
    /// Damping ratio (1 = critical: no overshoot; 0.3 overshoots by about a third).
    pub damping: f32,
    /// Scale on gravity (9.81 m/s^2 down -Y).
    pub gravity: f32,
    /// Scale on the inertia of the root's motion (0 = the fur ignores how the body moves).
    pub inertia: f32,
    /// Wind velocity, m/s, world space (strength = its length).
    pub wind: [f32; 3],
    /// Gusts: relative variation of the wind's strength in time, travelling downwind.
    pub gust: f32,
    /// Turbulence: relative variation of the wind's direction and strength in space and time.
    pub turbulence: f32,
    /// How far above its own skin's tangent plane a tip stays, in hair lengths (0 = the plane).
    pub clearance: f32,
    /// The subject's size in metres (the diagonal of its bounds): sets the world's scale for
    /// gravity, wind and stiffness where a model's units are not metres.
    pub body_size: f32,
    /// Seconds simulated before the first frame of a render, so that it shows settled,
    /// moving fur.
    pub preroll: f32,
}

impl Default for FurDynamics {
    fn default() -> Self {
        FurDynamics {
            enabled: false,
            stiffness: 4.0,
            damping: 0.3,
            gravity: 1.0,
            inertia: 1.0,
            wind: [0.0; 3],
            gust: 0.4,
            turbulence: 0.3,
            clearance: 0.2,
            body_size: 1.2,
            preroll: 1.0,
        }
    }
}

/// A dynamics field out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("fur dynamics: {field} = {value} is out of range {range}")]
pub struct DynamicsError {
    /// The field's name.
    pub field: &'static str,
    /// The value as given, formatted.
    pub value: String,
    /// The allowed range, from [`FurDynamics::FIELDS`].
    pub range: String,
}

impl FurDynamics {
    /// Every field with its label and range, in the viewer's order.
    pub const FIELDS: &'static [FieldSpec<FurDynamics>] = &[
        FieldSpec::flag(field!(FurDynamics: Bool enabled), "simulate").section("Dynamics"),
        FieldSpec::float(
            field!(FurDynamics: F32 stiffness),
            "stiffness (Hz at 5 cm)",
            0.2,
            50.0,
        )
        .log(),
        FieldSpec::float(field!(FurDynamics: F32 damping), "damping ratio", 0.0, 4.0),
        FieldSpec::float(field!(FurDynamics: F32 gravity), "gravity", 0.0, 10.0),
        FieldSpec::float(field!(FurDynamics: F32 inertia), "inertia", 0.0, 10.0),
        FieldSpec::float(field!(FurDynamics: Vec3 wind), "wind (m/s)", -50.0, 50.0)
            .hint(Hint::Drag)
            .step(0.05),
        FieldSpec::float(field!(FurDynamics: F32 gust), "gusts", 0.0, 2.0),
        FieldSpec::float(field!(FurDynamics: F32 turbulence), "turbulence", 0.0, 2.0),
        FieldSpec::float(
            field!(FurDynamics: F32 clearance),
            "clearance (lengths)",
            0.0,
            0.9,
        ),
        FieldSpec::float(
            field!(FurDynamics: F32 body_size),
            "body size (m)",
            0.01,
            100.0,
        )
        .log(),
        FieldSpec::float(field!(FurDynamics: F32 preroll), "pre-roll (s)", 0.0, 10.0),
    ];

    /// Checks every field against [`FurDynamics::FIELDS`]; the error names the first bad field,
    /// its value and its range.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        match crate::field_table::first_out_of_range(Self::FIELDS, self, Notation::Interval) {
            Some((field, value, range)) => Err(DynamicsError {
                field,
                value,
                range,
            }),
            None => Ok(()),
        }
    }

    /// Angular natural frequency of a [`REFERENCE_LENGTH`] hair, rad/s.
    pub fn omega(&self) -> f32 {
        std::f32::consts::TAU * self.stiffness
    }
}

/// What one frame of simulation does, as [`SimClock::advance`] decides it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Advance {
    /// Seconds since the previous frame (0 after a reset): the roots' velocity is their motion
    /// over it.
    pub frame_dt: f32,
    /// Fixed steps of [`STEP`] to take.
    pub substeps: u32,
    /// Start again from rest (settled by [`SETTLE_STEPS`]): the first frame, or a jump.
    pub reset: bool,
}

/// The simulation's clock: fixed steps of [`STEP`] from an accumulator, so that the motion does
/// not depend on the frame rate, and a reset where time jumps (backwards, or forward by more
/// than [`MAX_SUBSTEPS`] steps: a lone frame, a cut, a clip change).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimClock {
    last: Option<f64>,
    accumulated: f64,
}

impl SimClock {
    /// A clock whose first frame resets.
    pub fn new() -> SimClock {
        SimClock::default()
    }

    /// Makes the next frame reset.
    pub fn reset(&mut self) {
        *self = SimClock::default();
    }

    /// Advances to scene time `time` (seconds) and says what the frame simulates.
    pub fn advance(&mut self, time: f64) -> Advance {
        let reset = Advance {
            frame_dt: 0.0,
            substeps: 0,
            reset: true,
        };
        let Some(last) = self.last.filter(|_| time.is_finite()) else {
            self.last = time.is_finite().then_some(time);
            self.accumulated = 0.0;
            return reset;
        };
        let dt = time - last;
        let h = f64::from(STEP);
        if !(0.0..=h * f64::from(MAX_SUBSTEPS) + 1e-9).contains(&dt) {
            self.last = Some(time);
            self.accumulated = 0.0;
            return reset;
        }
        self.last = Some(time);
        self.accumulated += dt;
        // A hair under one step's rounding counts as a whole step: 1/30 s is 4 steps exactly.
        let n = ((self.accumulated / h) + 1e-6).floor().max(0.0);
        self.accumulated = (self.accumulated - n * h).max(0.0);
        Advance {
            frame_dt: dt as f32,
            substeps: n as u32,
            reset: false,
        }
    }

    /// The time of the last frame, if any.
    pub fn last(&self) -> Option<f64> {
        self.last
    }
}

/// The times at which to simulate (without drawing) before drawing a frame at `time`, so that it
/// shows settled, motion-correct fur: `preroll` seconds before it at `fps`, ending one frame
/// before `time` (empty when `preroll` is 0).
pub fn preroll_times(time: f32, preroll: f32, fps: f32) -> Vec<f32> {
    if !(preroll > 0.0 && fps > 0.0 && time.is_finite()) {
        return Vec::new();
    }
    let n = (preroll * fps).ceil().min(10_000.0) as u32;
    (0..n).map(|i| time - (n - i) as f32 / fps).collect()
}

/// The CPU reference of a whole fur: one [`HairState`] per vertex, stepped with [`step_hair`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CpuFurSim {
    /// One state per vertex.
    pub hairs: Vec<HairState>,
    /// The clock.
    pub clock: SimClock,
}

impl CpuFurSim {
    /// State for `n` hairs, resetting on its first frame.
    pub fn new(n: usize) -> CpuFurSim {
        CpuFurSim {
            hairs: vec![HairState::default(); n],
            clock: SimClock::new(),
        }
    }

    /// Advances every hair to `time` with this frame's inputs (one per hair, metres).
    pub fn step(&mut self, params: &FurDynamics, time: f64, inputs: &[HairInput]) {
        let a = self.clock.advance(time);
        let frame = SimFrame::new(params, a, time as f32);
        for (s, input) in self.hairs.iter_mut().zip(inputs) {
            step_hair(s, input, &frame);
        }
    }
}

#[cfg(test)]
mod params_tests {
    use super::*;

    #[test]
    fn defaults_validate_and_the_table_lists_every_field() {
        let d = FurDynamics::default();
        d.validate().unwrap();
        let text = toml::to_string(&d).unwrap();
        let table: toml::Table = toml::from_str(&text).unwrap();
        let keys: Vec<String> = table.keys().cloned().collect();
        assert_eq!(keys.len(), FurDynamics::FIELDS.len());
        let problems = crate::field_table::audit(FurDynamics::FIELDS, &keys, &d);
        assert!(problems.is_empty(), "{problems:#?}");
    }

    #[test]
    fn out_of_range_values_name_the_field_and_range() {
        let e = FurDynamics {
            stiffness: 0.0,
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "fur dynamics: stiffness = 0 is out of range 0.2..=50"
        );
        let e = FurDynamics {
            wind: [0.0, f32::NAN, 0.0],
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.field, "wind");
        let e: Result<FurDynamics, _> = toml::from_str("stifness = 3");
        assert!(e.unwrap_err().to_string().contains("stifness"));
    }

    #[test]
    fn the_clock_takes_whole_steps_and_resets_on_jumps() {
        for fps in [24.0f64, 30.0, 60.0] {
            let mut c = SimClock::new();
            assert!(c.advance(0.0).reset);
            let mut total = 0;
            for f in 1..=(fps as u32) {
                let a = c.advance(f64::from(f) / fps);
                assert!(!a.reset);
                total += a.substeps;
            }
            // One second is 120 steps at every frame rate.
            assert_eq!(total, 120, "{fps} fps");
        }
        let mut c = SimClock::new();
        c.advance(1.0);
        assert!(c.advance(0.5).reset, "backwards");
        assert!(c.advance(5.0).reset, "a jump forward");
        assert!(!c.advance(5.1).reset);
        let a = c.advance(5.1);
        assert_eq!((a.substeps, a.frame_dt), (0, 0.0), "the same time again");
        assert!(c.advance(f64::NAN).reset);
    }

    #[test]
    fn preroll_ends_one_frame_before_the_time() {
        let t = preroll_times(5.0, 1.0, 30.0);
        assert_eq!(t.len(), 30);
        assert!((t[29] - (5.0 - 1.0 / 30.0)).abs() < 1e-5);
        assert!((t[0] - 4.0).abs() < 1e-5);
        assert!(preroll_times(5.0, 0.0, 30.0).is_empty());
    }
}
