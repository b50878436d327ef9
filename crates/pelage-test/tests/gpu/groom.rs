//! The groom on the GPU: each map changes what it should and nothing else, on a furry sphere
//! (UV set 0: u around, v pole to pole), shells, fins and the ray march alike.

use crate::fur::{VIEW, furry_mesh_groomed, mesh_camera};
use pelage_core::fur_look::FurLook;
use pelage_core::groom::{Groom, GroomMap, encode_comb};
use pelage_core::procedural::Shape;
use pelage_render::FurToggles;
use pelage_test::{flip_compare, with_gpu};

/// The tests of this file, run by `pelage_test::harness` (each needs an adapter).
pub(crate) const TESTS: &[pelage_test::harness::Test] = pelage_test::tests!(Adapter:
    a_bald_groom_draws_the_bare_sphere,
    a_bald_half_keeps_its_fur_on_the_other_half,
    a_length_map_is_a_shorter_look,
    a_comb_map_lays_the_fur,
    a_tint_map_colours_the_fur,
    a_clump_map_gathers_the_strands,
    a_groom_in_uv_set_1_is_sampled_there,
);

const SIZE: u32 = 96;

fn look(raymarch: bool) -> FurLook {
    FurLook {
        shell_lod: 0.0,
        shells: 8,
        tiling: 2.0,
        length: 0.08,
        raymarch,
        ..Default::default()
    }
}

fn map(width: u32, f: impl Fn(u32) -> [u8; 4]) -> GroomMap {
    GroomMap {
        width,
        height: 1,
        texels: (0..width).flat_map(f).collect(),
    }
}

fn mean_flip(a: &[u8], b: &[u8]) -> f32 {
    flip_compare(SIZE, SIZE, a, b, 0.99).0.mean
}

/// Pixels that differ from the background's (the top-left pixel's) colour.
fn covered(img: &[u8]) -> usize {
    let bg = &img[0..3];
    (img.chunks_exact(4))
        .filter(|p| (0..3).any(|c| p[c].abs_diff(bg[c]) > 6))
        .count()
}

fn draw(groom: Option<&Groom>, look: &FurLook, toggles: FurToggles) -> Vec<u8> {
    draw_on(&Shape::Sphere.build(), groom, look, toggles)
}

fn draw_on(
    mesh: &pelage_core::mesh::Mesh,
    groom: Option<&Groom>,
    look: &FurLook,
    toggles: FurToggles,
) -> Vec<u8> {
    let mesh = mesh.clone();
    let camera = mesh_camera(&mesh.bounds(), VIEW, 1.1);
    with_gpu(|ctx| furry_mesh_groomed(ctx, &mesh, camera, toggles, look, SIZE, groom))
}

fn bare() -> FurToggles {
    FurToggles {
        shells: false,
        fins: false,
        strands: false,
        ..FurToggles::default()
    }
}

fn a_bald_groom_draws_the_bare_sphere() {
    let bald = Groom {
        density: Some(GroomMap::filled(4, 4, [0, 0, 0, 255])),
        ..Groom::default()
    };
    let bare_img = draw(None, &look(false), bare());
    for raymarch in [false, true] {
        let l = look(raymarch);
        let furry = draw(None, &l, FurToggles::default());
        let groomed = draw(Some(&bald), &l, FurToggles::default());
        let (to_bare, to_furry) = (mean_flip(&bare_img, &groomed), mean_flip(&furry, &groomed));
        println!("raymarch {raymarch}: bald groom vs bare {to_bare:.4}, vs furry {to_furry:.4}");
        assert!(to_bare < 0.01, "a bald groom still draws fur: {to_bare}");
        assert!(to_furry > 0.05, "the furry sphere is not furry: {to_furry}");
    }
}

fn a_bald_half_keeps_its_fur_on_the_other_half() {
    // Bald for u < 0.5: half of the sphere around its axis.
    let half = Groom {
        density: Some(map(64, |x| if x < 32 { [0, 0, 0, 255] } else { [255; 4] })),
        ..Groom::default()
    };
    let l = look(false);
    let bare_img = draw(None, &l, bare());
    let furry = draw(None, &l, FurToggles::default());
    let groomed = draw(Some(&half), &l, FurToggles::default());
    let (to_bare, to_furry) = (mean_flip(&bare_img, &groomed), mean_flip(&furry, &groomed));
    println!("half bald: vs bare {to_bare:.4}, vs furry {to_furry:.4}");
    assert!(to_bare > 0.02 && to_furry > 0.02, "{to_bare} {to_furry}");
}

fn a_length_map_is_a_shorter_look() {
    // 0.5 look lengths everywhere (r = 0.5 / length_max = 0.25 of 255), against a look half as
    // long: the same fur.
    let groom = Groom {
        length: Some(GroomMap::filled(4, 4, [64, 64, 64, 255])),
        ..Groom::default()
    };
    for raymarch in [false, true] {
        let l = look(raymarch);
        let short = FurLook {
            length: l.length * 64.0 / 255.0 * 2.0,
            ..l.clone()
        };
        let groomed = draw(Some(&groom), &l, FurToggles::default());
        let reference = draw(None, &short, FurToggles::default());
        let full = draw(None, &l, FurToggles::default());
        let same = mean_flip(&reference, &groomed);
        let longer = mean_flip(&full, &groomed);
        println!(
            "raymarch {raymarch}: half length vs a shorter look {same:.4}, vs full {longer:.4}"
        );
        assert!(same < 0.01, "{same}");
        assert!(longer > 2.0 * same, "{longer} vs {same}");
        assert!(covered(&full) > covered(&groomed), "longer fur covers more");
    }
}

