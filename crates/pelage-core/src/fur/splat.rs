//! Shared rasterisation of hair segments: cutting a segment into short steps and spreading
//! each step's hair volume over the cells its footprint overlaps.
//!
//! A step is a piece of the segment no longer than half a cell across (x, y) and one cell up
//! (z). Spreading a step's volume evenly over its own z extent is exact for a straight
//! segment, so z needs no finer steps; x and y need them because the footprint there is
//! centred on the step's midpoint. Its footprint is
//! a box: half-width max(radius, half a cell, half the step's extent) across each axis, so a
//! thin hair is prefiltered to at least one cell (antialiased) and a thick one covers as many
//! cells as it is wide. The box's weights over the cells are the exact 1D overlaps divided by
//! the box width, so they sum to one and the bake conserves hair volume.

use glam::Vec3;

/// A segment cut into steps, in tile space (z normalised to the shell height).
#[derive(Debug, Clone, Copy)]
pub(crate) struct SegmentSteps {
    pub p0: Vec3,
    /// p1 - p0.
    pub d: Vec3,
    pub r0: f32,
    pub r1: f32,
    /// Number of steps.
    pub n: u32,
    /// 1 / n.
    pub inv_n: f32,
    /// Unit tangent root -> tip in isotropic space (the physical direction).
    pub tangent: Vec3,
    /// Isotropic length of one step.
    pub step_len: f32,
}

impl SegmentSteps {
    /// Cuts p0..p1 into steps of at most half a cell, where `cells` is the grid resolution per
    /// unit of tile space along x, y and z (an axis given 0 does not limit the step: the volume
    /// spreads each step exactly over its z extent, so it passes z = 0).
    pub fn new(
        p0: Vec3,
        p1: Vec3,
        r0: f32,
        r1: f32,
        shell_height: f32,
        cells: Vec3,
    ) -> SegmentSteps {
        let d = p1 - p0;
        let extent = (d.abs() * cells).max_element();
        let n = fast_ceil((extent * 2.0).min((1 << 16) as f32)).clamp(1, 1 << 16) as u32;
        let iso = Vec3::new(d.x, d.y, d.z * shell_height);
        let len = iso.length();
        let tangent = if len > 0.0 { iso / len } else { Vec3::Z };
        SegmentSteps {
            p0,
            d,
            r0,
            r1,
            n,
            inv_n: 1.0 / n as f32,
            tangent,
            step_len: len / n as f32,
        }
    }

    /// Centre and radius of step `k`.
    #[inline]
    pub fn step(&self, k: u32) -> (Vec3, f32) {
        let t = (k as f32 + 0.5) * self.inv_n;
        (self.p0 + self.d * t, self.r0 + (self.r1 - self.r0) * t)
    }

    /// Half the extent of one step along each axis, tile space.
    pub fn step_half_extent(&self) -> Vec3 {
        self.d.abs() * (0.5 * self.inv_n)
    }
}

/// floor() without a libm call (x86-64's baseline has no rounding instruction); exact for
/// the small magnitudes of cell coordinates.
#[inline]
pub(crate) fn fast_floor(v: f32) -> i64 {
    let i = v as i64;
    if (i as f32) > v { i - 1 } else { i }
}

/// min() for values known not to be NaN: one instruction, where `f32::min` also handles NaN.
#[inline(always)]
pub(crate) fn fmin(a: f32, b: f32) -> f32 {
    if a < b { a } else { b }
}

/// max() for values known not to be NaN, like [`fmin`].
#[inline(always)]
pub(crate) fn fmax(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// ceil() without a libm call, like [`fast_floor`].
#[inline]
pub(crate) fn fast_ceil(v: f32) -> i64 {
    -fast_floor(-v)
}

/// `v` minus the nearest whole number, in [-0.5, 0.5]: the wrapped offset on the tile.
#[inline]
pub(crate) fn wrap_offset(v: f32) -> f32 {
    v - fast_floor(v + 0.5) as f32
}

/// Calls `f(index, weight)` for each of the `res` wrapping cells (cell i covers
/// [i/res, (i+1)/res)) overlapped by the box [c - h, c + h], with weights summing to one.
#[inline]
pub(crate) fn wrapped_box(c: f32, h: f32, res: u32, mut f: impl FnMut(usize, f32)) {
    let a = (c - h) * res as f32;
    let b = (c + h) * res as f32;
    let inv = 1.0 / (b - a);
    let i0 = fast_floor(a);
    let i1 = fast_floor(b);
    for i in i0..=i1 {
        let lo = a.max(i as f32);
        let hi = b.min((i + 1) as f32);
        if hi > lo {
            f(i.rem_euclid(i64::from(res)) as usize, (hi - lo) * inv);
        }
    }
}

/// Like [`wrapped_box`] but clamped: the part of the box past either end lands in the end cell.
#[inline]
pub(crate) fn clamped_box(c: f32, h: f32, res: u32, mut f: impl FnMut(usize, f32)) {
    let a = (c - h) * res as f32;
    let b = (c + h) * res as f32;
    let inv = 1.0 / (b - a);
    let last = i64::from(res) - 1;
    let i0 = fast_floor(a).clamp(0, last);
    let i1 = fast_floor(b).clamp(0, last);
    for i in i0..=i1 {
        let lo = if i == 0 { a } else { a.max(i as f32) };
        let hi = if i == last { b } else { b.min((i + 1) as f32) };
        if hi > lo {
            f(i as usize, (hi - lo) * inv);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_weights_sum_to_one_and_wrap() {
        let mut got = Vec::new();
        wrapped_box(0.001, 0.01, 64, |i, w| got.push((i, w)));
        let total: f32 = got.iter().map(|g| g.1).sum();
        assert!((total - 1.0).abs() < 1e-5, "{got:?}");
        assert!(
            got.iter().any(|g| g.0 == 63) && got.iter().any(|g| g.0 == 0),
            "{got:?}"
        );
        let mut sum = 0.0;
        clamped_box(0.999, 0.05, 16, |i, w| {
            assert_eq!(i, 15);
            sum += w;
        });
        assert!((sum - 1.0).abs() < 1e-5);
    }

    #[test]
    fn fast_floor_and_wrap_match_std() {
        for v in [-2.5f32, -1.0, -0.3, 0.0, 0.2, 0.999, 1.0, 7.5, 63.99] {
            assert_eq!(fast_floor(v), v.floor() as i64, "{v}");
            assert_eq!(fast_ceil(v), v.ceil() as i64, "{v}");
            assert!(
                (wrap_offset(v) - (v - v.round())).abs() < 1e-6
                    || (wrap_offset(v).abs() - 0.5).abs() < 1e-6,
                "{v}"
            );
        }
    }

    #[test]
    fn steps_are_at_most_half_a_cell() {
        let s = SegmentSteps::new(
            Vec3::ZERO,
            Vec3::new(0.1, 0.0, 0.5),
            0.001,
            0.001,
            0.1,
            Vec3::new(64.0, 64.0, 4.0),
        );
        assert_eq!(s.n, 13); // 0.1 * 64 = 6.4 cells -> 12.8 -> 13 steps
        assert!((s.step_len * 13.0 - Vec3::new(0.1, 0.0, 0.05).length()).abs() < 1e-6);
    }
}
