//! pelage-test: what the GPU tests share.
//!
//! - [`harness`]: the runner of the `harness = false` test binaries (the GPU tests here and the
//!   CLI tests that render): a test that needs an adapter or a display this machine lacks is
//!   reported as ignored, and with `CI=true` it fails.
//! - [`with_gpu`]: one headless [`GpuContext`] per test binary, used by one test at a time
//!   (lavapipe is CPU-bound; running GPU tests side by side only thrashes the two cores).
//! - [`assert_golden`]: compares an RGBA8 image with a reference PNG under `golden/` using
//!   NVIDIA FLIP, against a mean and a high-percentile threshold. A missing reference fails;
//!   references are written only with `PELAGE_BLESS=1`. On failure the actual image and a FLIP
//!   error map are written beside each other under `target/golden/`.
//! - [`in_ci`] and [`gltf_assets`]: the CI switch and where the glTF sample models are.

#![warn(missing_docs)]

mod browser;
pub mod harness;
mod test_env;
mod validator;

pub use browser::{browser_missing, chromium};
pub use test_env::{in_ci, sample_models_missing, workspace_root};

/// Where the Khronos glTF sample models are: `$PELAGE_GLTF_ASSETS` when set and not empty, else
/// `../shared/assets/gltf` beside the workspace root. They are not in the repository: when they
/// are missing, a test of a [`harness`] binary that asks for them is reported as ignored with
/// the folder named (with `CI=true`, as failed), as one without an adapter is.
pub fn gltf_assets() -> PathBuf {
    if let Some(why) = test_env::sample_models_missing() {
        std::panic::panic_any(harness::Missing(why));
    }
    test_env::gltf_assets()
}
pub use validator::assert_valid_gltf;

use pelage_render::{GpuContext, RenderError};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// [`small_fur_bake`], baked once for the whole test binary.
pub fn shared_fur_bake() -> &'static pelage_core::fur::FurBake {
    static BAKE: OnceLock<pelage_core::fur::FurBake> = OnceLock::new();
    BAKE.get_or_init(small_fur_bake)
}

/// A small, quick fur bake for GPU tests: 8 slices of 64x64, a few thousand hairs.
pub fn small_fur_bake() -> pelage_core::fur::FurBake {
    // The goldens were made with this bake: denser and thicker than the core's small one.
    let params = pelage_core::fur::FurParams {
        density: 3000,
        slices: 8,
        thickness: 0.012,
        ..pelage_core::fur::FurParams::small()
    };
    pelage_core::fur::bake(&params).expect("test fur parameters are valid")
}

/// The folder holding reference images.
pub fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("golden")
}

/// Where failing comparisons leave their -actual and -diff images.
pub fn output_dir() -> PathBuf {
    match std::env::var_os("PELAGE_GOLDEN_OUT") {
        Some(p) => PathBuf::from(p),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/golden"),
    }
}

static CONTEXT: OnceLock<Result<Mutex<GpuContext>, String>> = OnceLock::new();

/// The shared headless context, made on first use; `Err` (the first line of the message) when
/// there is no adapter. Any other failure to make it panics.
pub(crate) fn shared_context() -> &'static Result<Mutex<GpuContext>, String> {
    CONTEXT.get_or_init(|| match GpuContext::headless() {
        Ok(ctx) => Ok(Mutex::new(ctx)),
        Err(e @ RenderError::NoAdapter { .. }) => Err(e
            .to_string()
            .lines()
            .next()
            .unwrap_or_default()
            .trim_end_matches('.')
            .to_owned()),
        Err(e) => panic!("no GPU context for the tests: {e}"),
    })
}

/// Runs `f` with the shared headless context, one test at a time. Panics when there is no
/// adapter: a test calling this is listed as needing one ([`harness::Needs::Adapter`]), so the
/// harness has already ignored it (or, under CI, failed it) on a machine without.
pub fn with_gpu<R>(f: impl FnOnce(&GpuContext) -> R) -> R {
    let m = match shared_context() {
        Ok(m) => m,
        Err(why) => panic!("{why} (and this test is not marked as needing an adapter)"),
    };
    // A test that panicked while holding the lock leaves it poisoned; the context itself is
    // still sound (errors are drained below), so carry on.
    let ctx = m.lock().unwrap_or_else(|p| p.into_inner());
    // Drop any error a previous test left behind so it is not blamed on this one.
    let _ = ctx.check();
    f(&ctx)
}

