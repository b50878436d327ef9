//! Voxelizing hairs into the tiling fur volume: N slices of W x H RGBA8 texels.
//!
//! Slice k covers heights [k/N, (k+1)/N) of tile space (slice 0 also takes whatever footprint
//! pokes below the surface; hair above the top shell is cut off). A texel's alpha is the hair
//! volume fraction of its cell, clamped to 1: the sum over texels of alpha times cell volume is
//! the hairs' volume (length times cross-section), until cells saturate. Its RGB is the mean
//! hair tangent (root -> tip, isotropic) of the hair in it, weighted by volume and encoded
//! t * 0.5 + 0.5; an empty texel holds +z. The tangent's direction is the hair's; its length,
//! 0.5 + 0.5 rho, carries the hair's random value rho in 0..1 (per hair, from its index: the
//! shaders' per-hair colour variation and highlight noise), so a reader that normalises the
//! tangent (as the 2002 shaders did) sees the plain tangent. Where several hairs share a texel,
//! rho is their alpha-weighted mean. x and y wrap, so the slices tile. (The mip chain averages
//! the encoded vectors, so where hairs of different directions meet in a coarse texel its
//! length, and so rho, reads lower: the per-hair variation fades with distance.)
//!
//! Parallel by slice: segments are first binned (in hair order) into the slices their footprint
//! can touch, then each slice is rasterised on its own thread into its own accumulator (reused
//! from slice to slice) and encoded straight into the output. Every texel therefore sums its
//! contributions in the same order whatever the thread count, and the bytes are deterministic.

use super::hairs::Hairs;
use super::splat::{SegmentSteps, fast_floor, fmax, fmin, wrap_offset};
use glam::{Vec3, Vec4};
use rayon::prelude::*;
use std::ops::{AddAssign, Div, Mul};

/// The baked volume: `levels[0]` is the full-size mip, every level holds all slices in order.
#[derive(Debug, Clone, PartialEq)]
pub struct FurVolume {
    /// Number of slices (depth layers), root to tip.
    pub slices: u32,
    /// Width of a slice in texels, at level 0.
    pub width: u32,
    /// Height of a slice in texels, at level 0.
    pub height: u32,
    /// Mip levels, largest first; each is `slices` layers of tightly packed RGBA8 rows.
    pub levels: Vec<Vec<u8>>,
}

impl FurVolume {
    /// RGBA8 texels of slice `k` at full size.
    pub fn slice(&self, k: u32) -> &[u8] {
        let n = self.width as usize * self.height as usize * 4;
        &self.levels[0][k as usize * n..(k as usize + 1) * n]
    }
}

/// Grid description shared by the slice rasteriser.
#[derive(Debug, Clone, Copy)]
pub struct VolumeSize {
    /// Number of slices (depth layers).
    pub slices: u32,
    /// Width of a slice in texels.
    pub width: u32,
    /// Height of a slice in texels.
    pub height: u32,
}

/// Encodes a unit tangent as three bytes, t * 0.5 + 0.5 (rounded).
#[inline]
pub fn encode_tangent(t: Vec3) -> [u8; 3] {
    let e = (t * 0.5 + Vec3::splat(0.5)) * 255.0 + Vec3::splat(0.5);
    [e.x as u8, e.y as u8, e.z as u8]
}

/// Turns an accumulated (tangent sum, alpha) cell into RGBA8.
#[inline]
pub(crate) fn encode_cell(acc: [f32; 4]) -> [u8; 4] {
    let t = Vec3::new(acc[0], acc[1], acc[2]);
    let len = t.length();
    let t = if len > 1e-20 {
        t * (1.0 / len)
    } else {
        Vec3::Z
    };
    let [r, g, b] = encode_tangent(t);
    [r, g, b, (acc[3].clamp(0.0, 1.0) * 255.0 + 0.5) as u8]
}

/// The random value of hair `i` in 0..1 (a fixed hash of its index; the hairs' placement
/// already depends on the seed).
#[inline]
pub fn hair_random(i: usize) -> f32 {
    super::rng::SplitMix64::for_item(0x6861_6972, 0, i as u64).next_f32()
}

