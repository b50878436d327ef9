//! Units, up axis, transforms and time: from the file's space to pelage's (metres, Y up).

mod support;

use glam::Vec3;
use pelage_curves::{ReadOptions, read_usd, read_usd_bytes};
use support::*;

const LINE: &str = r#"
    uniform token type = "linear"
    int[] curveVertexCounts = [2]
    point3f[] points = [(1, 2, 3), (100, 200, 0)]
    float[] widths = [2] (interpolation = "constant")
"#;

#[test]
fn z_up_is_turned_to_y_up() {
    let text = format!(
        "#usda 1.0\n(\n    upAxis = \"Z\"\n    metersPerUnit = 1\n)\ndef BasisCurves \"Hair\" {{{LINE}}}\n"
    );
    let set = read(&text);
    close3(set.hairs[0].points[0], Vec3::new(1., 3., -2.));
    has_note(&set, "upAxis Z turned to Y up");
}

#[test]
fn centimetres_are_scaled_to_metres() {
    let text =
        format!("#usda 1.0\n(\n    metersPerUnit = 0.01\n)\ndef BasisCurves \"Hair\" {{{LINE}}}\n");
    let set = read(&text);
    close3(set.hairs[0].points[1], Vec3::new(1., 2., 0.));
    close(set.hairs[0].widths[0], 0.02);
    has_note(&set, "metersPerUnit 0.01: scaled to metres");
}

#[test]
fn unauthored_meters_per_unit_is_usds_fallback() {
    let text = format!("#usda 1.0\ndef BasisCurves \"Hair\" {{{LINE}}}\n");
    let set = read(&text);
    close3(set.hairs[0].points[1], Vec3::new(1., 2., 0.));
    has_note(&set, "metersPerUnit not authored: USD's fallback 0.01");
}

#[test]
fn parents_transforms_apply() {
    // p' = T (S p): (1, 2, 3) scaled by 2 then moved by (10, 0, 0); widths scale by 2.
    let set = read(&layer(&format!(
        r#"def Xform "Groom" (
    )
{{
    double3 xformOp:translate = (10, 0, 0)
    float3 xformOp:scale = (2, 2, 2)
    uniform token[] xformOpOrder = ["xformOp:translate", "xformOp:scale"]

    def BasisCurves "Hair"
    {{{LINE}}}
}}
"#
    )));
    close3(set.hairs[0].points[0], Vec3::new(12., 4., 6.));
    close(set.hairs[0].widths[0], 4.);
}

#[test]
fn rotations_orient_and_matrices_compose() {
    let set = read(&layer(&format!(
        r#"def Xform "A"
{{
    float xformOp:rotateZ = 90
    uniform token[] xformOpOrder = ["xformOp:rotateZ"]
    def Scope "Ignored"
    {{
        double3 xformOp:translate = (100, 100, 100)
        uniform token[] xformOpOrder = ["xformOp:translate"]
        def BasisCurves "Hair"
        {{
            matrix4d xformOp:transform = ( (1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 5, 1) )
            quatf xformOp:orient = (1, 0, 0, 0)
            uniform token[] xformOpOrder = ["xformOp:transform", "xformOp:orient"]
            {LINE}
        }}
    }}
}}
"#
    )));
    // (1, 2, 3) moved by (0, 0, 5), then turned 90 degrees about Z: (-2, 1, 8). The Scope's
    // translate does not apply (a Scope is not Xformable).
    close3(set.hairs[0].points[0], Vec3::new(-2., 1., 8.));
}

#[test]
fn reset_xform_stack_ignores_the_parents() {
    let set = read(&layer(&format!(
        r#"def Xform "A"
{{
    double3 xformOp:translate = (100, 0, 0)
    uniform token[] xformOpOrder = ["xformOp:translate"]
    def BasisCurves "Hair"
    {{
        double3 xformOp:translate = (0, 1, 0)
        uniform token[] xformOpOrder = ["!resetXformStack!", "xformOp:translate"]
        {LINE}
    }}
}}
"#
    )));
    close3(set.hairs[0].points[0], Vec3::new(1., 3., 3.));
}

fn samples(body: &str) -> String {
    curves(&format!(
        r#"
    uniform token type = "linear"
    int[] curveVertexCounts = [2]
    {body}
"#
    ))
}

fn tip_at(text: &str, time: Option<f64>) -> (Vec3, Vec<String>) {
    let opts = ReadOptions {
        time,
        ..ReadOptions::default()
    };
    let set = read_with(text, &opts).unwrap();
    (set.hairs[0].points[1], set.notes)
}

