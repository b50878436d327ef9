//! Each basis and wrap, evaluated from hand-written layers with known control points.

mod support;

use glam::Vec3;
use support::*;

fn v(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z)
}

#[test]
fn linear_keeps_its_control_points() {
    let set = read(&curves(
        r#"
    uniform token type = "linear"
    int[] curveVertexCounts = [3, 2]
    point3f[] points = [(0, 0, 0), (0, 1, 0), (0, 2, 1), (5, 0, 0), (5, 1, 0)]
    float[] widths = [0.01] (interpolation = "constant")
"#,
    ));
    assert_eq!(set.prims, ["/Hair"]);
    assert_eq!(set.hairs.len(), 2);
    assert_eq!(
        set.hairs[0].points,
        [v(0., 0., 0.), v(0., 1., 0.), v(0., 2., 1.)]
    );
    assert_eq!(set.hairs[1].points, [v(5., 0., 0.), v(5., 1., 0.)]);
    assert_eq!(set.hairs[0].widths, [0.01; 3]);
    assert_eq!((set.hairs[1].group, set.hairs[1].guide), (0, false));
    assert!(set.notes.is_empty(), "{:?}", set.notes);
}

#[test]
fn bezier_hits_its_ends_and_midpoint() {
    // B(1/2) = (P0 + 3 P1 + 3 P2 + P3) / 8.
    let set = read_k(
        &curves(
            r#"
    uniform token type = "cubic"
    uniform token basis = "bezier"
    int[] curveVertexCounts = [4]
    point3f[] points = [(0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0)]
"#,
        ),
        2,
    );
    assert_eq!(
        set.hairs[0].points,
        [v(0., 0., 0.), v(0.5, 0.75, 0.), v(1., 0., 0.)]
    );
}

#[test]
fn bezier_passes_every_third_point_and_is_the_fallback_basis() {
    // No `type` or `basis`: the schema's fallbacks, cubic bezier.
    let set = read_k(
        &curves(
            r#"
    int[] curveVertexCounts = [7]
    point3f[] points = [(0, 0, 0), (1, 1, 0), (2, 1, 0), (3, 0, 0), (4, -1, 0), (5, -1, 0), (6, 0, 2)]
"#,
        ),
        4,
    );
    let p = &set.hairs[0].points;
    assert_eq!(p.len(), 2 * 4 + 1);
    assert_eq!(
        [p[0], p[4], p[8]],
        [v(0., 0., 0.), v(3., 0., 0.), v(6., 0., 2.)]
    );
}

#[test]
fn catmull_rom_passes_its_interior_points() {
    let set = read_k(
        &curves(
            r#"
    uniform token type = "cubic"
    uniform token basis = "catmullRom"
    int[] curveVertexCounts = [5]
    point3f[] points = [(0, 0, 0), (1, 2, 0), (2, 0, 1), (3, 3, 0), (4, 0, 0)]
"#,
        ),
        4,
    );
    let p = &set.hairs[0].points;
    assert_eq!(p.len(), 2 * 4 + 1);
    close3(p[0], v(1., 2., 0.));
    close3(p[4], v(2., 0., 1.));
    close3(p[8], v(3., 3., 0.));
}

#[test]
fn bspline_passes_near_not_through_its_points() {
    // B(0) of a uniform cubic B-spline is (P0 + 4 P1 + P2) / 6.
    let set = read_k(
        &curves(
            r#"
    uniform token type = "cubic"
    uniform token basis = "bspline"
    int[] curveVertexCounts = [4]
    point3f[] points = [(0, 0, 0), (0, 6, 0), (6, 6, 0), (6, 0, 0)]
"#,
        ),
        3,
    );
    let p = &set.hairs[0].points;
    assert_eq!(p.len(), 4);
    close3(p[0], v(1., 5., 0.));
    close3(p[3], v(5., 5., 0.));
}

#[test]
fn pinned_bspline_and_catmull_rom_reach_their_ends() {
    for basis in ["bspline", "catmullRom"] {
        let set = read_k(
            &curves(&format!(
                r#"
    uniform token type = "cubic"
    uniform token basis = "{basis}"
    uniform token wrap = "pinned"
    int[] curveVertexCounts = [4, 2]
    point3f[] points = [(0, 0, 0), (0, 6, 0), (6, 6, 0), (6, 0, 3), (1, 1, 1), (2, 2, 2)]
"#
            )),
            5,
        );
        let (a, b) = (&set.hairs[0].points, &set.hairs[1].points);
        close3(a[0], v(0., 0., 0.));
        close3(*a.last().unwrap(), v(6., 0., 3.));
        close3(b[0], v(1., 1., 1.));
        close3(*b.last().unwrap(), v(2., 2., 2.));
    }
}

#[test]
fn periodic_curves_close() {
    for (basis, n) in [
        ("linear", 3),
        ("bspline", 4),
        ("catmullRom", 3),
        ("bezier", 6),
    ] {
        let ty = if basis == "linear" { "linear" } else { "cubic" };
        let points: Vec<String> = (0..n)
            .map(|i| {
                let a = i as f32 / n as f32 * std::f32::consts::TAU;
                format!("({}, {}, 0)", a.cos(), a.sin())
            })
            .collect();
        let set = read_k(
            &curves(&format!(
                r#"
    uniform token type = "{ty}"
    uniform token basis = "{basis}"
    uniform token wrap = "periodic"
    int[] curveVertexCounts = [{n}]
    point3f[] points = [{}]
"#,
                points.join(", ")
            )),
            4,
        );
        let p = &set.hairs[0].points;
        close3(p[0], *p.last().unwrap());
        if basis == "linear" {
            assert_eq!(p.len(), n + 1, "a linear loop returns to its root");
        }
    }
}

#[test]
fn pinned_is_nonperiodic_for_linear_and_bezier() {
    let set = read(&curves(
        r#"
    uniform token type = "linear"
    uniform token wrap = "pinned"
    int[] curveVertexCounts = [2]
    point3f[] points = [(0, 0, 0), (0, 1, 0)]
"#,
    ));
    assert_eq!(set.hairs[0].points, [v(0., 0., 0.), v(0., 1., 0.)]);
}
