//! Hair curves in and out: `pelage groom --guides` on the Khronos Fox (read from the shared
//! sample models) with `examples/groom/fox-guides.usdc`, a groom combed in Blender by
//! `scripts/blender-groom-usd fox` (1,000 hairs of Blender's particle system laid toward the tail
//! at 50 degrees from the normal, 0.06 of the Fox's diagonal long, half that on the legs, written
//! with Pixar's usd-core as BasisCurves in Blender's Z-up frame). The groomed file must grow the
//! hairs that rule asks for at their roots, checked against the rule itself (not against the
//! curves), and `pelage render --export-hair` must write curves that pelage reads back and
//! grooms from again. Bad curve files are refused naming the file and the problem. Run by
//! `pelage_test::harness` (`harness = false`): the cases that render need an adapter, and every
//! case needs the sample models.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use glam::{Vec2, Vec3};
use pelage_asset::fur_extension::read_carried;
use pelage_asset::gltf::{ImportOptions, TangentPolicy};
use pelage_core::groom::COMB_LAY;
use pelage_core::groom_pick::{rest_diagonal, rest_meshes};
use pelage_core::guides::SurfaceIndex;

fn main() -> std::process::ExitCode {
    pelage_test::harness::run(
        || pelage_test::harness::cli_probe(env!("CARGO_BIN_EXE_pelage")),
        &[
            pelage_test::tests!(Adapter:
                exported_hair_reads_back_and_grooms_the_fox_again,
                curves_are_drawn_as_the_strands,
            ),
            pelage_test::tests!(Nothing:
                blender_guides_groom_the_fox_as_they_were_combed,
                bad_curve_files_are_refused_naming_the_file,
            ),
        ],
    )
}

fn fox() -> PathBuf {
    pelage_test::gltf_assets().join("Fox/Fox.glb")
}

fn guides() -> PathBuf {
    pelage_test::workspace_root().join("examples/groom/fox-guides.usdc")
}

fn pelage<I, S>(args: I) -> Output
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    Command::new(env!("CARGO_BIN_EXE_pelage"))
        .args(args)
        .output()
        .expect("runs pelage")
}

