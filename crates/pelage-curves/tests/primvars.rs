//! Widths, root UVs, colours, groups and guides at every interpolation, indexed or not.

mod support;

use glam::{Vec2, Vec3};
use pelage_curves::DEFAULT_WIDTH;
use support::*;

/// Two linear curves of 3 and 2 points, and `extra`.
fn two_linear(extra: &str) -> String {
    curves(&format!(
        r#"
    uniform token type = "linear"
    int[] curveVertexCounts = [3, 2]
    point3f[] points = [(0, 0, 0), (0, 1, 0), (0, 2, 0), (1, 0, 0), (1, 1, 0)]
{extra}
"#
    ))
}

#[test]
fn widths_constant_uniform_vertex() {
    let set = read(&two_linear(
        r#"float[] primvars:widths = [0.5] (interpolation = "constant")"#,
    ));
    assert_eq!(set.hairs[0].widths, [0.5; 3]);
    assert_eq!(set.hairs[1].widths, [0.5; 2]);

    let set = read(&two_linear(
        r#"float[] widths = [0.5, 0.25] (interpolation = "uniform")"#,
    ));
    assert_eq!(set.hairs[0].widths, [0.5; 3]);
    assert_eq!(set.hairs[1].widths, [0.25; 2]);

    // `widths` falls back to vertex interpolation (the schema's).
    let set = read(&two_linear("float[] widths = [1, 2, 3, 4, 5]"));
    assert_eq!(set.hairs[0].widths, [1., 2., 3.]);
    assert_eq!(set.hairs[1].widths, [4., 5.]);
    assert!(set.notes.is_empty(), "{:?}", set.notes);
}

#[test]
fn widths_varying_on_a_bspline_are_linear_per_segment() {
    // 5 points nonperiodic: 2 segments, 3 varying values.
    let set = read_k(
        &curves(
            r#"
    uniform token type = "cubic"
    uniform token basis = "bspline"
    int[] curveVertexCounts = [5]
    point3f[] points = [(0, 0, 0), (0, 1, 0), (0, 2, 0), (0, 3, 0), (0, 4, 0)]
    float[] widths = [1, 2, 4] (interpolation = "varying")
"#,
        ),
        2,
    );
    let w = &set.hairs[0].widths;
    assert_eq!(w.len(), 5);
    for (got, want) in w.iter().zip([1., 1.5, 2., 3., 4.]) {
        close(*got, want);
    }
}

#[test]
fn widths_vertex_on_a_bezier_follow_the_basis() {
    // At t = 1/2 the weights are 1/8, 3/8, 3/8, 1/8: 1/8 + 3/8 + 9/8 + 3/8 = 2.
    let set = read_k(
        &curves(
            r#"
    int[] curveVertexCounts = [4]
    point3f[] points = [(0, 0, 0), (0, 1, 0), (0, 2, 0), (0, 3, 0)]
    float[] widths = [1, 1, 3, 3] (interpolation = "vertex")
"#,
        ),
        2,
    );
    assert_eq!(set.hairs[0].widths, [1., 2., 3.]);
}

#[test]
fn face_varying_reads_as_varying() {
    let set = read(&two_linear(
        r#"float[] widths = [1, 2, 3, 4, 5] (interpolation = "faceVarying")"#,
    ));
    assert_eq!(set.hairs[0].widths, [1., 2., 3.]);
}

#[test]
fn unreal_groom_width() {
    let set = read(&two_linear(
        r#"float[] primvars:groom_width = [0.5, 0.25] (interpolation = "uniform")"#,
    ));
    assert_eq!(set.hairs[1].widths, [0.25; 2]);
}

#[test]
fn no_widths_is_a_tenth_of_a_millimetre() {
    let set = read(&two_linear(""));
    assert_eq!(set.hairs[0].widths, [DEFAULT_WIDTH; 3]);
    has_note(&set, "no widths: 0.1 mm assumed");
}

#[test]
fn root_uv_uniform_vertex_varying_and_indexed() {
    let set = read(&two_linear(
        r#"float2[] primvars:groom_root_uv = [(0.25, 0.5), (0.75, 1)] (interpolation = "uniform")"#,
    ));
    assert_eq!(set.hairs[0].root_uv, Some(Vec2::new(0.25, 0.5)));
    assert_eq!(set.hairs[1].root_uv, Some(Vec2::new(0.75, 1.)));

    // At the root point.
    let set = read(&two_linear(
        r#"texCoord2f[] primvars:st = [(0.1, 0.2), (9, 9), (9, 9), (0.3, 0.4), (9, 9)] (interpolation = "vertex")"#,
    ));
    close2(set.hairs[0].root_uv.unwrap(), Vec2::new(0.1, 0.2));
    close2(set.hairs[1].root_uv.unwrap(), Vec2::new(0.3, 0.4));

    let set = read(&two_linear(
        r#"float2[] primvars:UVMap = [(0.1, 0.2), (9, 9), (9, 9), (0.3, 0.4), (9, 9)] (interpolation = "varying")"#,
    ));
    close2(set.hairs[1].root_uv.unwrap(), Vec2::new(0.3, 0.4));

    // Indexed: two values, one index per curve.
    let set = read(&two_linear(
        r#"float2[] primvars:uv = [(0.5, 0.5), (0.125, 0.25)] (interpolation = "uniform")
    int[] primvars:uv:indices = [1, 0]"#,
    ));
    assert_eq!(set.hairs[0].root_uv, Some(Vec2::new(0.125, 0.25)));
    assert_eq!(set.hairs[1].root_uv, Some(Vec2::new(0.5, 0.5)));
}

