//! How fur is drawn on a character: the render-side knobs of shell-and-fin fur, as opposed to
//! [`crate::fur::FurParams`], which describe the hairs baked into the volume. A fur preset (TOML)
//! names a bake and gives a `FurLook`; every field has a default and a validated range, both
//! written once in [`FurLook::FIELDS`].

use crate::field_table::{FieldSpec, Hint, Notation, field};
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
    /// How strongly `comb` bends the shells; 0 = straight along the normal.
    pub comb_strength: f32,
    /// Grooming: how strongly the hairs lie along the surface's own direction, the bitangent
    /// (the UV v direction: glTF's B = cross(N, T) x handedness), added to the comb's bend:
    /// normalize(N + comb_strength x comb + groom x B). A mesh whose UVs run along the hair
    /// (the built-in creature's run from head to tail, down the legs and out along the ears
    /// and tail) is groomed per vertex by it; 0 = not at all.
    pub groom: f32,
    /// Shell spacing exponent: shell k of N sits at height ((k+1)/N)^spacing; 1 = even,
    /// below 1 packs shells toward the tips.
    pub spacing: f32,
    /// Darkening of the innermost shell; rises linearly to 1 at the tips (0.8 in the 2007 sample).
    pub root_darkening: f32,
    /// Multiplies the volume's density (alpha).
    pub density: f32,
    /// Tint multiplied with the fur colour (linear RGB).
    pub tint: [f32; 3],
    /// Kajiya-Kay coefficients: ambient, diffuse, specular, exponent. The 2002 lighting's
    /// (`kajiya_kay`) only: the two-lobe model takes the ambient and its diffuse at full
    /// weight, as the skin does.
    pub ka: f32,
    /// Kajiya-Kay diffuse coefficient.
    pub kd: f32,
    /// Kajiya-Kay specular coefficient.
    pub ks: f32,
    /// Kajiya-Kay specular exponent.
    pub exponent: f32,
    /// Draw silhouette fins.
    pub fins: bool,
    /// Fin opacity at a full silhouette.
    pub fin_opacity: f32,
    /// |N.V| at which fins have faded to nothing (0.25 in the 2007 sample).
    pub fin_fade: f32,
    /// Alpha-to-coverage for the shells instead of blending.
    pub alpha_to_coverage: bool,
    /// The 2002 lighting: Kajiya-Kay (`ka`, `kd`, `ks`, `exponent`) with `root_darkening`,
    /// instead of the two-lobe hair model and coat occlusion below.
    pub kajiya_kay: bool,
    /// Longitudinal shift of the primary highlight (R), degrees; negative moves it toward the
    /// root (Marschner et al. 2003: -10 to -5). The secondary (TRT) shifts by -1.5 times it
    /// toward the tip, transmission (TT) by -0.5 times it.
    pub highlight_shift: f32,
    /// Longitudinal width of the primary highlight, degrees (Marschner: 5 to 10); the secondary
    /// is twice as wide, transmission half.
    pub highlight_width: f32,
    /// Strength of the primary, light-coloured highlight (R).
    pub primary: f32,
    /// Strength of the secondary, fur-coloured highlight (TRT).
    pub secondary: f32,
    /// How much the per-hair random value breaks up the secondary highlight (0 none, 1 full).
    pub secondary_noise: f32,
    /// Strength of the light transmitted through the hair (TT): the rim of backlit fur.
    pub transmission: f32,
    /// Per-hair brightness variation from the bake's per-hair random value (0 none).
    pub hair_variation: f32,
    /// Colour at the hair's tip relative to its root (linear RGB multiplier, 1 = uniform).
    pub tip_color: [f32; 3],
    /// Ambient occlusion inside the coat: ambient light at height h is attenuated by the fur
    /// above it, exp(-occlusion * optical depth of the volume above h).
    pub occlusion: f32,
    /// Optical depth of this fur for the light, relative to how dense it is drawn (1 = as
    /// dense; 0 = it casts no shadow on fur, skin or ground). Below 1 stands in for the light
    /// that many bounces carry deeper into a real coat.
    pub shadow_density: f32,
    /// Strands grown over the mesh from the same hairs, where the renderer draws them (0 = shells
    /// and fins only). They fade in as the fur grows on screen (`strand_fade_start` to
    /// `strand_fade_end`), and the outer shells and the fins fade out as they do.
    pub strands: u32,
    /// Segments per strand.
    pub strand_segments: u32,
    /// Strand width relative to the bake's hair thickness.
    pub strand_width: f32,
    /// Fur length on screen, pixels, below which no strands are drawn.
    pub strand_fade_start: f32,
    /// Fur length on screen, pixels, from which the strands are fully drawn (and the outer
    /// shells and fins faded by `strand_replace`). 0 for both = strands always.
    pub strand_fade_end: f32,
    /// How much of the outer shells and the fins the strands replace toward the silhouette when
    /// fully drawn (1: all, enough strands to carry the coat's edge; less: sparse strands
    /// added over the shells' coat).
    pub strand_replace: f32,
    /// Stochastic thinning of hairs thinner than a pixel (Cook, Halstead, Planck and Ryu 2007):
    /// a strand under a pixel wide is drawn a pixel wide with its coverage in alpha; below this
    /// coverage, only a share of the strands is drawn, each the more opaque (coverage / share,
    /// reaching this value), so the coat covers as much for less work. 0 = every strand.
    pub strand_thinning: f32,
    /// Screen length of a strand segment, pixels: a strand small on screen is drawn with fewer
    /// of its segments (at least 1, at most `strand_segments`). 0 = always all.
    pub strand_segment_pixels: f32,
    /// Ray-marched fur instead of shells: the fur layer's outer boundary is drawn once and each
    /// pixel marches its view ray through the volume (fins as with shells).
    pub raymarch: bool,
    /// Steps of the ray march relative to the default (one per volume slice along a ray
    /// straight down through the coat, more for longer paths, fewer for fur small on screen).
    pub raymarch_quality: f32,
    /// Shell level of detail: shells drawn per pixel of fur length on screen, at most `shells`
    /// (halved level by level, cross-faded, each drawn shell standing for the ones it replaces;
    /// heights stay put); with it on, fins under [`MIN_FIN_PIXELS`] are dropped. 0 = always
    /// `shells` and fins.
    pub shell_lod: f32,
}