fn ok(o: &Output) -> String {
    assert!(
        o.status.success(),
        "exit {:?}: {}",
        o.status,
        String::from_utf8_lossy(&o.stderr)
    );
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// `pelage groom Fox.glb --guides CURVES --fur fox --map-size SIZE --out OUT EXTRA...`; what it
/// printed.
fn groom_fox(curves: &Path, size: &str, out: &Path, extra: &[&str]) -> String {
    let mut args: Vec<std::ffi::OsString> = vec!["groom".into(), fox().into()];
    args.extend([
        "--guides".into(),
        curves.into(),
        "--fur".into(),
        "fox".into(),
    ]);
    args.extend(["--map-size".into(), size.into(), "--out".into(), out.into()]);
    args.extend(extra.iter().map(Into::into));
    ok(&pelage(args))
}

/// A refusal: exit status 1 (not a crash), no panic of pelage's own (the panic hook's "thread
/// '...' panicked at"), and the message (returned).
fn refused(o: &Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(!err.contains("' panicked at"), "panicked: {err}");
    err
}

/// The rule the Blender script combed by: toward the tail (glTF -Z) in the tangent plane, 50
/// degrees from the normal; 0.06 of the diagonal long, half on the legs (group 1).
fn rule(normal: Vec3, leg: bool, diagonal: f32) -> (Vec3, f32) {
    let along = Vec3::NEG_Z;
    let t = (along - normal * along.dot(normal)).normalize_or(Vec3::ZERO);
    let a = 50f32.to_radians();
    let len = 0.06 * diagonal * if leg { 0.5 } else { 1.0 };
    ((normal * a.cos() + t * a.sin()).normalize(), len)
}

/// The `q` quantile of `v`.
fn quantile(mut v: Vec<f32>, q: f32) -> f32 {
    v.sort_by(f32::total_cmp);
    v[((v.len() as f32 * q) as usize).min(v.len() - 1)]
}

/// How far the groom `glb` carries grows, at each root of `curves`, from the rule: (median and
/// 95th percentile angle in degrees, median and 95th percentile length error), over the roots
/// where the rule is defined (not where the normal points along the tail).
fn against_the_rule(glb: &Path, curves: &Path) -> (f32, f32, f32, f32) {
    let options = ImportOptions {
        load_images: false,
        tangents: TangentPolicy::Always,
        ..Default::default()
    };
    let model = pelage_asset::gltf::import(&fox(), &options).unwrap();
    let meshes = rest_meshes(&model);
    // The rule's lengths are of the Fox's bounds as Blender measured them: the mesh at rest.
    let carried = read_carried(glb)
        .unwrap()
        .expect("the groomed file carries fur");
    let groom = carried.groom;
    let preset = carried.preset.expect("a preset");
    let diagonal = rest_diagonal(&model);
    let look_units = preset.look.length * diagonal;
    let set = pelage_curves::read_usd(curves, &pelage_curves::ReadOptions::default()).unwrap();
    let index = SurfaceIndex::new(&meshes).unwrap();
    let (mut angles, mut lengths) = (Vec::new(), Vec::new());
    // The Blender script's diagonal: the mesh's bounds (read from the file it wrote beside the
    // rule: 0.06 of it is the body's hair length); here the longest hair says it.
    let longest = set
        .hairs
        .iter()
        .map(|h| {
            h.points
                .windows(2)
                .map(|w| w[0].distance(w[1]))
                .sum::<f32>()
        })
        .fold(0.0, f32::max);
    let blender_diagonal = longest / 0.06;
    for h in &set.hairs {
        let b = index.nearest(h.points[0], diagonal * 0.02).expect("bound");
        let m = &meshes[b.mesh];
        let t = &m.indices[b.triangle * 3..b.triangle * 3 + 3];
        let w = [b.bary.x, b.bary.y, b.bary.z];
        let uv: Vec2 = (0..3).map(|k| m.uvs[t[k] as usize] * w[k]).sum();
        let tan4: glam::Vec4 = (0..3).map(|k| m.tangents[t[k] as usize] * w[k]).sum();
        let n = b.normal;
        let tan = (tan4.truncate() - n * tan4.truncate().dot(n)).normalize();
        let sign = if m.tangents[t[0] as usize].w < 0.0 {
            -1.0
        } else {
            1.0
        };
        let bit = n.cross(tan) * sign;
        let (want, want_len) = rule(n, h.group == 1, blender_diagonal);
        if n.dot(Vec3::NEG_Z).abs() > 0.95 {
            continue;
        }
        let s = groom.at(uv);
        let grown = (n + (tan * s.comb.x + bit * s.comb.y) * COMB_LAY).normalize();
        angles.push(grown.dot(want).clamp(-1.0, 1.0).acos().to_degrees());
        lengths.push((s.length * look_units / want_len - 1.0).abs());
    }
    assert!(angles.len() > 900, "{} roots checked", angles.len());
    (
        quantile(angles.clone(), 0.5),
        quantile(angles, 0.95),
        quantile(lengths.clone(), 0.5),
        quantile(lengths, 0.95),
    )
}

fn blender_guides_groom_the_fox_as_they_were_combed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fox-guided.glb");
    let maps = dir.path().join("maps");
    let text = groom_fox(
        &guides(),
        "256x256",
        &out,
        &["--export-maps", maps.to_str().unwrap()],
    );
    println!("{text}");
    assert!(text.contains("upAxis"), "the Z-up stage is said: {text}");
    assert!(text.contains("1000 curves bound"), "{text}");
    for m in ["direction", "length", "density"] {
        assert!(maps.join(format!("{m}.png")).is_file(), "{m} map written");
    }
    let (median, p95, len_median, len_p95) = against_the_rule(&out, &guides());
    println!(
        "against Blender's comb: angle median {median:.2}, p95 {p95:.2} degrees; length error \
         median {:.2}%, p95 {:.2}%",
        len_median * 100.0,
        len_p95 * 100.0
    );
    assert!(median < 3.0 && p95 < 8.0, "angles {median} / {p95}");
    assert!(
        len_median < 0.03 && len_p95 < 0.25,
        "lengths {len_median} / {len_p95}"
    );
}

