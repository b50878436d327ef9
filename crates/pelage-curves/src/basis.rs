//! Cubic and linear curve evaluation after the UsdGeomBasisCurves schema: how one curve's
//! control points split into segments (`vstep`, wrap, pinned phantom points), and the weights
//! of each basis at a parameter. Pure arithmetic, no USD types.
//!
//! Symbols: `n` a curve's authored vertex count, `S` its segment count, `t` in [0, 1] the
//! parameter along one segment, `P_i` the control points.

/// The basis of a BasisCurves prim: `type = "linear"`, or `type = "cubic"` with this `basis`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Basis {
    /// Straight segments between consecutive points.
    Linear,
    /// Cubic Bezier: passes through every third point (`vstep` 3).
    Bezier,
    /// Uniform cubic B-spline: smooth, passes near its points (`vstep` 1).
    BSpline,
    /// Uniform Catmull-Rom: passes through every point but the end ones (`vstep` 1).
    CatmullRom,
}

/// The `wrap` of a BasisCurves prim.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wrap {
    /// Open curves.
    Nonperiodic,
    /// Closed loops: the last segments reach back to the first points.
    Periodic,
    /// Open curves that start and end at their end points (bspline and catmullRom; the others
    /// read it as nonperiodic).
    Pinned,
}

/// How one curve of `n` authored points is evaluated: a view of the expanded curve (pinned
/// phantom points added) in terms of the authored indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct CurvePlan {
    basis: Basis,
    periodic: bool,
    /// Authored control points.
    n: usize,
    /// Phantom points added at each end (pinned: 2 for bspline, 1 for catmullRom).
    pad: usize,
    /// Segments of the expanded curve.
    segments: usize,
    /// `varying` values the schema expects for this curve (authored, before any padding).
    varying: usize,
    /// Varying values repeated at each end to match the expanded segments (pinned bspline: 1).
    vpad: usize,
}

/// One polyline point: a weighted sum of up to four authored control points (indices local to
/// the curve), and where it falls between two `varying` values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sample {
    pub idx: [usize; 4],
    pub w: [f32; 4],
    /// Varying values `a` and `b` (local to the curve), and the parameter between them.
    pub var: (usize, usize, f32),
}

