//! [`FurParams`]: every knob of the fur design tool, as plain serde data read from TOML presets.
//!
//! A preset may give only some fields (`#[serde(default)]` fills the rest from
//! [`FurParams::default`]); an unknown key is an error naming the key
//! (`#[serde(deny_unknown_fields)]`). [`FurParams::validate`] checks every field against its
//! range in [`FurParams::FIELDS`] (the one table of ranges) and reports every bad field at once, each with its name, its value and the range
//! allowed. The ranges also bound the memory a bake can ask for, so a preset with absurd sizes
//! (100 000 slices, a billion hairs) is refused before anything is allocated.
//!
//! Units. Tile space has x, y across the tile (the unit square, one tile width = 1) and z the
//! height above the surface normalised so that z = 1 is the top shell. Horizontal sizes
//! (thickness, curl radius, clump size, fin slab depth) are in tile widths; `shell_height` says
//! how tall the fur volume is in tile widths, and hair `length` is in shell heights (1 = an
//! upright hair just reaches the top shell). Angles are in degrees.

use crate::field_table::{FieldSpec, Hint, Notation, Rule, field};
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
    /// The field's name.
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
    /// Every field outside its range.
    pub fields: Vec<FieldError>,
}

/// A preset that could not be read: bad TOML, a wrong type, an unknown key, or a bad value.
#[derive(Debug, thiserror::Error)]
pub enum PresetError {
    /// Not valid TOML, or a field of the wrong type or name (line, column and field in the
    /// message). Transparent: the chain of causes must not print it twice.
    #[error(transparent)]
    Toml(#[from] toml::de::Error),
    /// The parameters were read but some are out of range.
    #[error(transparent)]
    Invalid(#[from] InvalidParams),
}

impl FurParams {
    /// A small, fast bake for tests and previews: 2000 hairs (thicker than the default, so the
    /// sparse fur still covers the slices) in 4 slices of 64 x 64, a 64 x 32 fin texture and a
    /// 64-pixel preview; everything else as [`FurParams::default`]. A bake of it takes a few
    /// milliseconds even in a debug build.
    pub fn small() -> FurParams {
        FurParams {
            density: 2000,
            thickness: 0.006,
            slices: 4,
            width: 64,
            height: 64,
            fin_width: 64,
            fin_height: 32,
            preview_size: 64,
            ..FurParams::default()
        }
    }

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

    /// Every field with its label, range and editing hints, in the order of the struct: the
    /// one place the ranges are written ([`validate`](Self::validate) and the viewer's panel
    /// read them from here). The limits on products of fields are in `validate`.
    pub const FIELDS: &'static [FieldSpec<FurParams>] = &[
        // TOML integers are signed 64-bit: a larger seed could not be written back out.
        FieldSpec::int(field!(FurParams: U64 seed), "seed", 0, i64::MAX as u64).hint(Hint::Drag),
        FieldSpec::int(
            field!(FurParams: U32 density),
            "density (hairs/tile)",
            1,
            1_000_000,
        )
        .log()
        .section("Hairs"),
        FieldSpec::int(field!(FurParams: U32 segments), "segments", 1, 64),
        FieldSpec::float(field!(FurParams: F32 length), "length", 0.01, 4.0),
        FieldSpec::float(
            field!(FurParams: F32 length_jitter),
            "length jitter",
            0.0,
            1.0,
        ),
        FieldSpec::float(field!(FurParams: F32 thickness), "thickness", 0.0001, 0.05).log(),
        FieldSpec::float(
            field!(FurParams: F32 thickness_jitter),
            "thickness jitter",
            0.0,
            1.0,
        ),
        FieldSpec::float(field!(FurParams: F32 taper), "taper", 0.0, 1.0),
        FieldSpec::float(
            field!(FurParams: F32 inclination),
            "inclination (deg)",
            0.0,
            90.0,
        )
        .section("Direction"),
        FieldSpec::float(
            field!(FurParams: F32 azimuth),
            "azimuth (deg)",
            -360.0,
            360.0,
        ),
        FieldSpec::float(field!(FurParams: F32 spread), "spread (deg)", 0.0, 90.0),
        FieldSpec::float(
            field!(FurParams: F32 curl_radius),
            "curliness (curl radius)",
            0.0,
            0.1,
        )
        .section("Shape"),
        FieldSpec::float(field!(FurParams: F32 curl_turns), "curl turns", 0.0, 32.0),
        FieldSpec::float(field!(FurParams: F32 clumping), "clumping", 0.0, 1.0),
        FieldSpec::float(field!(FurParams: F32 clump_size), "clump size", 0.005, 0.5).log(),
        FieldSpec::float(field!(FurParams: F32 stiffness), "stiffness", 0.0, 1.0),
        FieldSpec::float(field!(FurParams: F32 gravity), "gravity", 0.0, 1.0),
        FieldSpec::float(field!(FurParams: Vec3 root_color), "root colour", 0.0, 1.0)
            .hint(Hint::Color),
        FieldSpec::float(field!(FurParams: Vec3 tip_color), "tip colour", 0.0, 1.0)
            .hint(Hint::Color),
        FieldSpec::float(
            field!(FurParams: F32 shell_height),
            "shell height",
            0.005,
            1.0,
        )
        .log()
        .section("Volume"),
        FieldSpec::int(field!(FurParams: U32 slices), "slices", 1, 64),
        FieldSpec::int(field!(FurParams: U32 width), "width", 4, 4096).rule(Rule::PowerOfTwo),
        FieldSpec::int(field!(FurParams: U32 height), "height", 4, 4096).rule(Rule::PowerOfTwo),
        FieldSpec::int(field!(FurParams: U32 fin_width), "fin width", 4, 4096).log(),
        FieldSpec::int(field!(FurParams: U32 fin_height), "fin height", 4, 4096).log(),
        FieldSpec::float(field!(FurParams: F32 fin_depth), "fin depth", 0.001, 1.0)
            .log()
            .rule(Rule::ZeroIsAuto { manual: 0.05 }),
        FieldSpec::int(
            field!(FurParams: U32 preview_size),
            "preview size",
            32,
            2048,
        )
        .log(),
    ];

    /// Checks every field against [`FurParams::FIELDS`], then the limits on products of
    /// fields; the error lists each field that is out of range.
    pub fn validate(&self) -> Result<(), InvalidParams> {
        let mut errors: Vec<FieldError> = Self::FIELDS
            .iter()
            .filter_map(|spec| {
                let value = spec.check(self).err()?;
                Some(FieldError {
                    field: spec.name,
                    value: value.to_string(),
                    allowed: spec.range_text(Notation::Words),
                })
            })
            .collect();
        // Joint limits: each field may be in range and their product still absurd. Checked only
        // when the factors themselves passed, so one bad field gives one message.
        let failed =
            |errors: &[FieldError], names: &[&str]| errors.iter().any(|e| names.contains(&e.field));
        let points = u64::from(self.density) * (u64::from(self.segments) + 1);
        if points > MAX_HAIR_POINTS && !failed(&errors, &["density", "segments"]) {
            errors.push(FieldError {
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
        if voxels > MAX_VOXELS && !failed(&errors, &["slices", "width", "height"]) {
            errors.push(FieldError {
                field: "slices",
                value: format!(
                    "{} (x {} x {} = {voxels} voxels)",
                    self.slices, self.width, self.height
                ),
                allowed: format!("slices * width * height at most {MAX_VOXELS}"),
            });
        }
        if errors.is_empty() {
            Ok(())
        } else {
            Err(InvalidParams { fields: errors })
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

    /// The serialised keys of a default `FurParams`: its fields, as serde sees them.
    fn keys() -> Vec<String> {
        let table: toml::Table = toml::from_str(&FurParams::default().to_toml_string()).unwrap();
        table.keys().cloned().collect()
    }

    #[test]
    fn the_table_lists_every_field_once_and_the_defaults_are_in_range() {
        let keys = keys();
        assert_eq!(keys.len(), 27, "{keys:?}");
        for p in [FurParams::default(), FurParams::small()] {
            let problems = crate::field_table::audit(FurParams::FIELDS, &keys, &p);
            assert!(problems.is_empty(), "{problems:#?}");
            p.validate().unwrap();
        }
    }

    #[test]
    fn every_fields_error_gives_the_tables_range() {
        // Each numeric field set past its maximum is refused alone, with the table's range in
        // the message (the joint limits do not fire on a field that failed by itself).
        use crate::field_table::{Range, Value};
        for spec in FurParams::FIELDS {
            let mut p = FurParams::default();
            let value = match (spec.range, spec.get(&p)) {
                (Range::Int { max, .. }, _) => Value::Int(max + 1),
                (Range::Float { max, .. }, Value::Vec3(_)) => Value::Vec3([0.0, max + 1.0, 0.0]),
                (Range::Float { max, .. }, _) => Value::Float(max + 1.0),
                (Range::Any, _) => continue,
            };
            assert!(spec.set(&mut p, value), "{}", spec.name);
            let e = p.validate().unwrap_err();
            assert_eq!(e.fields.len(), 1, "{}: {e}", spec.name);
            let want = format!(
                "`{}` = {value} is out of range (allowed: {})",
                spec.name,
                spec.range_text(crate::field_table::Notation::Words)
            );
            assert_eq!(e.fields[0].to_string(), want);
        }
    }

    #[test]
    fn fin_depth_is_automatic_at_zero_else_in_range() {
        for (depth, ok) in [
            (0.0, true),
            (0.0005, false),
            (0.001, true),
            (1.0, true),
            (2.0, false),
        ] {
            let p = FurParams {
                fin_depth: depth,
                ..FurParams::default()
            };
            assert_eq!(p.validate().is_ok(), ok, "fin_depth {depth}");
        }
        let e = FurParams {
            fin_depth: -1.0,
            ..FurParams::default()
        }
        .validate()
        .unwrap_err();
        assert!(
            e.to_string().contains(
                "`fin_depth` = -1 is out of range (allowed: 0 (automatic) or 0.001 to 1)"
            ),
            "{e}"
        );
    }
}