fn exported_hair_reads_back_and_grooms_the_fox_again() {
    let dir = tempfile::tempdir().unwrap();
    let guided = dir.path().join("fox-guided.glb");
    groom_fox(&guides(), "256x256", &guided, &[]);
    for ext in ["usda", "usdc"] {
        let hair = dir.path().join(format!("hair.{ext}"));
        let text = ok(&pelage([
            "render".as_ref(),
            guided.as_os_str(),
            "--size".as_ref(),
            "64x64".as_ref(),
            "--reference-hairs".as_ref(),
            "4000".as_ref(),
            "--out".as_ref(),
            dir.path().join("frame.png").as_os_str(),
            "--export-hair".as_ref(),
            hair.as_os_str(),
        ]));
        assert!(text.contains("as USD BasisCurves"), "{text}");
        let set = pelage_curves::read_usd(&hair, &pelage_curves::ReadOptions::default())
            .unwrap_or_else(|e| panic!("{}: {e}", hair.display()));
        let n = set.hairs.len();
        assert!((3000..=4000).contains(&n), "{n} hairs read back");
        assert!(
            set.hairs
                .iter()
                .all(|h| h.root_uv.is_some() && h.color.is_some())
        );
        assert!(
            set.hairs
                .iter()
                .all(|h| h.widths.len() == h.points.len() && h.widths[0] > 0.0)
        );
        // Grown from the groom at rest, they groom the Fox again as Blender's curves did.
        let again = dir.path().join(format!("again-{ext}.glb"));
        // Each drawn hair leans within the bake's spread: more of them average it out.
        let text = groom_fox(
            &hair,
            "256x256",
            &again,
            &["--guide-density", "coverage", "--guide-neighbours", "16"],
        );
        println!("{text}");
        let (median, p95, len_median, _) = against_the_rule(&again, &guides());
        println!(
            "{ext}: regroomed from pelage's own hair: angle median {median:.2}, p95 {p95:.2} \
             degrees; length error median {:.2}%",
            len_median * 100.0
        );
        // Looser than the maps themselves: the drawn hairs take the direction map per vertex
        // (the Fox has under 2,000), lean within the bake's spread and gather in its clumps
        // (measured: median 6.5, 95th percentile 24 degrees).
        assert!(median < 10.0 && p95 < 30.0, "angles {median} / {p95}");
        assert!(len_median < 0.1, "lengths {len_median}");
    }
}

fn curves_are_drawn_as_the_strands() {
    let dir = tempfile::tempdir().unwrap();
    let guided = dir.path().join("fox-guided.glb");
    groom_fox(&guides(), "128x128", &guided, &[]);
    let frame = |curves: bool, out: &Path| {
        let mut args: Vec<std::ffi::OsString> = vec![
            "render".into(),
            guided.clone().into(),
            "--fur-mode".into(),
            "strands".into(),
            "--size".into(),
            "96x96".into(),
            "--eye".into(),
            "110,95,95".into(),
            "--target".into(),
            "0,42,-5".into(),
            "--no-ground".into(),
            // Every strand (the level of detail would draw a share of them at this size).
            "--lod".into(),
            "off".into(),
            "--out".into(),
            out.into(),
        ];
        if curves {
            args.extend(["--hair-curves".into(), guides().into()]);
        }
        let text = ok(&pelage(args));
        (text, image::open(out).unwrap().to_rgba8())
    };
    let (text, drawn) = frame(true, &dir.path().join("curves.png"));
    assert!(text.contains("1000 curves drawn as strands"), "{text}");
    let (_, grown) = frame(false, &dir.path().join("grown.png"));
    let changed = (drawn.pixels().zip(grown.pixels()))
        .filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > 12))
        .count();
    println!("{changed} pixels differ between the curves and the grown strands");
    assert!(changed > 96 * 96 / 50, "{changed}");
    // On a shape, or with the fur off, it is refused.
    let e = refused(&pelage([
        "render",
        "--mesh",
        "sphere",
        "--fur",
        "sphere",
        "--hair-curves",
        guides().to_str().unwrap(),
        "--out",
        dir.path().join("x.png").to_str().unwrap(),
    ]));
    assert!(e.contains("--hair-curves"), "{e}");
}

