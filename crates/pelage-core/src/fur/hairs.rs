//! The hair particle system: each hair a polyline grown from a random root on the tile.
//!
//! A hair starts at a root drawn uniformly on the unit square, leaves the surface along its
//! direction in spherical coordinates (inclination from the normal, azimuth in the tangent
//! plane, perturbed inside a cone of half-angle `spread`), bends down under gravity as it grows
//! (more towards the tip, as a cantilever does), winds round a helix when curly, and has its
//! tip pulled towards its clump's centre. Everything is a pure function of the parameters and
//! the seed: hair `i` draws from its own [`SplitMix64`] stream, so the hairs are generated in
//! parallel and come out the same whatever the thread count.
//!
//! Geometry is built in isotropic units (tile widths on all three axes, where the fur is
//! `shell_height` tall) and stored in tile space: x, y in tile widths (roots in the unit square;
//! a hair may lean past an edge, the bake wraps it), z normalised so that 1 is the top shell.

use super::params::FurParams;
use super::rng::SplitMix64;
use glam::{Vec2, Vec3};
use rayon::prelude::*;
use std::f32::consts::TAU;

/// Stream ids for [`SplitMix64::for_item`]: hairs and clumps draw from unrelated streams.
const STREAM_HAIR: u64 = 1;
const STREAM_CLUMP: u64 = 2;

/// All hairs of a tile, stored flat: hair `i` owns points `i * points_per_hair ..` onwards.
#[derive(Debug, Clone, PartialEq)]
pub struct Hairs {
    /// Polyline points in tile space, root first.
    pub points: Vec<Vec3>,
    /// Hair radius at each point, tile widths.
    pub radii: Vec<f32>,
    /// Points per hair (segments + 1), the same for every hair.
    pub points_per_hair: usize,
    /// Height of the top shell in tile widths: converts tile-space z to isotropic units.
    pub shell_height: f32,
}

impl Hairs {
    /// Number of hairs.
    pub fn len(&self) -> usize {
        self.points.len() / self.points_per_hair.max(1)
    }

    /// True when there are no hairs.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Points and radii of hair `i`.
    pub fn hair(&self, i: usize) -> (&[Vec3], &[f32]) {
        let r = i * self.points_per_hair..(i + 1) * self.points_per_hair;
        (&self.points[r.clone()], &self.radii[r])
    }

    /// Converts a tile-space vector to isotropic units (tile widths on every axis).
    pub fn to_isotropic(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.x, v.y, v.z * self.shell_height)
    }

    /// Builds a hair set from explicit polylines (tile space), for tests and tools.
    /// Every polyline must have the same number of points.
    pub fn from_polylines(lines: &[(Vec<Vec3>, Vec<f32>)], shell_height: f32) -> Hairs {
        let points_per_hair = lines.first().map_or(2, |l| l.0.len());
        let mut points = Vec::new();
        let mut radii = Vec::new();
        for (p, r) in lines {
            assert!(
                p.len() == points_per_hair && r.len() == points_per_hair,
                "polylines must be the same length"
            );
            points.extend_from_slice(p);
            radii.extend_from_slice(r);
        }
        Hairs {
            points,
            radii,
            points_per_hair,
            shell_height,
        }
    }
}

/// Unit direction with inclination `theta` from +z and azimuth `phi` from +x towards +y.
fn spherical(theta: f32, phi: f32) -> Vec3 {
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    Vec3::new(st * cp, st * sp, ct)
}

/// Generates the hairs of `params` (which must have passed [`FurParams::validate`]).
pub fn generate(params: &FurParams) -> Hairs {
    let segs = params.segments as usize;
    let pph = segs + 1;
    let n = params.density as usize;
    let mut points = vec![Vec3::ZERO; n * pph];
    let mut radii = vec![0.0f32; n * pph];
    points
        .par_chunks_mut(pph)
        .zip(radii.par_chunks_mut(pph))
        .enumerate()
        .for_each(|(i, (pts, rs))| {
            grow_hair(params, i as u64, pts, rs);
        });
    Hairs {
        points,
        radii,
        points_per_hair: pph,
        shell_height: params.shell_height,
    }
}

