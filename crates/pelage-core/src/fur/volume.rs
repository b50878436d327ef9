//! Voxelizing hairs into the tiling fur volume: N slices of W x H RGBA8 texels.
//!
//! Slice k covers heights [k/N, (k+1)/N) of tile space (slice 0 also takes whatever footprint
//! pokes below the surface; hair above the top shell is cut off). A texel's alpha is the hair
//! volume fraction of its cell, clamped to 1: the sum over texels of alpha times cell volume is
//! the hairs' volume (length times cross-section), until cells saturate. Its RGB is the mean
//! hair tangent (root -> tip, isotropic, unit) of the hair in it, weighted by volume and
//! encoded t * 0.5 + 0.5; an empty texel holds +z. x and y wrap, so the slices tile.
//!
//! Parallel by slice: segments are first binned (in hair order) into the slices their footprint
//! can touch, then each slice is rasterised on its own thread into its own accumulator (reused
//! from slice to slice) and encoded straight into the output. Every texel therefore sums its
//! contributions in the same order whatever the thread count, and the bytes are deterministic.

use super::hairs::Hairs;
use super::splat::{SegmentSteps, fast_ceil, fast_floor};
use glam::{Vec3, Vec4};
use rayon::prelude::*;

/// The baked volume: `levels[0]` is the full-size mip, every level holds all slices in order.
#[derive(Debug, Clone, PartialEq)]
pub struct FurVolume {
    pub slices: u32,
    pub width: u32,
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
    pub slices: u32,
    pub width: u32,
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

/// Rasterises every hair into the slices, calling `on_slice` once per finished slice (from any
/// thread). Returns level 0: `slices` RGBA8 images, packed.
pub fn voxelize(hairs: &Hairs, size: VolumeSize, on_slice: &(dyn Fn() + Sync)) -> Vec<u8> {
    let slice_len = size.width as usize * size.height as usize;
    let mut level0 = vec![0u8; slice_len * 4 * size.slices as usize];
    voxelize_into(hairs, size, &mut level0, on_slice);
    level0
}

/// [`voxelize`] into `level0` (`slices * width * height * 4` bytes, overwritten).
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
    let bins = bin_segments(hairs, slices, cells.z);
    let slice_len = width as usize * height as usize;
    level0
        .par_chunks_exact_mut(slice_len * 4)
        .zip(bins.par_iter())
        .enumerate()
        .for_each_init(
            || vec![Vec4::ZERO; slice_len],
            |acc, (k, (out, bin))| {
                rasterise_slice(hairs, bin, k as u32, size, cells, acc);
                encode_slice(acc, out);
                on_slice();
            },
        );
}

/// Bins each segment into the slices its footprint's z range reaches; a segment's index is the
/// index of its first point. Hairs are cut into a few chunks binned in parallel, then each
/// slice's lists are joined in chunk order: the bins hold segments in hair order whatever the
/// thread count.
fn bin_segments(hairs: &Hairs, slices: u32, cells_z: f32) -> Vec<Vec<u32>> {
    let sh = hairs.shell_height;
    let pph = hairs.points_per_hair;
    let n_hairs = hairs.len();
    // A fixed chunk count (not the thread count) keeps the result independent of the pool.
    const CHUNKS: usize = 8;
    let per = n_hairs.div_ceil(CHUNKS).max(1);
    let parts: Vec<Vec<Vec<u32>>> = (0..CHUNKS)
        .into_par_iter()
        .map(|c| {
            let mut bins: Vec<Vec<u32>> = vec![Vec::new(); slices as usize];
            let hairs_range = (c * per).min(n_hairs)..((c + 1) * per).min(n_hairs);
            for j in hairs_range.start * pph..hairs_range.end * pph {
                if (j + 1) % pph == 0 {
                    continue; // the last point of a hair starts no segment
                }
                let (z0, z1) = (hairs.points[j].z, hairs.points[j + 1].z);
                let r = hairs.radii[j].max(hairs.radii[j + 1]) / sh;
                let lo = z0.min(z1) - r;
                let hi = z0.max(z1) + r;
                if lo >= 1.0 {
                    continue;
                }
                let k0 = ((lo * cells_z).floor().max(0.0) as u32).min(slices - 1);
                let k1 = ((hi * cells_z).floor().max(0.0) as u32).min(slices - 1);
                for bin in &mut bins[k0 as usize..=k1 as usize] {
                    bin.push(j as u32);
                }
            }
            bins
        })
        .collect();
    (0..slices as usize)
        .map(|k| {
            let mut bin = Vec::with_capacity(parts.iter().map(|p| p[k].len()).sum());
            for p in &parts {
                bin.extend_from_slice(&p[k]);
            }
            bin
        })
        .collect()
}

