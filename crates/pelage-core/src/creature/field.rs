//! The creature's body as an implicit surface: a smooth union of tapered capsules ("round
//! cones", optionally squashed along one axis) laid along the bones, negative inside.
//!
//! The blend is the polynomial smooth minimum (Quilez, "smooth minimum", 2013):
//! smin(a, b, k) = min(a, b) - h^2 k / 4 with h = max(k - |a - b|, 0) / k, which changes
//! nothing where the two distances differ by more than k, so a primitive can be skipped outside
//! its bounds grown by its blend radius plus a margin, and the grid sampler only visits the
//! grid points inside each primitive's box.

use glam::Vec3;

use crate::mesh::Aabb;

/// A tapered capsule from `a` (radius `ra`) to `b` (radius `rb`), blended into the body with
/// radius `k`, owned by skeleton bone `bone`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Prim {
    pub a: Vec3,
    pub b: Vec3,
    pub ra: f32,
    pub rb: f32,
    pub k: f32,
    pub bone: usize,
    /// Unit axis and factor s >= 1: the shape is s times thinner along the axis.
    pub squash: Option<(Vec3, f32)>,
}

impl Prim {
    /// Approximate signed distance (exact for an unsquashed capsule of constant radius).
    /// Squashing scales the axis component before measuring; dividing by sqrt(s) keeps the
    /// value within a factor sqrt(s) of the true distance either way.
    pub fn distance(&self, p: Vec3) -> f32 {
        let mut q = p - self.a;
        let mut ba = self.b - self.a;
        let mut scale = 1.0;
        if let Some((axis, s)) = self.squash {
            q += axis * (q.dot(axis) * (s - 1.0));
            ba += axis * (ba.dot(axis) * (s - 1.0));
            scale = 1.0 / s.sqrt();
        }
        let l2 = ba.length_squared();
        let t = if l2 > 0.0 {
            (q.dot(ba) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        ((q - ba * t).length() - (self.ra + (self.rb - self.ra) * t)) * scale
    }

    /// Points where this primitive can change the field by more than nothing, grown by
    /// `margin`.
    pub fn bounds(&self, margin: f32) -> Aabb {
        let r = self.ra.max(self.rb) + self.k + margin;
        Aabb {
            min: self.a.min(self.b) - Vec3::splat(r),
            max: self.a.max(self.b) + Vec3::splat(r),
        }
    }
}

/// Polynomial smooth minimum with blend radius `k` (> 0).
pub(crate) fn smin(a: f32, b: f32, k: f32) -> f32 {
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

/// Field value where no primitive reaches: outside, and far enough that no blend reaches it.
pub(crate) const FAR: f32 = 1.0e6;

/// The whole body: primitives in a fixed order (the blend is order-dependent in the last bits,
/// so the order is part of the determinism contract).
#[derive(Debug, Clone)]
pub(crate) struct Field {
    pub prims: Vec<Prim>,
    /// Per primitive: its bounds grown by `margin`.
    boxes: Vec<Aabb>,
}

/// A regular grid of field samples.
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    pub origin: Vec3,
    pub step: f32,
    /// Points along x, y, z.
    pub dims: [usize; 3],
    /// `values[x + dims[0] * (y + dims[1] * z)]`.
    pub values: Vec<f32>,
}

impl Grid {
    pub fn point(&self, index: usize) -> Vec3 {
        let [nx, ny, _] = self.dims;
        let x = index % nx;
        let y = (index / nx) % ny;
        let z = index / (nx * ny);
        self.origin + Vec3::new(x as f32, y as f32, z as f32) * self.step
    }
}

impl Field {
    /// `margin` must cover the largest distance from the surface at which values are used
    /// (two grid steps for polygonising, the relaxation's Newton steps, the weight falloff).
    pub fn new(prims: Vec<Prim>, margin: f32) -> Field {
        let boxes = prims.iter().map(|p| p.bounds(margin)).collect();
        Field { prims, boxes }
    }

    pub fn bounds(&self) -> Aabb {
        self.boxes.iter().fold(Aabb::EMPTY, |b, x| b.union(*x))
    }

    fn inside(b: &Aabb, p: Vec3) -> bool {
        p.cmpge(b.min).all() && p.cmple(b.max).all()
    }

    /// The blended field at `p`.
    pub fn eval(&self, p: Vec3) -> f32 {
        let mut f = FAR;
        for (prim, b) in self.prims.iter().zip(&self.boxes) {
            if Self::inside(b, p) {
                f = smin(f, prim.distance(p), prim.k);
            }
        }
        f
    }

    /// Each primitive's distance at `p` (FAR outside its box), for skin weights.
    pub fn distances(&self, p: Vec3, out: &mut Vec<f32>) {
        out.clear();
        out.extend(self.prims.iter().zip(&self.boxes).map(|(prim, b)| {
            if Self::inside(b, p) {
                prim.distance(p)
            } else {
                FAR
            }
        }));
    }

    /// Central-difference gradient with step `eps`.
    pub fn gradient(&self, p: Vec3, eps: f32) -> Vec3 {
        let d = |v: Vec3| self.eval(p + v) - self.eval(p - v);
        Vec3::new(d(Vec3::X * eps), d(Vec3::Y * eps), d(Vec3::Z * eps)) / (2.0 * eps)
    }

    /// Samples the field on a grid of spacing `step` covering [`Field::bounds`]. Each
    /// primitive updates only the points inside its box, in primitive order, so every point
    /// gets exactly the value [`Field::eval`] gives.
    pub fn sample(&self, step: f32) -> Grid {
        let b = self.bounds();
        let origin = b.min;
        let size = b.max - b.min;
        let dims = [
            (size.x / step).ceil() as usize + 2,
            (size.y / step).ceil() as usize + 2,
            (size.z / step).ceil() as usize + 2,
        ];
        let [nx, ny, nz] = dims;
        let mut values = vec![FAR; nx * ny * nz];
        let cell = |v: f32, n: usize| (v / step).max(0.0).min((n - 1) as f32);
        for (prim, pb) in self.prims.iter().zip(&self.boxes) {
            let lo = pb.min - origin;
            let hi = pb.max - origin;
            let x0 = cell(lo.x, nx).ceil() as usize;
            let x1 = cell(hi.x, nx).floor() as usize;
            let y0 = cell(lo.y, ny).ceil() as usize;
            let y1 = cell(hi.y, ny).floor() as usize;
            let z0 = cell(lo.z, nz).ceil() as usize;
            let z1 = cell(hi.z, nz).floor() as usize;
            for z in z0..=z1 {
                for y in y0..=y1 {
                    let row = nx * (y + ny * z);
                    for x in x0..=x1 {
                        let p = origin + Vec3::new(x as f32, y as f32, z as f32) * step;
                        // Same containment test as `eval`, so grid and point values agree.
                        if Self::inside(pb, p) {
                            let v = &mut values[row + x];
                            *v = smin(*v, prim.distance(p), prim.k);
                        }
                    }
                }
            }
        }
        Grid {
            origin,
            step,
            dims,
            values,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capsule_distance_and_blend() {
        let p = Prim {
            a: Vec3::ZERO,
            b: Vec3::X,
            ra: 0.5,
            rb: 0.5,
            k: 0.1,
            bone: 0,
            squash: None,
        };
        assert!((p.distance(Vec3::new(0.5, 1.0, 0.0)) - 0.5).abs() < 1e-6);
        assert!((p.distance(Vec3::new(-1.0, 0.0, 0.0)) - 0.5).abs() < 1e-6);
        assert_eq!(smin(1.0, 3.0, 0.5), 1.0);
        assert!(smin(1.0, 1.0, 0.5) < 1.0);
        let f = Field::new(vec![p], 0.1);
        let g = f.sample(0.1);
        for (i, v) in g.values.iter().enumerate() {
            let e = f.eval(g.point(i));
            assert_eq!(*v, e, "point {i}");
        }
    }
}