impl CurvePlan {
    /// The plan of a curve of `n >= 1` points, or the schema's rule it breaks.
    pub fn new(basis: Basis, wrap: Wrap, n: usize) -> Result<Self, &'static str> {
        // Pinned only changes bspline and catmullRom (the schema: "a special case of
        // nonperiodic" that the other bases ignore).
        let wrap = match (basis, wrap) {
            (Basis::Linear | Basis::Bezier, Wrap::Pinned) => Wrap::Nonperiodic,
            _ => wrap,
        };
        let periodic = wrap == Wrap::Periodic;
        let plan = |pad, segments, varying, vpad| CurvePlan {
            basis,
            periodic,
            n,
            pad,
            segments,
            varying,
            vpad,
        };
        match (basis, wrap) {
            (Basis::Linear, Wrap::Periodic) if n >= 2 => Ok(plan(0, n, n, 0)),
            (Basis::Linear, Wrap::Periodic) => Err("linear periodic curves need at least 2 points"),
            (Basis::Linear, _) if n >= 2 => Ok(plan(0, n - 1, n, 0)),
            (Basis::Linear, _) => Err("linear curves need at least 2 points"),
            (Basis::Bezier, Wrap::Periodic) if n >= 3 && n.is_multiple_of(3) => {
                Ok(plan(0, n / 3, n / 3, 0))
            }
            (Basis::Bezier, Wrap::Periodic) => {
                Err("cubic bezier periodic curves need 3 x segments (>= 3) points")
            }
            (Basis::Bezier, _) if n >= 4 && (n - 1).is_multiple_of(3) => {
                let s = (n - 1) / 3;
                Ok(plan(0, s, s + 1, 0))
            }
            (Basis::Bezier, _) => Err("cubic bezier curves need 3 x segments + 1 (>= 4) points"),
            (_, Wrap::Periodic) if n >= 3 => Ok(plan(0, n, n, 0)),
            (_, Wrap::Periodic) => {
                Err("cubic bspline/catmullRom periodic curves need at least 3 points")
            }
            (_, Wrap::Nonperiodic) if n >= 4 => Ok(plan(0, n - 3, n - 2, 0)),
            (_, Wrap::Nonperiodic) => {
                Err("cubic bspline/catmullRom nonperiodic curves need at least 4 points")
            }
            // Pinned, after HdsiPinnedCurveExpandingSceneIndex: a bspline's end points repeated
            // twice more (B(0) of P0 P0 P0 P1 is P0), a catmullRom's once (the segment from P0
            // to P1 then has tangent P1 - P0). Authored varying: n - 1 segments + 1.
            (Basis::BSpline, Wrap::Pinned) if n >= 2 => Ok(plan(2, n + 1, n, 1)),
            (Basis::CatmullRom, Wrap::Pinned) if n >= 2 => Ok(plan(1, n - 1, n, 0)),
            (_, Wrap::Pinned) => {
                Err("cubic bspline/catmullRom pinned curves need at least 2 points")
            }
        }
    }

    /// The number of `varying` (and `faceVarying`) values this curve takes.
    pub fn varying_count(&self) -> usize {
        self.varying
    }

    /// The number of polyline points [`Self::samples`] yields for `k` samples a segment.
    pub fn sample_count(&self, k: usize) -> usize {
        let k = self.per_segment(k);
        self.segments * k + 1
    }

    fn per_segment(&self, k: usize) -> usize {
        match self.basis {
            Basis::Linear => 1,
            _ => k.clamp(1, 64),
        }
    }

    /// The polyline, root first: each segment at t = 0, 1/k, ..., (k-1)/k, then the last
    /// segment's end (for a periodic curve, its start again). Linear curves take k = 1: their
    /// control points.
    pub fn samples(&self, k: usize) -> impl Iterator<Item = Sample> + '_ {
        let k = self.per_segment(k);
        let last = self.segments - 1;
        (0..self.segments)
            .flat_map(move |j| (0..k).map(move |s| (j, s as f32 / k as f32)))
            .chain(std::iter::once((last, 1.0)))
            .map(|(j, t)| self.sample(j, t))
    }

    fn sample(&self, j: usize, t: f32) -> Sample {
        let vstep = if self.basis == Basis::Bezier { 3 } else { 1 };
        let e = j * vstep;
        let (idx, w) = match self.basis {
            Basis::Linear => {
                let (a, b) = (self.vertex(e), self.vertex(e + 1));
                ([a, b, b, b], [1.0 - t, t, 0.0, 0.0])
            }
            basis => (
                [
                    self.vertex(e),
                    self.vertex(e + 1),
                    self.vertex(e + 2),
                    self.vertex(e + 3),
                ],
                weights(basis, t),
            ),
        };
        Sample {
            idx,
            w,
            var: (self.varying_index(j), self.varying_index(j + 1), t),
        }
    }

    /// The authored index behind expanded index `e`.
    fn vertex(&self, e: usize) -> usize {
        if self.periodic {
            e % self.n
        } else {
            e.saturating_sub(self.pad).min(self.n - 1)
        }
    }

    fn varying_index(&self, v: usize) -> usize {
        if self.periodic {
            v % self.varying
        } else {
            v.saturating_sub(self.vpad).min(self.varying - 1)
        }
    }
}

