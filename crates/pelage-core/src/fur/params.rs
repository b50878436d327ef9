//! [`FurParams`]: every knob of the fur design tool, as plain serde data read from TOML presets.
//!
//! A preset may give only some fields (`#[serde(default)]` fills the rest from
//! [`FurParams::default`]); an unknown key is an error naming the key
//! (`#[serde(deny_unknown_fields)]`). [`FurParams::validate`] checks every field against its
//! range and reports every bad field at once, each with its name, its value and the range
//! allowed. The ranges also bound the memory a bake can ask for, so a preset with absurd sizes
//! (100 000 slices, a billion hairs) is refused before anything is allocated.
//!
//! Units. Tile space has x, y across the tile (the unit square, one tile width = 1) and z the
//! height above the surface normalised so that z = 1 is the top shell. Horizontal sizes
//! (thickness, curl radius, clump size, fin slab depth) are in tile widths; `shell_height` says
//! how tall the fur volume is in tile widths, and hair `length` is in shell heights (1 = an
//! upright hair just reaches the top shell). Angles are in degrees.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Parameters of a fur bake. See the module docs for units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FurParams {
    /// Seed of the particle system: the same seed gives byte-identical output.
    pub seed: u64,
    /// Hairs rooted in one tile.
    pub density: u32,
    /// Polyline segments per hair.
    pub segments: u32,
    /// Hair length in shell heights (1 = an upright hair reaches the top shell).
    pub length: f32,
    /// Relative random variation of length: each hair's length is scaled by 1 + j*u, u in [-1, 1).
    pub length_jitter: f32,
    /// Hair diameter at the root, in tile widths.
    pub thickness: f32,
    /// Relative random variation of thickness, as for `length_jitter`.
    pub thickness_jitter: f32,
    /// Root-to-tip taper: tip diameter = root diameter * (1 - taper).
    pub taper: f32,
    /// Angle of the hair from the surface normal at the root, degrees (0 = upright).
    pub inclination: f32,
    /// Direction of lean in the tangent plane, degrees from +x towards +y.
    pub azimuth: f32,
    /// Random spread of the root direction: half-angle of the cone it is drawn from, degrees.
    pub spread: f32,
    /// Radius of the curl helix, tile widths (0 = straight).
    pub curl_radius: f32,
    /// Turns of the curl helix along the hair's length.
    pub curl_turns: f32,
    /// How far hair tips are pulled towards their clump's centre hair (0 = none, 1 = fully).
    pub clumping: f32,
    /// Size of a clump cell, tile widths.
    pub clump_size: f32,
    /// Resistance to bending under gravity (1 = rigid, 0 = limp).
    pub stiffness: f32,
    /// Strength of gravity: a limp hair under gravity 1 bends by 90 degrees at its tip.
    pub gravity: f32,
    /// Colour at the root (linear RGB, 0..1), used by the preview.
    pub root_color: [f32; 3],
    /// Colour at the tip (linear RGB, 0..1), used by the preview.
    pub tip_color: [f32; 3],
    /// Height of the top shell in tile widths: the fur volume's z extent.
    pub shell_height: f32,
    /// Slices (shell layers) of the fur volume.
    pub slices: u32,
    /// Width of each slice in texels (a power of two).
    pub width: u32,
    /// Height of each slice in texels (a power of two).
    pub height: u32,
    /// Width of the fin texture in texels.
    pub fin_width: u32,
    /// Height of the fin texture in texels.
    pub fin_height: u32,
    /// Depth of the slab of fur, in tile widths, that the fin texture shows side-on; 0 (the
    /// default) = automatic, from the density and thickness so that about 1.5 hairs cross each
    /// fin texel column at the root (see [`crate::fur::fin::auto_depth`]). A bake's resolved
    /// parameters hold the depth used.
    pub fin_depth: f32,
    /// Size of each of the preview's two square panels, in pixels.
    pub preview_size: u32,
}

impl Default for FurParams {
    fn default() -> FurParams {
        FurParams {
            seed: 1,
            density: 40_000,
            segments: 12,
            length: 0.9,
            length_jitter: 0.2,
            thickness: 0.003,
            thickness_jitter: 0.2,
            taper: 0.7,
            inclination: 20.0,
            azimuth: 0.0,
            spread: 10.0,
            curl_radius: 0.0,
            curl_turns: 0.0,
            clumping: 0.0,
            clump_size: 0.05,
            stiffness: 0.8,
            gravity: 0.3,
            root_color: [0.25, 0.18, 0.12],
            tip_color: [0.75, 0.65, 0.5],
            shell_height: 0.08,
            slices: 16,
            width: 256,
            height: 256,
            fin_width: 256,
            fin_height: 128,
            fin_depth: 0.0,
            preview_size: 256,
        }
    }
}

/// Most hair points (density * (segments + 1)) a bake may generate: about 100 MB of geometry.
pub const MAX_HAIR_POINTS: u64 = 8_000_000;
/// Most voxels (slices * width * height) a volume may have: the bake accumulates 16 bytes each.
pub const MAX_VOXELS: u64 = 1 << 25;