#[test]
fn time_samples_default_then_earliest() {
    let text = samples(
        "point3f[] points.timeSamples = { 1: [(0, 0, 0), (0, 1, 0)], 2: [(0, 0, 0), (0, 2, 0)] }",
    );
    assert_eq!(tip_at(&text, None).0, Vec3::new(0., 1., 0.));
    assert_eq!(tip_at(&text, Some(2.0)).0, Vec3::new(0., 2., 0.));
    close3(tip_at(&text, Some(1.5)).0, Vec3::new(0., 1.5, 0.));

    // With no time the default wins; at a time, the samples do (USD's rule).
    let both = samples(
        "point3f[] points = [(0, 0, 0), (0, 7, 0)]\n    point3f[] points.timeSamples = { 1: [(0, 0, 0), (0, 1, 0)] }",
    );
    assert_eq!(tip_at(&both, None).0, Vec3::new(0., 7., 0.));
    assert_eq!(tip_at(&both, Some(1.0)).0, Vec3::new(0., 1., 0.));
}

#[test]
fn time_samples_out_of_order_are_sorted() {
    // openusd 0.6 keeps them in file order; read as written they would give 2 first.
    let text = samples(
        "point3f[] points.timeSamples = { 2: [(0, 0, 0), (0, 2, 0)], 1: [(0, 0, 0), (0, 1, 0)] }",
    );
    let (tip, notes) = tip_at(&text, None);
    assert_eq!(tip, Vec3::new(0., 1., 0.));
    assert!(
        notes
            .iter()
            .any(|n| n.contains("/Hair.points: timeSamples out of order")),
        "{notes:?}"
    );
    assert_eq!(tip_at(&text, Some(1.5)).0, Vec3::new(0., 1., 0.), "held");
    assert_eq!(tip_at(&text, Some(9.0)).0, Vec3::new(0., 2., 0.));
}

#[test]
fn files_of_every_kind_and_usd_by_content() {
    let dir = tempfile::tempdir().unwrap();
    let text = curves(LINE);
    for name in ["a.usda", "a.usd"] {
        let path = dir.path().join(name);
        std::fs::write(&path, &text).unwrap();
        let set = read_usd(&path, &ReadOptions::default()).unwrap();
        assert_eq!(set.source, path.display().to_string());
        assert_eq!(set.hairs[0].points[0], Vec3::new(1., 2., 3.));
    }
    // A binary crate named .usd, and a package, written by pelage-curves then read back from
    // a file and from memory.
    let hairs = read(&text);
    for name in ["b.usd", "b.usdc", "b.usdz"] {
        let path = dir.path().join(name);
        pelage_curves::write_usd(&path, &hairs, &Default::default()).unwrap();
        let from_file = read_usd(&path, &ReadOptions::default()).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let from_memory = read_usd_bytes(&bytes, name, &ReadOptions::default()).unwrap();
        assert_eq!(from_file.hairs, hairs.hairs, "{name}");
        assert_eq!(from_memory.hairs, hairs.hairs, "{name}");
    }
}

#[test]
fn references_compose() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("hair.usda"), curves(LINE)).unwrap();
    let root = dir.path().join("shot.usda");
    std::fs::write(
        &root,
        layer(
            r#"def Xform "Shot"
{
    double3 xformOp:translate = (0, 10, 0)
    uniform token[] xformOpOrder = ["xformOp:translate"]
    def "Fur" (prepend references = @./hair.usda@</Hair>) {}
}"#,
        ),
    )
    .unwrap();
    let set = read_usd(&root, &ReadOptions::default()).unwrap();
    assert_eq!(set.prims, ["/Shot/Fur"]);
    close3(set.hairs[0].points[0], Vec3::new(1., 12., 3.));
}

#[test]
fn a_package_composes_its_own_layers_from_memory() {
    // A .usdz whose root layer references a second layer inside the package.
    let root = layer(
        r#"def Xform "Shot" { def "Fur" (prepend references = @./parts/hair.usda@</Hair>) {} }"#,
    );
    let mut bytes = std::io::Cursor::new(Vec::new());
    let mut zip = openusd::usdz::ArchiveWriter::new(&mut bytes);
    zip.add_layer("root.usda", root.as_bytes()).unwrap();
    zip.add_layer("parts/hair.usda", curves(LINE).as_bytes())
        .unwrap();
    zip.finish().unwrap();
    let bytes = bytes.into_inner();

    let set = read_usd_bytes(&bytes, "shot.usdz", &ReadOptions::default()).unwrap();
    assert_eq!(set.prims, ["/Shot/Fur"]);
    assert_eq!(set.hairs[0].points[0], Vec3::new(1., 2., 3.));

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("shot.usdz");
    std::fs::write(&path, &bytes).unwrap();
    assert_eq!(
        read_usd(&path, &ReadOptions::default()).unwrap().hairs,
        set.hairs
    );
}