/// Encodes an accumulated slice into RGBA8 `out` and clears the accumulator for reuse.
fn encode_slice(acc: &mut [Vec4], out: &mut [u8]) {
    let empty = encode_cell([0.0; 4]);
    for (a, px) in acc.iter_mut().zip(out.chunks_exact_mut(4)) {
        // Most texels of the upper slices hold no hair: skip the normalisation there.
        let bytes = if *a == Vec4::ZERO {
            empty
        } else {
            encode_cell(a.to_array())
        };
        px.copy_from_slice(&bytes);
        *a = Vec4::ZERO;
    }
}

/// Adds `v` spread by a box footprint, [cx - hx, cx + hx] x [cy - hy, cy + hy] in tile space,
/// over the wrapping `w` x `h` grid `acc` (both powers of two): each cell gets `v` times the
/// fraction of the box it overlaps (exact 1D overlaps, so the weights sum to one).
#[inline(always)]
fn splat_box(acc: &mut [Vec4], w: u32, h: u32, c: Vec3, hx: f32, hy: f32, v: Vec4) {
    let (wf, hf) = (w as f32, h as f32);
    let (ax, bx) = ((c.x - hx) * wf, (c.x + hx) * wf);
    let (ay, by) = ((c.y - hy) * hf, (c.y + hy) * hf);
    let v = v / ((bx - ax) * (by - ay));
    let (ix0, ix1) = (fast_floor(ax), fast_floor(bx));
    let (iy0, iy1) = (fast_floor(ay), fast_floor(by));
    let (wmask, hmask) = (w as i64 - 1, h as i64 - 1);
    for iy in iy0..=iy1 {
        // Weights are never negative: ay <= iy0 + 1 and by >= iy1.
        let wy = by.min((iy + 1) as f32) - ay.max(iy as f32);
        let start = (iy & hmask) as usize * w as usize;
        let row = &mut acc[start..start + w as usize];
        let vy = v * wy;
        for ix in ix0..=ix1 {
            let wx = bx.min((ix + 1) as f32) - ax.max(ix as f32);
            row[(ix & wmask) as usize] += vy * wx;
        }
    }
}

/// Rasterises the segments of `bin` into slice `k`, adding to `acc` (zeroed, W x H cells of
/// tangent sum and alpha).
fn rasterise_slice(
    hairs: &Hairs,
    bin: &[u32],
    k: u32,
    size: VolumeSize,
    cells: Vec3,
    acc: &mut [Vec4],
) {
    let (w, h) = (size.width, size.height);
    let sh = hairs.shell_height;
    // Alpha per unit of isotropic hair volume: one cell of normalised tile space has volume
    // 1 / (W H N), and isotropic volume maps to normalised volume by 1 / shell_height.
    let alpha_per_volume = cells.x * cells.y * cells.z / sh;
    let z_lo = if k == 0 {
        f32::NEG_INFINITY
    } else {
        k as f32 / cells.z
    };
    let z_hi = (k + 1) as f32 / cells.z;
    let half_cell = Vec3::splat(0.5) / cells;
    let inv_sh = 1.0 / sh;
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
        let t = seg.tangent.extend(1.0);
        // Alpha of one step per unit squared radius: pi r^2 * step length * alpha per volume.
        let volume_scale = std::f32::consts::PI * seg.step_len * alpha_per_volume;
        // Only the steps whose footprint can reach this slice: z is linear along the segment,
        // so they form one run of step indices (found conservatively, checked exactly below).
        let reach = seg.r0.max(seg.r1) * inv_sh + ext.z;
        let (first, last) = if seg.d.z.abs() > 1e-12 {
            // Step s is centred at z(s) = p0.z + d.z (s + 0.5) / n and reaches `reach` either
            // side. The margin guards rounding: a hundredth of a step, plus the error of the
            // z differences (a few ulps) measured in steps, large for a nearly flat segment.
            let n = seg.n as f32;
            let margin = 0.01 + 1e-5 * n / seg.d.z.abs();
            let ta = (z_lo - reach - seg.p0.z) / seg.d.z * n - 0.5;
            let tb = (z_hi + reach - seg.p0.z) / seg.d.z * n - 0.5;
            let lo = (ta.min(tb) - margin).max(0.0);
            let hi = (ta.max(tb) + margin).min(n - 1.0);
            if hi < lo {
                continue;
            }
            (fast_ceil(lo) as u32, fast_floor(hi) as u32 + 1)
        } else {
            (0, seg.n)
        };
        for s in first..last.min(seg.n) {
            let (c, r) = seg.step(s);
            // Vertical footprint: the hair's thickness or the step's own rise, whichever is more.
            let hz = (r * inv_sh).max(ext.z).max(1e-7);
            let overlap = (c.z + hz).min(z_hi) - (c.z - hz).max(z_lo);
            if overlap <= 0.0 {
                continue;
            }
            let wz = overlap / (2.0 * hz);
            let base = volume_scale * r * r * wz;
            let hx = r.max(half_cell.x).max(ext.x);
            let hy = r.max(half_cell.y).max(ext.y);
            splat_box(acc, w, h, c, hx, hy, t * base);
        }
    }
}
