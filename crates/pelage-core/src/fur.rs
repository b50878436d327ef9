//! Fur generation and baking: the engine of the fur design tool.
//!
//! The pipeline follows NVIDIA's Wolfman tool (2002) and Lengyel et al. 2001: hairs are grown
//! as a particle system in spherical coordinates ([`hairs`]), voxelized into a tiling volume of
//! N slices whose alpha is hair density and RGB the hair tangent ([`volume`]), drawn side-on
//! into a fin texture ([`fin`]), drawn as line strips into a preview image ([`preview`]), and
//! the volume gets a box-filtered mip chain ([`mips`]); [`strands`] grows the same hairs as
//! geometry over a mesh. [`params`] holds the knobs, read from
//! TOML presets (built-ins in [`presets`]); [`rng`] the seeded generator.
//!
//! Everything here is deterministic from the parameters: the same [`FurParams`] give the same
//! bytes whatever the thread count. This module owns data in memory only: it must not depend
//! on image, wgpu or gltf, and writes no files (pelage-asset's `fur_output` does).

pub mod fin;
pub mod hairs;
pub mod mips;
pub mod params;
pub mod presets;
pub mod preview;
pub mod raymarch;
pub mod rng;
mod splat;
pub mod strands;
pub mod volume;

#[cfg(test)]
mod tests;

pub use hairs::Hairs;
pub use params::{FieldError, FurParams, InvalidParams, PresetError};
pub use volume::FurVolume;

/// A tightly packed RGBA8 image, rows top to bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct RgbaImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// RGBA8 pixels, `width * height * 4` bytes.
    pub pixels: Vec<u8>,
}

/// A unit of bake progress, reported as it completes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BakeStep {
    /// The hairs have been generated.
    Hairs,
    /// One slice of the volume (reported once per slice, from any thread).
    Slice,
    /// The mip levels have been built.
    Mips,
    /// The fin texture has been baked.
    Fin,
    /// The preview image has been rendered.
    Preview,
}

/// Everything a bake produces, in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct FurBake {
    /// The parameters baked, as resolved (defaults filled in, an automatic `fin_depth` replaced
    /// by the depth used).
    pub params: FurParams,
    /// The baked volume texture.
    pub volume: FurVolume,
    /// The fin texture.
    pub fin: RgbaImage,
    /// A preview image of the fur.
    pub preview: RgbaImage,
}

impl FurParams {
    /// How many [`BakeStep`]s a bake of these parameters reports.
    pub fn bake_steps(&self) -> u64 {
        u64::from(self.slices) + 4
    }
}

/// Validates `params`, grows the hairs and bakes them.
pub fn bake(params: &FurParams) -> Result<FurBake, InvalidParams> {
    bake_with_progress(params, &|_| {})
}

/// [`bake`], calling `progress` after each step (from worker threads too).
pub fn bake_with_progress(
    params: &FurParams,
    progress: &(dyn Fn(BakeStep) + Sync),
) -> Result<FurBake, InvalidParams> {
    // Validation comes first and bounds every allocation below.
    params.validate()?;
    let hairs = hairs::generate(params);
    progress(BakeStep::Hairs);
    Ok(bake_hairs(params, &hairs, progress))
}

/// Bakes given hairs with the sizes of `params` (already validated); for tests and tools that
/// place hairs by hand.
pub fn bake_hairs(
    params: &FurParams,
    hairs: &Hairs,
    progress: &(dyn Fn(BakeStep) + Sync),
) -> FurBake {
    let size = volume::VolumeSize {
        slices: params.slices,
        width: params.width,
        height: params.height,
    };
    let fin_depth = fin::resolve_depth(params.fin_depth, hairs, params.fin_width);
    // The fin and the preview are sequential and independent of the volume: run them beside
    // the slices (work stealing balances them in), not after.
    let (levels, (fin, preview)) = rayon::join(
        || {
            let level0 = volume::voxelize(hairs, size, &|| progress(BakeStep::Slice));
            let levels = mips::mip_chain(level0, params.width, params.height, params.slices);
            progress(BakeStep::Mips);
            levels
        },
        || {
            let fin = fin::fin_texture(hairs, params.fin_width, params.fin_height, fin_depth);
            progress(BakeStep::Fin);
            let preview = preview::preview(hairs, params);
            progress(BakeStep::Preview);
            (fin, preview)
        },
    );
    FurBake {
        params: FurParams {
            fin_depth,
            ..params.clone()
        },
        volume: FurVolume {
            slices: params.slices,
            width: params.width,
            height: params.height,
            levels,
        },
        fin,
        preview,
    }
}