/// Hair `index` of `params` alone (as [`generate`] grows it): its points (tile space) and radii.
pub fn hair_at(params: &FurParams, index: u64) -> (Vec<Vec3>, Vec<f32>) {
    let n = params.segments as usize + 1;
    let (mut pts, mut rs) = (vec![Vec3::ZERO; n], vec![0.0; n]);
    grow_hair(params, index, &mut pts, &mut rs);
    (pts, rs)
}

/// Grows hair `index` (of `p.density`) into `pts` / `rs` (one entry per point).
fn grow_hair(p: &FurParams, index: u64, pts: &mut [Vec3], rs: &mut [f32]) {
    let segs = pts.len() - 1;
    let mut rng = SplitMix64::for_item(p.seed, STREAM_HAIR, index);
    // Roots are stratified in y (hair i in the band [i/n, (i+1)/n)) and uniform in x: as even
    // a cover as uniform sampling or better, and hairs come out sorted by row, which keeps the
    // voxelizer's writes local in memory.
    let root = Vec2::new(
        rng.next_f32(),
        ((index as f32 + rng.next_f32()) / p.density as f32).min(0.999_999_9),
    );
    let length = p.length * p.shell_height * (1.0 + p.length_jitter * rng.signed()).max(0.05);
    let r_root = 0.5 * p.thickness * (1.0 + p.thickness_jitter * rng.signed()).max(0.05);

    // Root direction: the preset's direction perturbed uniformly inside a cone of half-angle
    // `spread` (uniform in solid angle: cos of the cone angle uniform in [cos spread, 1]).
    let base = spherical(p.inclination.to_radians(), p.azimuth.to_radians());
    let cos_a = 1.0 - rng.next_f32() * (1.0 - p.spread.to_radians().cos());
    let sin_a = (1.0 - cos_a * cos_a).max(0.0).sqrt();
    let beta = rng.next_f32() * TAU;
    let (a, b) = base.any_orthonormal_pair();
    let mut dir = base * cos_a + (a * beta.cos() + b * beta.sin()) * sin_a;
    // A hair never grows into the skin: mirror a direction the spread pushed below the surface.
    dir.z = dir.z.abs();
    let theta0 = dir.z.clamp(-1.0, 1.0).acos();
    let phi = dir.y.atan2(dir.x);
    // Gravity bends the hair away from the normal, by `bend` at the tip, growing as s^2
    // along it (a cantilever bends most near its free end); capped at lying flat.
    let bend = p.gravity * (1.0 - p.stiffness) * std::f32::consts::FRAC_PI_2;

    // Curl: a helix of radius R and `curl_turns` turns around the root direction. The axis is
    // shortened so the helix's arc length, sqrt(axis^2 + (2 pi R turns)^2), is still `length`.
    let coil = TAU * p.curl_radius * p.curl_turns;
    let axis_len = (length * length - coil * coil)
        .max((0.2 * length).powi(2))
        .sqrt();
    let (u, v) = spherical(theta0, phi).any_orthonormal_pair();
    let psi = rng.next_f32() * TAU;
    let curly = p.curl_radius != 0.0 && p.curl_turns != 0.0;
    let (psi_sin, psi_cos) = psi.sin_cos();
    let curl = |s: f32| -> Vec3 {
        if !curly {
            return Vec3::ZERO;
        }
        let ang = psi + TAU * p.curl_turns * s;
        let (sa, ca) = ang.sin_cos();
        (u * (ca - psi_cos) + v * (sa - psi_sin)) * p.curl_radius
    };

    // Clumping: tiles are cut into cells of `clump_size`; each cell has a centre jittered from
    // its own stream, and a hair's tip moves towards it by `clumping`, linearly along the hair.
    let cells = (1.0 / p.clump_size).round().max(1.0);
    let cell = (root * cells).floor().min(Vec2::splat(cells - 1.0));
    let cell_index = (cell.y as u64) * (cells as u64) + cell.x as u64;
    let mut crng = SplitMix64::for_item(p.seed, STREAM_CLUMP, cell_index);
    let centre = (cell + Vec2::new(crng.range(0.25, 0.75), crng.range(0.25, 0.75))) / cells;
    let pull = (centre - root) * p.clumping;

    let (phi_sin, phi_cos) = phi.sin_cos();
    let step = axis_len / segs as f32;
    let mut axis = Vec3::new(root.x, root.y, 0.0);
    for j in 0..=segs {
        let s = j as f32 / segs as f32;
        if j > 0 {
            let s_mid = (j as f32 - 0.5) / segs as f32;
            let theta = (theta0 + bend * s_mid * s_mid).min(std::f32::consts::FRAC_PI_2);
            // spherical(theta, phi), with phi's sine and cosine computed once per hair.
            let (st, ct) = theta.sin_cos();
            axis += Vec3::new(st * phi_cos, st * phi_sin, ct) * step;
        }
        let mut q = axis + curl(s) + (pull * s).extend(0.0);
        q.z = q.z.max(0.0) / p.shell_height;
        pts[j] = q;
        rs[j] = r_root * (1.0 - p.taper * s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hairs_start_on_the_tile_and_stay_above_the_surface() {
        let h = generate(&FurParams::small());
        assert_eq!(h.len(), FurParams::small().density as usize);
        for i in 0..h.len() {
            let (pts, rs) = h.hair(i);
            assert_eq!(pts[0].z, 0.0);
            assert!((0.0..1.0).contains(&pts[0].x) && (0.0..1.0).contains(&pts[0].y));
            assert!(pts.iter().all(|q| q.z >= 0.0 && q.is_finite()));
            assert!(rs[0] > rs[rs.len() - 1], "taper thins the tip");
        }
    }

    #[test]
    fn hair_length_matches_the_parameter() {
        let p = FurParams {
            length_jitter: 0.0,
            curl_radius: 0.004,
            curl_turns: 2.0,
            ..FurParams::small()
        };
        let h = generate(&p);
        let want = p.length * p.shell_height;
        for i in 0..h.len() {
            let (pts, _) = h.hair(i);
            let l: f32 = pts
                .windows(2)
                .map(|w| h.to_isotropic(w[1] - w[0]).length())
                .sum();
            // The polyline is a chord approximation of the helix: a little shorter.
            assert!((l - want).abs() < 0.1 * want, "hair {i}: {l} vs {want}");
        }
    }

    #[test]
    fn same_seed_same_hairs_other_seed_other_hairs() {
        let a = generate(&FurParams::small());
        assert_eq!(a, generate(&FurParams::small()));
        assert_ne!(
            a,
            generate(&FurParams {
                seed: 2,
                ..FurParams::small()
            })
        );
    }

    #[test]
    fn full_clumping_gathers_each_cells_tips_to_one_point() {
        // Identical directions and lengths, so with clumping 1 every hair of a clump cell ends
        // at the same tip; without clumping the tips are as scattered as the roots.
        let distinct_tips = |clumping: f32| {
            let p = FurParams {
                clumping,
                clump_size: 0.25,
                spread: 0.0,
                length_jitter: 0.0,
                ..FurParams::small()
            };
            let h = generate(&p);
            let mut tips: Vec<(i32, i32)> = (0..h.len())
                .map(|i| {
                    let t = h.hair(i).0.last().copied().unwrap_or_default();
                    ((t.x * 1e4).round() as i32, (t.y * 1e4).round() as i32)
                })
                .collect();
            tips.sort_unstable();
            tips.dedup();
            tips.len()
        };
        assert!(distinct_tips(1.0) <= 16, "{}", distinct_tips(1.0));
        assert!(distinct_tips(0.0) > 250);
    }
}