fn a_comb_map_lays_the_fur() {
    // Laid hard along +v (toward one pole) and along -v: both differ from the unlaid fur and
    // from each other, and laid fur stands lower (covers less beyond the skin).
    let comb = |y: f32| {
        let [r, g] = encode_comb(glam::Vec2::new(0.0, y));
        Groom {
            direction: Some(GroomMap::filled(2, 2, [r, g, 128, 255])),
            ..Groom::default()
        }
    };
    let l = FurLook {
        length: 0.15,
        ..look(false)
    };
    let plain = draw(None, &l, FurToggles::default());
    let up = draw(Some(&comb(1.0)), &l, FurToggles::default());
    let down = draw(Some(&comb(-1.0)), &l, FurToggles::default());
    let (a, b, c) = (
        mean_flip(&plain, &up),
        mean_flip(&plain, &down),
        mean_flip(&up, &down),
    );
    println!("comb: plain vs up {a:.4}, vs down {b:.4}, up vs down {c:.4}");
    assert!(a > 0.02 && b > 0.02 && c > 0.02, "{a} {b} {c}");
    assert!(covered(&up) < covered(&plain), "laid fur stands lower");
}

fn a_tint_map_colours_the_fur() {
    let red = Groom {
        color: Some(GroomMap::filled(2, 2, [255, 40, 40, 255])),
        ..Groom::default()
    };
    let l = look(false);
    let plain = draw(None, &l, FurToggles::default());
    let tinted = draw(Some(&red), &l, FurToggles::default());
    let redness = |img: &[u8]| {
        let (r, g) = (img.chunks_exact(4))
            .fold((0u64, 0u64), |(r, g), p| (r + p[0] as u64, g + p[1] as u64));
        r as f64 / g.max(1) as f64
    };
    println!(
        "tint: red/green {:.3} -> {:.3}",
        redness(&plain),
        redness(&tinted)
    );
    assert!(redness(&tinted) > 1.3 * redness(&plain));
    // Only the colour: as much of the image is covered.
    let (a, b) = (covered(&plain) as f64, covered(&tinted) as f64);
    assert!((a - b).abs() < 0.02 * a, "{a} {b}");
}

fn a_clump_map_gathers_the_strands() {
    // Strands alone (the bake's own clumping, if any, is the same in both): a full clump map
    // pulls each strand's tip to its clump's centre, so tufts stand where single hairs were.
    let l = FurLook {
        strands: 6000,
        strand_segments: 4,
        length: 0.15,
        ..look(false)
    };
    let strands_only = FurToggles {
        shells: false,
        fins: false,
        strands: true,
        ..FurToggles::default()
    };
    let clumped = Groom {
        clump: Some(GroomMap::filled(2, 2, [255, 255, 255, 255])),
        ..Groom::default()
    };
    // A clump map of zeros is no clumping (the neutral groom's), one of ones gathers them.
    let none = Groom {
        clump: Some(GroomMap::filled(2, 2, [0, 0, 0, 255])),
        ..Groom::default()
    };
    let loose = draw(None, &l, strands_only);
    let zero = draw(Some(&none), &l, strands_only);
    let tufts = draw(Some(&clumped), &l, strands_only);
    let (same, d) = (mean_flip(&loose, &zero), mean_flip(&loose, &tufts));
    println!("clump map: zeros vs none {same:.4}, ones vs none {d:.4}");
    assert!(same < 0.001, "{same}");
    assert!(d > 0.01, "{d}");
}

/// A sphere whose UV set 1 runs the other way round (u' = 1 - u): a groom bald for u' < 0.5 in
/// set 1 is the groom bald for u >= 0.5 in set 0, per vertex and per pixel alike, and not the
/// one bald for u < 0.5. Shells and fins, and the ray march (which samples set 1 where its ray
/// enters, so the edge between the halves moves a little).
fn a_groom_in_uv_set_1_is_sampled_there() {
    let half = |bald_left: bool| {
        map(64, move |x| {
            if (x < 32) == bald_left {
                [0, 0, 0, 255]
            } else {
                [255; 4]
            }
        })
    };
    let mut mesh = Shape::Sphere.build();
    mesh.uvs1 = (mesh.uvs.iter())
        .map(|uv| glam::Vec2::new(1.0 - uv.x, uv.y))
        .collect();
    let groom = |tex_coord: u32, bald_left: bool| Groom {
        tex_coord,
        density: Some(half(bald_left)),
        // A longer half too: the per-vertex length follows set 1 as well.
        length: Some(map(64, move |x| {
            if (x < 32) == bald_left {
                [64, 0, 0, 255]
            } else {
                [128, 0, 0, 255]
            }
        })),
        ..Groom::default()
    };
    for raymarch in [false, true] {
        let l = look(raymarch);
        let set1 = draw_on(&mesh, Some(&groom(1, true)), &l, FurToggles::default());
        let same = draw_on(&mesh, Some(&groom(0, false)), &l, FurToggles::default());
        let other = draw_on(&mesh, Some(&groom(0, true)), &l, FurToggles::default());
        let (to_same, to_other) = (mean_flip(&set1, &same), mean_flip(&set1, &other));
        println!(
            "raymarch {raymarch}: set 1 vs its set-0 mirror {to_same:.4}, vs set 0 as is {to_other:.4}"
        );
        // The march's edge between the halves moves where it samples set 1 at the entry
        // point instead of along its ray (measured 0.019 against 0.000 for the shells).
        let tolerance = if raymarch { 0.03 } else { 0.01 };
        assert!(to_same < tolerance, "{to_same}");
        assert!(
            to_other > 0.03 && to_other > 5.0 * to_same,
            "{to_other} {to_same}"
        );
    }
}