/// One field outside its allowed range.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    pub field: &'static str,
    /// The value as given, formatted.
    pub value: String,
    /// The allowed range, in words.
    pub allowed: String,
}

impl fmt::Display for FieldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "`{}` = {} is out of range (allowed: {})",
            self.field, self.value, self.allowed
        )
    }
}

/// Every field of a [`FurParams`] that failed validation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid fur parameters: {}", .fields.iter().map(|e| e.to_string()).collect::<Vec<_>>().join("; "))]
pub struct InvalidParams {
    pub fields: Vec<FieldError>,
}

/// A preset that could not be read: bad TOML, a wrong type, an unknown key, or a bad value.
#[derive(Debug, thiserror::Error)]
pub enum PresetError {
    /// Not valid TOML, or a field of the wrong type or name (line, column and field in the
    /// message). Transparent: the chain of causes must not print it twice.
    #[error(transparent)]
    Toml(#[from] toml::de::Error),
    #[error(transparent)]
    Invalid(#[from] InvalidParams),
}

/// Collects range failures; each check names the field so the message can.
struct Checker(Vec<FieldError>);

impl Checker {
    fn float(&mut self, field: &'static str, v: f32, lo: f32, hi: f32) {
        // `contains` is false for NaN, so NaN is reported like any other bad value.
        if !(lo..=hi).contains(&v) {
            self.0.push(FieldError {
                field,
                value: format!("{v}"),
                allowed: format!("{lo} to {hi}"),
            });
        }
    }

    fn int(&mut self, field: &'static str, v: u32, lo: u32, hi: u32) {
        if !(lo..=hi).contains(&v) {
            self.0.push(FieldError {
                field,
                value: v.to_string(),
                allowed: format!("{lo} to {hi}"),
            });
        }
    }

    fn pow2(&mut self, field: &'static str, v: u32, lo: u32, hi: u32) {
        if !(lo..=hi).contains(&v) || !v.is_power_of_two() {
            self.0.push(FieldError {
                field,
                value: v.to_string(),
                allowed: format!("a power of two from {lo} to {hi}"),
            });
        }
    }

    fn color(&mut self, field: &'static str, c: [f32; 3]) {
        if !c.iter().all(|v| (0.0..=1.0).contains(v)) {
            self.0.push(FieldError {
                field,
                value: format!("{c:?}"),
                allowed: "three components, each 0 to 1".into(),
            });
        }
    }
}

impl FurParams {
    /// Parses a TOML preset (fields not given take their defaults) and validates it.
    pub fn from_toml_str(text: &str) -> Result<FurParams, PresetError> {
        let params: FurParams = toml::from_str(text)?;
        params.validate()?;
        Ok(params)
    }

    /// The fully resolved parameters as TOML (every field written), for the bake's folder.
    pub fn to_toml_string(&self) -> String {
        // Serialising a struct of plain numbers and fixed arrays to TOML cannot fail.
        toml::to_string(self).unwrap_or_default()
    }

    /// Checks every field against its range; the error lists each field that is out of range.
    pub fn validate(&self) -> Result<(), InvalidParams> {
        let mut c = Checker(Vec::new());
        // TOML integers are signed 64-bit: a larger seed could not be written back out.
        if self.seed > i64::MAX as u64 {
            c.0.push(FieldError {
                field: "seed",
                value: self.seed.to_string(),
                allowed: format!("0 to {}", i64::MAX),
            });
        }
        c.int("density", self.density, 1, 1_000_000);
        c.int("segments", self.segments, 1, 64);
        c.float("length", self.length, 0.01, 4.0);
        c.float("length_jitter", self.length_jitter, 0.0, 1.0);
        c.float("thickness", self.thickness, 0.0001, 0.05);
        c.float("thickness_jitter", self.thickness_jitter, 0.0, 1.0);
        c.float("taper", self.taper, 0.0, 1.0);
        c.float("inclination", self.inclination, 0.0, 90.0);
        c.float("azimuth", self.azimuth, -360.0, 360.0);
        c.float("spread", self.spread, 0.0, 90.0);
        c.float("curl_radius", self.curl_radius, 0.0, 0.1);
        c.float("curl_turns", self.curl_turns, 0.0, 32.0);
        c.float("clumping", self.clumping, 0.0, 1.0);
        c.float("clump_size", self.clump_size, 0.005, 0.5);
        c.float("stiffness", self.stiffness, 0.0, 1.0);
        c.float("gravity", self.gravity, 0.0, 1.0);
        c.color("root_color", self.root_color);
        c.color("tip_color", self.tip_color);
        c.float("shell_height", self.shell_height, 0.005, 1.0);
        c.int("slices", self.slices, 1, 64);
        c.pow2("width", self.width, 4, 4096);
        c.pow2("height", self.height, 4, 4096);
        c.int("fin_width", self.fin_width, 4, 4096);
        c.int("fin_height", self.fin_height, 4, 4096);
        if self.fin_depth != 0.0 {
            c.float("fin_depth", self.fin_depth, 0.001, 1.0);
        }
        c.int("preview_size", self.preview_size, 32, 2048);
        // Joint limits: each field may be in range and their product still absurd. Checked only
        // when the factors themselves passed, so one bad field gives one message.
        let failed = |c: &Checker, names: &[&str]| c.0.iter().any(|e| names.contains(&e.field));
        let points = u64::from(self.density) * (u64::from(self.segments) + 1);
        if points > MAX_HAIR_POINTS && !failed(&c, &["density", "segments"]) {
            c.0.push(FieldError {
                field: "density",
                value: format!(
                    "{} (x {} points per hair = {points} points)",
                    self.density,
                    self.segments + 1
                ),
                allowed: format!("density * (segments + 1) at most {MAX_HAIR_POINTS}"),
            });
        }
        let voxels = u64::from(self.slices) * u64::from(self.width) * u64::from(self.height);
        if voxels > MAX_VOXELS && !failed(&c, &["slices", "width", "height"]) {
            c.0.push(FieldError {
                field: "slices",
                value: format!(
                    "{} (x {} x {} = {voxels} voxels)",
                    self.slices, self.width, self.height
                ),
                allowed: format!("slices * width * height at most {MAX_VOXELS}"),
            });
        }
        if c.0.is_empty() {
            Ok(())
        } else {
            Err(InvalidParams { fields: c.0 })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_match_the_issue() {
        let p = FurParams::default();
        p.validate().unwrap();
        assert_eq!((p.slices, p.width, p.height), (16, 256, 256));
    }

    #[test]
    fn partial_preset_takes_defaults_for_the_rest() {
        let p = FurParams::from_toml_str("density = 500\nslices = 8\n").unwrap();
        assert_eq!(p.density, 500);
        assert_eq!(p.slices, 8);
        assert_eq!(p.width, FurParams::default().width);
    }

    #[test]
    fn unknown_key_is_an_error_naming_it() {
        let e = FurParams::from_toml_str("densty = 5\n").unwrap_err();
        assert!(matches!(e, PresetError::Toml(_)));
        assert!(e.to_string().contains("densty"), "{e}");
    }

    #[test]
    fn wrong_type_is_an_error_naming_the_key() {
        let e = FurParams::from_toml_str("length = \"long\"\n").unwrap_err();
        assert!(e.to_string().contains("length"), "{e}");
    }

    #[test]
    fn out_of_range_fields_are_named_with_value_and_range() {
        let e = FurParams::from_toml_str("slices = 100000\nlength = -1.0\n").unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("`slices` = 100000"), "{msg}");
        assert!(msg.contains("1 to 64"), "{msg}");
        assert!(msg.contains("`length` = -1"), "{msg}");
        assert!(msg.contains("0.01 to 4"), "{msg}");
        let PresetError::Invalid(inv) = e else {
            panic!("expected a range error")
        };
        assert_eq!(inv.fields.len(), 2);
    }

    #[test]
    fn absurd_sizes_are_rejected_not_allocated() {
        let p = FurParams {
            density: 1_000_000_000,
            ..FurParams::default()
        };
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.contains("`density` = 1000000000") && msg.contains("1 to 1000000"),
            "{msg}"
        );
        // Each in range, the product not.
        let p = FurParams {
            slices: 64,
            width: 4096,
            height: 4096,
            ..FurParams::default()
        };
        let msg = p.validate().unwrap_err().to_string();
        assert!(msg.contains("slices * width * height"), "{msg}");
        let p = FurParams {
            density: 1_000_000,
            segments: 64,
            ..FurParams::default()
        };
        assert!(
            p.validate()
                .unwrap_err()
                .to_string()
                .contains("density * (segments + 1)")
        );
    }

    #[test]
    fn nan_and_non_power_of_two_are_rejected() {
        let p = FurParams {
            taper: f32::NAN,
            width: 100,
            ..FurParams::default()
        };
        let msg = p.validate().unwrap_err().to_string();
        assert!(msg.contains("`taper` = NaN"), "{msg}");
        assert!(
            msg.contains("`width` = 100") && msg.contains("power of two"),
            "{msg}"
        );
        let e = FurParams::from_toml_str("root_color = [0.5, 2.0, 0.1]\n").unwrap_err();
        assert!(e.to_string().contains("root_color"), "{e}");
    }

    #[test]
    fn resolved_params_round_trip_through_toml() {
        let p = FurParams {
            seed: 99,
            curl_turns: 3.5,
            azimuth: -45.0,
            root_color: [0.1, 0.2, 0.3],
            ..FurParams::default()
        };
        let text = p.to_toml_string();
        assert!(text.contains("curl_turns"), "{text}");
        assert_eq!(FurParams::from_toml_str(&text).unwrap(), p);
    }
}
