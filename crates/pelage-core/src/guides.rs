//! Guide curves to a groom: hairs an artist groomed in another tool (Blender, Houdini, XGen ...),
//! bound to the character's rest surface at their roots and turned into the groom's maps
//! ([`crate::groom`]) by interpolation between nearby guides.
//!
//! - **Binding**: each hair's root is bound to the nearest point of the furry meshes at rest
//!   ([`SurfaceIndex::nearest`]: a uniform grid of triangles, the closest point of each
//!   triangle after Ericson, *Real-Time Collision Detection*, 5.1.5): triangle, barycentric
//!   coordinates, the distance and the surface frame (welded normal, tangent, bitangent) there.
//!   A root farther than [`GuideOptions::max_root_distance`] is dropped and said; when every
//!   root is, the curves are in another space (axis or units) and that is an error.
//! - **Per hair**: its direction is the chord from the root to the point halfway along it (a
//!   gently curved or curly hair leaves the skin along its mean direction), its length the arc
//!   length of its polyline.
//! - **Per texel** of the [`GroomCanvas`]: the [`GuideOptions::neighbours`] nearest roots of the
//!   same group as the nearest one (groups do not blend across their border: a short-haired leg
//!   beside a long-haired flank stays apart), weighted by inverse squared distance, give a world
//!   direction and a length. The direction becomes the comb of the direction map: pelage grows
//!   a hair along `normalize(N + COMB_LAY * (c.x T + c.y B))`, so `c = (d.T, d.B) / (COMB_LAY
//!   d.N)`, scaled down until each component fits -1..1 (at most about 70 degrees from the
//!   normal: a guide laid flatter is laid as flat as the map allows, and said).
//! - **Density**: from guides ([`DensitySource::Coverage`]) the fur grows wherever guides are
//!   near (within [`COVER_SPACINGS`] of their spacing, faded over the last spacing) and nowhere
//!   else; from a full groom ([`DensitySource::Roots`]) it follows the roots' own density (a
//!   kernel estimate over two spacings, over its 90th percentile). [`DensitySource::Auto`]
//!   picks roots when no curve is marked a guide, coverage otherwise.
//! - **Clump**: where the curves hold both guides and the hairs grown from them, each hair's
//!   clumping is how much nearer its tip lies to its guide's tip than its root to its guide's
//!   root (`1 - tip gap / root gap`, 0..1), interpolated as the lengths are.
//! - **Colour** (when asked for): the hairs' own colours as a tint, sRGB-encoded.
//!
//! Interpolating guides into maps is the approach of grooming systems that bake a groom to
//! textures for real time (HairWorks' control textures; Unreal's groom "guides" that interpolate
//! rendered strands from the nearest guides by distance, `groom_closest_guides` and weights);
//! here the interpolation runs once per texel, offline, into pelage's maps.

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

use crate::groom::{
    COMB_LAY, Groom, GroomCanvas, GroomMap, MAX_LENGTH_SCALE, MapKind, encode_comb,
};
use crate::mesh::Mesh;

/// How many spacings (the median distance from a root to its nearest neighbour) away from
/// every guide the fur stops growing under [`DensitySource::Coverage`].
pub const COVER_SPACINGS: f32 = 3.0;
/// The most hairs a groom takes.
pub const MAX_GUIDES: usize = 4_000_000;

/// One curve of the artist's groom, at the rest pose, in the model's space (glTF's: Y up,
/// metres).
#[derive(Debug, Clone, PartialEq)]
pub struct Guide {
    /// The polyline, root first.
    pub points: Vec<Vec3>,
    /// Its colour (linear RGB), if the file gave one.
    pub color: Option<Vec3>,
    /// Its group (an Unreal `groom_group_id`, or the prim it came from).
    pub group: u32,
    /// Whether it is a guide (rather than one of the hairs grown from the guides).
    pub guide: bool,
}

/// Where the density map comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DensitySource {
    /// [`DensitySource::Roots`] when no curve is marked a guide, else coverage.
    #[default]
    Auto,
    /// The fur grows wherever a guide is near.
    Coverage,
    /// The fur follows the roots' density (a full groom).
    Roots,
}

/// How guides become a groom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuideOptions {
    /// Guides blended at each texel.
    pub neighbours: usize,
    /// Farthest a root may lie from the surface, as a fraction of the model's rest diagonal.
    pub max_root_distance: f32,
    /// Where the density comes from.
    pub density: DensitySource,
    /// Whether the hairs' colours become a colour map.
    pub colors: bool,
}

impl Default for GuideOptions {
    fn default() -> GuideOptions {
        GuideOptions {
            neighbours: 4,
            max_root_distance: 0.02,
            density: DensitySource::Auto,
            colors: false,
        }
    }
}

/// A root bound to the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Binding {
    /// Which mesh of the index.
    pub mesh: usize,
    /// Which triangle of it.
    pub triangle: usize,
    /// Barycentric coordinates of the bound point.
    pub bary: Vec3,
    /// The bound point.
    pub position: Vec3,
    /// Distance from the root to it.
    pub distance: f32,
    /// The surface's unit normal there (the meshes' normals, interpolated).
    pub normal: Vec3,
}

/// What is wrong with a set of guides.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GuideError {
    /// No curve has two points.
    #[error("no curve has two or more points")]
    Empty,
    /// Too many curves.
    #[error("{0} curves: a groom takes at most {MAX_GUIDES}")]
    TooMany(usize),
    /// Every root is far from the surface.
    #[error(
        "none of the {count} roots lies within {limit:.4} (of the model's units; {fraction} of \
         its rest diagonal) of the furry surface: the nearest is {nearest:.4} away. Are the \
         curves in the model's space (Y up, the same units: a USD stage's upAxis and \
         metersPerUnit)?"
    )]
    AllFar {
        /// Curves.
        count: usize,
        /// The distance allowed.
        limit: f32,
        /// It as a fraction of the diagonal.
        fraction: f32,
        /// The nearest root's distance.
        nearest: f32,
    },
    /// No mesh to bind to.
    #[error("no furry triangle to bind the roots to")]
    NoSurface,
}

/// The furry surface's triangles in a uniform grid, for nearest-point queries.
pub struct SurfaceIndex<'a> {
    meshes: Vec<&'a Mesh>,
    grid: Grid,
    /// (mesh, triangle) per entry of the grid's lists.
    triangles: Vec<(u32, u32)>,
}

