//! `pelage compare`: how far one picture is from another, as FLIP (Andersson et al. 2020, the
//! perceptual difference every quality figure of pelage's is given in), over the whole frame and
//! over the subject's footprint, with each picture's mean colour there: the figures behind the
//! level-of-detail and colour checks, and behind `scripts/fidelity`'s table.
//!
//! The footprint is where a picture differs from its own background (the colour of its top-left
//! pixel, so render with `--no-ground`): by default where either picture does, or where the
//! picture given by `--mask` does (the bare model's silhouette, say, to measure the coat's colour
//! over the body alone).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::Args;
use serde::Serialize;

/// Pictures larger than this are refused before they are decoded.
const MAX_PIXELS: u64 = 64 << 20;

/// How far from the background colour (of 255, in any channel) a pixel is the subject's.
const BACKGROUND_TOLERANCE: u8 = 6;

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The reference picture (PNG).
    pub reference: PathBuf,
    /// The picture compared with it (PNG, the same size).
    pub test: PathBuf,
    /// The footprint is where this picture (PNG, the same size) differs from its top-left
    /// pixel; without it, where either picture differs from its own.
    #[arg(long)]
    pub mask: Option<PathBuf>,
    /// Write the FLIP error map here (PNG, magma colours).
    #[arg(long)]
    pub heatmap: Option<PathBuf>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// What `pelage compare` measures.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    pub width: u32,
    pub height: u32,
    /// FLIP mean over the whole frame.
    pub flip: f64,
    /// Pixels in the footprint.
    pub footprint_pixels: usize,
    /// FLIP mean over the footprint (0 when it is empty).
    pub flip_footprint: f64,
    /// The reference's mean colour over the footprint, linear RGB.
    pub reference_mean: [f64; 3],
    /// The test picture's mean colour over the footprint, linear RGB.
    pub test_mean: [f64; 3],
    /// Relative luminance (Rec. 709) of those means.
    pub reference_luminance: f64,
    pub test_luminance: f64,
    /// test_luminance / reference_luminance (0 when the reference is black).
    pub luminance_ratio: f64,
}

fn load(path: &Path) -> anyhow::Result<pelage_asset::output::PngFile> {
    pelage_asset::output::read_png(path, MAX_PIXELS)
        .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))
}

fn linear(c: u8) -> f64 {
    f64::from(pelage_asset::output::srgb8_to_linear(c))
}

fn luminance(c: [f64; 3]) -> f64 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

/// Where `rgba` differs from its top-left pixel.
pub fn subject_pixels(rgba: &[u8]) -> Vec<bool> {
    let bg = [rgba[0], rgba[1], rgba[2]];
    rgba.chunks_exact(4)
        .map(|p| (0..3).any(|c| p[c].abs_diff(bg[c]) > BACKGROUND_TOLERANCE))
        .collect()
}

fn mean_colour(rgba: &[u8], mask: &[bool]) -> [f64; 3] {
    let mut sum = [0.0f64; 3];
    let mut n = 0usize;
    for (p, &m) in rgba.chunks_exact(4).zip(mask) {
        if m {
            for c in 0..3 {
                sum[c] += linear(p[c]);
            }
            n += 1;
        }
    }
    if n == 0 {
        return [0.0; 3];
    }
    sum.map(|s| s / n as f64)
}

/// Compares `test` with `reference` (RGBA8, `width` x `height`) over the footprint `mask`
/// (`None`: where either differs from its background).
pub fn compare(
    width: u32,
    height: u32,
    reference: &[u8],
    test: &[u8],
    mask: Option<&[bool]>,
) -> Comparison {
    let map = pelage_bench::harness::flip_map(width, height, reference, test);
    let union: Vec<bool>;
    let mask = match mask {
        Some(m) => m,
        None => {
            let (a, b) = (subject_pixels(reference), subject_pixels(test));
            union = a.iter().zip(&b).map(|(a, b)| *a || *b).collect();
            &union
        }
    };
    let flip = map.iter().map(|&e| f64::from(e)).sum::<f64>() / map.len().max(1) as f64;
    let footprint_pixels = mask.iter().filter(|m| **m).count();
    let flip_footprint = map
        .iter()
        .zip(mask)
        .filter(|(_, m)| **m)
        .map(|(&e, _)| f64::from(e))
        .sum::<f64>()
        / footprint_pixels.max(1) as f64;
    let (reference_mean, test_mean) = (mean_colour(reference, mask), mean_colour(test, mask));
    let (rl, tl) = (luminance(reference_mean), luminance(test_mean));
    Comparison {
        width,
        height,
        flip,
        footprint_pixels,
        flip_footprint,
        reference_mean,
        test_mean,
        reference_luminance: rl,
        test_luminance: tl,
        luminance_ratio: if rl > 0.0 { tl / rl } else { 0.0 },
    }
}

