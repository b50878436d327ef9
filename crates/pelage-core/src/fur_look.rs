//! How fur is drawn on a character: the render-side knobs of shell-and-fin fur, as opposed to
//! [`crate::fur::FurParams`], which describe the hairs baked into the volume. A fur preset (TOML)
//! names a bake and gives a `FurLook`; every field has a default and a validated range.

use serde::{Deserialize, Serialize};

/// Render-side fur parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FurLook {
    /// Number of shells (1..=64). Wolfman drew 8; NVIDIA's 2007 sample 15-16.
    pub shells: u32,
    /// Fur length as a fraction of the character's bounding-box diagonal.
    pub length: f32,
    /// How many times the fur volume tiles across the mesh UV range 0..1.
    pub tiling: f32,
    /// Comb direction in model space; bends the shell offset: normalize(N + strength * comb).
    pub comb: [f32; 3],
    pub comb_strength: f32,
    /// Shell spacing exponent: shell k of N sits at height ((k+1)/N)^spacing; 1 = even,
    /// below 1 packs shells toward the tips.
    pub spacing: f32,
    /// Darkening of the innermost shell; rises linearly to 1 at the tips (0.8 in the 2007 sample).
    pub root_darkening: f32,
    /// Multiplies the volume's density (alpha).
    pub density: f32,
    /// Tint multiplied with the fur colour (linear RGB).
    pub tint: [f32; 3],
    /// Kajiya-Kay coefficients: ambient, diffuse, specular, exponent.
    pub ka: f32,
    pub kd: f32,
    pub ks: f32,
    pub exponent: f32,
    /// Draw silhouette fins.
    pub fins: bool,
    /// Fin opacity at a full silhouette.
    pub fin_opacity: f32,
    /// |N.V| at which fins have faded to nothing (0.25 in the 2007 sample).
    pub fin_fade: f32,
    /// Alpha-to-coverage for the shells instead of blending.
    pub alpha_to_coverage: bool,
}

impl Default for FurLook {
    fn default() -> Self {
        FurLook {
            shells: 16,
            length: 0.03,
            tiling: 10.0,
            comb: [0.0, -1.0, 0.0],
            comb_strength: 0.0,
            spacing: 1.0,
            root_darkening: 0.8,
            density: 1.0,
            tint: [1.0, 1.0, 1.0],
            ka: crate::hair_lighting::KA,
            kd: crate::hair_lighting::KD,
            ks: crate::hair_lighting::KS,
            exponent: crate::hair_lighting::EXPONENT,
            fins: true,
            fin_opacity: 1.0,
            fin_fade: 0.25,
            alpha_to_coverage: false,
        }
    }
}

/// A field out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("fur look: {field} = {value} is out of range {range}")]
pub struct LookError {
    pub field: &'static str,
    pub value: String,
    pub range: &'static str,
}

fn check(
    field: &'static str,
    v: f32,
    lo: f32,
    hi: f32,
    range: &'static str,
) -> Result<(), LookError> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(LookError {
            field,
            value: v.to_string(),
            range,
        })
    }
}

impl FurLook {
    pub const MAX_SHELLS: u32 = 64;

    pub fn validate(&self) -> Result<(), LookError> {
        if !(1..=Self::MAX_SHELLS).contains(&self.shells) {
            return Err(LookError {
                field: "shells",
                value: self.shells.to_string(),
                range: "1..=64",
            });
        }
        check("length", self.length, 0.0, 1.0, "0..=1")?;
        check("tiling", self.tiling, 0.01, 1000.0, "0.01..=1000")?;
        for c in self.comb {
            check("comb", c, -100.0, 100.0, "-100..=100 per component")?;
        }
        check("comb_strength", self.comb_strength, 0.0, 10.0, "0..=10")?;
        check("spacing", self.spacing, 0.1, 10.0, "0.1..=10")?;
        check("root_darkening", self.root_darkening, 0.0, 1.0, "0..=1")?;
        check("density", self.density, 0.0, 10.0, "0..=10")?;
        for c in self.tint {
            check("tint", c, 0.0, 10.0, "0..=10 per channel")?;
        }
        check("ka", self.ka, 0.0, 10.0, "0..=10")?;
        check("kd", self.kd, 0.0, 10.0, "0..=10")?;
        check("ks", self.ks, 0.0, 10.0, "0..=10")?;
        check("exponent", self.exponent, 1.0, 1000.0, "1..=1000")?;
        check("fin_opacity", self.fin_opacity, 0.0, 1.0, "0..=1")?;
        check("fin_fade", self.fin_fade, 0.01, 1.0, "0.01..=1")?;
        Ok(())
    }

    /// Height of shell `k` (0-based) of `self.shells`, in 0..=1 of the fur length.
    pub fn shell_height(&self, k: u32) -> f32 {
        ((k + 1) as f32 / self.shells as f32).powf(self.spacing)
    }

    /// The inner-layer darkening factor of shell `k`: `root_darkening` at the root, 1 at the tip.
    pub fn shell_shade(&self, k: u32) -> f32 {
        let h = self.shell_height(k);
        self.root_darkening + (1.0 - self.root_darkening) * h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_shells_rise_to_the_tip() {
        let l = FurLook::default();
        l.validate().unwrap();
        assert!((l.shell_height(l.shells - 1) - 1.0).abs() < 1e-6);
        for k in 1..l.shells {
            assert!(l.shell_height(k) > l.shell_height(k - 1));
            assert!(l.shell_shade(k) > l.shell_shade(k - 1));
        }
        assert!(l.shell_shade(0) < 0.82 && l.shell_shade(0) >= 0.8);
    }

    #[test]
    fn spacing_below_one_packs_shells_toward_the_tips() {
        let l = FurLook {
            spacing: 0.5,
            ..Default::default()
        };
        let gap_root = l.shell_height(1) - l.shell_height(0);
        let gap_tip = l.shell_height(15) - l.shell_height(14);
        assert!(gap_tip < gap_root);
    }

    #[test]
    fn bad_values_name_the_field_and_range() {
        let e = FurLook {
            shells: 65,
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "fur look: shells = 65 is out of range 1..=64"
        );
        let e = FurLook {
            length: f32::NAN,
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.field, "length");
        let e: Result<FurLook, _> = toml::from_str("shels = 3");
        assert!(e.unwrap_err().to_string().contains("shels"));
    }
}
