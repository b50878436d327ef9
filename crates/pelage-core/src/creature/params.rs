//! [`CreatureParams`]: the knobs of the procedural creature (seed, mesh detail, proportions,
//! clip frame rate), read from TOML/JSON through serde and checked by
//! [`CreatureParams::validate`] with messages that name the field, its value and the range.

use serde::{Deserialize, Serialize};

/// Shape and sampling parameters of the built-in creature. Proportions are multipliers of the
/// default wolf (1.0 each); `size` scales everything (shoulder height is about 0.8 x size
/// metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CreatureParams {
    /// Seeds the small per-creature variations (proportion jitter of a few percent, coat
    /// pattern). Same seed and parameters, same model, bit for bit.
    pub seed: u64,
    /// Mesh density: about 20,000 x detail^2 triangles.
    pub detail: f32,
    /// Overall scale.
    pub size: f32,
    /// Body (torso) length multiplier.
    pub body_length: f32,
    /// Leg length multiplier.
    pub leg_length: f32,
    /// Neck length multiplier.
    pub neck_length: f32,
    /// Snout length multiplier.
    pub snout_length: f32,
    /// Tail length multiplier.
    pub tail_length: f32,
    /// Ear size multiplier.
    pub ear_size: f32,
    /// Thickness of torso, neck and limbs.
    pub girth: f32,
    /// Key frames per second of the clips.
    pub fps: u32,
    /// Whether `walk` and `trot` move the root along +Z (the clip then no longer loops in
    /// place: its root translation grows by one stride per cycle).
    pub root_motion: bool,
}

impl Default for CreatureParams {
    fn default() -> Self {
        CreatureParams {
            seed: 0,
            detail: 1.0,
            size: 1.0,
            body_length: 1.0,
            leg_length: 1.0,
            neck_length: 1.0,
            snout_length: 1.0,
            tail_length: 1.0,
            ear_size: 1.0,
            girth: 1.0,
            fps: 30,
            root_motion: false,
        }
    }
}

/// A parameter outside its range.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
#[error("creature parameter `{field}` = {value} is outside its range {range}")]
pub struct ParamError {
    /// The field's name.
    pub field: &'static str,
    /// The value as given, formatted.
    pub value: String,
    /// The allowed range, in words.
    pub range: &'static str,
}

impl CreatureParams {
    /// Triangles of the skin at `detail` 1.
    pub const BASE_TRIANGLES: f32 = 20_000.0;

    /// Checks every field against its range (non-finite values fail too).
    pub fn validate(&self) -> Result<(), ParamError> {
        let check = |field: &'static str, value: f32, lo: f32, hi: f32, range: &'static str| {
            if value.is_finite() && (lo..=hi).contains(&value) {
                Ok(())
            } else {
                Err(ParamError {
                    field,
                    value: value.to_string(),
                    range,
                })
            }
        };
        check("detail", self.detail, 0.25, 3.0, "0.25..=3")?;
        check("size", self.size, 0.01, 100.0, "0.01..=100")?;
        check("body_length", self.body_length, 0.6, 1.6, "0.6..=1.6")?;
        check("leg_length", self.leg_length, 0.6, 1.5, "0.6..=1.5")?;
        check("neck_length", self.neck_length, 0.5, 1.5, "0.5..=1.5")?;
        check("snout_length", self.snout_length, 0.5, 1.6, "0.5..=1.6")?;
        check("tail_length", self.tail_length, 0.3, 1.6, "0.3..=1.6")?;
        check("ear_size", self.ear_size, 0.5, 1.6, "0.5..=1.6")?;
        check("girth", self.girth, 0.7, 1.4, "0.7..=1.4")?;
        if !(10..=120).contains(&self.fps) {
            return Err(ParamError {
                field: "fps",
                value: self.fps.to_string(),
                range: "10..=120",
            });
        }
        Ok(())
    }

    /// The triangle count aimed at.
    pub fn target_triangles(&self) -> f32 {
        Self::BASE_TRIANGLES * self.detail * self.detail
    }
}
