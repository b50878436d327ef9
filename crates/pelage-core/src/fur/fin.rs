//! The fin texture: the fur seen side-on, as Lengyel et al. 2001 texture their fins with a
//! slice taken along the growth direction.
//!
//! The hairs rooted anywhere whose steps fall inside a slab of depth `fin_depth` (tile widths)
//! centred on y = 0.5 (wrapping) are projected along y onto the x-z plane: texel columns run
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
        for s in 0..seg.n {
            let (c, r) = seg.step(s);
            if !in_slab(c.y) || c.z >= 1.0 {
                continue;
            }
            // Projected area of the step: its diameter by its visible length; an end-on step
            // still shows its disc.
            let area = (2.0 * r * seg.step_len * side).max(std::f32::consts::PI * r * r);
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