/// Turns an accumulated cell (tangent sum and alpha, and the alpha-weighted sum of the hairs'
/// random values) into RGBA8: the direction of the tangent sum, 0.5 + 0.5 mean rho long.
#[inline]
pub(crate) fn encode_hair_cell(acc: [f32; 4], rho: f32) -> [u8; 4] {
    let t = Vec3::new(acc[0], acc[1], acc[2]);
    let len = t.length();
    if len <= 1e-20 || acc[3] <= 0.0 {
        return encode_cell([0.0; 4]);
    }
    let scale = 0.5 + 0.5 * (rho / acc[3]).clamp(0.0, 1.0);
    let [r, g, b] = encode_tangent(t * (scale / len));
    [r, g, b, (acc[3].clamp(0.0, 1.0) * 255.0 + 0.5) as u8]
}

/// One cell of the bake's accumulator: tangent sum and alpha in `v`, and the alpha-weighted sum
/// of the random values of the hairs in it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Acc {
    v: Vec4,
    rho: f32,
}

impl Acc {
    const ZERO: Acc = Acc {
        v: Vec4::ZERO,
        rho: 0.0,
    };
}

impl Mul<f32> for Acc {
    type Output = Acc;
    #[inline(always)]
    fn mul(self, k: f32) -> Acc {
        Acc {
            v: self.v * k,
            rho: self.rho * k,
        }
    }
}

impl Div<f32> for Acc {
    type Output = Acc;
    #[inline(always)]
    fn div(self, k: f32) -> Acc {
        self * (1.0 / k)
    }
}

impl AddAssign for Acc {
    #[inline(always)]
    fn add_assign(&mut self, o: Acc) {
        self.v += o.v;
        self.rho += o.rho;
    }
}

/// Rasterises every hair into the slices, calling `on_slice` once per finished slice (from any
/// thread). Returns level 0: `slices` RGBA8 images, packed.
pub fn voxelize(hairs: &Hairs, size: VolumeSize, on_slice: &(dyn Fn() + Sync)) -> Vec<u8> {
    let slice_len = size.width as usize * size.height as usize;
    let mut level0 = vec![0u8; slice_len * 4 * size.slices as usize];
    voxelize_into(hairs, size, &mut level0, on_slice);
    level0
}

/// Row bands the tile is cut into for the parallel bake (fewer when the slices are shorter).
const BANDS: usize = 16;

/// [`voxelize`] into `level0` (`slices * width * height * 4` bytes, overwritten).
///
/// Parallel by band of rows: each segment is binned into the bands its footprint's rows reach,
/// each band is rasterised, through every slice at once, into its own accumulator, and the
/// encoded bands are copied into the slices. A segment is cut into steps once per band (not
/// once per slice), and every texel sums its contributions in hair order whatever the thread
/// count.
pub(crate) fn voxelize_into(
    hairs: &Hairs,
    size: VolumeSize,
    level0: &mut [u8],
    on_slice: &(dyn Fn() + Sync),
) {
    let VolumeSize {
        slices,
        width,
        height,
    } = size;
    debug_assert!(width.is_power_of_two() && height.is_power_of_two());
    let cells = Vec3::new(width as f32, height as f32, slices as f32);
    let bands = BANDS.min(height as usize);
    let band_rows = height as usize / bands;
    let bins = bin_segments(hairs, size, bands, band_rows);
    let band_texels = band_rows * width as usize * slices as usize;
    // Band-major: band, slice, row in band, column.
    let mut banded = vec![0u8; band_texels * 4 * bands];
    banded
        .par_chunks_exact_mut(band_texels * 4)
        .zip(bins.par_iter())
        .enumerate()
        .for_each_init(
            || vec![Acc::ZERO; band_texels],
            |acc, (b, (out, bin))| {
                rasterise_band(hairs, bin, b * band_rows, band_rows, size, cells, acc);
                encode_slice(acc, out);
            },
        );
    let band_bytes = band_rows * width as usize * 4;
    let slice_bytes = band_bytes * bands;
    level0
        .par_chunks_exact_mut(slice_bytes)
        .enumerate()
        .for_each(|(k, dst)| {
            for (b, rows) in dst.chunks_exact_mut(band_bytes).enumerate() {
                let src = (b * slices as usize + k) * band_bytes;
                rows.copy_from_slice(&banded[src..src + band_bytes]);
            }
            on_slice();
        });
}

