//! Marching tetrahedra over a sampled field, then relaxation back onto the surface.
//!
//! Each grid cube is cut into the six tetrahedra of the Freudenthal (Kuhn) triangulation, all
//! sharing the cube's main diagonal; neighbouring cubes then cut their common faces the same
//! way, so the tetrahedra form one simplicial complex. The zero set of the piecewise-linear
//! interpolant over a simplicial complex, with no sample exactly on it (zero counts as
//! outside), is a closed 2-manifold: unlike marching cubes there are no ambiguous cases. One
//! vertex per crossed tetrahedron edge (shared through a map keyed on the edge's grid points),
//! one triangle or a quad per tetrahedron, each oriented so its normal points from the inside
//! corners to the outside ones (glTF front faces, counter-clockwise seen from outside).
//!
//! Crossings are clamped to [0.02, 0.98] along their edge so that no two vertices coincide
//! (edges meet only at grid points), which keeps the welded topology equal to the indexed one.

use std::collections::HashMap;

use glam::Vec3;

use super::field::{Field, Grid};

/// An indexed triangle surface.
#[derive(Debug, Clone, Default)]
pub(crate) struct Surface {
    pub positions: Vec<Vec3>,
    pub indices: Vec<u32>,
}

/// The six tetrahedra of a cube (corner index bits: 1 = +x, 2 = +y, 4 = +z), one per order
/// in which the axes are stepped from corner 0 to corner 7.
const TETS: [[usize; 4]; 6] = [
    [0, 1, 3, 7],
    [0, 1, 5, 7],
    [0, 2, 3, 7],
    [0, 2, 6, 7],
    [0, 4, 5, 7],
    [0, 4, 6, 7],
];

struct Builder<'a> {
    grid: &'a Grid,
    edges: HashMap<(u32, u32), u32>,
    out: Surface,
}

impl Builder<'_> {
    /// The vertex where the field crosses zero between grid points `a` and `b`.
    fn vertex(&mut self, a: usize, b: usize) -> u32 {
        let key = (a.min(b) as u32, a.max(b) as u32);
        if let Some(&v) = self.edges.get(&key) {
            return v;
        }
        let (lo, hi) = (key.0 as usize, key.1 as usize);
        let (fa, fb) = (self.grid.values[lo], self.grid.values[hi]);
        let t = (fa / (fa - fb)).clamp(0.02, 0.98);
        let p = self.grid.point(lo).lerp(self.grid.point(hi), t);
        let v = self.out.positions.len() as u32;
        self.out.positions.push(p);
        self.edges.insert(key, v);
        v
    }

    /// Emits the polygon `poly` (a cycle of vertices) turned so that its normal has a positive
    /// component along `outward`, as a triangle or as a quad split along its shorter diagonal.
    fn emit(&mut self, poly: &[u32], outward: Vec3) {
        let p = |i: u32| self.out.positions[i as usize];
        let mut poly = poly.to_vec();
        let n = match poly.len() {
            3 => (p(poly[1]) - p(poly[0])).cross(p(poly[2]) - p(poly[0])),
            _ => (p(poly[2]) - p(poly[0])).cross(p(poly[3]) - p(poly[1])),
        };
        if n.dot(outward) < 0.0 {
            poly.reverse();
        }
        if poly.len() == 3 {
            self.out.indices.extend_from_slice(&poly);
        } else {
            let d02 = p(poly[0]).distance_squared(p(poly[2]));
            let d13 = p(poly[1]).distance_squared(p(poly[3]));
            let q = if d02 <= d13 {
                [poly[0], poly[1], poly[2], poly[0], poly[2], poly[3]]
            } else {
                [poly[1], poly[2], poly[3], poly[1], poly[3], poly[0]]
            };
            self.out.indices.extend_from_slice(&q);
        }
    }

    fn tet(&mut self, corners: [usize; 4]) {
        let g = self.grid;
        let inside: Vec<bool> = corners.iter().map(|&c| g.values[c] < 0.0).collect();
        let count = inside.iter().filter(|&&i| i).count();
        if count == 0 || count == 4 {
            return;
        }
        let ins: Vec<usize> = (0..4).filter(|&i| inside[i]).map(|i| corners[i]).collect();
        let outs: Vec<usize> = (0..4).filter(|&i| !inside[i]).map(|i| corners[i]).collect();
        let centroid = |v: &[usize]| v.iter().map(|&c| g.point(c)).sum::<Vec3>() / v.len() as f32;
        let outward = centroid(&outs) - centroid(&ins);
        match count {
            1 => {
                let poly = [
                    self.vertex(ins[0], outs[0]),
                    self.vertex(ins[0], outs[1]),
                    self.vertex(ins[0], outs[2]),
                ];
                self.emit(&poly, outward);
            }
            3 => {
                let poly = [
                    self.vertex(outs[0], ins[0]),
                    self.vertex(outs[0], ins[1]),
                    self.vertex(outs[0], ins[2]),
                ];
                self.emit(&poly, outward);
            }
            _ => {
                // The four crossed edges, in cycle order around the quad.
                let poly = [
                    self.vertex(ins[0], outs[0]),
                    self.vertex(ins[0], outs[1]),
                    self.vertex(ins[1], outs[1]),
                    self.vertex(ins[1], outs[0]),
                ];
                self.emit(&poly, outward);
            }
        }
    }
}

