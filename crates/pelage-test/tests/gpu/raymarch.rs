//! Ray-marched fur (`[look] raymarch`): goldens on the furry sphere and the Fox, a grazing view
//! where 16 shells show their layers and the ray march does not (both against 64 shells, 2x2
//! supersampled), and no seams along the triangle edges of a low-polygon sphere.

use crate::fur::{VIEW, furry_fox_with, furry_mesh, mesh_camera};
use glam::{Vec3, Vec4Swizzles};
use pelage_core::fur_look::FurLook;
use pelage_core::procedural::{Shape, uv_sphere};
use pelage_render::FurToggles;
use pelage_test::{Tolerance, assert_golden, flip_compare, with_gpu};

/// The tests of this file, run by `pelage_test::harness` (each needs an adapter).
pub(crate) const TESTS: &[pelage_test::harness::Test] = pelage_test::tests!(Adapter:
    golden_raymarched_sphere,
    golden_raymarched_fox,
    a_grazing_view_shows_no_layers,
    no_seams_along_triangle_edges,
);

const SIZE: u32 = 128;

fn look(shells: u32, raymarch: bool) -> FurLook {
    FurLook {
        // Every shell: these images test the technique; the level of detail has its own tests.
        shell_lod: 0.0,
        shells,
        tiling: 2.0,
        length: 0.06,
        raymarch,
        ..Default::default()
    }
}

fn golden_raymarched_sphere() {
    let img = with_gpu(|ctx| {
        let mesh = Shape::Sphere.build();
        let camera = mesh_camera(&mesh.bounds(), VIEW, 1.1);
        furry_mesh(
            ctx,
            &mesh,
            camera,
            FurToggles::default(),
            &look(16, true),
            SIZE,
        )
    });
    assert_golden("raymarch-sphere", SIZE, SIZE, &img, Tolerance::RENDER);
}

fn golden_raymarched_fox() {
    let img = with_gpu(|ctx| furry_fox_with(ctx, 2, 0.6, |l| l.raymarch = true));
    assert_golden("raymarch-fox-run-0.6", 160, 160, &img, Tolerance::RENDER);
}

/// Close to the sphere's outline, where the view grazes the surface: 16 shells are 16 sheets
/// there, the ray march samples the volume continuously. Each against the converged reference
/// (64 shells drawn at twice the size, averaged down).
fn a_grazing_view_shows_no_layers() {
    // Looking at the sphere's right-hand outline from the front, a little above the equator.
    let mesh = Shape::Sphere.build();
    let mut camera = mesh_camera(&mesh.bounds(), Vec3::new(0.0, 0.25, 1.0), 2.8);
    let shift = Vec3::new(0.97, 0.0, 0.0);
    (camera.eye, camera.target) = (camera.eye + shift, camera.target + shift);
    camera.near = 0.05;
    let (shells, marched, reference) = with_gpu(|ctx| {
        let draw =
            |l: &FurLook, size| furry_mesh(ctx, &mesh, camera, FurToggles::default(), l, size);
        let big = draw(&look(FurLook::MAX_SHELLS, false), 2 * SIZE);
        (
            draw(&look(16, false), SIZE),
            draw(&look(16, true), SIZE),
            pelage_asset::output::downsample_2x_srgb(&big, 2 * SIZE, 2 * SIZE),
        )
    });
    if std::env::var_os("PELAGE_DUMP").is_some() {
        for (name, img) in [
            ("shells", &shells),
            ("marched", &marched),
            ("reference", &reference),
        ] {
            let path = pelage_test::output_dir().join(format!("grazing-{name}.png"));
            pelage_asset::output::write_png_rgba8(&path, SIZE, SIZE, img).expect("write");
        }
    }
    let flip = |img: &[u8]| flip_compare(SIZE, SIZE, &reference, img, 0.99).0.mean;
    let (f_shells, f_marched) = (flip(&shells), flip(&marched));
    eprintln!(
        "grazing view, FLIP mean against 64 shells: 16 shells {f_shells:.4}, ray march {f_marched:.4}"
    );
    assert!(
        f_marched < 0.85 * f_shells,
        "the ray march is no closer to the reference than 16 shells: {f_marched} vs {f_shells}"
    );
}