/// A uniform grid of cells holding indices into a list.
struct Grid {
    min: Vec3,
    cell: f32,
    dims: [i32; 3],
    /// Per cell, the range of `items`.
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl Grid {
    /// A grid over `bounds` (min, max) of about `target` cells, holding each item in every cell
    /// its box (from `boxes`) overlaps.
    fn new(bounds: (Vec3, Vec3), target: usize, boxes: &[(Vec3, Vec3)]) -> Grid {
        let (min, max) = bounds;
        let size = (max - min).max(Vec3::splat(1e-6));
        let volume = size.x * size.y * size.z;
        let cell = (volume / target.max(1) as f32)
            .cbrt()
            .max(size.max_element() / 512.0);
        let dims = ((size / cell).ceil().as_ivec3().max(glam::IVec3::ONE)).to_array();
        let cells = dims.iter().map(|&d| d as usize).product::<usize>();
        let mut counts = vec![0u32; cells + 1];
        let grid = Grid {
            min,
            cell,
            dims,
            starts: Vec::new(),
            items: Vec::new(),
        };
        for b in boxes {
            grid.each_cell(b.0, b.1, |c| counts[c] += 1);
        }
        let mut starts = vec![0u32; cells + 1];
        for c in 0..cells {
            starts[c + 1] = starts[c] + counts[c];
        }
        let mut fill = starts.clone();
        let mut items = vec![0u32; starts[cells] as usize];
        for (i, b) in boxes.iter().enumerate() {
            grid.each_cell(b.0, b.1, |c| {
                items[fill[c] as usize] = i as u32;
                fill[c] += 1;
            });
        }
        Grid {
            starts,
            items,
            ..grid
        }
    }

    fn coord(&self, p: Vec3) -> [i32; 3] {
        let c = ((p - self.min) / self.cell).floor();
        [
            (c.x as i32).clamp(0, self.dims[0] - 1),
            (c.y as i32).clamp(0, self.dims[1] - 1),
            (c.z as i32).clamp(0, self.dims[2] - 1),
        ]
    }

    fn index(&self, c: [i32; 3]) -> usize {
        (c[0] + self.dims[0] * (c[1] + self.dims[1] * c[2])) as usize
    }

    fn each_cell(&self, lo: Vec3, hi: Vec3, mut f: impl FnMut(usize)) {
        let (a, b) = (self.coord(lo), self.coord(hi));
        for z in a[2]..=b[2] {
            for y in a[1]..=b[1] {
                for x in a[0]..=b[0] {
                    f(self.index([x, y, z]));
                }
            }
        }
    }

    fn cell_items(&self, c: [i32; 3]) -> &[u32] {
        let k = self.index(c);
        &self.items[self.starts[k] as usize..self.starts[k + 1] as usize]
    }

    /// Visits the items of the cells in the shell of cells `ring` away from `p`'s cell
    /// (Chebyshev distance); returns false when the ring lies wholly outside the grid.
    fn ring(&self, p: Vec3, ring: i32, mut f: impl FnMut(u32)) -> bool {
        let c = self.coord(p);
        let mut inside = false;
        for z in c[2] - ring..=c[2] + ring {
            for y in c[1] - ring..=c[1] + ring {
                for x in c[0] - ring..=c[0] + ring {
                    let on_shell = (x - c[0]).abs() == ring
                        || (y - c[1]).abs() == ring
                        || (z - c[2]).abs() == ring;
                    if !on_shell
                        || x < 0
                        || y < 0
                        || z < 0
                        || x >= self.dims[0]
                        || y >= self.dims[1]
                        || z >= self.dims[2]
                    {
                        continue;
                    }
                    inside = true;
                    for &i in self.cell_items([x, y, z]) {
                        f(i);
                    }
                }
            }
        }
        inside || ring == 0
    }

    /// The distance from `p` beyond which every item of ring `ring + 1` and farther lies (a
    /// lower bound for points in those cells).
    fn ring_clearance(&self, p: Vec3, ring: i32) -> f32 {
        // p's offset inside its cell, to the nearest face of the box of cells within `ring`.
        let c = self.coord(p);
        let lo = self.min + Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32) * self.cell;
        let inner = (p - lo)
            .min(lo + Vec3::splat(self.cell) - p)
            .max(Vec3::ZERO);
        inner.min_element() + ring as f32 * self.cell
    }

    fn max_rings(&self) -> i32 {
        self.dims[0].max(self.dims[1]).max(self.dims[2])
    }
}

/// The closest point of triangle `abc` to `p`, as barycentric coordinates (Ericson 5.1.5).
fn closest_on_triangle(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return Vec3::X;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return Vec3::Y;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return Vec3::new(1.0 - v, v, 0.0);
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return Vec3::Z;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return Vec3::new(1.0 - w, 0.0, w);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return Vec3::new(0.0, 1.0 - w, w);
    }
    let denom = 1.0 / (va + vb + vc);
    if !denom.is_finite() {
        // A degenerate triangle: its first corner.
        return Vec3::X;
    }
    let (v, w) = (vb * denom, vc * denom);
    Vec3::new(1.0 - v - w, v, w)
}

impl<'a> SurfaceIndex<'a> {
    /// Indexes the triangles of `meshes` (positions and normals in one space: the rest pose).
    pub fn new(meshes: &'a [Mesh]) -> Result<SurfaceIndex<'a>, GuideError> {
        SurfaceIndex::of(meshes.iter())
    }

    /// [`SurfaceIndex::new`] over meshes held elsewhere (mesh `i` of the index is the `i`-th).
    pub fn of(meshes: impl IntoIterator<Item = &'a Mesh>) -> Result<SurfaceIndex<'a>, GuideError> {
        let meshes: Vec<&'a Mesh> = meshes.into_iter().collect();
        let mut triangles = Vec::new();
        let mut boxes = Vec::new();
        let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
        for (mi, m) in meshes.iter().enumerate() {
            for (ti, t) in m.indices.chunks_exact(3).enumerate() {
                let p = [0, 1, 2].map(|k| m.positions[t[k] as usize]);
                if p.iter().any(|v| !v.is_finite()) {
                    continue;
                }
                let (a, b) = (p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]));
                lo = lo.min(a);
                hi = hi.max(b);
                boxes.push((a, b));
                triangles.push((mi as u32, ti as u32));
            }
        }
        if triangles.is_empty() {
            return Err(GuideError::NoSurface);
        }
        let grid = Grid::new((lo, hi), triangles.len(), &boxes);
        Ok(SurfaceIndex {
            meshes,
            grid,
            triangles,
        })
    }

    /// The nearest point of the surface to `p`, if one lies within `limit`.
    pub fn nearest(&self, p: Vec3, limit: f32) -> Option<Binding> {
        let mut best: Option<(f32, u32, Vec3)> = None;
        let mut ring = 0;
        loop {
            let inside = self.grid.ring(p, ring, |i| {
                let (mi, ti) = self.triangles[i as usize];
                let m = &self.meshes[mi as usize];
                let t = &m.indices[ti as usize * 3..ti as usize * 3 + 3];
                let v = [0, 1, 2].map(|k| m.positions[t[k] as usize]);
                let bary = closest_on_triangle(p, v[0], v[1], v[2]);
                let q = v[0] * bary.x + v[1] * bary.y + v[2] * bary.z;
                let d = q.distance_squared(p);
                if best.is_none_or(|b| d < b.0) {
                    best = Some((d, i, bary));
                }
            });
            let clear = self.grid.ring_clearance(p, ring);
            if best.is_some_and(|b| b.0.sqrt() <= clear)
                || clear > limit
                || !inside
                || ring > self.grid.max_rings()
            {
                break;
            }
            ring += 1;
        }
        let (d2, i, bary) = best?;
        let distance = d2.sqrt();
        if distance > limit {
            return None;
        }
        let (mi, ti) = self.triangles[i as usize];
        let m = &self.meshes[mi as usize];
        let t = &m.indices[ti as usize * 3..ti as usize * 3 + 3];
        let v = [0, 1, 2].map(|k| m.positions[t[k] as usize]);
        let position = v[0] * bary.x + v[1] * bary.y + v[2] * bary.z;
        let face = (v[1] - v[0]).cross(v[2] - v[0]).normalize_or(Vec3::Y);
        let normal = if m.normals.len() == m.positions.len() {
            let n = [0, 1, 2].map(|k| m.normals[t[k] as usize]);
            (n[0] * bary.x + n[1] * bary.y + n[2] * bary.z).normalize_or(face)
        } else {
            face
        };
        Some(Binding {
            mesh: mi as usize,
            triangle: ti as usize,
            bary,
            position,
            distance,
            normal,
        })
    }
}