/// The zero set of `grid` as a closed, consistently oriented triangle surface.
pub(crate) fn marching_tetrahedra(grid: &Grid) -> Surface {
    let [nx, ny, nz] = grid.dims;
    let mut b = Builder {
        grid,
        edges: HashMap::new(),
        out: Surface::default(),
    };
    let at = |x: usize, y: usize, z: usize| x + nx * (y + ny * z);
    for z in 0..nz.saturating_sub(1) {
        for y in 0..ny.saturating_sub(1) {
            for x in 0..nx.saturating_sub(1) {
                let c: [usize; 8] = std::array::from_fn(|i| {
                    at(x + (i & 1), y + ((i >> 1) & 1), z + ((i >> 2) & 1))
                });
                let first = grid.values[c[0]] < 0.0;
                if c.iter().all(|&i| (grid.values[i] < 0.0) == first) {
                    continue;
                }
                for t in TETS {
                    b.tet(t.map(|i| c[i]));
                }
            }
        }
    }
    b.out
}

/// Improves the marching-tetrahedra triangles (many are slivers): `iterations` rounds of
/// moving each vertex (of grid spacing `step`) halfway to the mean of its neighbours, then back onto the surface by
/// Newton steps along the field gradient. Connectivity is untouched, so the surface stays
/// closed and manifold.
pub(crate) fn relax(surface: &mut Surface, field: &Field, iterations: usize, step: f32) {
    let eps = 0.1 * step;
    let n = surface.positions.len();
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); n];
    for t in surface.indices.chunks_exact(3) {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            neighbours[a as usize].push(b);
            neighbours[b as usize].push(a);
        }
    }
    for list in &mut neighbours {
        list.sort_unstable();
        list.dedup();
    }
    for _ in 0..iterations {
        let old = surface.positions.clone();
        for (i, p) in surface.positions.iter_mut().enumerate() {
            let list = &neighbours[i];
            if list.is_empty() {
                continue;
            }
            let mean = list.iter().map(|&j| old[j as usize]).sum::<Vec3>() / list.len() as f32;
            let mut q = old[i].lerp(mean, 0.5);
            for _ in 0..2 {
                let f = field.eval(q);
                let g = field.gradient(q, eps);
                let g2 = g.length_squared();
                if g2 > 1e-12 {
                    // Near the medial axis the gradient is unreliable: never jump more than a
                    // grid step.
                    q -= (g * (f / g2)).clamp_length_max(step);
                }
            }
            if q.is_finite() {
                *p = q;
            }
        }
    }
}