/// A 12 x 6 sphere (big flat triangles, normals, tangents and curvature interpolated across
/// them): the image is no rougher along the triangles' edges, as the boundary projects them,
/// than between them.
fn no_seams_along_triangle_edges() {
    let mesh = uv_sphere(1.0, 12, 6);
    let zoom = 1.6;
    let l = look(16, true);
    let bounds = mesh.bounds();
    let camera = mesh_camera(&bounds, VIEW, zoom);
    let size = 2 * SIZE;
    let img = with_gpu(|ctx| furry_mesh(ctx, &mesh, camera, FurToggles::default(), &l, size));
    // Where the edges of the triangles facing the eye fall on screen, at mid-height of the coat.
    let view_proj = camera.view_projection(1.0);
    let length = l.length * bounds.diagonal();
    let lifted = |i: u32| {
        let (p, n) = (mesh.positions[i as usize], mesh.normals[i as usize]);
        p + n * (0.5 * length)
    };
    let screen = |p: Vec3| {
        let c = view_proj * p.extend(1.0);
        let ndc = c.xyz() / c.w;
        glam::Vec2::new(
            (ndc.x * 0.5 + 0.5) * size as f32,
            (0.5 - ndc.y * 0.5) * size as f32,
        )
    };
    let mut edge = vec![false; (size * size) as usize];
    for [a, b, c] in mesh.triangles() {
        let centre =
            (mesh.positions[a as usize] + mesh.positions[b as usize] + mesh.positions[c as usize])
                / 3.0;
        if (camera.eye - centre).dot(centre) <= 0.0 {
            continue;
        }
        for (i, j) in [(a, b), (b, c), (c, a)] {
            let (p, q) = (screen(lifted(i)), screen(lifted(j)));
            let steps = (p.distance(q).ceil() as usize).max(1) * 2;
            for k in 0..=steps {
                let s = p.lerp(q, k as f32 / steps as f32);
                for (dx, dy) in [(0, 0), (1, 0), (0, 1), (-1, 0), (0, -1)] {
                    let (x, y) = (s.x as i32 + dx, s.y as i32 + dy);
                    if (0..size as i32).contains(&x) && (0..size as i32).contains(&y) {
                        edge[(y as u32 * size + x as u32) as usize] = true;
                    }
                }
            }
        }
    }
    // Roughness: the luminance step to the right and below, on fur pixels (not background).
    let lum = |x: u32, y: u32| {
        let p = &img[((y * size + x) * 4) as usize..][..3];
        0.3 * f32::from(p[0]) + 0.59 * f32::from(p[1]) + 0.11 * f32::from(p[2])
    };
    let background = lum(0, 0);
    let (mut on, mut off) = ((0.0f64, 0u32), (0.0f64, 0u32));
    for y in 0..size - 1 {
        for x in 0..size - 1 {
            let v = lum(x, y);
            if (v - background).abs() < 4.0 {
                continue;
            }
            let g = f64::from((lum(x + 1, y) - v).abs() + (lum(x, y + 1) - v).abs());
            let bin = if edge[(y * size + x) as usize] {
                &mut on
            } else {
                &mut off
            };
            bin.0 += g;
            bin.1 += 1;
        }
    }
    let (g_on, g_off) = (
        on.0 / f64::from(on.1.max(1)),
        off.0 / f64::from(off.1.max(1)),
    );
    eprintln!(
        "luminance steps: {g_on:.2} along {} edge pixels, {g_off:.2} over {} others",
        on.1, off.1
    );
    assert!(
        on.1 > 500 && off.1 > 5000,
        "too few pixels: {} on edges, {} off",
        on.1,
        off.1
    );
    assert!(
        g_on < 1.15 * g_off,
        "seams: {g_on:.2} along the edges vs {g_off:.2} elsewhere"
    );
}