pub fn run(args: CompareArgs) -> anyhow::Result<()> {
    let reference = load(&args.reference)?;
    let test = load(&args.test)?;
    let same = |p: &pelage_asset::output::PngFile| {
        p.width == reference.width && p.height == reference.height
    };
    if !same(&test) {
        bail!(
            "{} is {}x{} but {} is {}x{}: the pictures must be the same size",
            args.test.display(),
            test.width,
            test.height,
            args.reference.display(),
            reference.width,
            reference.height
        );
    }
    let mask = match &args.mask {
        Some(path) => {
            let m = load(path)?;
            if !same(&m) {
                bail!(
                    "{} is {}x{} but the pictures compared are {}x{}",
                    path.display(),
                    m.width,
                    m.height,
                    reference.width,
                    reference.height
                );
            }
            Some(subject_pixels(&m.rgba))
        }
        None => None,
    };
    let (w, h) = (reference.width, reference.height);
    let c = compare(w, h, &reference.rgba, &test.rgba, mask.as_deref());
    if let Some(path) = &args.heatmap {
        let rgb = pelage_bench::harness::flip_heatmap(w, h, &reference.rgba, &test.rgba);
        let rgba: Vec<u8> = rgb
            .chunks_exact(3)
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect();
        pelage_asset::output::write_png_rgba8(path, w, h, &rgba)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&c)?);
    } else {
        let rgb = |m: [f64; 3]| format!("({:.3}, {:.3}, {:.3})", m[0], m[1], m[2]);
        println!("size        {w}x{h}");
        println!("FLIP        {:.4} (whole frame)", c.flip);
        println!(
            "footprint   {} pixels, FLIP {:.4}",
            c.footprint_pixels, c.flip_footprint
        );
        println!(
            "mean colour reference {} (luminance {:.3}), test {} (luminance {:.3}): ratio {:.3}",
            rgb(c.reference_mean),
            c.reference_luminance,
            rgb(c.test_mean),
            c.test_luminance,
            c.luminance_ratio
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(w: u32, h: u32, bg: [u8; 3], square: Option<(u32, [u8; 3])>) -> Vec<u8> {
        let mut v = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let c = match square {
                    Some((s, c)) if x >= 4 && y >= 4 && x < 4 + s && y < 4 + s => c,
                    _ => bg,
                };
                v.extend_from_slice(&[c[0], c[1], c[2], 255]);
            }
        }
        v
    }

    #[test]
    fn equal_pictures_score_zero_and_a_darker_subject_shows_in_the_ratio() {
        let a = image(32, 32, [40, 40, 50], Some((16, [250, 220, 0])));
        let same = compare(32, 32, &a, &a, None);
        assert_eq!(same.flip, 0.0);
        assert_eq!(same.footprint_pixels, 256);
        assert!((same.luminance_ratio - 1.0).abs() < 1e-12);
        let b = image(32, 32, [40, 40, 50], Some((16, [125, 110, 0])));
        let darker = compare(32, 32, &a, &b, None);
        assert!(darker.flip_footprint > darker.flip, "{darker:?}");
        assert!(darker.flip_footprint > 0.1, "{darker:?}");
        // sRGB 125/250 is about 0.21 in linear light.
        assert!((darker.luminance_ratio - 0.21).abs() < 0.02, "{darker:?}");
    }

    #[test]
    fn a_mask_limits_the_footprint() {
        let a = image(32, 32, [0, 0, 0], Some((16, [200, 200, 200])));
        let mask = subject_pixels(&image(32, 32, [0, 0, 0], Some((8, [255, 255, 255]))));
        let c = compare(32, 32, &a, &a, Some(&mask));
        assert_eq!(c.footprint_pixels, 64);
    }
}
