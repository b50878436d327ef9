//! The line-strip preview: the hairs drawn as coloured polylines on the CPU, the way the
//! Wolfman design tool showed them before voxelizing.
//!
//! Two square panels side by side. Left, a side view in true proportions: a window of the tile
//! `1.25 * shell_height` wide around x = 0.5, showing the hairs rooted in a slab of the same
//! depth around y = 0.5, the skin at the bottom and the top shell marked. Right, the whole tile
//! from above (at most [`MAX_TOP_HAIRS`] hairs, evenly picked, so the pattern stays readable).
//! Hairs are coloured from `root_color` to `tip_color` and blended with constant opacity.

use super::RgbaImage;
use super::hairs::Hairs;
use super::params::FurParams;
use super::splat::fast_floor;
use glam::{Vec2, Vec3};

/// Most hairs drawn in the top view.
pub const MAX_TOP_HAIRS: usize = 4000;

const BACKGROUND: [f32; 3] = [0.08, 0.08, 0.1];

struct Canvas {
    width: usize,
    height: usize,
    rgb: Vec<[f32; 3]>,
}

impl Canvas {
    fn blend(&mut self, x: i64, y: i64, c: Vec3, a: f32) {
        if x < 0 || y < 0 || x as usize >= self.width || y as usize >= self.height {
            return;
        }
        let p = &mut self.rgb[y as usize * self.width + x as usize];
        for i in 0..3 {
            p[i] += (c[i] - p[i]) * a;
        }
    }

    /// A one-pixel line from `a` to `b` (pixel coordinates), colour interpolated from `ca` to
    /// `cb`: a DDA stepping once per pixel along the major axis.
    fn line(&mut self, a: Vec2, b: Vec2, ca: Vec3, cb: Vec3, alpha: f32) {
        let d = b - a;
        let n = d.abs().max_element().ceil().max(1.0) as u32;
        for i in 0..=n {
            let t = i as f32 / n as f32;
            let p = a + d * t;
            // fast_floor: floor() is a libm call on baseline x86-64, and this runs per pixel.
            self.blend(fast_floor(p.x), fast_floor(p.y), ca.lerp(cb, t), alpha);
        }
    }
}

/// Draws the preview of `hairs`: `2 * preview_size` x `preview_size` RGBA8.
pub fn preview(hairs: &Hairs, params: &FurParams) -> RgbaImage {
    let s = params.preview_size as usize;
    let mut canvas = Canvas {
        width: 2 * s,
        height: s,
        rgb: vec![BACKGROUND; 2 * s * s],
    };
    let root_c = Vec3::from(params.root_color);
    let tip_c = Vec3::from(params.tip_color);
    let sz = s as f32;
    let pph = hairs.points_per_hair;
    let colour = |j: usize| root_c.lerp(tip_c, j as f32 / (pph - 1).max(1) as f32);

    // Side view: window of width `win` (tile widths) around x = 0.5, z up; 1 px = win / s.
    let win = 1.25 * hairs.shell_height;
    let scale = sz / win;
    let shell_row = sz - 1.0 - hairs.shell_height * scale;
    for x in 0..s {
        canvas.blend(x as i64, shell_row as i64, Vec3::splat(0.35), 1.0);
    }
    for h in 0..hairs.len() {
        let (pts, _) = hairs.hair(h);
        let root = pts[0];
        let dy = root.y - 0.5 - (root.y - 0.5).round();
        if dy.abs() > 0.5 * win {
            continue;
        }
        // Shift the hair by whole tiles to the copy nearest the window (the tile repeats).
        let shift = (root.x - 0.5).round();
        let to_px = |q: Vec3| {
            let iso = hairs.to_isotropic(q);
            Vec2::new(
                (iso.x - shift - (0.5 - 0.5 * win)) * scale,
                sz - 1.0 - iso.z * scale,
            )
        };
        for j in 0..pph - 1 {
            canvas.line(
                to_px(pts[j]),
                to_px(pts[j + 1]),
                colour(j),
                colour(j + 1),
                0.8,
            );
        }
    }

    // Top view: the whole tile, x right, y down (like the slices' rows), offset by one panel.
    let stride = hairs.len().div_ceil(MAX_TOP_HAIRS).max(1);
    for h in (0..hairs.len()).step_by(stride) {
        let (pts, _) = hairs.hair(h);
        let to_px = |q: Vec3| Vec2::new(sz + q.x.rem_euclid(1.0) * sz, q.y.rem_euclid(1.0) * sz);
        for j in 0..pph - 1 {
            let (a, b) = (pts[j], pts[j + 1]);
            // A segment that wraps across the tile edge would streak across the panel: skip it.
            if (a.x.rem_euclid(1.0) - b.x.rem_euclid(1.0)).abs() > 0.5
                || (a.y.rem_euclid(1.0) - b.y.rem_euclid(1.0)).abs() > 0.5
            {
                continue;
            }
            canvas.line(to_px(a), to_px(b), colour(j), colour(j + 1), 0.5);
        }
    }
    // Panel separator.
    for y in 0..s {
        canvas.blend(s as i64, y as i64, Vec3::splat(0.5), 1.0);
    }

    let pixels = canvas
        .rgb
        .iter()
        .flat_map(|p| {
            let [r, g, b] = p.map(|v| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8);
            [r, g, b, 255]
        })
        .collect();
    RgbaImage {
        width: 2 * params.preview_size,
        height: params.preview_size,
        pixels,
    }
}
