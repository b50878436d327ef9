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
    /// Head size multiplier (skull, muzzle and ears together).
    pub head_size: f32,
    /// Depth of the ribcage and brisket (a wolf's deep chest is 1).
    pub chest_depth: f32,
    /// Thickness of the waist behind the ribs (smaller is a more tucked-up belly).
    pub waist: f32,
    /// How bushy the tail is: its thickness and fur length.
    pub tail_bush: f32,
    /// Length of the ruff: the longer fur of the neck, throat and shoulders.
    pub ruff: f32,
    /// How pointed the ears are (1 a wolf's; smaller is rounder, as a bear's).
    pub ear_point: f32,
    /// Colours of the coat's regions (linear RGB).
    pub coat: Coat,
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
            head_size: 1.0,
            chest_depth: 1.0,
            waist: 1.0,
            tail_bush: 1.0,
            ruff: 1.0,
            ear_point: 1.0,
            coat: Coat::default(),
            fps: 30,
            root_motion: false,
        }
    }
}

/// The coat's colours by region, linear RGB each channel in 0..=1: a wolf's by default (a
/// dark saddle over grey-buff flanks, cream belly and throat, tawny legs, a darker mask and ear
/// backs, a black tail tip). The regions blend smoothly into each other.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Coat {
    /// The back and the top of the neck (the saddle).
    pub saddle: [f32; 3],
    /// The flanks, shoulders and haunches.
    pub flank: [f32; 3],
    /// Belly, throat, chest, inner legs, cheeks and the inside of the ears.
    pub belly: [f32; 3],
    /// The outside of the lower legs.
    pub legs: [f32; 3],
    /// The paws.
    pub paws: [f32; 3],
    /// The forehead, around the eyes and the top of the muzzle.
    pub mask: [f32; 3],
    /// The backs of the ears.
    pub ear_backs: [f32; 3],
    /// The last third of the tail.
    pub tail_tip: [f32; 3],
}

impl Default for Coat {
    fn default() -> Self {
        Coat {
            saddle: [0.06, 0.058, 0.055],
            flank: [0.34, 0.33, 0.31],
            belly: [0.72, 0.71, 0.68],
            legs: [0.44, 0.39, 0.31],
            paws: [0.5, 0.47, 0.42],
            mask: [0.1, 0.095, 0.09],
            ear_backs: [0.09, 0.08, 0.07],
            tail_tip: [0.02, 0.02, 0.02],
        }
    }
}

impl Coat {
    fn validate(&self) -> Result<(), ParamError> {
        let fields = [
            ("coat.saddle", self.saddle),
            ("coat.flank", self.flank),
            ("coat.belly", self.belly),
            ("coat.legs", self.legs),
            ("coat.paws", self.paws),
            ("coat.mask", self.mask),
            ("coat.ear_backs", self.ear_backs),
            ("coat.tail_tip", self.tail_tip),
        ];
        for (field, c) in fields {
            if !c.iter().all(|x| x.is_finite() && (0.0..=1.0).contains(x)) {
                return Err(ParamError {
                    field,
                    value: format!("{c:?}"),
                    range: "0..=1 per channel",
                });
            }
        }
        Ok(())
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
        check("head_size", self.head_size, 0.6, 1.6, "0.6..=1.6")?;
        check("chest_depth", self.chest_depth, 0.6, 1.6, "0.6..=1.6")?;
        check("waist", self.waist, 0.6, 1.5, "0.6..=1.5")?;
        check("tail_bush", self.tail_bush, 0.5, 2.0, "0.5..=2")?;
        check("ruff", self.ruff, 0.3, 2.0, "0.3..=2")?;
        check("ear_point", self.ear_point, 0.3, 1.5, "0.3..=1.5")?;
        self.coat.validate()?;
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