fn bad_curve_files_are_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.glb");
    let groom_with = |curves: &Path, extra: &[&str]| {
        let mut args: Vec<std::ffi::OsString> = vec![
            "groom".into(),
            fox().into(),
            "--guides".into(),
            curves.into(),
            "--out".into(),
            out.clone().into(),
        ];
        args.extend(extra.iter().map(Into::into));
        pelage(args)
    };
    // Missing.
    let missing = dir.path().join("nothing.usda");
    let e = refused(&groom_with(&missing, &["--fur", "fox"]));
    assert!(e.contains("nothing.usda"), "{e}");
    // Truncated.
    let bytes = std::fs::read(guides()).unwrap();
    let cut = dir.path().join("cut.usdc");
    std::fs::write(&cut, &bytes[..bytes.len() / 3]).unwrap();
    let e = refused(&groom_with(&cut, &["--fur", "fox"]));
    assert!(e.contains("cut.usdc"), "{e}");
    // Not USD at all.
    let junk = dir.path().join("junk.usda");
    std::fs::write(&junk, "this is not a USD layer {{{").unwrap();
    let e = refused(&groom_with(&junk, &["--fur", "fox"]));
    assert!(e.contains("junk.usda"), "{e}");
    // In centimetres by USD's fallback (no metersPerUnit): every root 100 times too near the
    // origin, far from the surface.
    let cm = dir.path().join("units.usda");
    std::fs::write(
        &cm,
        "#usda 1.0\n(\n    upAxis = \"Y\"\n)\n\ndef BasisCurves \"Hair\"\n{\n    uniform token type = \
         \"linear\"\n    int[] curveVertexCounts = [2, 2]\n    point3f[] points = [(0, 40, 60), \
         (0, 45, 60), (5, 40, 20), (5, 45, 20)]\n}\n",
    )
    .unwrap();
    let e = refused(&groom_with(&cm, &["--fur", "fox"]));
    assert!(
        e.contains("units.usda") && e.contains("metersPerUnit"),
        "{e}"
    );
    assert!(e.contains("of the furry surface"), "{e}");
    // No preset to take the length.
    let e = refused(&groom_with(&guides(), &[]));
    assert!(e.contains("--fur"), "{e}");
    // Alembic is not read.
    let abc = dir.path().join("groom.abc");
    std::fs::write(&abc, b"Ogawa\0\0\0").unwrap();
    let e = refused(&groom_with(&abc, &["--fur", "fox"]));
    assert!(e.contains("groom.abc"), "{e}");
    // Files on which openusd 0.6 panics (caught) or asks for 65 TB and aborts (the reader runs
    // in a child process, so the command says so and names the file): fuzzing's finds.
    let data = pelage_test::workspace_root().join("crates/pelage-curves/tests/data");
    for (file, said) in [
        ("openusd_panic_paths.usdc", "panicked"),
        ("openusd_huge_alloc.usdc", "died on this file"),
    ] {
        let e = refused(&groom_with(&data.join(file), &["--fur", "fox"]));
        assert!(e.contains(file) && e.contains(said), "{e}");
    }
    // A bad option.
    let e = refused(&groom_with(
        &guides(),
        &["--fur", "fox", "--max-root-distance=-1"],
    ));
    assert!(e.contains("--max-root-distance"), "{e}");
    assert!(!out.exists(), "nothing written");
}