/// Points (hair roots) in a grid, for k-nearest queries.
struct PointIndex {
    grid: Grid,
    points: Vec<Vec3>,
}

impl PointIndex {
    fn new(points: Vec<Vec3>) -> PointIndex {
        let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
        for p in &points {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let boxes: Vec<(Vec3, Vec3)> = points.iter().map(|&p| (p, p)).collect();
        // About two points a cell.
        let grid = Grid::new((lo, hi), points.len().div_ceil(2), &boxes);
        PointIndex { grid, points }
    }

    /// The `k` nearest points to `p` (index, distance), nearest first, each passing `keep`.
    fn nearest(
        &self,
        p: Vec3,
        k: usize,
        skip: Option<u32>,
        keep: impl Fn(u32) -> bool,
    ) -> Vec<(u32, f32)> {
        let mut found: Vec<(u32, f32)> = Vec::with_capacity(k + 1);
        let mut ring = 0;
        loop {
            let inside = self.grid.ring(p, ring, |i| {
                if Some(i) == skip || !keep(i) {
                    return;
                }
                let d = self.points[i as usize].distance(p);
                if found.len() < k || d < found[found.len() - 1].1 {
                    let at = found.partition_point(|f| f.1 <= d);
                    found.insert(at, (i, d));
                    found.truncate(k);
                }
            });
            let clear = self.grid.ring_clearance(p, ring);
            if (found.len() == k && found[k - 1].1 <= clear)
                || !inside
                || ring > self.grid.max_rings()
            {
                break;
            }
            ring += 1;
        }
        found
    }
}

/// A guide as the interpolation uses it.
#[derive(Debug, Clone, Copy)]
struct Bound {
    root: Vec3,
    direction: Vec3,
    length: f32,
    group: u32,
    clump: Option<f32>,
    color: Option<Vec3>,
}

/// The groom made from guides, and what was done to get it.
#[derive(Debug, Clone)]
pub struct GuideGroom {
    /// The maps (direction, length, density; clump and colour where made), at the canvas's
    /// size, in its UV set; `length_max` set.
    pub groom: Groom,
    /// The look's length that the length map is a fraction of (`length_max` of it at most), as
    /// a fraction of the rest diagonal: the hairs' median length.
    pub look_length: f32,
    /// Hairs bound to the surface.
    pub bound: usize,
    /// The hairs' median length (model units).
    pub median_length: f32,
    /// The median angle of the hairs from the surface normal at their roots (degrees).
    pub median_angle: f32,
    /// The median distance of a root to the surface (model units).
    pub median_root_distance: f32,
    /// The roots' spacing (the median distance to the nearest other root, model units).
    pub spacing: f32,
    /// The density's source.
    pub density: DensitySource,
    /// How well the maps grow the curves they came from ([`GuideGroom::fit`]).
    pub fit: Fit,
    /// Each repair or choice, a line each.
    pub notes: Vec<String>,
}

/// How well a groom grows the curves it was made from: at each bound root, the angle between
/// the hair the maps grow there and the curve's own direction, and the ratio of their lengths.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Fit {
    /// Roots checked.
    pub checked: usize,
    /// Median angle (degrees).
    pub median_angle: f32,
    /// 95th percentile angle (degrees).
    pub p95_angle: f32,
    /// Median of |length / curve length - 1|.
    pub median_length_error: f32,
    /// 95th percentile of it.
    pub p95_length_error: f32,
}

/// The `q` quantile (0..1) of `v`.
fn quantile(mut v: Vec<f32>, q: f32) -> f32 {
    if v.is_empty() {
        return 0.0;
    }
    let at = ((v.len() as f32 * q) as usize).min(v.len() - 1);
    v.select_nth_unstable_by(at, f32::total_cmp);
    v[at]
}

/// The fit of `groom` (its maps in UV set `groom.tex_coord` of `meshes`) to `hairs`: each
/// bound hair (binding, unit direction, length), `look_units` the look's length in model units.
fn fit(
    meshes: &[Mesh],
    groom: &Groom,
    hairs: &[(usize, Binding, Vec3, f32)],
    look_units: f32,
) -> Fit {
    let (angles, lengths): (Vec<f32>, Vec<f32>) = hairs
        .par_iter()
        .filter_map(|(_, b, d, l)| {
            let m = &meshes[b.mesh];
            let uvs = groom.uvs(m);
            if uvs.len() != m.positions.len() || m.tangents.len() != m.positions.len() {
                return None;
            }
            let t = &m.indices[b.triangle * 3..b.triangle * 3 + 3];
            let w = [b.bary.x, b.bary.y, b.bary.z];
            let uv = (0..3).map(|k| uvs[t[k] as usize] * w[k]).sum::<Vec2>();
            let tangent4 = (0..3)
                .map(|k| m.tangents[t[k] as usize] * w[k])
                .sum::<Vec4>();
            let n = b.normal;
            let tan = tangent4.truncate();
            let tan = (tan - n * tan.dot(n)).try_normalize()?;
            let sign = if m.tangents[t[0] as usize].w < 0.0 {
                -1.0
            } else {
                1.0
            };
            let bit = n.cross(tan) * sign;
            let s = groom.at(uv);
            let grown = (n + (tan * s.comb.x + bit * s.comb.y) * COMB_LAY).normalize();
            let angle = grown.dot(*d).clamp(-1.0, 1.0).acos().to_degrees();
            let length = s.length * look_units;
            Some((angle, (length / l - 1.0).abs()))
        })
        .unzip();
    Fit {
        checked: angles.len(),
        median_angle: quantile(angles.clone(), 0.5),
        p95_angle: quantile(angles, 0.95),
        median_length_error: quantile(lengths.clone(), 0.5),
        p95_length_error: quantile(lengths, 0.95),
    }
}

/// The median of `v` (0 when empty).
fn median(mut v: Vec<f32>) -> f32 {
    if v.is_empty() {
        return 0.0;
    }
    let mid = v.len() / 2;
    v.select_nth_unstable_by(mid, f32::total_cmp);
    v[mid]
}