/// Perceptual thresholds for one golden comparison (FLIP values are 0..1).
#[derive(Debug, Clone, Copy)]
pub struct Tolerance {
    /// Largest allowed mean FLIP error over the image.
    pub mean: f32,
    /// Largest allowed value at `percentile`.
    pub percentile_value: f32,
    /// The percentile checked, e.g. 0.99.
    pub percentile: f32,
}

impl Tolerance {
    /// The default for renders: covers lavapipe vs llvmpipe (GL) differences (~0.2% of pixels
    /// by a few /255) with margin, fails on a changed colour or a missing or moved shape.
    pub const RENDER: Tolerance = Tolerance {
        mean: 0.01,
        percentile_value: 0.1,
        percentile: 0.99,
    };
}

/// FLIP statistics of one comparison.
#[derive(Debug, Clone, Copy)]
pub struct FlipStats {
    /// Mean FLIP error over the image (0..1).
    pub mean: f32,
    /// FLIP error at the percentile asked for (0..1).
    pub percentile_value: f32,
    /// Largest FLIP error of any pixel (0..1).
    pub max: f32,
}

fn rgb_of(rgba: &[u8]) -> Vec<u8> {
    rgba.chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect()
}

/// FLIP of `test` against `reference` (both RGBA8 sRGB, same size). Also returns the error map
/// as an RGB8 magma image.
pub fn flip_compare(
    width: u32,
    height: u32,
    reference: &[u8],
    test: &[u8],
    percentile: f32,
) -> (FlipStats, Vec<u8>) {
    let r = nv_flip::FlipImageRgb8::with_data(width, height, &rgb_of(reference));
    let t = nv_flip::FlipImageRgb8::with_data(width, height, &rgb_of(test));
    let err = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    let mut pool = nv_flip::FlipPool::from_image(&err);
    let stats = FlipStats {
        mean: pool.mean(),
        percentile_value: pool.get_percentile(percentile, false),
        max: pool.max_value(),
    };
    let map = err.apply_color_lut(&nv_flip::magma_lut()).to_vec();
    (stats, map)
}

fn write_png(path: &Path, width: u32, height: u32, rgba: &[u8]) {
    if let Some(dir) = path.parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    if let Err(e) = pelage_asset::output::write_png_rgba8(path, width, height, rgba) {
        eprintln!("could not write {}: {e}", path.display());
    }
}

/// Compares a rendered RGBA8 image with `golden/<name>.png`; panics with a readable report when
/// it is missing, of another size, or over `tol`. With `PELAGE_BLESS=1` it writes the image as
/// the new reference instead.
pub fn assert_golden(name: &str, width: u32, height: u32, rgba: &[u8], tol: Tolerance) {
    if std::env::var("PELAGE_BLESS").is_ok_and(|v| v == "1") {
        let reference_path = golden_dir().join(format!("{name}.png"));
        write_png(&reference_path, width, height, rgba);
        eprintln!("blessed {}", reference_path.display());
        return;
    }
    if let Err(report) = check_golden(name, width, height, rgba, tol) {
        panic!("{report}");
    }
}

