//! Properties of the whole bake: determinism, conservation of hair volume, tangents, tiling,
//! and that the knobs move the result the way their names say.

use super::*;
use glam::Vec3;

fn decode(t: &[u8]) -> Vec3 {
    Vec3::new(t[0] as f32, t[1] as f32, t[2] as f32) / 255.0 * 2.0 - Vec3::ONE
}

/// Alpha-weighted mean decoded tangent over the whole volume.
fn mean_tangent(v: &FurVolume) -> Vec3 {
    let mut sum = Vec3::ZERO;
    for px in v.levels[0].chunks_exact(4) {
        sum += decode(px) * px[3] as f32;
    }
    sum.normalize()
}

#[test]
fn same_seed_gives_identical_bytes_and_another_seed_differs() {
    let a = bake(&FurParams::small()).unwrap();
    let b = bake(&FurParams::small()).unwrap();
    assert!(a == b, "two bakes of the same preset differ");
    let c = bake(&FurParams {
        seed: 2,
        ..FurParams::small()
    })
    .unwrap();
    assert_ne!(a.volume.levels[0], c.volume.levels[0]);
    assert_ne!(a.fin, c.fin);
}

#[test]
fn bytes_do_not_depend_on_the_thread_count() {
    let p = FurParams {
        curl_radius: 0.01,
        curl_turns: 2.0,
        clumping: 0.5,
        ..FurParams::small()
    };
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| bake(&p).unwrap());
    let three = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap()
        .install(|| bake(&p).unwrap());
    assert!(one == three, "bake differs between 1 and 3 threads");
}

#[test]
fn alpha_integrates_to_the_hairs_volume() {
    // Few, thin, upright hairs that stay under the top shell: no cell saturates.
    let p = FurParams {
        density: 300,
        length: 0.8,
        length_jitter: 0.0,
        inclination: 30.0,
        gravity: 0.0,
        thickness: 0.008,
        taper: 0.5,
        ..FurParams::small()
    };
    let hairs = hairs::generate(&p);
    let mut expected = 0.0f64;
    for h in 0..hairs.len() {
        let (pts, rs) = hairs.hair(h);
        for j in 0..pts.len() - 1 {
            let l = hairs.to_isotropic(pts[j + 1] - pts[j]).length() as f64;
            let (r0, r1) = (rs[j] as f64, rs[j + 1] as f64);
            // Frustum volume, then isotropic -> normalised tile space (z / shell_height).
            expected += std::f64::consts::PI / 3.0 * l * (r0 * r0 + r0 * r1 + r1 * r1)
                / p.shell_height as f64;
        }
    }
    let out = bake_hairs(&p, &hairs, &|_| {});
    let max_alpha = out.volume.levels[0]
        .chunks_exact(4)
        .map(|px| px[3])
        .max()
        .unwrap();
    assert!(max_alpha < 255, "test case saturates");
    let voxel = 1.0 / (p.slices as f64 * p.width as f64 * p.height as f64);
    let got: f64 = out.volume.levels[0]
        .chunks_exact(4)
        .map(|px| px[3] as f64 / 255.0 * voxel)
        .sum();
    let err = (got - expected).abs() / expected;
    assert!(
        err < 0.1,
        "volume from alpha {got:.3e} vs hairs {expected:.3e} ({:.1}% off)",
        err * 100.0
    );
}

#[test]
fn tangents_carry_the_hairs_random_value_in_their_length() {
    // Fin tangents are unit; volume tangents are 0.5 + 0.5 rho long, rho the hair's random
    // value, spread over the whole range (a single hair's texels all read the same rho).
    let p = FurParams {
        curl_radius: 0.01,
        curl_turns: 3.0,
        spread: 40.0,
        ..FurParams::small()
    };
    let out = bake(&p).unwrap();
    let mut covered = 0;
    for px in out.fin.pixels.chunks_exact(4).filter(|px| px[3] > 0) {
        let len = decode(px).length();
        assert!(
            (len - 1.0).abs() < 0.02,
            "fin tangent {px:?} has length {len}"
        );
        covered += 1;
    }
    let mut buckets = [0u32; 5];
    for px in out.volume.levels[0].chunks_exact(4).filter(|px| px[3] > 0) {
        let len = decode(px).length();
        assert!(
            (0.49..=1.01).contains(&len),
            "tangent {px:?} has length {len}"
        );
        buckets[(((len - 0.5) * 2.0).clamp(0.0, 0.999) * 5.0) as usize] += 1;
        covered += 1;
    }
    assert!(covered > 1000);
    assert!(
        buckets.iter().all(|&b| b > 50),
        "rho is not spread: {buckets:?}"
    );
    // The value is the hair's: the same index, the same value; most indices differ.
    assert_eq!(volume::hair_random(7), volume::hair_random(7));
    let distinct: std::collections::BTreeSet<u32> = (0..100)
        .map(|i| (volume::hair_random(i) * 1e6) as u32)
        .collect();
    assert!(distinct.len() > 95);
}