/// The chord from a polyline's root to its point halfway along (unit), and its arc length.
fn direction_and_length(points: &[Vec3]) -> Option<(Vec3, f32)> {
    let length: f32 = points.windows(2).map(|w| w[0].distance(w[1])).sum();
    if !(length.is_finite() && length > 0.0) {
        return None;
    }
    let half = length * 0.5;
    let mut walked = 0.0;
    for w in points.windows(2) {
        let s = w[0].distance(w[1]);
        if walked + s >= half && s > 0.0 {
            let mid = w[0].lerp(w[1], (half - walked) / s);
            return (mid - points[0]).try_normalize().map(|d| (d, length));
        }
        walked += s;
    }
    None
}

/// The comb (a direction map's tangent-frame vector) that grows a hair along `d` from a surface
/// with frame `n`, `t`, `b`; `true` when the hair lies flatter than the map can lay it.
pub fn comb_for_direction(d: Vec3, n: Vec3, t: Vec3, b: Vec3) -> (Vec2, bool) {
    let up = d.dot(n);
    let along = Vec2::new(d.dot(t), d.dot(b));
    if along.length_squared() < 1e-12 {
        return (Vec2::ZERO, false);
    }
    let c = if up > 1e-3 {
        along / (COMB_LAY * up)
    } else {
        along.normalize() * 1e3
    };
    let fit = c.x.abs().max(c.y.abs()).max(1.0);
    (c / fit, fit > 1.0)
}

/// Turns `guides` into a groom on the furry `meshes` at rest (model space; the `canvas` made of
/// them, in UV set `tex_coord`), `diagonal` the model's rest diagonal.
pub fn groom_from_guides(
    meshes: &[Mesh],
    canvas: &GroomCanvas,
    tex_coord: u32,
    guides: &[Guide],
    diagonal: f32,
    options: &GuideOptions,
) -> Result<GuideGroom, GuideError> {
    if guides.len() > MAX_GUIDES {
        return Err(GuideError::TooMany(guides.len()));
    }
    let mut notes = Vec::new();
    let index = SurfaceIndex::new(meshes)?;
    let limit = options.max_root_distance * diagonal;
    let usable: Vec<(usize, Vec3, f32)> = guides
        .iter()
        .enumerate()
        .filter_map(|(i, g)| direction_and_length(&g.points).map(|(d, l)| (i, d, l)))
        .collect();
    if usable.is_empty() {
        return Err(GuideError::Empty);
    }
    if usable.len() < guides.len() {
        notes.push(format!(
            "{} curves of no length (one point, or every point the same) skipped",
            guides.len() - usable.len()
        ));
    }
    // Roots bound in parallel; the far ones dropped.
    let bindings: Vec<Option<Binding>> = usable
        .par_iter()
        .map(|&(i, _, _)| index.nearest(guides[i].points[0], limit))
        .collect();
    let far = bindings.iter().filter(|b| b.is_none()).count();
    if far == usable.len() {
        let nearest = usable
            .iter()
            .filter_map(|&(i, _, _)| index.nearest(guides[i].points[0], f32::MAX))
            .map(|b| b.distance)
            .fold(f32::MAX, f32::min);
        return Err(GuideError::AllFar {
            count: usable.len(),
            limit,
            fraction: options.max_root_distance,
            nearest,
        });
    }
    if far > 0 {
        notes.push(format!(
            "{far} of {} roots lie farther than {limit:.4} ({} of the rest diagonal) from the \
             furry surface: those curves dropped",
            usable.len(),
            options.max_root_distance
        ));
    }
    let mut hairs: Vec<(usize, Binding, Vec3, f32)> = Vec::new();
    for (&(i, d, l), b) in usable.iter().zip(&bindings) {
        if let Some(b) = b {
            hairs.push((i, *b, d, l));
        }
    }
    let mut angles = Vec::new();
    let mut inward = 0;
    for (_, b, d, _) in &hairs {
        let c = d.dot(b.normal).clamp(-1.0, 1.0);
        if c < 0.0 {
            inward += 1;
        }
        angles.push(c.acos().to_degrees());
    }
    if inward > 0 {
        notes.push(format!(
            "{inward} hairs point into the surface at their roots: laid flat along it"
        ));
    }
    let density = match options.density {
        DensitySource::Auto => {
            if hairs.iter().any(|h| guides[h.0].guide) {
                DensitySource::Coverage
            } else {
                DensitySource::Roots
            }
        }
        d => d,
    };
    // Clumping, where both guides and the hairs grown from them are present.
    let guide_roots: Vec<usize> = (0..hairs.len())
        .filter(|&k| guides[hairs[k].0].guide)
        .collect();
    let mut clumps: Vec<Option<f32>> = vec![None; hairs.len()];
    if !guide_roots.is_empty() && guide_roots.len() < hairs.len() {
        let gi = PointIndex::new(guide_roots.iter().map(|&k| hairs[k].1.position).collect());
        for (k, h) in hairs.iter().enumerate() {
            let g = &guides[h.0];
            if g.guide {
                continue;
            }
            let near = gi.nearest(h.1.position, 1, None, |j| {
                guides[hairs[guide_roots[j as usize]].0].group == g.group
            });
            if let Some(&(j, gap)) = near.first()
                && gap > 1e-9
            {
                let guide = &guides[hairs[guide_roots[j as usize]].0];
                let tips =
                    g.points[g.points.len() - 1].distance(guide.points[guide.points.len() - 1]);
                clumps[k] = Some((1.0 - tips / gap).clamp(0.0, 1.0));
            }
        }
        notes.push(format!(
            "clumping from {} guides and the {} hairs grown from them",
            guide_roots.len(),
            hairs.len() - guide_roots.len()
        ));
    }
    let bound: Vec<Bound> = hairs
        .iter()
        .zip(&clumps)
        .map(|((i, b, d, l), c)| Bound {
            root: b.position,
            direction: *d,
            length: *l,
            group: guides[*i].group,
            clump: *c,
            color: guides[*i].color,
        })
        .collect();
    let median_length = median(bound.iter().map(|b| b.length).collect());
    let max_length = bound.iter().map(|b| b.length).fold(0.0, f32::max);
    let look_length = (median_length / diagonal).clamp(1e-4, 1.0);
    let look_units = look_length * diagonal;
    let length_max = (max_length / look_units * 1.02).clamp(1.0, MAX_LENGTH_SCALE);
    if max_length / look_units > MAX_LENGTH_SCALE {
        notes.push(format!(
            "the longest hair is {:.1} times the median: lengths over {MAX_LENGTH_SCALE} times \
             the median are cut to it",
            max_length / look_units
        ));
    }
    let points = PointIndex::new(bound.iter().map(|b| b.root).collect());
    let spacing = median(
        (0..bound.len())
            .into_par_iter()
            .filter_map(|k| {
                points
                    .nearest(bound[k].root, 1, Some(k as u32), |_| true)
                    .first()
                    .map(|n| n.1)
            })
            .collect(),
    )
    .max(diagonal * 1e-5);
    let k = options.neighbours.clamp(1, 64);
    let reach = COVER_SPACINGS * spacing;
    let kernel = 2.0 * spacing;
    // Per texel: direction comb, length fraction, density, clump, colour.
    let texels: Vec<Option<[Vec4; 4]>> = canvas
        .texels
        .par_iter()
        .map(|t| {
            let t = t.as_ref()?;
            let first = points.nearest(t.position, 1, None, |_| true);
            let &(f, fd) = first.first()?;
            let group = bound[f as usize].group;
            let near = points.nearest(t.position, k, None, |j| bound[j as usize].group == group);
            let eps = (0.25 * spacing).powi(2);
            let (mut dir, mut len, mut wsum) = (Vec3::ZERO, 0.0f32, 0.0f32);
            let (mut clump, mut cw) = (0.0f32, 0.0f32);
            let (mut color, mut colw) = (Vec3::ZERO, 0.0f32);
            for &(j, d) in &near {
                let b = &bound[j as usize];
                let w = 1.0 / (d * d + eps);
                dir += b.direction * w;
                len += b.length * w;
                wsum += w;
                if let Some(c) = b.clump {
                    clump += c * w;
                    cw += w;
                }
                if let Some(c) = b.color {
                    color += c * w;
                    colw += w;
                }
            }
            let dir = dir.normalize_or(t.normal);
            let (comb, _) = comb_for_direction(dir, t.normal, t.tangent, t.bitangent);
            let [r8, g8] = encode_comb(comb);
            let length = (len / wsum / look_units / length_max).clamp(0.0, 1.0);
            let dens = match density {
                DensitySource::Roots => {
                    let all = points.nearest(t.position, 64, None, |_| true);
                    all.iter()
                        .filter(|n| n.1 < kernel)
                        .map(|n| (1.0 - (n.1 / kernel).powi(2)).powi(2))
                        .sum::<f32>()
                }
                _ => ((reach - fd) / spacing).clamp(0.0, 1.0),
            };
            let clump = if cw > 0.0 { clump / cw } else { 0.0 };
            let color = if colw > 0.0 {
                (color / colw).map(linear_to_srgb)
            } else {
                Vec3::ONE
            };
            Some([
                Vec4::new(r8 as f32 / 255.0, g8 as f32 / 255.0, 0.0, 1.0),
                Vec4::new(length, length, length, 1.0),
                Vec4::new(dens, dens, dens, 1.0),
                Vec4::new(clump, color.x, color.y, color.z),
            ])
        })
        .collect();
    let mut texels = texels;
    if density == DensitySource::Roots {
        // Root density over its 90th percentile.
        let mut d: Vec<f32> = texels.iter().flatten().map(|t| t[2].x).collect();
        let p90 = if d.is_empty() {
            1.0
        } else {
            let at = (d.len() * 9 / 10).min(d.len() - 1);
            d.select_nth_unstable_by(at, f32::total_cmp);
            d[at].max(1e-6)
        };
        notes.push(format!(
            "density from the roots' own density (a full groom): 1 at its 90th percentile, \
             {p90:.2} roots a kernel"
        ));
        for t in texels.iter_mut().flatten() {
            let v = (t[2].x / p90).min(1.0);
            t[2] = Vec4::new(v, v, v, 1.0);
        }
    } else {
        notes.push(format!(
            "density from the guides' coverage: fur within {COVER_SPACINGS} spacings ({reach:.4}) \
             of a guide"
        ));
    }
    Ok(finish(
        canvas,
        &texels,
        &bound,
        options,
        GuideGroom {
            groom: Groom {
                tex_coord,
                length_max,
                ..Groom::default()
            },
            look_length,
            bound: bound.len(),
            median_length,
            median_angle: median(angles),
            median_root_distance: median(hairs.iter().map(|h| h.1.distance).collect()),
            spacing,
            density,
            fit: Fit::default(),
            notes,
        },
    )
    .with_fit(meshes, &hairs, look_units))
}