/// Which of a fur's shells are drawn at one size on screen ([`FurLook::shell_lod`]): every
/// `step`-th of the look's shells (the outermost always among them), `drawn` of them; the
/// ones that the next coarser level keeps stand for `step * (2 - fine)` shells, the others for
/// `step * fine`, so that the coat's optical depth never changes and nothing pops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShellLod {
    /// Shells drawn.
    pub drawn: u32,
    /// Every `step`-th shell of the look's.
    pub step: u32,
    /// How far toward this level (1) from the next coarser one (0) the cross-fade is.
    pub fine: f32,
}

/// How a fur's strands are drawn at one size on screen ([`FurLook::strand_lod`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrandLod {
    /// The strand weight: how much of the fur is drawn as strands (the cross-fade with the
    /// shells, [`FurLook::strand_weight`]).
    pub weight: f32,
    /// Share of the strands drawn, 0..=1: the weight times the thinning's share.
    pub share: f32,
    /// What the drawn strands' coverage is multiplied by (1 / the thinning's share).
    pub coverage_scale: f32,
    /// Segments drawn a strand.
    pub segments: u32,
}

impl StrandLod {
    /// No strands.
    pub const NONE: StrandLod = StrandLod {
        weight: 0.0,
        share: 0.0,
        coverage_scale: 1.0,
        segments: 1,
    };
}

/// The narrowest a strand is drawn, pixels: a thinner one is drawn this wide with its coverage
/// in alpha.
pub const MIN_STRAND_PIXELS: f32 = 1.0;

/// With the level of detail on, fins whose fur is shorter on screen than this (pixels) are not
/// drawn ([`FurLook::fins_at`]).
pub const MIN_FIN_PIXELS: f32 = 1.0;

/// The fewest shells the level of detail draws (or the look's shells, if fewer) where the fur
/// is at least [`LOD_FLOOR_PIXELS`] long on screen, whatever `shell_lod` asks for. A shell
/// samples one slice of the volume, so fewer shells show fewer slices' dots of hair: under about
/// 8 the coat turns blotchy wherever its texture is not minified away, most of all on a bright
/// coat (the Khronos Duck at 256x256: FLIP 0.031 from every shell with 4 of 16 drawn, 0.017 with
/// 8), while the shells' parallax, which `shell_lod` follows, is already under a pixel there.
pub const MIN_LOD_SHELLS: u32 = 8;

