//! Texture coordinates for tiling fur: one cylindrical chart per body part around its axis
//! polyline (v = arc length along the axis, u = angle x the part's local radius, so both run
//! in metres and the fur tiles at the same density everywhere), plus planar cap charts where
//! the surface faces along the axis (paw soles, nose, ear tips). UVs are in units of the
//! creature's `size`.
//!
//! Each triangle picks one chart (its dominant part; a cap if its normal is within about 40°
//! of the axis) and computes its three corners there; a vertex used by triangles of different
//! charts, or on both sides of a cylinder's angle seam, is split into copies. Only UVs differ
//! between copies, and fins and shells are built on welded positions, so seams open nothing.

use std::collections::HashMap;

use glam::{Vec2, Vec3};

use super::rig::{Axis, Part, Rig};

/// An axis prepared for projection: a rounded, extended polyline with one frame per segment.
struct Chart {
    points: Vec<Vec3>,
    /// Arc length at each point.
    arc: Vec<f32>,
    /// Per segment: unit direction and the unit reference direction perpendicular to it.
    frames: Vec<(Vec3, Vec3)>,
    /// Mean surface distance from the axis at each point.
    radius: Vec<f32>,
}

/// Where a point projects onto a chart's axis.
struct Foot {
    segment: usize,
    t: f32,
    /// From the closest axis point to the point.
    offset: Vec3,
}

impl Chart {
    fn new(axis: &Axis, extend: f32) -> Chart {
        // Chaikin corner cutting (three rounds) spreads each bend over a short arc, so that
        // arc length keeps growing around the outside of a joint instead of standing still.
        let mut pts = axis.points.clone();
        for _ in 0..3 {
            if pts.len() < 3 {
                break;
            }
            let mut next = vec![pts[0]];
            for w in pts.windows(2) {
                next.push(w[0].lerp(w[1], 0.25));
                next.push(w[0].lerp(w[1], 0.75));
            }
            next.push(pts[pts.len() - 1]);
            pts = next;
        }
        // Extend both ends so points past them still have a growing arc length.
        let n = pts.len();
        if n >= 2 {
            let d0 = (pts[0] - pts[1]).normalize_or(Vec3::NEG_Z);
            let d1 = (pts[n - 1] - pts[n - 2]).normalize_or(Vec3::Z);
            pts.insert(0, pts[0] + d0 * extend);
            let last = pts[pts.len() - 1];
            pts.push(last + d1 * extend);
        }
        let mut arc = vec![0.0];
        let mut frames = Vec::new();
        for w in pts.windows(2) {
            let d = w[1] - w[0];
            arc.push(arc[arc.len() - 1] + d.length());
            let a = d.normalize_or(Vec3::Z);
            let r = axis.reference - a * axis.reference.dot(a);
            let r = r
                .try_normalize()
                .unwrap_or_else(|| a.any_orthonormal_vector());
            frames.push((a, r));
        }
        let radius = vec![0.0; pts.len()];
        Chart {
            points: pts,
            arc,
            frames,
            radius,
        }
    }