impl GuideGroom {
    /// With [`GuideGroom::fit`] measured on the bound `hairs`.
    fn with_fit(
        mut self,
        meshes: &[Mesh],
        hairs: &[(usize, Binding, Vec3, f32)],
        look_units: f32,
    ) -> GuideGroom {
        self.fit = fit(meshes, &self.groom, hairs, look_units);
        self
    }
}

/// A furry part as the strand expansion sees it at rest (strands_expand.wgsl's `strand_root`),
/// for [`strands_from_guides`].
pub struct StrandSurface<'a> {
    /// The part's mesh at rest in the model's space (vertex for vertex the primitive the
    /// strands root on): positions, normals, tangents, colours (alpha: the local length).
    pub world: &'a Mesh,
    /// Per vertex, the groom's comb (x along T, y along B) and length (look lengths), as the
    /// renderer samples the groom at each vertex.
    pub lay: Vec<Vec3>,
    /// The look's own comb (direction times strength, world).
    pub comb: Vec3,
    /// The look's groom strength along the bitangent.
    pub groom: f32,
    /// The fur's full length (model units).
    pub length: f32,
}

impl StrandSurface<'_> {
    /// Each vertex's lay from `groom` (neutral where the mesh lacks its UV set).
    pub fn lay_of(groom: Option<&Groom>, mesh: &Mesh) -> Vec<Vec3> {
        match groom {
            Some(g) if !g.is_empty() && g.uvs(mesh).len() == mesh.positions.len() => (g.uvs(mesh))
                .iter()
                .map(|&uv| {
                    let s = g.at(uv);
                    Vec3::new(s.comb.x, s.comb.y, s.length)
                })
                .collect(),
            _ => vec![Vec3::new(0.0, 0.0, 1.0); mesh.positions.len()],
        }
    }

    /// Where a root bound on triangle `tri` at `bary` lies, and the frame and length a strand
    /// is placed with there: (position, tangent, bitangent, combed direction, length).
    fn frame(&self, tri: usize, bary: Vec3) -> Option<(Vec3, Vec3, Vec3, Vec3, f32)> {
        let m = self.world;
        let ix = &m.indices[tri * 3..tri * 3 + 3];
        let w = [bary.x, bary.y, bary.z];
        let mix =
            |f: &dyn Fn(usize) -> Vec3| (0..3).map(|k| f(ix[k] as usize) * w[k]).sum::<Vec3>();
        let p = mix(&|i| m.positions[i]);
        let n = mix(&|i| m.normals[i]).try_normalize()?;
        let tw = mix(&|i| m.tangents[i].truncate());
        let t = (tw - n * tw.dot(n) + Vec3::new(1e-7, 0.0, 0.0)).try_normalize()?;
        let sign = if m.tangents[ix[0] as usize].w < 0.0 {
            -1.0
        } else {
            1.0
        };
        let b = n.cross(t) * sign;
        let lay = mix(&|i| self.lay[i]);
        // vertex.wgsl's groomed_direction.
        let bl = b.length_squared();
        let mut along = Vec3::ZERO;
        let mut laid = Vec3::ZERO;
        if bl > 1e-12 {
            along = b * (self.groom / bl.sqrt());
            if lay.x != 0.0 || lay.y != 0.0 {
                laid = (t * lay.x + b * (lay.y / bl.sqrt())) * COMB_LAY;
            }
        }
        let dir = (n + self.comb + along + laid).try_normalize()?;
        let alpha = if m.colors.len() == m.positions.len() {
            (0..3)
                .map(|k| m.colors[ix[k] as usize].w * w[k])
                .sum::<f32>()
        } else {
            1.0
        };
        Some((p, t, b, dir, self.length * alpha * lay.z))
    }
}