#[test]
fn a_hair_across_the_edge_covers_both_sides() {
    let p = FurParams::small();
    // One hair leaning from x = 0.99 past the right edge, one from y = 0.005 past the top edge.
    let line = |a: Vec3, b: Vec3| {
        let pts: Vec<Vec3> = (0..5).map(|i| a.lerp(b, i as f32 / 4.0)).collect();
        (pts, vec![0.004; 5])
    };
    let hairs = Hairs::from_polylines(
        &[
            line(Vec3::new(0.99, 0.5, 0.0), Vec3::new(1.05, 0.5, 0.9)),
            line(Vec3::new(0.3, 0.005, 0.0), Vec3::new(0.3, -0.05, 0.9)),
        ],
        p.shell_height,
    );
    let out = bake_hairs(&p, &hairs, &|_| {});
    let w = p.width as usize;
    let alpha = |k: usize, x: usize, y: usize| out.volume.slice(k as u32)[(y * w + x) * 4 + 3];
    let row = 32; // y = 0.5
    // Bottom slice: the root side (x = 0.99 -> column 63); top slice: wrapped to column 2.
    assert!(alpha(0, 63, row) > 0 && alpha(3, 2, row) > 0);
    let col = 19; // x = 0.3
    assert!(alpha(0, col, 0) > 0 && alpha(3, col, 61) > 0);
    // Nothing leaks into the far side of the tile.
    assert_eq!(alpha(3, 32, row), 0);
}

#[test]
fn edge_columns_look_like_interior_columns() {
    let out = bake(&FurParams {
        density: 6000,
        inclination: 50.0,
        ..FurParams::small()
    })
    .unwrap();
    let w = 64;
    let column_mean = |x: usize| -> f32 {
        let mut s = 0.0;
        for k in 0..4 {
            for y in 0..64 {
                s += out.volume.slice(k)[(y * w + x) * 4 + 3] as f32;
            }
        }
        s / (4.0 * 64.0)
    };
    let interior: f32 = (8..56).map(column_mean).sum::<f32>() / 48.0;
    for x in [0, 63] {
        let m = column_mean(x);
        assert!(
            (m - interior).abs() < 0.25 * interior,
            "column {x}: {m} vs interior {interior}"
        );
    }
}

#[test]
fn longer_hair_fills_more_slices() {
    let filled = |length: f32| {
        let p = FurParams {
            slices: 8,
            length,
            length_jitter: 0.0,
            inclination: 0.0,
            spread: 0.0,
            gravity: 0.0,
            ..FurParams::small()
        };
        let v = bake(&p).unwrap().volume;
        (0..8)
            .filter(|&k| v.slice(k).chunks_exact(4).any(|px| px[3] > 0))
            .count()
    };
    let (short, long) = (filled(0.3), filled(0.9));
    assert_eq!(short, 3, "z up to 0.3 reaches slice 2 of 8");
    assert_eq!(long, 8);
}

#[test]
fn direction_angles_rotate_the_mean_tangent() {
    let tangent = |inclination: f32, azimuth: f32| {
        let p = FurParams {
            inclination,
            azimuth,
            spread: 5.0,
            gravity: 0.0,
            ..FurParams::small()
        };
        mean_tangent(&bake(&p).unwrap().volume)
    };
    let up = tangent(0.0, 0.0);
    assert!(up.z > 0.97, "inclination 0: {up}");
    let x = tangent(60.0, 0.0);
    assert!(
        x.x > 0.75 && x.y.abs() < 0.1 && x.z > 0.3,
        "inclination 60, azimuth 0: {x}"
    );
    let y = tangent(60.0, 90.0);
    assert!(
        y.y > 0.75 && y.x.abs() < 0.1,
        "inclination 60, azimuth 90: {y}"
    );
}

#[test]
fn gravity_droops_limp_hair() {
    let mean_z = |stiffness: f32| {
        let p = FurParams {
            inclination: 30.0,
            gravity: 1.0,
            stiffness,
            ..FurParams::small()
        };
        mean_tangent(&bake(&p).unwrap().volume).z
    };
    assert!(mean_z(0.0) < mean_z(1.0) - 0.1);
}