    fn foot(&self, p: Vec3) -> Foot {
        let mut best = (f32::INFINITY, 0, 0.0, Vec3::ZERO);
        for (i, w) in self.points.windows(2).enumerate() {
            let d = w[1] - w[0];
            let l2 = d.length_squared();
            let t = if l2 > 0.0 {
                ((p - w[0]).dot(d) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let off = p - (w[0] + d * t);
            let dist = off.length_squared();
            if dist < best.0 {
                best = (dist, i, t, off);
            }
        }
        Foot {
            segment: best.1,
            t: best.2,
            offset: best.3,
        }
    }

    /// (arc length, angle around the axis in -pi..pi, distance from the axis).
    fn cylindrical(&self, f: &Foot) -> (f32, f32, f32) {
        let (a, e1) = self.frames[f.segment];
        let e2 = a.cross(e1);
        let s = self.arc[f.segment] + (self.arc[f.segment + 1] - self.arc[f.segment]) * f.t;
        let theta = f.offset.dot(e2).atan2(f.offset.dot(e1));
        let rho = (f.offset - a * f.offset.dot(a)).length();
        (s, theta, rho)
    }

    fn radius_at(&self, f: &Foot) -> f32 {
        let (r0, r1) = (self.radius[f.segment], self.radius[f.segment + 1]);
        r0 + (r1 - r0) * f.t
    }
}

/// A mesh with split vertices: `source[i]` is the welded vertex new vertex `i` copies, in
/// chart `charts[i]`.
pub(crate) struct Charted {
    pub source: Vec<u32>,
    pub uvs: Vec<Vec2>,
    pub charts: Vec<u32>,
    pub indices: Vec<u32>,
}

/// The groom's UV set (TEXCOORD_1): every chart of `charted` moved, at one common scale, into
/// its own cell of the unit square, so that no two charts share texels and a groom map painted
/// on one part (a left leg) leaves the others (the right leg) alone. Set 0 cannot do that: its
/// charts all start at their own origin and overlap, which suits the tiling fur volume and
/// nothing else. Charts are packed in rows (tallest first), each with a gutter of
/// `ATLAS_GUTTER` of the square's side so that filtering and mip levels do not bleed across.
pub(crate) fn atlas(charted: &Charted) -> Vec<Vec2> {
    let mut boxes: std::collections::BTreeMap<u32, (Vec2, Vec2)> = Default::default();
    for (uv, &c) in charted.uvs.iter().zip(&charted.charts) {
        let b = boxes.entry(c).or_insert((*uv, *uv));
        b.0 = b.0.min(*uv);
        b.1 = b.1.max(*uv);
    }
    let area: f32 = boxes
        .values()
        .map(|(lo, hi)| (*hi - *lo).element_product())
        .sum();
    let side = area.max(1e-12).sqrt();
    let gutter = ATLAS_GUTTER * 1.3 * side;
    // Rows as wide as a square holding the padded charts (area over the packing's ~75%).
    let row_width = side * 1.3;
    let mut order: Vec<(u32, Vec2, Vec2)> = boxes.iter().map(|(&c, &(l, h))| (c, l, h)).collect();
    order.sort_by(|a, b| {
        (b.2.y - b.1.y)
            .total_cmp(&(a.2.y - a.1.y))
            .then(a.0.cmp(&b.0))
    });
    let mut place: std::collections::HashMap<u32, Vec2> = Default::default();
    let (mut x, mut y, mut row_h, mut width) = (gutter, gutter, 0.0f32, 0.0f32);
    for (c, lo, hi) in order {
        let size = hi - lo;
        if x > gutter && x + size.x + gutter > row_width {
            x = gutter;
            y += row_h + gutter;
            row_h = 0.0;
        }
        // Offset that moves the chart's corner `lo` to (x, y).
        place.insert(c, Vec2::new(x, y) - lo);
        x += size.x + gutter;
        width = width.max(x);
        row_h = row_h.max(size.y);
    }
    let extent = width.max(y + row_h + gutter).max(1e-12);
    (charted.uvs.iter().zip(&charted.charts))
        .map(|(uv, c)| (*uv + place[c]) / extent)
        .collect()
}

/// The gutter between charts in the groom's atlas, as a fraction of its side (about 4 texels
/// of a 512 map).
pub(crate) const ATLAS_GUTTER: f32 = 0.008;

/// Charts `positions`/`indices` (welded) given each vertex's part membership.
pub(crate) fn chart(
    positions: &[Vec3],
    indices: &[u32],
    parts: &[[f32; 10]],
    rig: &Rig,
) -> Charted {
    let mut charts: Vec<Chart> = rig
        .axes
        .iter()
        .map(|a| Chart::new(a, 0.06 * rig.size))
        .collect();
    // Dominant part per vertex, then each chart's mean radius along its axis.
    let dominant: Vec<usize> = parts
        .iter()
        .map(|w| (0..10).fold(0, |best, i| if w[i] > w[best] { i } else { best }))
        .collect();
    for (c, chart) in charts.iter_mut().enumerate() {
        let n = chart.points.len();
        let mut sum = vec![0.0f32; n];
        let mut weight = vec![0.0f32; n];
        for (p, _) in positions.iter().zip(&dominant).filter(|(_, d)| **d == c) {
            let f = chart.foot(*p);
            let (_, _, rho) = chart.cylindrical(&f);
            sum[f.segment] += (1.0 - f.t) * rho;
            weight[f.segment] += 1.0 - f.t;
            sum[f.segment + 1] += f.t * rho;
            weight[f.segment + 1] += f.t;
        }
        // Points no vertex projects onto take the nearest known radius.
        let known: Vec<Option<f32>> = sum
            .iter()
            .zip(&weight)
            .map(|(s, w)| (*w > 1e-3).then(|| s / w))
            .collect();
        let fallback = 0.05 * rig.size;
        chart.radius = (0..n)
            .map(|i| {
                (0..n)
                    .filter_map(|j| known[j].map(|r| (i.abs_diff(j), r)))
                    .min_by_key(|(d, _)| *d)
                    .map_or(fallback, |(_, r)| r)
            })
            .collect();
    }

    let inv_size = 1.0 / rig.size;
    let mut map: HashMap<(u32, u32, i8), u32> = HashMap::new();
    let mut out = Charted {
        source: Vec::new(),
        uvs: Vec::new(),
        charts: Vec::new(),
        indices: Vec::with_capacity(indices.len()),
    };
    for tri in indices.chunks_exact(3) {
        let p = [0, 1, 2].map(|k| positions[tri[k] as usize]);
        let mut score = [0.0f32; 10];
        for &v in tri {
            for (s, w) in score.iter_mut().zip(&parts[v as usize]) {
                *s += w;
            }
        }
        let part = (0..10).fold(0, |best, i| if score[i] > score[best] { i } else { best });
        let chart = &charts[part];
        let normal = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
        let centre = chart.foot((p[0] + p[1] + p[2]) / 3.0);
        let (axis, e1) = chart.frames[centre.segment];
        let along = normal.dot(axis);
        let feet = p.map(|q| chart.foot(q));
        let mut corners = [(0u32, 0i8, Vec2::ZERO); 3];
        if along.abs() > 0.75 {
            // Cap: planar projection on the plane across the axis at this segment.
            let e2 = axis.cross(e1);
            let id = (part as u32) * 1000 + 1 + 2 * centre.segment as u32 + u32::from(along > 0.0);
            for k in 0..3 {
                let q = p[k] - chart.points[centre.segment];
                corners[k] = (id, 0, Vec2::new(q.dot(e1), q.dot(e2)) * inv_size);
            }
        } else {
            let id = (part as u32) * 1000;
            let cyl = feet.each_ref().map(|f| chart.cylindrical(f));
            for k in 0..3 {
                let (s, mut theta, _) = cyl[k];
                let mut wrap = 0i8;
                let d = theta - cyl[0].1;
                if d > std::f32::consts::PI {
                    theta -= std::f32::consts::TAU;
                    wrap = -1;
                } else if d < -std::f32::consts::PI {
                    theta += std::f32::consts::TAU;
                    wrap = 1;
                }
                let r = chart.radius_at(&feet[k]);
                corners[k] = (id, wrap, Vec2::new(theta * r, s) * inv_size);
            }
        }
        for (k, &(id, wrap, uv)) in corners.iter().enumerate() {
            let v = tri[k];
            let next = out.source.len() as u32;
            let index = *map.entry((v, id, wrap)).or_insert_with(|| {
                out.source.push(v);
                out.uvs.push(uv);
                out.charts.push(id);
                next
            });
            out.indices.push(index);
        }
    }
    let _ = Part::ALL;
    out
}