/// `points` points spaced evenly along the polyline `line` by arc length.
fn resample(line: &[Vec3], points: usize) -> Vec<Vec3> {
    let total: f32 = line.windows(2).map(|w| w[0].distance(w[1])).sum();
    let mut out = Vec::with_capacity(points);
    let (mut seg, mut walked) = (0usize, 0.0f32);
    for k in 0..points {
        let at = total * k as f32 / (points - 1).max(1) as f32;
        while seg + 1 < line.len() - 1 && walked + line[seg].distance(line[seg + 1]) < at {
            walked += line[seg].distance(line[seg + 1]);
            seg += 1;
        }
        let l = line[seg].distance(line[seg + 1]).max(1e-12);
        out.push(line[seg].lerp(line[seg + 1], ((at - walked) / l).clamp(0.0, 1.0)));
    }
    out
}

/// Strands that draw `guides` as they are (an artist's full groom): each curve bound to the
/// nearest of the `parts` at rest (within `limit`), resampled to `points` points by arc length,
/// and expressed in the frame the strand expansion places a shape in at its root (tangent,
/// bitangent and the combed direction, in fur lengths), so that at rest the expansion puts
/// every point back where the curve has it; skinned, they move with the body. `radius`: the
/// radius at each of the `points`, in fur lengths (the look's hair profile). The strands are
/// shuffled by `seed` (the first n are a uniform sample, as the level of detail takes them);
/// no clumping (the curves are where they are). Returns one [`Strands`](crate::fur::strands::Strands) per part (`None` where
/// no curve bound to it) and how many curves were dropped (too far, or of no length).
pub fn strands_from_guides(
    parts: &[StrandSurface<'_>],
    guides: &[Guide],
    points: u32,
    radius: &[f32],
    limit: f32,
    seed: u64,
) -> Result<(Vec<Option<crate::fur::strands::Strands>>, usize), GuideError> {
    use crate::fur::strands::{StrandRoot, Strands};
    if guides.len() > MAX_GUIDES {
        return Err(GuideError::TooMany(guides.len()));
    }
    let index = SurfaceIndex::of(parts.iter().map(|p| p.world))?;
    let n = points.clamp(2, 33) as usize;
    // Per curve: its part, its root and its shape.
    type Placed = (usize, StrandRoot, Vec<[f32; 4]>);
    let placed: Vec<Option<Placed>> = guides
        .par_iter()
        .map(|g| {
            if g.points.len() < 2 {
                return None;
            }
            let b = index.nearest(g.points[0], limit)?;
            let part = &parts[b.mesh];
            let (p, t, bt, dir, len) = part.frame(b.triangle, b.bary)?;
            if !(len > 0.0 && len.is_finite()) {
                return None;
            }
            let basis = glam::Mat3::from_cols(t, bt, dir);
            if basis.determinant().abs() < 1e-6 {
                return None;
            }
            let inverse = basis.inverse();
            // The curve moved onto the surface by its root's offset.
            let shift = p - g.points[0];
            let shape = resample(&g.points, n)
                .into_iter()
                .zip(radius.iter().copied().chain(std::iter::repeat(0.0)))
                .map(|(q, r)| {
                    let s = inverse * ((q + shift - p) / len);
                    [s.x, s.y, s.z, r]
                })
                .collect();
            Some((
                b.mesh,
                StrandRoot {
                    triangle: b.triangle as u32,
                    bary: [b.bary.y, b.bary.z],
                    shape: 0,
                },
                shape,
            ))
        })
        .collect();
    let dropped = placed.iter().filter(|p| p.is_none()).count();
    if dropped == guides.len() {
        return Err(GuideError::Empty);
    }
    // A shuffled order, the same for the same seed.
    let mut order: Vec<usize> = (0..placed.len()).collect();
    let mut rng = crate::fur::rng::SplitMix64::new(seed);
    for i in (1..order.len()).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        order.swap(i, j);
    }
    let mut out: Vec<Option<Strands>> = vec![None; parts.len()];
    for &i in &order {
        let Some((part, mut root, shape)) = placed[i].clone() else {
            continue;
        };
        let s = out[part].get_or_insert_with(|| Strands {
            roots: Vec::new(),
            shapes: Vec::new(),
            points: n as u32,
            clumps: Vec::new(),
            clumping: 0.0,
        });
        root.shape = s.roots.len() as u32;
        s.clumps.push(s.roots.len() as u32);
        s.roots.push(root);
        s.shapes.extend(shape);
    }
    Ok((out, dropped))
}