/// Bins each segment into the bands of rows its footprint can reach (wrapping); a segment's
/// index is the index of its first point. Hairs are cut into a fixed number of chunks binned in
/// parallel, then each band's lists are joined in chunk order: the bins hold segments in hair
/// order whatever the thread count.
fn bin_segments(hairs: &Hairs, size: VolumeSize, bands: usize, band_rows: usize) -> Vec<Vec<u32>> {
    let sh = hairs.shell_height;
    let pph = hairs.points_per_hair;
    let n_hairs = hairs.len();
    let rows = size.height as f32;
    let half_cell = 0.5 / rows;
    const CHUNKS: usize = 8;
    let per = n_hairs.div_ceil(CHUNKS).max(1);
    let parts: Vec<Vec<Vec<u32>>> = (0..CHUNKS)
        .into_par_iter()
        .map(|c| {
            let mut bins: Vec<Vec<u32>> = vec![Vec::new(); bands];
            let hairs_range = (c * per).min(n_hairs)..((c + 1) * per).min(n_hairs);
            for j in hairs_range.start * pph..hairs_range.end * pph {
                if (j + 1) % pph == 0 {
                    continue; // the last point of a hair starts no segment
                }
                let (p0, p1) = (hairs.points[j], hairs.points[j + 1]);
                let r = fmax(hairs.radii[j], hairs.radii[j + 1]);
                if fmin(p0.z, p1.z) - r / sh >= 1.0 {
                    continue; // wholly above the top shell
                }
                // The footprint's half-height is at most r + half a cell + half a step, and a
                // step is at most the segment: margin the segment's own y range by r + a cell.
                let m = r + 2.0 * half_cell;
                let b0 = fast_floor((fmin(p0.y, p1.y) - m) * rows).div_euclid(band_rows as i64);
                let b1 = fast_floor((fmax(p0.y, p1.y) + m) * rows).div_euclid(band_rows as i64);
                if b1 - b0 + 1 >= bands as i64 {
                    bins.iter_mut().for_each(|bin| bin.push(j as u32));
                } else {
                    for b in b0..=b1 {
                        bins[b.rem_euclid(bands as i64) as usize].push(j as u32);
                    }
                }
            }
            bins
        })
        .collect();
    (0..bands)
        .map(|b| {
            let mut bin = Vec::with_capacity(parts.iter().map(|p| p[b].len()).sum());
            for p in &parts {
                bin.extend_from_slice(&p[b]);
            }
            bin
        })
        .collect()
}

/// Encodes an accumulated slice into RGBA8 `out` and clears the accumulator for reuse.
fn encode_slice(acc: &mut [Acc], out: &mut [u8]) {
    let empty = encode_cell([0.0; 4]);
    for (a, px) in acc.iter_mut().zip(out.chunks_exact_mut(4)) {
        // Most texels of the upper slices hold no hair: skip the normalisation there.
        let bytes = if a.v == Vec4::ZERO {
            empty
        } else {
            encode_hair_cell(a.v.to_array(), a.rho)
        };
        px.copy_from_slice(&bytes);
        *a = Acc::ZERO;
    }
}

/// Adds `v` spread by a box footprint, [cx - hx, cx + hx] x [cy - hy, cy + hy] in tile space,
/// over the wrapping `w` x `h` grid (both powers of two) restricted to the band of rows
/// `row0 .. row0 + band_rows` held in `acc`: each cell gets `v` times the fraction of the box
/// it overlaps (exact 1D overlaps, so over the whole grid the weights sum to one).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn splat_box(
    acc: &mut [Acc],
    w: u32,
    h: u32,
    row0: usize,
    band_rows: usize,
    c: Vec3,
    hx: f32,
    hy: f32,
    v: Acc,
) {
    let (wf, hf) = (w as f32, h as f32);
    let (ax, bx) = ((c.x - hx) * wf, (c.x + hx) * wf);
    let (ay, by) = ((c.y - hy) * hf, (c.y + hy) * hf);
    let v = v / ((bx - ax) * (by - ay));
    let (ix0, ix1) = (fast_floor(ax), fast_floor(bx));
    let (iy0, iy1) = (fast_floor(ay), fast_floor(by));
    let (wmask, hmask) = (w as i64 - 1, h as i64 - 1);
    for iy in iy0..=iy1 {
        let row = ((iy & hmask) as usize).wrapping_sub(row0);
        if row >= band_rows {
            continue;
        }
        // Weights are never negative: ay <= iy0 + 1 and by >= iy1.
        let wy = fmin(by, (iy + 1) as f32) - fmax(ay, iy as f32);
        let start = row * w as usize;
        let row = &mut acc[start..start + w as usize];
        let vy = v * wy;
        for ix in ix0..=ix1 {
            let wx = fmin(bx, (ix + 1) as f32) - fmax(ax, ix as f32);
            row[(ix & wmask) as usize] += vy * wx;
        }
    }
}