/// The comparison behind [`assert_golden`], never blessing: the FLIP statistics when the image
/// is within `tol`, else the report (and the -actual / -diff images are written).
pub fn check_golden(
    name: &str,
    width: u32,
    height: u32,
    rgba: &[u8],
    tol: Tolerance,
) -> Result<FlipStats, String> {
    let reference_path = golden_dir().join(format!("{name}.png"));
    let out = output_dir();
    let actual_path = out.join(format!("{name}-actual.png"));
    let reference = match image::open(&reference_path) {
        Ok(img) => img.to_rgba8(),
        Err(e) => {
            write_png(&actual_path, width, height, rgba);
            return Err(format!(
                "golden '{name}': no usable reference at {} ({e}).\n  actual image written to {}\n  \
                 look at it, then run with PELAGE_BLESS=1 to make it the reference",
                reference_path.display(),
                actual_path.display()
            ));
        }
    };
    if reference.dimensions() != (width, height) {
        write_png(&actual_path, width, height, rgba);
        return Err(format!(
            "golden '{name}': reference is {}x{}, rendered image is {width}x{height} (actual: {})",
            reference.width(),
            reference.height(),
            actual_path.display()
        ));
    }
    let (stats, map) = flip_compare(width, height, reference.as_raw(), rgba, tol.percentile);
    let pass = stats.mean <= tol.mean && stats.percentile_value <= tol.percentile_value;
    eprintln!(
        "golden '{name}': FLIP mean {:.5} (max {:.5}), p{} {:.5} (max {:.5}), worst pixel {:.5}",
        stats.mean,
        tol.mean,
        tol.percentile * 100.0,
        stats.percentile_value,
        tol.percentile_value,
        stats.max
    );
    if pass {
        return Ok(stats);
    }
    write_png(&actual_path, width, height, rgba);
    let diff_path = out.join(format!("{name}-diff.png"));
    let diff_rgba: Vec<u8> = map
        .chunks_exact(3)
        .flat_map(|p| [p[0], p[1], p[2], 255])
        .collect();
    write_png(&diff_path, width, height, &diff_rgba);
    Err(format!(
        "golden '{name}' differs from {}:\n  FLIP mean {:.5} (allowed {:.5}), {}th percentile {:.5} \
         (allowed {:.5}), worst pixel {:.5}\n  actual: {}\n  FLIP error map: {}",
        reference_path.display(),
        stats.mean,
        tol.mean,
        tol.percentile * 100.0,
        stats.percentile_value,
        tol.percentile_value,
        stats.max,
        actual_path.display(),
        diff_path.display()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn checker(w: u32, h: u32, a: [u8; 3], b: [u8; 3]) -> Vec<u8> {
        (0..w * h)
            .flat_map(|i| {
                let (x, y) = (i % w, i / w);
                let c = if (x / 8 + y / 8) % 2 == 0 { a } else { b };
                [c[0], c[1], c[2], 255]
            })
            .collect()
    }

    #[test]
    fn identical_images_have_zero_error() {
        let img = checker(64, 64, [200, 30, 30], [20, 20, 90]);
        let (s, _) = flip_compare(64, 64, &img, &img, 0.99);
        // The C++ pool reports FLT_MIN rather than exactly 0 for an all-zero map.
        assert!(s.mean < 1e-30 && s.max < 1e-30, "{s:?}");
    }

    #[test]
    fn a_changed_colour_exceeds_the_render_tolerance() {
        let a = checker(64, 64, [200, 30, 30], [20, 20, 90]);
        let b = checker(64, 64, [30, 200, 30], [20, 20, 90]);
        let (s, _) = flip_compare(64, 64, &a, &b, 0.99);
        assert!(s.mean > Tolerance::RENDER.mean, "{s:?}");
    }

    #[test]
    fn a_few_small_differences_stay_within_the_render_tolerance() {
        let a = checker(64, 64, [200, 30, 30], [20, 20, 90]);
        let mut b = a.clone();
        for px in b.chunks_exact_mut(4).step_by(97) {
            px[0] = px[0].saturating_add(5);
        }
        let (s, _) = flip_compare(64, 64, &a, &b, 0.99);
        assert!(
            s.mean <= Tolerance::RENDER.mean
                && s.percentile_value <= Tolerance::RENDER.percentile_value,
            "{s:?}"
        );
    }

    #[test]
    fn a_missing_reference_fails() {
        let img = checker(8, 8, [0, 0, 0], [255, 255, 255]);
        let e = check_golden("no-such-reference-xyz", 8, 8, &img, Tolerance::RENDER).unwrap_err();
        assert!(
            e.contains("no usable reference") && e.contains("PELAGE_BLESS=1"),
            "{e}"
        );
    }
}