#[test]
fn color_constant_uniform_vertex_and_indexed() {
    let set = read(&two_linear(
        r#"color3f[] primvars:displayColor = [(1, 0.5, 0)] (interpolation = "constant")"#,
    ));
    assert_eq!(set.hairs[1].color, Some(Vec3::new(1., 0.5, 0.)));

    // groom_color wins over displayColor.
    let set = read(&two_linear(
        r#"color3f[] primvars:displayColor = [(1, 1, 1)] (interpolation = "constant")
    color3f[] primvars:groom_color = [(0.1, 0.2, 0.3), (0.4, 0.5, 0.6)] (interpolation = "uniform")"#,
    ));
    assert_eq!(set.hairs[0].color, Some(Vec3::new(0.1, 0.2, 0.3)));
    assert_eq!(set.hairs[1].color, Some(Vec3::new(0.4, 0.5, 0.6)));

    let set = read(&two_linear(
        r#"color3f[] primvars:displayColor = [(0, 0, 1), (0, 0, 0), (0, 0, 0), (0, 1, 0), (0, 0, 0)] (interpolation = "vertex")"#,
    ));
    assert_eq!(set.hairs[0].color, Some(Vec3::new(0., 0., 1.)));
    assert_eq!(set.hairs[1].color, Some(Vec3::new(0., 1., 0.)));

    let set = read(&two_linear(
        r#"color3f[] primvars:displayColor = [(0, 0, 0), (0.5, 0.5, 0.5)] (interpolation = "constant")
    int[] primvars:displayColor:indices = [1]"#,
    ));
    assert_eq!(set.hairs[0].color, Some(Vec3::splat(0.5)));
}

#[test]
fn groups_and_guides() {
    let set = read(&two_linear(
        r#"int[] primvars:groom_group_id = [7, 3] (interpolation = "uniform")
    bool[] primvars:groom_guide = [false, true] (interpolation = "uniform")"#,
    ));
    assert_eq!((set.hairs[0].group, set.hairs[0].guide), (7, false));
    assert_eq!((set.hairs[1].group, set.hairs[1].guide), (3, true));

    let set = read(&two_linear(
        r#"int[] primvars:groom_guide = [2] (interpolation = "constant")"#,
    ));
    assert!(set.hairs.iter().all(|h| h.guide));
}

#[test]
fn without_group_ids_the_group_is_the_prims_index() {
    let prim = |name: &str| {
        format!(
            r#"def BasisCurves "{name}"
{{
    uniform token type = "linear"
    int[] curveVertexCounts = [2]
    point3f[] points = [(0, 0, 0), (0, 1, 0)]
}}
"#
        )
    };
    let set = read(&layer(&format!(
        "def Xform \"Groom\"\n{{\n{}{}}}\n",
        prim("A"),
        prim("B")
    )));
    assert_eq!(set.prims, ["/Groom/A", "/Groom/B"]);
    assert_eq!(
        set.hairs.iter().map(|h| h.group).collect::<Vec<_>>(),
        [0, 1]
    );
}

#[test]
fn counts_that_do_not_fit_are_ignored_with_a_note() {
    let set = read(&two_linear(
        r#"float[] widths = [1, 2, 3] (interpolation = "vertex")"#,
    ));
    assert_eq!(set.hairs[0].widths, [DEFAULT_WIDTH; 3]);
    has_note(
        &set,
        "/Hair: widths ignored: 3 values for 5 (vertex interpolation)",
    );

    let set = read(&two_linear(
        r#"float2[] primvars:st = [(0, 0)] (interpolation = "uniform")
    int[] primvars:st:indices = [0, 5]"#,
    ));
    assert_eq!(set.hairs[0].root_uv, None);
    has_note(
        &set,
        "primvars:st ignored: index 5 in primvars:st:indices is outside its 1 values",
    );

    let set = read(&two_linear(
        r#"float[] widths = [1, 2, 3] (interpolation = "sideways")"#,
    ));
    has_note(&set, "widths ignored: unknown interpolation \"sideways\"");

    let set = read(&two_linear(
        r#"color3f[] primvars:groom_color = [(1, 1, 1)] (interpolation = "uniform")"#,
    ));
    assert_eq!(set.hairs[0].color, None);
    has_note(
        &set,
        "primvars:groom_color ignored: 1 values for 2 (uniform interpolation)",
    );

    let set = read(&two_linear(
        r#"float[] primvars:groom_root_uv = [1, 2] (interpolation = "uniform")"#,
    ));
    has_note(
        &set,
        "primvars:groom_root_uv ignored: FloatVec is not float2[]",
    );
}

#[test]
fn a_count_without_interpolation_that_fits_one_is_read_as_it() {
    let set = read(&two_linear("float[] primvars:widths = [0.5, 0.25]"));
    assert_eq!(set.hairs[1].widths, [0.25; 2]);
    has_note(
        &set,
        "primvars:widths has no interpolation and 2 values: read as uniform",
    );
}