/// Rasterises the segments of `bin` into the band of rows `row0 .. row0 + band_rows` of every
/// slice, adding to `acc` (zeroed; slice by slice, band_rows x W cells of tangent sum and
/// alpha each).
fn rasterise_band(
    hairs: &Hairs,
    bin: &[u32],
    row0: usize,
    band_rows: usize,
    size: VolumeSize,
    cells: Vec3,
    acc: &mut [Acc],
) {
    let (w, h) = (size.width, size.height);
    let slices = size.slices as usize;
    let sh = hairs.shell_height;
    // Alpha per unit of isotropic hair volume: one cell of normalised tile space has volume
    // 1 / (W H N), and isotropic volume maps to normalised volume by 1 / shell_height.
    let alpha_per_volume = cells.x * cells.y * cells.z / sh;
    let half_cell = Vec3::splat(0.5) / cells;
    let inv_sh = 1.0 / sh;
    let slice_cells = band_rows * w as usize;
    // Band rows in tile space, widened by the largest footprint a step can have, to skip the
    // steps that cannot reach the band.
    let (y_lo, y_hi) = (row0 as f32 / cells.y, (row0 + band_rows) as f32 / cells.y);
    // Steps are cut to half a cell across only: a step's volume is spread exactly over its own
    // z extent, so its length in z needs no limit.
    let step_cells = Vec3::new(cells.x, cells.y, 0.0);
    for &j in bin {
        let j = j as usize;
        let seg = SegmentSteps::new(
            hairs.points[j],
            hairs.points[j + 1],
            hairs.radii[j],
            hairs.radii[j + 1],
            sh,
            step_cells,
        );
        let ext = seg.step_half_extent();
        let rho = hair_random(j / hairs.points_per_hair);
        let t = Acc {
            v: seg.tangent.extend(1.0),
            rho,
        };
        // Alpha of one step per unit squared radius: pi r^2 * step length * alpha per volume.
        let volume_scale = std::f32::consts::PI * seg.step_len * alpha_per_volume;
        let reach_y = fmax(fmax(seg.r0, seg.r1), half_cell.y) + ext.y + half_cell.y;
        for s in 0..seg.n {
            let (c, r) = seg.step(s);
            // Skip steps whose footprint misses the band's rows (wrapping).
            let dy = wrap_offset(c.y - 0.5 * (y_lo + y_hi));
            if dy.abs() > 0.5 * (y_hi - y_lo) + reach_y {
                continue;
            }
            // Vertical footprint: the hair's thickness or the step's own rise, whichever is more.
            let hz = fmax(fmax(r * inv_sh, ext.z), 1e-7);
            let (zl, zh) = (c.z - hz, c.z + hz);
            if zl >= 1.0 {
                continue; // above the top shell
            }
            let k0 = fast_floor(zl * cells.z).clamp(0, slices as i64 - 1) as usize;
            let k1 = fast_floor(zh * cells.z).clamp(0, slices as i64 - 1) as usize;
            let hx = fmax(fmax(r, half_cell.x), ext.x);
            let hy = fmax(fmax(r, half_cell.y), ext.y);
            let base = volume_scale * r * r / (2.0 * hz);
            for k in k0..=k1 {
                // Slice 0 also takes whatever pokes below the surface.
                let z_lo = if k == 0 {
                    f32::NEG_INFINITY
                } else {
                    k as f32 / cells.z
                };
                let z_hi = (k + 1) as f32 / cells.z;
                let overlap = fmin(zh, z_hi) - fmax(zl, z_lo);
                if overlap <= 0.0 {
                    continue;
                }
                let acc = &mut acc[k * slice_cells..(k + 1) * slice_cells];
                splat_box(acc, w, h, row0, band_rows, c, hx, hy, t * (base * overlap));
            }
        }
    }
}
