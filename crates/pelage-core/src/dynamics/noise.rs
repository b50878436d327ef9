//! Smooth value noise for the wind, in the arithmetic `dynamics.wgsl` repeats: an integer
//! lattice hashed to values in -1..1, blended with the quintic fade of Perlin 2002. No
//! trigonometry, so the GPU and this reference agree to rounding.

/// The lowbias32 integer hash (Wellons), as in the shaders.
pub fn hash_u32(x: u32) -> u32 {
    let mut h = x;
    h = (h ^ (h >> 16)).wrapping_mul(0x7feb_352d);
    h = (h ^ (h >> 15)).wrapping_mul(0x846c_a68b);
    h ^ (h >> 16)
}

/// A lattice value in -1..1.
fn lattice(h: u32) -> f32 {
    (h >> 8) as f32 * (2.0 / 16_777_216.0) - 1.0
}

fn fade(t: f32) -> f32 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

fn cell(x: f32) -> (u32, f32) {
    let f = x.floor();
    ((f as i32) as u32, x - f)
}

/// One-dimensional value noise in -1..1, smooth, one lattice point per unit.
pub fn noise1(x: f32) -> f32 {
    let (i, f) = cell(x);
    let a = lattice(hash_u32(i));
    let b = lattice(hash_u32(i.wrapping_add(1)));
    a + (b - a) * fade(f)
}

fn hash3(x: u32, y: u32, z: u32) -> u32 {
    hash_u32(x ^ hash_u32(y ^ hash_u32(z)))
}

/// Three-dimensional value noise in -1..1, smooth, one lattice point per unit.
pub fn noise3(p: [f32; 3]) -> f32 {
    let (ix, fx) = cell(p[0]);
    let (iy, fy) = cell(p[1]);
    let (iz, fz) = cell(p[2]);
    let (ux, uy, uz) = (fade(fx), fade(fy), fade(fz));
    let v = |dx: u32, dy: u32, dz: u32| {
        lattice(hash3(
            ix.wrapping_add(dx),
            iy.wrapping_add(dy),
            iz.wrapping_add(dz),
        ))
    };
    let lerp = |a: f32, b: f32, t: f32| a + (b - a) * t;
    let x00 = lerp(v(0, 0, 0), v(1, 0, 0), ux);
    let x10 = lerp(v(0, 1, 0), v(1, 1, 0), ux);
    let x01 = lerp(v(0, 0, 1), v(1, 0, 1), ux);
    let x11 = lerp(v(0, 1, 1), v(1, 1, 1), ux);
    lerp(lerp(x00, x10, uy), lerp(x01, x11, uy), uz)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_is_bounded_continuous_and_not_constant() {
        let at = |x: f32| noise3([x, 0.3 + x * 0.5, 0.7]);
        let mut prev = at(-13.0);
        let (mut lo, mut hi) = (f32::MAX, f32::MIN);
        for i in 1..4000 {
            let x = i as f32 * 0.01 - 13.0;
            let v = at(x);
            assert!((-1.0..=1.0).contains(&v));
            assert!((v - prev).abs() < 0.1, "jump at {x}");
            prev = v;
            lo = lo.min(v);
            hi = hi.max(v);
            let w = noise1(x);
            assert!((-1.0..=1.0).contains(&w));
        }
        assert!(hi - lo > 0.8, "{lo}..{hi}");
        // Lattice points take their hashed values exactly.
        assert_eq!(noise1(3.0), lattice(hash_u32(3)));
        assert_eq!(noise1(-2.0), lattice(hash_u32((-2i32) as u32)));
    }
}