/// sRGB-encodes a linear 0..1 value.
fn linear_to_srgb(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    if x <= 0.003_130_8 {
        x * 12.92
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// Writes the per-texel values into the groom's maps (dilated past the islands).
fn finish(
    canvas: &GroomCanvas,
    texels: &[Option<[Vec4; 4]>],
    bound: &[Bound],
    options: &GuideOptions,
    mut out: GuideGroom,
) -> GuideGroom {
    let (w, h) = (canvas.width, canvas.height);
    let mut maps = [
        (MapKind::Direction, [128u8, 128, 0, 255]),
        (MapKind::Length, [0u8; 4]),
        (MapKind::Density, [0, 0, 0, 255]),
    ]
    .map(|(kind, fill)| (kind, GroomMap::filled(w, h, fill)));
    maps[1].1 = GroomMap::filled(w, h, {
        let v = (255.0 / out.groom.length_max).round() as u8;
        [v, v, v, 255]
    });
    let with_clump = bound.iter().any(|b| b.clump.is_some());
    let with_color = options.colors && bound.iter().any(|b| b.color.is_some());
    let mut clump = GroomMap::filled(w, h, [0, 0, 0, 255]);
    let mut color = GroomMap::filled(w, h, [255; 4]);
    for (k, t) in texels.iter().enumerate() {
        let Some(t) = t else { continue };
        for (m, (_, map)) in maps.iter_mut().enumerate() {
            map.put(k, t[m]);
        }
        clump.put(k, Vec4::new(t[3].x, t[3].x, t[3].x, 1.0));
        color.put(k, Vec4::new(t[3].y, t[3].z, t[3].w, 1.0));
    }
    for (kind, mut map) in maps {
        canvas.dilate(&mut map);
        *out.groom.map_mut(kind) = Some(map);
    }
    if with_clump {
        canvas.dilate(&mut clump);
        out.groom.clump = Some(clump);
    }
    if with_color {
        canvas.dilate(&mut color);
        out.groom.color = Some(color);
        out.notes
            .push("the hairs' colours became the colour map (a tint over the preset's)".into());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::procedural;

    #[test]
    fn closest_point_on_a_triangle() {
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        let at = |p: Vec3| {
            let w = closest_on_triangle(p, a, b, c);
            a * w.x + b * w.y + c * w.z
        };
        assert!(at(Vec3::new(0.25, 0.25, 1.0)).distance(Vec3::new(0.25, 0.25, 0.0)) < 1e-6);
        assert!(at(Vec3::new(-1.0, -1.0, 0.0)).distance(a) < 1e-6);
        assert!(at(Vec3::new(2.0, -0.5, 0.3)).distance(b) < 1e-6);
        assert!(at(Vec3::new(1.0, 1.0, 0.0)).distance(Vec3::new(0.5, 0.5, 0.0)) < 1e-6);
        assert!(at(Vec3::new(0.5, -1.0, 0.0)).distance(Vec3::new(0.5, 0.0, 0.0)) < 1e-6);
    }

    #[test]
    fn the_nearest_point_of_a_sphere_is_found_from_inside_and_out() {
        let sphere = procedural::uv_sphere(1.0, 32, 16);
        let meshes = [sphere];
        let index = SurfaceIndex::new(&meshes).unwrap();
        for p in [
            Vec3::new(0.0, 1.3, 0.0),
            Vec3::new(0.5, -0.2, 0.4),
            Vec3::splat(2.0),
        ] {
            let b = index.nearest(p, 10.0).unwrap();
            // The polygonal sphere lies within 1% of the unit sphere.
            assert!((b.position.length() - 1.0).abs() < 0.01, "{b:?}");
            assert!(
                b.position.normalize().distance(p.normalize()) < 0.05,
                "{b:?}"
            );
            assert!((b.distance - (p.length() - 1.0).abs()).abs() < 0.01);
            assert!(b.normal.dot(p.normalize()) > 0.99);
        }
        assert!(index.nearest(Vec3::splat(3.0), 0.5).is_none());
    }

    #[test]
    fn a_comb_grows_the_hair_it_came_from() {
        let (n, t, b) = (Vec3::Y, Vec3::X, Vec3::Z);
        for deg in [0.0f32, 20.0, 45.0, 60.0, 65.0] {
            let a = deg.to_radians();
            let d = Vec3::new(a.sin() * 0.6, a.cos(), a.sin() * 0.8);
            let (c, flat) = comb_for_direction(d, n, t, b);
            assert!(!flat, "{deg}");
            let grown = (n + (t * c.x + b * c.y) * COMB_LAY).normalize();
            assert!(grown.dot(d) > 0.99999, "{deg}: {grown} from {d}");
        }
        let (_, flat) = comb_for_direction(Vec3::X, n, t, b);
        assert!(flat);
    }

    fn sphere_guides(count: usize, tilt_deg: f32, length: f32) -> Vec<Guide> {
        // A Fibonacci sphere of roots, laid toward the south pole.
        let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
        (0..count)
            .map(|i| {
                let y = 1.0 - 2.0 * (i as f32 + 0.5) / count as f32;
                let r = (1.0 - y * y).sqrt();
                let root = Vec3::new(
                    r * (golden * i as f32).cos(),
                    y,
                    r * (golden * i as f32).sin(),
                );
                let n = root.normalize();
                let south = (-Vec3::Y - n * (-Vec3::Y).dot(n)).normalize_or(Vec3::X);
                let a = tilt_deg.to_radians();
                let d = n * a.cos() + south * a.sin();
                let l = length * (1.0 + 0.5 * y);
                Guide {
                    points: (0..5).map(|k| root + d * (l * k as f32 / 4.0)).collect(),
                    color: Some(Vec3::new(0.5, 0.25, 0.1)),
                    group: 0,
                    guide: true,
                }
            })
            .collect()
    }

    #[test]
    fn guides_on_a_sphere_become_the_maps_that_grow_them() {
        let sphere = procedural::uv_sphere(1.0, 48, 24);
        let meshes = [sphere];
        let parts: Vec<(&Mesh, glam::Mat4)> =
            meshes.iter().map(|m| (m, glam::Mat4::IDENTITY)).collect();
        let canvas = GroomCanvas::new(&parts, 128, 64, 0);
        let guides = sphere_guides(3000, 50.0, 0.1);
        let diag = 2.0 * 3f32.sqrt();
        let g = groom_from_guides(&meshes, &canvas, 0, &guides, diag, &GuideOptions::default())
            .unwrap();
        assert_eq!(g.bound, 3000);
        assert_eq!(g.density, DensitySource::Coverage);
        assert!((g.median_angle - 50.0).abs() < 1.0, "{}", g.median_angle);
        let look = g.look_length * diag;
        assert!((look - 0.1).abs() < 0.005, "median length {look}");
        // At the texels away from the poles: the grown direction within a few degrees, the
        // length within a few per cent.
        let mut worst_angle = 0.0f32;
        let mut worst_length = 0.0f32;
        for (k, t) in canvas.texels.iter().enumerate() {
            let Some(t) = t else { continue };
            if t.position.y.abs() > 0.8 {
                continue;
            }
            let (u, v) = (
                (k as u32 % canvas.width) as f32 + 0.5,
                (k as u32 / canvas.width) as f32 + 0.5,
            );
            let s = g
                .groom
                .at(Vec2::new(u / canvas.width as f32, v / canvas.height as f32));
            let grown =
                (t.normal + (t.tangent * s.comb.x + t.bitangent * s.comb.y) * COMB_LAY).normalize();
            let n = t.position.normalize();
            let south = (-Vec3::Y - n * (-Vec3::Y).dot(n)).normalize();
            let want = n * 50f32.to_radians().cos() + south * 50f32.to_radians().sin();
            worst_angle = worst_angle.max(grown.dot(want).clamp(-1.0, 1.0).acos().to_degrees());
            let length = s.length * look;
            let want_len = 0.1 * (1.0 + 0.5 * t.position.y);
            worst_length = worst_length.max((length / want_len - 1.0).abs());
            assert!(s.density > 0.99, "covered everywhere: {}", s.density);
        }
        assert!(
            worst_angle < 4.0,
            "directions off by up to {worst_angle} degrees"
        );
        // The fit the command reports says as much, at the roots.
        assert_eq!(g.fit.checked, 3000);
        assert!(
            g.fit.median_angle < 2.0 && g.fit.p95_angle < 6.0,
            "{:?}",
            g.fit
        );
        assert!(g.fit.median_length_error < 0.02, "{:?}", g.fit);
        assert!(
            worst_length < 0.05,
            "lengths off by up to {:.1}%",
            worst_length * 100.0
        );
    }

    #[test]
    fn strands_from_curves_are_placed_back_where_the_curves_are() {
        let sphere = procedural::uv_sphere(1.0, 32, 16);
        let groom = Groom::default();
        let part = StrandSurface {
            world: &sphere,
            lay: StrandSurface::lay_of(Some(&groom), &sphere),
            comb: Vec3::new(0.0, -0.2, 0.0),
            groom: 0.1,
            length: 0.1,
        };
        let mut guides = sphere_guides(300, 40.0, 0.1);
        // A curved one too.
        for g in guides.iter_mut().step_by(3) {
            let n = g.points[0].normalize();
            let side = n.cross(Vec3::Y).normalize_or(Vec3::X);
            for (k, p) in g.points.iter_mut().enumerate() {
                *p += side * (k as f32 * 0.01).powi(2) * 20.0;
            }
        }
        let (strands, dropped) =
            strands_from_guides(&[part], &guides, 9, &[0.01; 9], 0.1, 7).unwrap();
        assert_eq!(dropped, 0);
        let s = strands[0].as_ref().unwrap();
        assert_eq!(s.roots.len(), 300);
        let part = StrandSurface {
            world: &sphere,
            lay: StrandSurface::lay_of(Some(&groom), &sphere),
            comb: Vec3::new(0.0, -0.2, 0.0),
            groom: 0.1,
            length: 0.1,
        };
        // Placed as strands_expand.wgsl's strand_point places them (at rest: no tip, no pull),
        // every curve's resampled points come back, moved by its root's offset to the surface.
        let index_of = |root: &crate::fur::strands::StrandRoot| {
            let b = Vec3::new(
                1.0 - root.bary[0] - root.bary[1],
                root.bary[0],
                root.bary[1],
            );
            part.frame(root.triangle as usize, b).unwrap()
        };
        let mut worst = 0.0f32;
        for (i, root) in s.roots.iter().enumerate() {
            let (p, t, b, dir, len) = index_of(root);
            let shape = s.shape(root.shape);
            let first = p + (t * shape[0][0] + b * shape[0][1]) * len + dir * (shape[0][2] * len);
            assert!(first.distance(p) < 1e-5, "strand {i} starts on the surface");
            let tip = shape[8];
            let tip = p + (t * tip[0] + b * tip[1]) * len + dir * (tip[2] * len);
            // Which curve: the one whose root is nearest this strand's.
            let g = guides
                .iter()
                .min_by(|a, c| a.points[0].distance(p).total_cmp(&c.points[0].distance(p)))
                .unwrap();
            let want = *g.points.last().unwrap() + (p - g.points[0]);
            worst = worst.max(tip.distance(want));
        }
        assert!(worst < 1e-3, "tips off by up to {worst}");
    }

    #[test]
    fn guides_on_one_side_leave_the_other_bald_and_far_roots_are_dropped() {
        let sphere = procedural::uv_sphere(1.0, 32, 16);
        let meshes = [sphere];
        let parts: Vec<(&Mesh, glam::Mat4)> =
            meshes.iter().map(|m| (m, glam::Mat4::IDENTITY)).collect();
        let canvas = GroomCanvas::new(&parts, 64, 32, 0);
        let mut guides: Vec<Guide> = sphere_guides(2000, 30.0, 0.1)
            .into_iter()
            .filter(|g| g.points[0].x > 0.0)
            .collect();
        let mut far = guides[0].clone();
        for p in &mut far.points {
            *p += Vec3::new(5.0, 0.0, 0.0);
        }
        guides.push(far);
        let diag = 2.0 * 3f32.sqrt();
        let g = groom_from_guides(&meshes, &canvas, 0, &guides, diag, &GuideOptions::default())
            .unwrap();
        assert!(
            g.notes.iter().any(|n| n.starts_with("1 of")),
            "{:?}",
            g.notes
        );
        let (mut bald, mut furry) = (0, 0);
        for (k, t) in canvas.texels.iter().enumerate() {
            let Some(t) = t else { continue };
            let uv = Vec2::new(
                ((k as u32 % 64) as f32 + 0.5) / 64.0,
                ((k as u32 / 64) as f32 + 0.5) / 32.0,
            );
            let d = g.groom.at(uv).density;
            if t.position.x < -0.5 {
                assert!(d < 0.01, "bald side {d}");
                bald += 1;
            } else if t.position.x > 0.3 {
                assert!(d > 0.99, "furry side {d}");
                furry += 1;
            }
        }
        assert!(bald > 100 && furry > 100);
        // All far: an error that says so.
        let far: Vec<Guide> = guides
            .iter()
            .map(|g| Guide {
                points: g.points.iter().map(|p| *p * 100.0).collect(),
                ..g.clone()
            })
            .collect();
        let e = groom_from_guides(&meshes, &canvas, 0, &far, diag, &GuideOptions::default())
            .unwrap_err();
        assert!(matches!(e, GuideError::AllFar { .. }), "{e}");
        assert!(e.to_string().contains("Y up"), "{e}");
        let e = groom_from_guides(&meshes, &canvas, 0, &[], diag, &GuideOptions::default())
            .unwrap_err();
        assert_eq!(e, GuideError::Empty);
    }

    #[test]
    fn groups_do_not_blend_and_a_full_groom_gives_its_density() {
        let sphere = procedural::uv_sphere(1.0, 32, 16);
        let meshes = [sphere];
        let parts: Vec<(&Mesh, glam::Mat4)> =
            meshes.iter().map(|m| (m, glam::Mat4::IDENTITY)).collect();
        let canvas = GroomCanvas::new(&parts, 64, 32, 0);
        // Long hair on the top half (group 0), short on the bottom (group 1), none guides; the
        // top half twice as dense.
        let mut guides = Vec::new();
        for (i, g) in sphere_guides(4000, 0.0, 0.1).into_iter().enumerate() {
            let top = g.points[0].y > 0.0;
            if !top && i % 2 == 1 {
                continue;
            }
            let root = g.points[0];
            let l = if top { 0.2 } else { 0.05 };
            guides.push(Guide {
                points: vec![root, root + root.normalize() * l],
                group: u32::from(!top),
                guide: false,
                ..g
            });
        }
        let diag = 2.0 * 3f32.sqrt();
        let g = groom_from_guides(&meshes, &canvas, 0, &guides, diag, &GuideOptions::default())
            .unwrap();
        assert_eq!(g.density, DensitySource::Roots);
        let look = g.look_length * diag;
        let (mut top_d, mut bottom_d, mut n_top, mut n_bottom) = (0.0, 0.0, 0, 0);
        for (k, t) in canvas.texels.iter().enumerate() {
            let Some(t) = t else { continue };
            let uv = Vec2::new(
                ((k as u32 % 64) as f32 + 0.5) / 64.0,
                ((k as u32 / 64) as f32 + 0.5) / 32.0,
            );
            let s = g.groom.at(uv);
            let len = s.length * look;
            if t.position.y > 0.15 && t.position.y < 0.8 {
                assert!((len - 0.2).abs() < 0.01, "top {len}");
                top_d += s.density;
                n_top += 1;
            } else if t.position.y < -0.15 && t.position.y > -0.8 {
                assert!((len - 0.05).abs() < 0.01, "bottom {len}");
                bottom_d += s.density;
                n_bottom += 1;
            }
        }
        let ratio = (bottom_d / n_bottom as f32) / (top_d / n_top as f32);
        assert!((0.35..0.65).contains(&ratio), "density ratio {ratio}");
    }
}