/// The four cubic weights at `t` (the basis matrices of the BasisCurves schema and of
/// RenderMan's `RiCurves`, applied to [1 t t^2 t^3]).
pub(crate) fn weights(basis: Basis, t: f32) -> [f32; 4] {
    let (t2, t3) = (t * t, t * t * t);
    let u = 1.0 - t;
    match basis {
        Basis::Linear => [u, t, 0.0, 0.0],
        Basis::Bezier => [u * u * u, 3.0 * t * u * u, 3.0 * t2 * u, t3],
        Basis::BSpline => [
            u * u * u / 6.0,
            (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
            t3 / 6.0,
        ],
        Basis::CatmullRom => [
            0.5 * (-t3 + 2.0 * t2 - t),
            0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
            0.5 * (-3.0 * t3 + 4.0 * t2 + t),
            0.5 * (t3 - t2),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(plan: &CurvePlan, k: usize, p: &[f32]) -> Vec<f32> {
        plan.samples(k)
            .map(|s| (0..4).map(|i| s.w[i] * p[s.idx[i]]).sum())
            .collect()
    }

    #[test]
    fn weights_sum_to_one() {
        for basis in [
            Basis::Linear,
            Basis::Bezier,
            Basis::BSpline,
            Basis::CatmullRom,
        ] {
            for i in 0..=10 {
                let sum: f32 = weights(basis, i as f32 / 10.0).iter().sum();
                assert!((sum - 1.0).abs() < 1e-6, "{basis:?}: {sum}");
            }
        }
    }

    #[test]
    fn counts_follow_the_schema() {
        let plan = |b, w, n| CurvePlan::new(b, w, n).map(|p| (p.segments, p.varying_count()));
        assert_eq!(plan(Basis::Linear, Wrap::Nonperiodic, 5), Ok((4, 5)));
        assert_eq!(plan(Basis::Linear, Wrap::Periodic, 5), Ok((5, 5)));
        assert!(plan(Basis::Linear, Wrap::Nonperiodic, 1).is_err());
        assert_eq!(plan(Basis::Bezier, Wrap::Nonperiodic, 7), Ok((2, 3)));
        assert_eq!(plan(Basis::Bezier, Wrap::Pinned, 7), Ok((2, 3)));
        assert!(plan(Basis::Bezier, Wrap::Nonperiodic, 6).is_err());
        assert_eq!(plan(Basis::Bezier, Wrap::Periodic, 6), Ok((2, 2)));
        assert_eq!(plan(Basis::BSpline, Wrap::Nonperiodic, 6), Ok((3, 4)));
        assert!(plan(Basis::CatmullRom, Wrap::Nonperiodic, 3).is_err());
        assert_eq!(plan(Basis::BSpline, Wrap::Periodic, 3), Ok((3, 3)));
        assert_eq!(plan(Basis::BSpline, Wrap::Pinned, 2), Ok((3, 2)));
        assert_eq!(plan(Basis::CatmullRom, Wrap::Pinned, 5), Ok((4, 5)));
    }

    #[test]
    fn catmull_rom_passes_through_interior_points() {
        let p = [0.0, 1.0, 4.0, 2.0, 7.0];
        let plan = CurvePlan::new(Basis::CatmullRom, Wrap::Nonperiodic, 5).unwrap();
        let y = eval(&plan, 4, &p);
        assert_eq!(y.len(), 2 * 4 + 1);
        assert_eq!([y[0], y[4], y[8]], [1.0, 4.0, 2.0]);
    }

    #[test]
    fn pinned_reaches_both_ends() {
        let p = [3.0, 1.0, 4.0, 1.0, 5.0];
        for basis in [Basis::BSpline, Basis::CatmullRom] {
            let plan = CurvePlan::new(basis, Wrap::Pinned, 5).unwrap();
            let y = eval(&plan, 5, &p);
            assert!((y[0] - 3.0).abs() < 1e-6, "{basis:?} starts at {}", y[0]);
            assert!(
                (y[y.len() - 1] - 5.0).abs() < 1e-6,
                "{basis:?} ends at {}",
                y[y.len() - 1]
            );
        }
    }

    #[test]
    fn periodic_closes() {
        let p = [0.0, 1.0, 0.0, -1.0];
        let plan = CurvePlan::new(Basis::BSpline, Wrap::Periodic, 4).unwrap();
        let y = eval(&plan, 3, &p);
        assert_eq!(y.len(), 4 * 3 + 1);
        assert!((y[0] - y[12]).abs() < 1e-6);
    }
}
