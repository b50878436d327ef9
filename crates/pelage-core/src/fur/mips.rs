//! Box-filtered mip chains for arrays of RGBA8 images (one chain per layer; layers never mix).
//!
//! Each level halves width and height (floor, never below 1) down to 1 x 1, and each texel
//! averages the 2 x 2 (or 2 x 1, 1 x 2) texels under it. Alpha is averaged plainly; RGB is
//! averaged weighted by alpha (the box filter of premultiplied colour, divided back by the
//! mean alpha), so an empty texel's placeholder tangent does not bleed into a hair's. Where a
//! footprint holds no hair at all RGB is averaged plainly. Integer sums with rounding: the
//! result is exact and deterministic.

use rayon::prelude::*;

/// Number of levels of a full chain for `width` x `height`.
pub fn full_chain_levels(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

/// Halves `src` (`layers` images of `width` x `height`, packed) into the next level. Layers
/// are independent and halved in parallel.
pub fn downsample(src: &[u8], width: u32, height: u32, layers: u32) -> Vec<u8> {
    let (w, h) = (width as usize, height as usize);
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    let mut out = vec![0u8; nw * nh * 4 * layers as usize];
    out.par_chunks_exact_mut(nw * nh * 4)
        .zip(src.par_chunks_exact(w * h * 4))
        .for_each(|(dst, layer)| downsample_layer(layer, w, h, dst));
    out
}

/// Halves one `w` x `h` image into `dst`.
fn downsample_layer(layer: &[u8], w: usize, h: usize, dst: &mut [u8]) {
    let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
    for y in 0..nh {
        let ys = [(2 * y).min(h - 1), (2 * y + 1).min(h - 1)];
        let ys = if h == 1 { &ys[..1] } else { &ys[..] };
        for x in 0..nw {
            let xs = [(2 * x).min(w - 1), (2 * x + 1).min(w - 1)];
            let xs = if w == 1 { &xs[..1] } else { &xs[..] };
            let (mut a_sum, mut wrgb, mut rgb, mut n) = (0u32, [0u32; 3], [0u32; 3], 0u32);
            for &sy in ys {
                for &sx in xs {
                    let p = &layer[(sy * w + sx) * 4..][..4];
                    let a = u32::from(p[3]);
                    a_sum += a;
                    n += 1;
                    for c in 0..3 {
                        wrgb[c] += u32::from(p[c]) * a;
                        rgb[c] += u32::from(p[c]);
                    }
                }
            }
            let px = &mut dst[(y * nw + x) * 4..][..4];
            for c in 0..3 {
                // No alpha at all (a_sum = 0): fall back to the plain mean.
                let v = (wrgb[c] + a_sum / 2)
                    .checked_div(a_sum)
                    .unwrap_or((rgb[c] + n / 2) / n);
                px[c] = v as u8;
            }
            px[3] = ((a_sum + n / 2) / n) as u8;
        }
    }
}

/// The full chain of `level0` (`layers` images of `width` x `height`), largest level first.
pub fn mip_chain(level0: Vec<u8>, width: u32, height: u32, layers: u32) -> Vec<Vec<u8>> {
    let count = full_chain_levels(width, height);
    let mut levels = vec![level0];
    let (mut w, mut h) = (width, height);
    for _ in 1..count {
        let next = downsample(levels.last().map_or(&[][..], |v| v), w, h, layers);
        levels.push(next);
        w = (w / 2).max(1);
        h = (h / 2).max(1);
    }
    levels
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chain_length_and_sizes() {
        assert_eq!(full_chain_levels(256, 256), 9);
        assert_eq!(full_chain_levels(8, 2), 4);
        let chain = mip_chain(vec![7; 8 * 2 * 4 * 3], 8, 2, 3);
        let sizes: Vec<usize> = chain.iter().map(Vec::len).collect();
        assert_eq!(sizes, vec![8 * 2 * 12, 4 * 12, 2 * 12, 12]);
        assert!(chain.iter().all(|l| l.iter().all(|&b| b == 7)));
    }

    #[test]
    fn rgb_is_weighted_by_alpha_and_layers_stay_apart() {
        // Layer 0: one hair texel (red, alpha 200) among empty blue ones. Layer 1: all empty.
        let mut src = Vec::new();
        src.extend_from_slice(&[255, 0, 0, 200, 0, 0, 255, 0, 0, 0, 255, 0, 0, 0, 255, 0]);
        src.extend_from_slice(&[0, 0, 255, 0].repeat(4));
        let out = downsample(&src, 2, 2, 2);
        assert_eq!(out, vec![255, 0, 0, 50, 0, 0, 255, 0]);
    }
}
