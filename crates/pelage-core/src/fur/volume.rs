//! Voxelizing hairs into the tiling fur volume: N slices of W x H RGBA8 texels.
//!
//! Slice k covers heights [k/N, (k+1)/N) of tile space (slice 0 also takes whatever footprint
//! pokes below the surface; hair above the top shell is cut off). A texel's alpha is the hair
//! volume fraction of its cell, clamped to 1: the sum over texels of alpha times cell volume is
//! the hairs' volume (length times cross-section), until cells saturate. Its RGB is the mean
//! hair tangent (root -> tip, isotropic, unit) of the hair in it, weighted by volume and
//! encoded t * 0.5 + 0.5; an empty texel holds +z. x and y wrap, so the slices tile.
//!
//! Parallel by slice: segments are first binned (sequentially, in hair order) into the slices
//! their footprint can touch, then each slice is rasterised on its own thread into its own
//! accumulator. Every texel therefore sums its contributions in the same order whatever the
//! thread count, and the bytes are deterministic.

use super::hairs::Hairs;
use super::splat::{SegmentSteps, wrapped_box};
use glam::Vec3;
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
    let t = if len > 1e-20 { t / len } else { Vec3::Z };
    let [r, g, b] = encode_tangent(t);
    [r, g, b, (acc[3].clamp(0.0, 1.0) * 255.0 + 0.5) as u8]
}

/// Rasterises every hair into the slices, calling `on_slice` once per finished slice (from any
/// thread). Returns level 0: `slices` RGBA8 images, packed.
pub fn voxelize(hairs: &Hairs, size: VolumeSize, on_slice: &(dyn Fn() + Sync)) -> Vec<u8> {
    let VolumeSize {
        slices,
        width,
        height,
    } = size;
    let cells = Vec3::new(width as f32, height as f32, slices as f32);
    let sh = hairs.shell_height;
    let pph = hairs.points_per_hair;

    // Bin each segment into the slices its footprint's z range reaches. A segment's index is
    // the index of its first point.
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); slices as usize];
    for h in 0..hairs.len() {
        for j in h * pph..(h + 1) * pph - 1 {
            let (z0, z1) = (hairs.points[j].z, hairs.points[j + 1].z);
            let r = hairs.radii[j].max(hairs.radii[j + 1]) / sh;
            let lo = z0.min(z1) - r;
            let hi = z0.max(z1) + r;
            if lo >= 1.0 {
                continue;
            }
            let k0 = ((lo * cells.z).floor().max(0.0) as u32).min(slices - 1);
            let k1 = ((hi * cells.z).floor().max(0.0) as u32).min(slices - 1);
            for bin in &mut bins[k0 as usize..=k1 as usize] {
                bin.push(j as u32);
            }
        }
    }

    let slice_len = width as usize * height as usize;
    let out: Vec<Vec<u8>> = bins
        .par_iter()
        .enumerate()
        .map(|(k, bin)| {
            let bytes = rasterise_slice(hairs, bin, k as u32, size, cells);
            on_slice();
            bytes
        })
        .collect();
    let mut level0 = Vec::with_capacity(slice_len * 4 * slices as usize);
    for s in out {
        level0.extend_from_slice(&s);
    }
    level0
}

/// Rasterises the segments of `bin` into slice `k`.
fn rasterise_slice(hairs: &Hairs, bin: &[u32], k: u32, size: VolumeSize, cells: Vec3) -> Vec<u8> {
    let (w, h) = (size.width, size.height);
    let sh = hairs.shell_height;
    let mut acc = vec![[0.0f32; 4]; w as usize * h as usize];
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
    for &j in bin {
        let j = j as usize;
        let seg = SegmentSteps::new(
            hairs.points[j],
            hairs.points[j + 1],
            hairs.radii[j],
            hairs.radii[j + 1],
            sh,
            cells,
        );
        let ext = seg.step_half_extent();
        let t = seg.tangent;
        // Alpha of one step per unit squared radius: pi r^2 * step length * alpha per volume.
        let volume_scale = std::f32::consts::PI * seg.step_len * alpha_per_volume;
        // Only the steps whose footprint can reach this slice: z is linear along the segment,
        // so they form one run of step indices (found conservatively, checked exactly below).
        let reach = seg.r0.max(seg.r1) * inv_sh + ext.z;
        let (first, last) = if seg.d.z.abs() > 1e-12 {
            let ta = (z_lo - reach - seg.p0.z) / seg.d.z;
            let tb = (z_hi + reach - seg.p0.z) / seg.d.z;
            let n = seg.n as f32;
            let lo = (ta.min(tb) * n - 1.0).max(0.0);
            let hi = (ta.max(tb) * n + 1.0).min(n);
            (lo as u32, hi as u32)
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
            wrapped_box(c.y, hy, h, |iy, wy| {
                let row = &mut acc[iy * w as usize..(iy + 1) * w as usize];
                let by = base * wy;
                wrapped_box(c.x, hx, w, |ix, wx| {
                    let a = by * wx;
                    let cell = &mut row[ix];
                    cell[0] += a * t.x;
                    cell[1] += a * t.y;
                    cell[2] += a * t.z;
                    cell[3] += a;
                });
            });
        }
    }
    acc.iter().flat_map(|&a| encode_cell(a)).collect()
}