/// The fur length on screen, pixels, from which [`MIN_LOD_SHELLS`] holds (faded in from 1 px:
/// shorter fur's texture is minified, its dots averaged away).
pub const LOD_FLOOR_PIXELS: f32 = 2.0;

/// The least share of strands [`FurLook::strand_thinning`] keeps.
pub const MIN_STRAND_SHARE: f32 = 1.0 / 16.0;

impl Default for FurLook {
    fn default() -> Self {
        FurLook {
            shells: 16,
            length: 0.03,
            tiling: 10.0,
            comb: [0.0, -1.0, 0.0],
            comb_strength: 0.0,
            groom: 0.0,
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
            kajiya_kay: false,
            highlight_shift: -7.0,
            highlight_width: 8.0,
            primary: 0.6,
            secondary: 1.0,
            secondary_noise: 0.6,
            transmission: 1.0,
            hair_variation: 0.3,
            tip_color: [1.15, 1.1, 1.05],
            occlusion: 0.5,
            shadow_density: 0.5,
            strands: 0,
            strand_segments: 6,
            strand_width: 1.0,
            strand_fade_start: 3.0,
            strand_fade_end: 8.0,
            strand_replace: 1.0,
            strand_thinning: 1.0,
            strand_segment_pixels: 4.0,
            raymarch: false,
            raymarch_quality: 1.0,
            shell_lod: 0.5,
        }
    }
}

/// A field out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("fur look: {field} = {value} is out of range {range}")]
pub struct LookError {
    /// The field's name.
    pub field: &'static str,
    /// The value as given, formatted.
    pub value: String,
    /// The allowed range, from [`FurLook::FIELDS`].
    pub range: String,
}

impl FurLook {
    /// Most shells a look may ask for.
    pub const MAX_SHELLS: u32 = 64;