#[test]
fn fin_shows_hair_from_the_root_at_the_bottom_to_the_tip_at_the_top() {
    let p = FurParams {
        length: 0.5,
        length_jitter: 0.0,
        inclination: 0.0,
        spread: 0.0,
        gravity: 0.0,
        ..FurParams::small()
    };
    let fin = bake(&p).unwrap().fin;
    let row_alpha = |y: usize| -> u32 {
        (0..64)
            .map(|x| fin.pixels[(y * 64 + x) * 4 + 3] as u32)
            .sum()
    };
    assert_eq!(
        row_alpha(0),
        0,
        "tips stop at half height: the top row is empty"
    );
    assert_eq!(row_alpha(10), 0);
    assert!(
        row_alpha(31) > 0 && row_alpha(20) > 0,
        "the lower half shows hair"
    );
}

#[test]
fn preview_draws_hair_in_both_panels() {
    let out = bake(&FurParams::small()).unwrap();
    let pv = &out.preview;
    assert_eq!((pv.width, pv.height), (128, 64));
    let bg = pv.pixels[..4].to_vec();
    let differs = |x0: usize, x1: usize| {
        (0..64).any(|y| (x0..x1).any(|x| pv.pixels[(y * 128 + x) * 4..][..4] != bg[..]))
    };
    assert!(differs(0, 60) && differs(68, 128));
}

#[test]
fn volume_has_a_full_mip_chain() {
    let out = bake(&FurParams::small()).unwrap();
    let v = &out.volume;
    assert_eq!(v.levels.len(), 7);
    assert_eq!(v.levels[6].len(), 4 * 4);
    assert_eq!(v.levels[1].len(), 32 * 32 * 4 * 4);
}

#[test]
fn invalid_params_are_refused_before_baking() {
    let e = bake(&FurParams {
        slices: 100_000,
        density: 1_000_000_000,
        ..FurParams::small()
    })
    .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("`slices` = 100000") && msg.contains("`density` = 1000000000"),
        "{msg}"
    );
}

/// Mean fin alpha (0 to 1) over the whole texture, its top quarter of rows (the tips) and its
/// bottom quarter (the roots), and the fraction of opaque texels in the bottom quarter.
fn fin_alpha_stats(fin: &RgbaImage) -> (f32, f32, f32, f32) {
    let (w, h) = (fin.width as usize, fin.height as usize);
    let alpha = |rows: std::ops::Range<usize>| {
        let px = &fin.pixels[rows.start * w * 4..rows.end * w * 4];
        let n = px.len() / 4;
        let mean = px.chunks_exact(4).map(|p| p[3] as f32).sum::<f32>() / (255.0 * n as f32);
        let opaque = px.chunks_exact(4).filter(|p| p[3] == 255).count() as f32 / n as f32;
        (mean, opaque)
    };
    let q = h / 4;
    let (mean, _) = alpha(0..h);
    let (top, _) = alpha(0..q);
    let (bottom, opaque) = alpha(h - q..h);
    (mean, top, bottom, opaque)
}

/// The fin is a painted cross-section of the fur seen side-on: separate hairs with gaps, not an
/// opaque band, densest at the root and thinning towards the tips, for dense presets too.
#[test]
fn fins_of_every_builtin_preset_show_separate_hairs_thinning_to_the_tips() {
    for (name, text) in presets::BUILTIN {
        let p = FurParams::from_toml_str(text).unwrap();
        let hairs = hairs::generate(&p);
        let depth = fin::resolve_depth(p.fin_depth, &hairs, p.fin_width);
        let fin = fin::fin_texture(&hairs, p.fin_width, p.fin_height, depth);
        let (mean, top, bottom, opaque) = fin_alpha_stats(&fin);
        eprintln!(
            "{name}: depth {depth:.4}, alpha mean {mean:.3}, tips {top:.3}, roots {bottom:.3}, \
             {opaque:.3} of the roots opaque"
        );
        assert!(
            (0.15..=0.70).contains(&mean),
            "{name}: fin alpha mean {mean:.3} (depth {depth})"
        );
        assert!(
            top < bottom,
            "{name}: tips {top:.3} not sparser than roots {bottom:.3}"
        );
        assert!(
            opaque < 0.5,
            "{name}: {:.0}% of the root rows are opaque",
            opaque * 100.0
        );
    }
}
