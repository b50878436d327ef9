//! Strand fur: the bake's hairs grown over a mesh as geometry, one strand a root.
//!
//! Roots are sampled by area, weighted by the fur's local length (vertex colour alpha: no
//! strands where there is no fur), each at a triangle and barycentric coordinates, so it follows
//! skinning exactly: the GPU places it from the skinned vertices every frame. Each strand takes
//! the shape of one hair of the same particle system the shell volume is voxelized from
//! ([`super::hairs::hair_at`], same [`FurParams`]: inclination, azimuth, spread, curl, length
//! jitter, gravity bend, taper), so strands and shells show the same fur. Clumping is left out of
//! the shapes: it pulls a hair toward its tile neighbours' clump centre, which means nothing for a
//! strand rooted on its own.
//!
//! A shape is stored relative to its root in the hair's own frame, in fur lengths: x along the
//! surface tangent, y along the bitangent, z up the (combed) normal, as the shells stack the
//! volume; w is the radius. `z` is the height in the coat (0 root, about 1 tip), as the shells'
//! height, so the dynamics bend a strand point by `tip * z^2` as they bend a shell.
//! Deterministic: the same mesh, parameters, count and seed give the same strands.

use super::hairs::hair_at;
use super::params::FurParams;
use super::rng::SplitMix64;
use crate::groom::Groom;
use crate::mesh::Mesh;
use bytemuck::{Pod, Zeroable};

/// Stream id of root sampling (hairs use 1, clumps 2).
const STREAM_ROOT: u64 = 3;
/// Most distinct shapes a strand set holds; strands past it reuse them.
pub const MAX_SHAPES: u32 = 4096;
/// Most strands one fur may have.
pub const MAX_STRANDS: u32 = 1_000_000;

/// Where one strand grows: a triangle of the mesh and barycentric coordinates in it, and which
/// shape it takes (the GPU's layout, 16 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct StrandRoot {
    /// Triangle index (indices `3t .. 3t + 3` of the mesh).
    pub triangle: u32,
    /// Weights of the triangle's second and third vertices (the first's is 1 - both).
    pub bary: [f32; 2],
    /// Index into the shapes.
    pub shape: u32,
}

/// Strands grown over a mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct Strands {
    /// One per strand, sorted by nothing in particular (a strand's index is its random order:
    /// the first n are a uniform sample of all, which LOD uses).
    pub roots: Vec<StrandRoot>,
    /// `shape_count * points` points: x, y, z in fur lengths in the hair's frame, w the radius
    /// in fur lengths.
    pub shapes: Vec<[f32; 4]>,
    /// Points per strand (segments + 1).
    pub points: u32,
    /// Per strand, the strand whose root is its clump's centre (itself where there is no
    /// clumping; always an index no greater than its own).
    pub clumps: Vec<u32>,
    /// How far strands are pulled toward their clump's centre at the tip (the bake's
    /// `clumping`; linearly along the hair, as the bake pulls its hairs), 0..1.
    pub clumping: f32,
}

/// How [`grow_groomed`] grows strands besides the count, shapes and seed.
#[derive(Debug, Clone, Copy, Default)]
pub struct GrowOptions<'a> {
    /// The character's groom: where strands root (density times length).
    pub groom: Option<&'a Groom>,
    /// The side of a clump cell in mesh units (0: no clumping): strands rooted in one cell
    /// gather toward the cell's first strand. [`clump_cell`] gives the bake's; a cell is never
    /// smaller than one holding [`STRANDS_PER_CLUMP`] strands on average.
    pub clump_cell: f32,
}

/// Strands a clump holds at least, on average (see [`grow_groomed`]).
pub const STRANDS_PER_CLUMP: f32 = 6.0;

/// The bake's clump cell (`clump_size` tile widths) in the units of a fur `length` long: a tile
/// is `length / shell_height` across. (Strands get clumps even where the bake's `clumping` is 0:
/// the groom's clump map can pull them.)
pub fn clump_cell(params: &FurParams, length: f32) -> f32 {
    params.clump_size * length / params.shell_height.max(1e-6)
}

/// Why no strands could be grown.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StrandError {
    /// The strand count is out of range.
    #[error("strands: {0} strands is out of range 1..={MAX_STRANDS}")]
    Count(u32),
    /// The segment count is out of range.
    #[error("strands: {0} segments is out of range 1..=32")]
    Segments(u32),
    /// The mesh has no triangle with fur on it.
    #[error("strands: the mesh has no triangle with fur (area and vertex alpha)")]
    NoFur,
}

