//! The fin texture: the fur seen side-on, as Lengyel et al. 2001 texture their fins with a
//! slice taken along the growth direction.
//!
//! The hairs rooted anywhere whose steps fall inside a slab of depth `fin_depth` (tile widths)
//! centred on y = 0.5 (wrapping) are projected along y onto the x-z plane. A `fin_depth` of 0
//! (the default) picks the depth from the hairs, [`auto_depth`]: deep enough that about
//! [`HAIRS_PER_COLUMN`] hairs cross each texel column at the root, so the fin shows separate
//! hairs with gaps between them, densest at the root and thinning towards the tips, whatever
//! the density and thickness (a fixed depth saturates dense fur into an opaque band). texel columns run
//! along the tile's x (wrapping, so the fin tiles along an edge), rows are height with the top
//! row at z = 1 (the tips) and the bottom row at the skin. Alpha is coverage: with
//! sigma = projected hair area over texel area, alpha = 1 - exp(-sigma), the chance that a ray
//! through the slab hits a hair when hairs overlap at random. RGB is the volume-weighted mean
//! tangent, encoded like the volume's. Sequential: only the slab's hairs are drawn, a few
//! percent of the bake's work, and a fixed order keeps the bytes deterministic.

use super::RgbaImage;
use super::hairs::Hairs;
use super::splat::{SegmentSteps, clamped_box, wrap_offset, wrapped_box};
use super::volume::encode_cell;
use glam::Vec3;

/// Hairs that cross one texel column of the fin at the root, on average, at the automatic slab
/// depth. With hair diameter d and column width c, about d / (c + d) of each crossing is
/// covered, so at the root the fin is roughly 1 - exp(-1.5 d / (c + d)) opaque (35-60% for
/// the built-in presets), less higher up as short hairs end, tips taper and hairs lean.
pub const HAIRS_PER_COLUMN: f32 = 2.0;

/// The automatic slab depth for `hairs` seen on a fin `width` texels wide: with n hairs rooted
/// on the (unit) tile and mean root diameter d, a slab of depth D holds n D (1 / width + d)
/// hairs crossing a column's width (each hair's diameter widens the band it can be centred in),
/// so D = [`HAIRS_PER_COLUMN`] / (n (1 / width + d)), clamped to the range `fin_depth` allows.
pub fn auto_depth(hairs: &Hairs, width: u32) -> f32 {
    let n = hairs.len();
    if n == 0 {
        return 1.0;
    }
    let pph = hairs.points_per_hair;
    let diameter = 2.0 * hairs.radii.iter().step_by(pph).sum::<f32>() / n as f32;
    let column = 1.0 / width as f32;
    (HAIRS_PER_COLUMN / (n as f32 * (column + diameter))).clamp(0.001, 1.0)
}

/// The slab depth a fin of `width` texels uses for `fin_depth`: itself, or [`auto_depth`]
/// when it is 0.
pub fn resolve_depth(fin_depth: f32, hairs: &Hairs, width: u32) -> f32 {
    if fin_depth > 0.0 {
        fin_depth
    } else {
        auto_depth(hairs, width)
    }
}

/// Renders the fin texture of `hairs`, `width` x `height`, from the slab of depth `depth`.
pub fn fin_texture(hairs: &Hairs, width: u32, height: u32, depth: f32) -> RgbaImage {
    let sh = hairs.shell_height;
    let (w, h) = (width as usize, height as usize);
    let mut acc = vec![[0.0f32; 4]; w * h];
    // Grid along x (fin columns), y (the slab, for step length only) and z (fin rows).
    let cells = Vec3::new(width as f32, (1.0 / depth).max(1.0), height as f32);
    let half = 0.5 * depth;
    // Texel area in isotropic units: (1 / W) tile widths by (shell_height / H).
    let inv_texel_area = width as f32 * height as f32 / sh;
    let in_slab = |y: f32| wrap_offset(y - 0.5).abs() <= half;
    let pph = hairs.points_per_hair;
    for j in 0..hairs.points.len() {
        if (j + 1).is_multiple_of(pph) {
            continue; // the last point of a hair starts no segment
        }
        let (p0, p1) = (hairs.points[j], hairs.points[j + 1]);
        if !in_slab(p0.y) && !in_slab(p1.y) && (p1.y - p0.y).abs() < depth {
            continue;
        }
        let seg = SegmentSteps::new(p0, p1, hairs.radii[j], hairs.radii[j + 1], sh, cells);
        let ext = seg.step_half_extent();
        // Fraction of the step's length seen side-on (its extent in the x-z plane).
        let t = seg.tangent;
        let side = (t.x * t.x + t.z * t.z).sqrt();
        let disc = std::f32::consts::PI * t.y.abs() / depth;
        for s in 0..seg.n {
            let (c, r) = seg.step(s);
            if !in_slab(c.y) || c.z >= 1.0 {
                continue;
            }
            // Projected area of the step: its diameter by its visible length, plus its share
            // of the disc a hair shows where it crosses the slab (pi r^2 per crossing, spread
            // over the crossing's steps by their extent in y, step_len |t.y| / depth). Summed
            // over a crossing that is 2 r (visible length) + pi r^2: an end-on hair shows its
            // disc once, an upright one its silhouette only, however finely it is stepped.
            let area = seg.step_len * r * (2.0 * side + disc * r);
            let base = area * inv_texel_area;
            let hx = r.max(0.5 / cells.x).max(ext.x);
            let hz = (r / sh).max(0.5 / cells.z).max(ext.z);
            // Row 0 is the top (z = 1): flip z before binning into rows.
            clamped_box(1.0 - c.z, hz, height, |iz, wz| {
                let bz = base * wz;
                wrapped_box(c.x, hx, width, |ix, wx| {
                    let a = bz * wx;
                    let cell = &mut acc[iz * w + ix];
                    cell[0] += a * t.x;
                    cell[1] += a * t.y;
                    cell[2] += a * t.z;
                    cell[3] += a;
                });
            });
        }
    }
    let pixels = acc
        .iter()
        .flat_map(|&[x, y, z, sigma]| encode_cell([x, y, z, 1.0 - (-sigma).exp()]))
        .collect();
    RgbaImage {
        width,
        height,
        pixels,
    }
}