    /// Every field with its label, range and editing hints, in the viewer's order: the one
    /// place the ranges are written ([`validate`](Self::validate) and the viewer's panel read
    /// them from here).
    pub const FIELDS: &'static [FieldSpec<FurLook>] = &[
        FieldSpec::int(
            field!(FurLook: U32 shells),
            "shells",
            1,
            Self::MAX_SHELLS as u64,
        ),
        // Valid up to the whole diagonal; most fur is a few percent of it.
        FieldSpec::float(field!(FurLook: F32 length), "fur length (x size)", 0.0, 1.0)
            .track(0.0, 0.2),
        FieldSpec::float(field!(FurLook: F32 tiling), "tiling", 0.01, 1000.0).log(),
        FieldSpec::float(field!(FurLook: F32 density), "density", 0.0, 10.0),
        FieldSpec::float(field!(FurLook: F32 spacing), "spacing", 0.1, 10.0).log(),
        FieldSpec::float(
            field!(FurLook: F32 root_darkening),
            "root darkening",
            0.0,
            1.0,
        ),
        FieldSpec::float(field!(FurLook: Vec3 comb), "comb", -100.0, 100.0)
            .hint(Hint::Drag)
            .step(0.02),
        FieldSpec::float(
            field!(FurLook: F32 comb_strength),
            "comb strength",
            0.0,
            10.0,
        ),
        FieldSpec::float(
            field!(FurLook: F32 groom),
            "groom (along UV v)",
            -10.0,
            10.0,
        ),
        FieldSpec::float(field!(FurLook: Vec3 tint), "tint", 0.0, 10.0)
            .hint(Hint::Color)
            .step(0.01),
        FieldSpec::float(field!(FurLook: F32 ka), "ka (ambient)", 0.0, 10.0).section("Kajiya-Kay"),
        FieldSpec::float(field!(FurLook: F32 kd), "kd (diffuse)", 0.0, 10.0),
        FieldSpec::float(field!(FurLook: F32 ks), "ks (specular)", 0.0, 10.0),
        FieldSpec::float(field!(FurLook: F32 exponent), "exponent", 1.0, 1000.0).log(),
        FieldSpec::flag(field!(FurLook: Bool fins), "draw fins").section("Fins"),
        FieldSpec::float(field!(FurLook: F32 fin_opacity), "fin opacity", 0.0, 1.0),
        FieldSpec::float(field!(FurLook: F32 fin_fade), "fin fade (|N.V|)", 0.01, 1.0),
        FieldSpec::flag(field!(FurLook: Bool alpha_to_coverage), "alpha to coverage"),
        FieldSpec::flag(
            field!(FurLook: Bool kajiya_kay),
            "Kajiya-Kay (the 2002 look)",
        )
        .section("Hair lighting"),
        FieldSpec::float(
            field!(FurLook: F32 highlight_shift),
            "highlight shift (deg)",
            -30.0,
            30.0,
        ),
        FieldSpec::float(
            field!(FurLook: F32 highlight_width),
            "highlight width (deg)",
            1.0,
            45.0,
        ),
        FieldSpec::float(field!(FurLook: F32 primary), "primary (R)", 0.0, 10.0),
        FieldSpec::float(field!(FurLook: F32 secondary), "secondary (TRT)", 0.0, 10.0),
        FieldSpec::float(
            field!(FurLook: F32 secondary_noise),
            "secondary noise",
            0.0,
            1.0,
        ),
        FieldSpec::float(
            field!(FurLook: F32 transmission),
            "transmission (TT, rim)",
            0.0,
            10.0,
        ),
        FieldSpec::float(
            field!(FurLook: F32 hair_variation),
            "per-hair variation",
            0.0,
            1.0,
        ),
        FieldSpec::float(field!(FurLook: Vec3 tip_color), "tip colour", 0.0, 10.0)
            .hint(Hint::Color)
            .step(0.01),
        FieldSpec::float(field!(FurLook: F32 occlusion), "coat occlusion", 0.0, 10.0),
        FieldSpec::float(
            field!(FurLook: F32 shadow_density),
            "shadow density",
            0.0,
            10.0,
        ),
        FieldSpec::int(
            field!(FurLook: U32 strands),
            "strands",
            0,
            crate::fur::strands::MAX_STRANDS as u64,
        )
        .section("Strands"),
        FieldSpec::int(
            field!(FurLook: U32 strand_segments),
            "strand segments",
            1,
            32,
        ),
        FieldSpec::float(
            field!(FurLook: F32 strand_width),
            "strand width",
            0.05,
            20.0,
        )
        .log(),
        FieldSpec::float(
            field!(FurLook: F32 strand_fade_start),
            "strands from (fur px)",
            0.0,
            10000.0,
        )
        .track(0.0, 64.0),
        FieldSpec::float(
            field!(FurLook: F32 strand_fade_end),
            "strands full at (fur px)",
            0.0,
            10000.0,
        )
        .track(0.0, 64.0),
        FieldSpec::float(
            field!(FurLook: F32 strand_replace),
            "strands replace shells",
            0.0,
            1.0,
        ),
        FieldSpec::float(
            field!(FurLook: F32 strand_thinning),
            "strand thinning",
            0.0,
            1.0,
        ),
        FieldSpec::float(
            field!(FurLook: F32 strand_segment_pixels),
            "strand segment (px)",
            0.0,
            1000.0,
        )
        .track(0.0, 32.0),
        FieldSpec::float(
            field!(FurLook: F32 shell_lod),
            "shells per fur px",
            0.0,
            64.0,
        )
        .section("Level of detail"),
        FieldSpec::flag(field!(FurLook: Bool raymarch), "ray-marched").section("Ray march"),
        FieldSpec::float(
            field!(FurLook: F32 raymarch_quality),
            "march quality",
            0.25,
            4.0,
        ),
    ];

    /// Checks every field against [`FurLook::FIELDS`]; the error names the first bad field,
    /// its value and its range.
    pub fn validate(&self) -> Result<(), LookError> {
        match crate::field_table::first_out_of_range(Self::FIELDS, self, Notation::Interval) {
            Some((field, value, range)) => Err(LookError {
                field,
                value,
                range,
            }),
            None => Ok(()),
        }
    }

    /// How much of the fur is drawn as strands (0 none: shells and fins; 1 all: strands and the
    /// inner shells) when it is `pixels` long on screen: a smooth step from `strand_fade_start`
    /// to `strand_fade_end`, 1 everywhere when both are 0, 0 without strands.
    pub fn strand_weight(&self, pixels: f32) -> f32 {
        if self.strands == 0 {
            return 0.0;
        }
        let (a, b) = (
            self.strand_fade_start,
            self.strand_fade_end.max(self.strand_fade_start),
        );
        if b <= 0.0 {
            return 1.0;
        }
        if b - a < 1e-6 {
            return if pixels >= b { 1.0 } else { 0.0 };
        }
        glam::FloatExt::smoothstep(pixels, a, b)
    }

    /// How the strands are drawn when the fur is `pixels` long on screen and a hair's root is
    /// `hair_width` fur lengths wide (before `strand_width`): the weight
    /// ([`FurLook::strand_weight`]), the thinning of sub-pixel hairs (`strand_thinning`) and
    /// the segments (`strand_segment_pixels`).
    pub fn strand_lod(&self, pixels: f32, hair_width: f32) -> StrandLod {
        let weight = self.strand_weight(pixels);
        if weight <= 0.0 {
            return StrandLod::NONE;
        }
        let hair_px = pixels.max(0.0) * hair_width.max(0.0) * self.strand_width;
        let coverage = hair_px / MIN_STRAND_PIXELS;
        let keep = if self.strand_thinning > 0.0 && coverage < self.strand_thinning {
            (coverage / self.strand_thinning).clamp(MIN_STRAND_SHARE, 1.0)
        } else {
            1.0
        };
        let all = self.strand_segments.max(1);
        let segments = if self.strand_segment_pixels > 0.0 {
            let s = (pixels / self.strand_segment_pixels).ceil();
            if s.is_finite() {
                (s.max(1.0) as u32).min(all)
            } else {
                all
            }
        } else {
            all
        };
        StrandLod {
            weight,
            share: weight * keep,
            coverage_scale: 1.0 / keep,
            segments,
        }
    }

    /// The shells drawn when the fur is `pixels` long on screen ([`ShellLod`]): about
    /// `shell_lod * pixels` of them but at least [`MIN_LOD_SHELLS`] from [`LOD_FLOOR_PIXELS`]
    /// on, in levels of halves of `shells` (as far as it divides by two, down to 2 shells),
    /// cross-faded on a log scale.
    pub fn shell_lod(&self, pixels: f32) -> ShellLod {
        let all = ShellLod {
            drawn: self.shells,
            step: 1,
            fine: 1.0,
        };
        if self.shell_lod <= 0.0 || self.shells < 4 {
            return all;
        }
        // Levels: shells / 2^L while that divides and leaves at least 2.
        let mut levels = 0u32;
        while self.shells.is_multiple_of(2 << levels) && self.shells / (2 << levels) >= 2 {
            levels += 1;
        }
        let px = pixels.max(0.0);
        let floor = MIN_LOD_SHELLS.min(self.shells) as f32
            * ((px - 1.0) / (LOD_FLOOR_PIXELS - 1.0)).clamp(0.0, 1.0);
        let wanted = (self.shell_lod * px).max(floor).max(1e-3);
        let level = (self.shells as f32 / wanted)
            .log2()
            .clamp(0.0, levels as f32);
        if !level.is_finite() {
            return all;
        }
        let l = (level.floor() as u32).min(levels);
        let step = 1u32 << l;
        ShellLod {
            drawn: self.shells / step,
            step,
            // The last level has no coarser one to fade to.
            fine: if l == levels {
                1.0
            } else {
                1.0 - level.fract()
            },
        }
    }

    /// Whether the fins are drawn when the fur is `pixels` long on screen: as the look says,
    /// except that with the level of detail on (`shell_lod` > 0) fins shorter than
    /// [`MIN_FIN_PIXELS`] are dropped (a fin under a pixel high adds nothing the shells do not,
    /// and costs its vertex work).
    pub fn fins_at(&self, pixels: f32) -> bool {
        self.fins && (self.shell_lod <= 0.0 || pixels >= MIN_FIN_PIXELS)
    }

    /// Whether the shells may evaluate their light terms (the body's soft shadow, the fur's
    /// optical depth toward the light) once a vertex and interpolate them: with the two-lobe
    /// model, whose body shadow is softened over a disc as wide as the fur, on a mesh whose
    /// mean edge (`mean_edge`, a fraction of its bounding-box diagonal, as `length` is) is no
    /// longer than the fur. The 2002 lighting's 3x3 PCF shadow stays per fragment.
    pub fn light_per_vertex(&self, mean_edge: f32) -> bool {
        !self.kajiya_kay && mean_edge <= self.length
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
    fn light_per_vertex_needs_edges_no_longer_than_the_fur_and_the_two_lobe_model() {
        let l = FurLook {
            length: 0.04,
            ..Default::default()
        };
        assert!(l.light_per_vertex(0.01) && l.light_per_vertex(0.04));
        assert!(!l.light_per_vertex(0.05));
        let y2002 = FurLook {
            kajiya_kay: true,
            ..l
        };
        assert!(!y2002.light_per_vertex(0.01));
    }

    #[test]
    fn fins_drop_under_a_pixel_only_with_the_level_of_detail() {
        let on = FurLook::default();
        assert!(on.shell_lod > 0.0, "on by default");
        assert!(on.fins_at(MIN_FIN_PIXELS) && !on.fins_at(0.5 * MIN_FIN_PIXELS));
        let off = FurLook {
            shell_lod: 0.0,
            ..on.clone()
        };
        assert!(off.fins_at(0.0));
        let none = FurLook { fins: false, ..on };
        assert!(!none.fins_at(100.0));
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

    /// The serialised keys of a default `FurLook`: its fields, as serde sees them.
    fn keys() -> Vec<String> {
        let text = toml::to_string(&FurLook::default()).unwrap();
        let table: toml::Table = toml::from_str(&text).unwrap();
        table.keys().cloned().collect()
    }

    #[test]
    fn the_table_lists_every_field_once_and_the_defaults_are_in_range() {
        let keys = keys();
        assert_eq!(keys.len(), 40, "{keys:?}");
        let problems = crate::field_table::audit(FurLook::FIELDS, &keys, &FurLook::default());
        assert!(problems.is_empty(), "{problems:#?}");
    }

    #[test]
    fn each_field_is_checked_at_its_tables_bounds() {
        // Just past either end of every numeric field's range is refused, naming the field
        // and the table's range; each end itself is accepted.
        use crate::field_table::{Range, Value};
        for spec in FurLook::FIELDS {
            let outside = match spec.range {
                Range::Int { min, max } => vec![
                    (Value::Int(min), true),
                    (Value::Int(max), true),
                    (Value::Int(max + 1), false),
                    (Value::Int(min.saturating_sub(1)), min == 0),
                ],
                Range::Float { min, max } => {
                    let v = |x: f32| match spec.get(&FurLook::default()) {
                        Value::Vec3(_) => Value::Vec3([1.0f32.clamp(min, max), x, x]),
                        _ => Value::Float(x),
                    };
                    vec![
                        (v(min), true),
                        (v(max), true),
                        (v(min - 0.5 * min.abs().max(0.01)), false),
                        (v(max * 1.5 + 0.01), false),
                        (v(f32::NAN), false),
                    ]
                }
                Range::Any => continue,
            };
            for (value, ok) in outside {
                let mut l = FurLook::default();
                assert!(spec.set(&mut l, value), "{}", spec.name);
                match l.validate() {
                    Ok(()) => assert!(ok, "{} = {value} was accepted", spec.name),
                    Err(e) => {
                        assert!(!ok, "{} = {value}: {e}", spec.name);
                        assert_eq!(e.field, spec.name);
                        assert!(e.to_string().contains(&spec.range_text(Notation::Interval)));
                    }
                }
            }
        }
    }

    #[test]
    fn shell_lod_halves_the_shells_and_keeps_the_coat_depth() {
        let look = FurLook {
            shells: 16,
            shell_lod: 0.5,
            ..FurLook::default()
        };
        // 32 px of fur want 16 shells: all, full weight.
        assert_eq!(
            look.shell_lod(32.0),
            ShellLod {
                drawn: 16,
                step: 1,
                fine: 1.0
            }
        );
        // 20 px want 10: between 16 and 8 shells, drawn as 16 part-way to 8.
        let lod = look.shell_lod(20.0);
        assert_eq!((lod.drawn, lod.step), (16, 1));
        assert!(
            (lod.fine - (1.0 - (16.0f32 / 10.0).log2().fract())).abs() < 1e-6,
            "{lod:?}"
        );
        // The drawn shells stand for all 16 at any fade: half of them step * (2 - fine), half
        // step * fine.
        let total = lod.drawn as f32 / 2.0 * lod.step as f32 * (2.0 - lod.fine)
            + lod.drawn as f32 / 2.0 * lod.step as f32 * lod.fine;
        assert!((total - 16.0).abs() < 1e-4, "{total}");
        // 12 px want 6, but from LOD_FLOOR_PIXELS on at least MIN_LOD_SHELLS are drawn.
        assert_eq!(
            look.shell_lod(12.0),
            ShellLod {
                drawn: 8,
                step: 2,
                fine: 1.0
            }
        );
        // The floor fades in from 1 px: at 1.5 px it is 4 shells.
        assert_eq!(look.shell_lod(1.5).drawn, 4);
        // A look of fewer shells than the floor draws them all there.
        let few = FurLook { shells: 4, ..look };
        assert_eq!(few.shell_lod(3.0).drawn, 4);
        // Tiny fur: 2 shells, no further level to fade to.
        assert_eq!(
            look.shell_lod(0.5),
            ShellLod {
                drawn: 2,
                step: 8,
                fine: 1.0
            }
        );
        // The fade is continuous across a level: just above and below 8 wanted shells.
        let (a, b) = (look.shell_lod(16.01), look.shell_lod(15.99));
        assert_eq!((a.drawn, b.drawn), (16, 8));
        assert!(a.fine < 0.01 && b.fine > 0.99, "{a:?} {b:?}");
        // Off: every shell.
        let off = FurLook {
            shell_lod: 0.0,
            ..look
        };
        assert_eq!(off.shell_lod(1.0).drawn, 16);
    }

    #[test]
    fn strand_lod_thins_sub_pixel_hairs_keeping_their_coverage() {
        let look = FurLook {
            strands: 1000,
            strand_segments: 6,
            ..FurLook::default()
        };
        // Hairs 0.02 fur lengths wide: 20 px fur makes them 0.4 px, under the thinning's 1.
        let lod = look.strand_lod(20.0, 0.02);
        assert_eq!(lod.weight, 1.0);
        assert!((lod.share - 0.4).abs() < 1e-6, "{lod:?}");
        // The coverage drawn: share x coverage_scale x 0.4 px = 0.4 px of the full set.
        assert!((lod.share * lod.coverage_scale - 1.0).abs() < 1e-6);
        assert_eq!(lod.segments, 5);
        // Wide hairs: all drawn, all segments.
        let close = look.strand_lod(200.0, 0.02);
        assert_eq!(
            (close.share, close.coverage_scale, close.segments),
            (1.0, 1.0, 6)
        );
        // Tiny on screen: the least share, one segment; below the fade: nothing.
        let far = look.strand_lod(7.9, 0.0001);
        assert_eq!(far.share, far.weight * MIN_STRAND_SHARE);
        assert_eq!(far.segments, 2);
        assert_eq!(look.strand_lod(2.0, 0.02), StrandLod::NONE);
        // Off: every strand, every segment.
        let off = FurLook {
            strand_thinning: 0.0,
            strand_segment_pixels: 0.0,
            ..look
        };
        let lod = off.strand_lod(20.0, 0.02);
        assert_eq!((lod.share, lod.coverage_scale, lod.segments), (1.0, 1.0, 6));
    }

    #[test]
    fn long_fur_past_the_sliders_track_is_valid() {
        let l = FurLook {
            length: 0.5,
            ..Default::default()
        };
        l.validate().unwrap();
        let e = FurLook {
            length: 1.5,
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "fur look: length = 1.5 is out of range 0..=1"
        );
        let e = FurLook {
            tint: [1.0, 20.0, 1.0],
            ..Default::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "fur look: tint = [1.0, 20.0, 1.0] is out of range 0..=10 per component"
        );
    }
}