/// The shape of hair `index` of `params`, cut where it leaves the top of the coat (z = 1: what
/// the shell volume holds of it) and resampled to `segments` even segments, in fur lengths.
fn shape(params: &FurParams, index: u64, segments: u32) -> Vec<[f32; 4]> {
    let (pts, rs) = hair_at(params, index);
    let root = pts[0];
    // Tile space to fur lengths: x, y are tile widths and the fur is `shell_height` of them
    // tall; z is already 0..1 of the fur's height.
    let h = params.shell_height.max(1e-6);
    let mut line: Vec<([f32; 3], f32)> = Vec::with_capacity(pts.len());
    for (i, (p, r)) in pts.iter().zip(&rs).enumerate() {
        let q = *p - root;
        let here = ([q.x / h, q.y / h, q.z], r / h);
        if q.z <= 1.0 || i == 0 {
            line.push(here);
            continue;
        }
        // The crossing of z = 1 between the last point kept and this one.
        let (a, ra) = line[line.len() - 1];
        let f = ((1.0 - a[2]) / (q.z - a[2]).max(1e-9)).clamp(0.0, 1.0);
        let lerp = |x: f32, y: f32| x + (y - x) * f;
        line.push((
            [lerp(a[0], here.0[0]), lerp(a[1], here.0[1]), 1.0],
            lerp(ra, here.1),
        ));
        break;
    }
    // Even arc-length steps along what is left.
    let dist = |a: [f32; 3], b: [f32; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let mut along = vec![0.0f32];
    for w in line.windows(2) {
        along.push(along[along.len() - 1] + dist(w[0].0, w[1].0));
    }
    let total = along[along.len() - 1];
    (0..=segments)
        .map(|k| {
            let target = total * k as f32 / segments as f32;
            let j = along
                .partition_point(|&d| d < target)
                .clamp(1, line.len().max(2) - 1);
            let (i, j) = (j - 1, j.min(line.len() - 1));
            let span = (along[j] - along[i]).max(1e-9);
            let f = ((target - along[i]) / span).clamp(0.0, 1.0);
            let (a, b) = (line[i], line[j]);
            let lerp = |x: f32, y: f32| x + (y - x) * f;
            [
                lerp(a.0[0], b.0[0]),
                lerp(a.0[1], b.0[1]),
                lerp(a.0[2], b.0[2]),
                lerp(a.1, b.1),
            ]
        })
        .collect()
}

/// Grows `count` strands of `segments` segments over `mesh` (its triangles, vertex colour alpha
/// as the local fur length) with the hair shapes of `params` and roots from `seed`.
pub fn grow(
    mesh: &Mesh,
    params: &FurParams,
    count: u32,
    segments: u32,
    seed: u64,
) -> Result<Strands, StrandError> {
    grow_groomed(mesh, params, count, segments, seed, &GrowOptions::default())
}

/// Most draws a root takes to land where the groom lets fur grow (see [`grow_groomed`]).
pub const GROOM_TRIES: u32 = 8;

/// [`grow`] on a groomed mesh: triangles are weighted by their area, local length and the
/// groom's density times length (sampled at the corners and the centre, in its UV set), and a
/// root lands inside its triangle where the groom's density at its UV says, by rejection
/// against the triangle's densest sample (at most [`GROOM_TRIES`] draws; the last is kept), so
/// a bald patch painted finer than the mesh stays bald. `None`, or a groom without maps, grows
/// exactly what [`grow`] does. With a clump cell, each strand is given its clump's centre:
/// the first strand rooted in its cell of a grid over the rest positions (so clumps follow
/// the skin as the roots do, and the centre of a drawn prefix of the strands is one of them or
/// a strand before it).
pub fn grow_groomed(
    mesh: &Mesh,
    params: &FurParams,
    count: u32,
    segments: u32,
    seed: u64,
    options: &GrowOptions<'_>,
) -> Result<Strands, StrandError> {
    let groom = (options.groom).filter(|g| !g.is_empty() && !g.uvs(mesh).is_empty());
    // The groom's UV set (empty without a groom: nothing reads it then).
    let guv = groom.map_or(&[][..], |g| g.uvs(mesh));
    if !(1..=MAX_STRANDS).contains(&count) {
        return Err(StrandError::Count(count));
    }
    if !(1..=32).contains(&segments) {
        return Err(StrandError::Segments(segments));
    }
    let alpha = |i: u32| mesh.colors.get(i as usize).map_or(1.0, |c| c.w.max(0.0));
    // Cumulative weight of the triangles: area x mean local length.
    let mut cdf = Vec::with_capacity(mesh.triangle_count());
    let mut total = 0.0f64;
    // Per triangle, the groom's densest sample (for the rejection below).
    let mut densest = Vec::with_capacity(if groom.is_some() {
        mesh.triangle_count()
    } else {
        0
    });
    for [a, b, c] in mesh.triangles() {
        let area = mesh.triangle_area([a, b, c]);
        let mut groomed = 1.0;
        if let Some(g) = groom {
            let uv = [a, b, c].map(|i| guv[i as usize]);
            let centre = (uv[0] + uv[1] + uv[2]) / 3.0;
            let samples = [uv[0], uv[1], uv[2], centre].map(|p| g.at(p));
            groomed = samples.iter().map(|s| s.density * s.length).sum::<f32>() / 4.0;
            densest.push(samples.iter().map(|s| s.density).fold(0.0f32, f32::max));
        }
        let w = f64::from(area * groomed * (alpha(a) + alpha(b) + alpha(c)) / 3.0);
        if w.is_finite() {
            total += w;
        }
        cdf.push(total);
    }
    if total.is_nan() || total <= 0.0 {
        return Err(StrandError::NoFur);
    }
    let unclumped = FurParams {
        clumping: 0.0,
        ..params.clone()
    };
    let shape_count = count.min(MAX_SHAPES).min(params.density.max(1));
    let shapes: Vec<[f32; 4]> = (0..shape_count)
        .flat_map(|k| shape(&unclumped, u64::from(k), segments))
        .collect();
    let roots: Vec<StrandRoot> = (0..count)
        .map(|i| {
            let mut rng = SplitMix64::for_item(seed, STREAM_ROOT, u64::from(i));
            // Stratified over the strands' order would make the first n clustered in a band of
            // the mesh; uniform keeps every prefix a uniform sample (for LOD).
            let draw = |rng: &mut SplitMix64| {
                let u = f64::from(rng.next_f32()) * total;
                let t = cdf.partition_point(|&c| c <= u).min(cdf.len() - 1);
                // Uniform in the triangle: the square-root warp.
                let (r1, r2) = (rng.next_f32().sqrt(), rng.next_f32());
                (t, [r1 * (1.0 - r2), r1 * r2])
            };
            let (mut t, mut bary) = draw(&mut rng);
            // Only a density map says where within a triangle fur grows.
            if let Some(g) = groom.filter(|g| g.density.is_some()) {
                for _ in 1..GROOM_TRIES {
                    let ix = &mesh.indices[3 * t..3 * t + 3];
                    let uv = guv[ix[0] as usize] * (1.0 - bary[0] - bary[1])
                        + guv[ix[1] as usize] * bary[0]
                        + guv[ix[2] as usize] * bary[1];
                    let keep = g.at(uv).density / densest[t].max(1e-6);
                    if rng.next_f32() < keep {
                        break;
                    }
                    (t, bary) = draw(&mut rng);
                }
            }
            StrandRoot {
                triangle: t as u32,
                bary,
                shape: (rng.next_u64() % u64::from(shape_count)) as u32,
            }
        })
        .collect();
    // Never smaller than a cell holding STRANDS_PER_CLUMP strands on average: the bake's clump
    // cell is sized for its 10,000s of hairs a tile, and strands are far sparser.
    let spacing = (mesh.area() / count as f32).sqrt();
    let cell = (options.clump_cell).max(STRANDS_PER_CLUMP.sqrt() * spacing);
    let cell = if options.clump_cell > 0.0 { cell } else { 0.0 };
    let (clumps, clumping) = if cell > 0.0 && cell.is_finite() {
        let mut first: std::collections::HashMap<[i64; 3], u32> = Default::default();
        let clumps = (roots.iter().enumerate())
            .map(|(i, r)| {
                let ix = &mesh.indices[3 * r.triangle as usize..3 * r.triangle as usize + 3];
                let p = mesh.positions[ix[0] as usize] * (1.0 - r.bary[0] - r.bary[1])
                    + mesh.positions[ix[1] as usize] * r.bary[0]
                    + mesh.positions[ix[2] as usize] * r.bary[1];
                let key = (p / cell).floor().to_array().map(|c| c as i64);
                *first.entry(key).or_insert(i as u32)
            })
            .collect();
        (clumps, params.clumping.clamp(0.0, 1.0))
    } else {
        ((0..count).collect(), 0.0)
    };
    Ok(Strands {
        roots,
        shapes,
        points: segments + 1,
        clumps,
        clumping,
    })
}

impl Strands {
    /// Number of strands.
    pub fn len(&self) -> usize {
        self.roots.len()
    }

    /// True when there are none.
    pub fn is_empty(&self) -> bool {
        self.roots.is_empty()
    }

    /// The points of shape `s`.
    pub fn shape(&self, s: u32) -> &[[f32; 4]] {
        let n = self.points as usize;
        &self.shapes[s as usize * n..(s as usize + 1) * n]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::procedural::uv_sphere;

    #[test]
    fn strands_are_deterministic_and_spread_by_area() {
        let mesh = uv_sphere(1.0, 24, 12);
        let p = FurParams::small();
        let a = grow(&mesh, &p, 2000, 6, 7).unwrap();
        assert_eq!(a, grow(&mesh, &p, 2000, 6, 7).unwrap());
        assert_ne!(a.roots, grow(&mesh, &p, 2000, 6, 8).unwrap().roots);
        assert_eq!(a.len(), 2000);
        assert_eq!(a.points, 7);
        // By area: as many roots in the upper as in the lower hemisphere, within noise.
        let upper = (a.roots.iter())
            .filter(|r| {
                let t = r.triangle as usize;
                let c: glam::Vec3 = (0..3)
                    .map(|k| mesh.positions[mesh.indices[3 * t + k] as usize])
                    .sum();
                c.y > 0.0
            })
            .count();
        assert!(
            (900..1100).contains(&upper),
            "{upper} of 2000 above the equator"
        );
        for r in &a.roots {
            assert!(r.bary[0] >= 0.0 && r.bary[1] >= 0.0 && r.bary[0] + r.bary[1] <= 1.0);
        }
    }

    #[test]
    fn shapes_are_the_particle_systems_hairs_in_fur_lengths() {
        let mesh = uv_sphere(1.0, 8, 4);
        let p = FurParams {
            length_jitter: 0.0,
            spread: 0.0,
            curl_radius: 0.0,
            gravity: 0.0,
            ..FurParams::small()
        };
        let s = grow(&mesh, &p, 50, 8, 1).unwrap();
        let incl = p.inclination.to_radians();
        for k in 0..s.shapes.len() as u32 / s.points {
            let pts = s.shape(k);
            assert_eq!(pts[0][..3], [0.0, 0.0, 0.0], "shapes start at the root");
            let tip = glam::Vec3::from_slice(&pts[pts.len() - 1][..3]);
            // A straight hair at the preset's inclination, `length` shell heights long (or cut
            // where it leaves the coat's top).
            let lean = (tip.x * tip.x + tip.y * tip.y).sqrt().atan2(tip.z);
            assert!((lean - incl).abs() < 0.02, "lean {lean} vs {incl}");
            let full = p.length.min(1.0 / incl.cos());
            assert!((tip.length() - full).abs() < 0.02 * full, "{tip}");
            assert!(tip.z <= 1.0 + 1e-5);
            assert!(pts[0][3] > pts[pts.len() - 1][3], "tapered");
        }
    }

    #[test]
    fn long_hairs_are_cut_at_the_top_of_the_coat() {
        let mesh = uv_sphere(1.0, 8, 4);
        let p = FurParams {
            length: 3.0,
            ..FurParams::small()
        };
        let s = grow(&mesh, &p, 50, 8, 1).unwrap();
        for k in 0..s.shapes.len() as u32 / s.points {
            let pts = s.shape(k);
            assert!(pts.iter().all(|q| q[2] <= 1.0 + 1e-5 && q[2] >= 0.0));
            // Evenly spaced along the hair.
            let seg = |i: usize| {
                let (a, b) = (pts[i], pts[i + 1]);
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
            };
            let (first, last) = (seg(0), seg(pts.len() - 2));
            assert!(
                (first - last).abs() < 0.05 * first.max(1e-6),
                "{first} vs {last}"
            );
        }
    }

    #[test]
    fn no_fur_no_strands_and_bad_counts_are_refused() {
        let mut mesh = uv_sphere(1.0, 8, 4);
        mesh.colors = vec![glam::Vec4::new(1.0, 1.0, 1.0, 0.0); mesh.vertex_count()];
        let p = FurParams::small();
        assert_eq!(grow(&mesh, &p, 10, 4, 1), Err(StrandError::NoFur));
        // Strands only where the fur is: half the sphere bald.
        for (c, q) in mesh.colors.iter_mut().zip(&mesh.positions) {
            c.w = if q.y > 0.3 { 1.0 } else { 0.0 };
        }
        let s = grow(&mesh, &p, 500, 4, 1).unwrap();
        for r in &s.roots {
            let t = r.triangle as usize;
            let furry = (0..3).any(|k| mesh.positions[mesh.indices[3 * t + k] as usize].y > 0.3);
            assert!(furry, "a strand on bald skin");
        }
        assert!(matches!(
            grow(&mesh, &p, 0, 4, 1),
            Err(StrandError::Count(0))
        ));
        assert!(matches!(
            grow(&mesh, &p, 5, 0, 1),
            Err(StrandError::Segments(0))
        ));
    }
}

#[cfg(test)]
mod groom_tests {
    use super::*;
    use crate::groom::{Groom, GroomMap};

    #[test]
    fn no_strand_roots_in_a_bald_half_and_none_groom_is_grow() {
        let mesh = crate::procedural::uv_sphere(1.0, 32, 16);
        let params = FurParams::default();
        let plain = grow(&mesh, &params, 2000, 4, 7).unwrap();
        let with = |groom| GrowOptions {
            groom,
            clump_cell: 0.0,
        };
        assert_eq!(
            grow_groomed(&mesh, &params, 2000, 4, 7, &with(None)).unwrap(),
            plain
        );
        let empty = Groom::default();
        let g = grow_groomed(&mesh, &params, 2000, 4, 7, &with(Some(&empty))).unwrap();
        assert_eq!(g, plain);
        // Bald for u < 0.5 (a 64 x 1 map: the left half 0, the right half 1).
        let mut texels = Vec::new();
        for x in 0..64 {
            let d = if x < 32 { 0 } else { 255 };
            texels.extend([d, d, d, 255]);
        }
        let groom = Groom {
            density: Some(GroomMap {
                width: 64,
                height: 1,
                texels,
            }),
            ..Groom::default()
        };
        let s = grow_groomed(&mesh, &params, 2000, 4, 7, &with(Some(&groom))).unwrap();
        let bald = (s.roots.iter())
            .filter(|r| {
                let ix = &mesh.indices[3 * r.triangle as usize..3 * r.triangle as usize + 3];
                let uv = mesh.uvs[ix[0] as usize] * (1.0 - r.bary[0] - r.bary[1])
                    + mesh.uvs[ix[1] as usize] * r.bary[0]
                    + mesh.uvs[ix[2] as usize] * r.bary[1];
                uv.x < 0.48
            })
            .count();
        // Plain growth puts about half there.
        assert!(bald < 20, "{bald} of 2000 strands in the bald half");
    }
}

#[cfg(test)]
mod clump_tests {
    use super::*;

    #[test]
    fn clumps_gather_strands_of_one_cell_to_an_earlier_strand() {
        let mesh = crate::procedural::uv_sphere(1.0, 32, 16);
        let params = FurParams {
            clumping: 0.5,
            ..FurParams::default()
        };
        let options = GrowOptions {
            groom: None,
            clump_cell: 0.2,
        };
        let s = grow_groomed(&mesh, &params, 3000, 4, 7, &options).unwrap();
        assert_eq!(s.clumping, 0.5);
        assert_eq!(s.clumps.len(), 3000);
        assert!(s.clumps.iter().enumerate().all(|(i, &c)| c as usize <= i));
        let centres: std::collections::HashSet<u32> = s.clumps.iter().copied().collect();
        // About as many clumps as cells the sphere's surface crosses (area 12.6 / 0.04).
        assert!(
            (100..800).contains(&centres.len()),
            "{} clumps",
            centres.len()
        );
        // A centre is its own centre.
        assert!(centres.iter().all(|&c| s.clumps[c as usize] == c));
        // The same roots as without clumps.
        let plain = grow(&mesh, &params, 3000, 4, 7).unwrap();
        assert_eq!(s.roots, plain.roots);
        assert_eq!(plain.clumping, 0.0);
        assert!(
            plain
                .clumps
                .iter()
                .enumerate()
                .all(|(i, &c)| c as usize == i)
        );
        let p = FurParams::default();
        assert_eq!(clump_cell(&p, 2.0), p.clump_size * 2.0 / p.shell_height);
    }
}
