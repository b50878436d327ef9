//! `pelage groom` as a user runs it on the Khronos Fox (read from the shared sample models,
//! never copied): a density map with a bald patch and brush strokes go into a new .glb as its
//! PELAGE_fur extension, which pelage's importer, `pelage info` and the Khronos validator read
//! back; bad maps, a broken extension and an output that is the input are refused naming the
//! file and the problem. `pelage render` of the groomed file grows the fur it carries (needs an
//! adapter: run by `pelage_test::harness`, `harness = false`).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use image::ImageEncoder;
use pelage_asset::fur_extension::read_carried;
use pelage_core::groom::MapKind;

fn main() -> std::process::ExitCode {
    pelage_test::harness::run(
        || pelage_test::harness::cli_probe(env!("CARGO_BIN_EXE_pelage")),
        &[
            pelage_test::tests!(Adapter:
                render_grows_the_fur_the_file_carries,
                an_exported_creature_carries_its_fur_and_a_groom_uv_set,
            ),
            pelage_test::tests!(Nothing:
                a_density_map_goes_in_and_info_reads_it_back,
                strokes_paint_where_the_named_joints_are,
                grooming_again_starts_from_the_carried_groom,
                bad_maps_are_refused_naming_the_file,
                the_output_is_never_the_input,
                a_broken_extension_is_refused_naming_the_field,
                bad_strokes_are_refused_naming_the_stroke,
            ),
        ],
    )
}

fn fox() -> PathBuf {
    pelage_test::gltf_assets().join("Fox/Fox.glb")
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
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn failed(o: &Output) -> String {
    assert!(
        !o.status.success(),
        "succeeded: {}",
        String::from_utf8_lossy(&o.stdout)
    );
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A `size` x `size` gray PNG, 255 but for 0 in the square `patch` (x0..x1, y0..y1).
fn gray_png(path: &Path, size: u32, patch: (u32, u32, u32, u32)) {
    let (x0, x1, y0, y1) = patch;
    let px: Vec<u8> = (0..size * size)
        .map(|i| {
            let (x, y) = (i % size, i / size);
            if (x0..x1).contains(&x) && (y0..y1).contains(&y) {
                0
            } else {
                255
            }
        })
        .collect();
    let f = std::fs::File::create(path).unwrap();
    image::codecs::png::PngEncoder::new(f)
        .write_image(&px, size, size, image::ExtendedColorType::L8)
        .unwrap();
}

/// Grooms the Fox with a 64x64 density map bald in x, y 8..24 and the fox preset into `out`.
fn groomed_fox(dir: &Path, out: &Path, extra: &[&str]) -> String {
    let map = dir.join("density.png");
    gray_png(&map, 64, (8, 24, 8, 24));
    let mut args: Vec<std::ffi::OsString> = vec!["groom".into(), fox().into()];
    args.extend([
        "--out".into(),
        out.into(),
        "--density-map".into(),
        map.into(),
    ]);
    args.extend(["--fur".into(), "fox".into()]);
    args.extend(extra.iter().map(Into::into));
    ok(&pelage(args))
}

fn a_density_map_goes_in_and_info_reads_it_back() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fox.glb");
    let before = std::fs::read(fox()).unwrap();
    let maps = dir.path().join("maps");
    let said = groomed_fox(dir.path(), &out, &["--export-maps", maps.to_str().unwrap()]);
    assert!(said.contains("density 64x64"), "{said}");
    assert_eq!(std::fs::read(fox()).unwrap(), before, "the input changed");
    // The map is carried texel for texel: bald inside the patch, full outside.
    let fur = read_carried(&out).unwrap().expect("carries fur");
    let d = fur.groom.density.as_ref().unwrap();
    assert_eq!((d.width, d.height), (64, 64));
    let r = |x: u32, y: u32| d.texels[((y * 64 + x) * 4) as usize];
    assert_eq!((r(8, 8), r(23, 23), r(7, 8), r(24, 30)), (0, 0, 255, 255));
    assert!(fur.groom.length.is_none() && fur.groom.direction.is_none());
    let preset = fur.preset.unwrap();
    assert_eq!(
        preset.look,
        pelage_asset::fur_preset::load("fox").unwrap().look
    );
    // The exported PNG is the same map.
    let exported = pelage_asset::groom_maps::read_map(&maps.join("density.png"), MapKind::Density);
    assert_eq!(&exported.unwrap(), d);
    // The model is the Fox still.
    let a = pelage_asset::gltf::import(&fox(), &Default::default()).unwrap();
    let b = pelage_asset::gltf::import(&out, &Default::default()).unwrap();
    assert_eq!(a.triangle_count(), b.triangle_count());
    assert_eq!(a.clips.len(), b.clips.len());
    assert_eq!(
        a.meshes[0].primitives[0].mesh,
        b.meshes[0].primitives[0].mesh
    );
    // `pelage info` reports it; the plain Fox carries nothing.
    let v: serde_json::Value = serde_json::from_str(&ok(&pelage([
        "info".as_ref(),
        "--json".as_ref(),
        out.as_os_str(),
    ])))
    .unwrap();
    assert_eq!(v["fur"]["maps"][0]["map"], "density");
    assert_eq!(v["fur"]["maps"][0]["width"], 64);
    assert_eq!(v["fur"]["maps"].as_array().unwrap().len(), 1);
    assert_eq!(v["fur"]["length_max"], 2.0);
    assert!(v["fur"]["preset"]["name"].as_str().unwrap().contains("fox"));
    let text = ok(&pelage(["info".as_ref(), out.as_os_str()]));
    assert!(text.contains("groom maps [density 64x64]"), "{text}");
    let plain = ok(&pelage(["info".as_ref(), fox().as_os_str()]));
    assert!(plain.contains("fur        none carried"), "{plain}");
    // Every glTF reader opens it: the Khronos validator finds no error and no warning.
    pelage_test::assert_valid_gltf(&out);
}

/// The rest-pose world position of the Fox's node `name`.
fn joint(model: &pelage_core::model::Model, name: &str) -> glam::Vec3 {
    let k = (model.hierarchy.nodes().iter())
        .position(|n| n.name.as_deref() == Some(name))
        .unwrap();
    model.evaluate(&model.pose(None, 0.0)).world[k]
        .w_axis
        .truncate()
}

fn strokes_paint_where_the_named_joints_are() {
    let dir = tempfile::tempdir().unwrap();
    let strokes = dir.path().join("strokes.toml");
    std::fs::write(
        &strokes,
        "[[stroke]]\nbrush = \"density\"\nvalue = 0.0\nat = [\"b_Head_05\"]\nradius = 0.08\n\
         falloff = \"constant\"\n\n[[stroke]]\nbrush = \"comb\"\n\
         at = [\"b_Spine01_02\", \"b_Tail01_012\"]\nradius = 0.1\n",
    )
    .unwrap();
    let out = dir.path().join("fox.glb");
    let o = pelage([
        "groom".as_ref(),
        fox().as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--strokes".as_ref(),
        strokes.as_os_str(),
        "--map-size".as_ref(),
        "96x96".as_ref(),
    ]);
    let said = ok(&o);
    assert!(said.contains("2 stroke(s)"), "{said}");
    let fur = read_carried(&out).unwrap().unwrap();
    assert!(fur.preset.is_none());
    let density = fur.groom.density.as_ref().unwrap();
    assert_eq!((density.width, density.height), (96, 96));
    // Near the head joint the fur is gone, far from it (the tail's tip) it is all there.
    let model = pelage_asset::gltf::import(&fox(), &Default::default()).unwrap();
    let mesh = &model.meshes[0].primitives[0].mesh;
    let posed = &model.pose_node(
        model.drawn_nodes()[0],
        &model.evaluate(&model.pose(None, 0.0)),
    )[0];
    let nearest = |p: glam::Vec3| {
        (0..posed.positions.len())
            .min_by(|&a, &b| {
                let (da, db) = (
                    posed.positions[a].distance(p),
                    posed.positions[b].distance(p),
                );
                da.total_cmp(&db)
            })
            .unwrap()
    };
    let head = nearest(joint(&model, "b_Head_05"));
    let tail = nearest(joint(&model, "b_Tail03_014"));
    assert!(fur.groom.at(mesh.uvs[head]).density < 0.05);
    assert_eq!(fur.groom.at(mesh.uvs[tail]).density, 1.0);
    // The comb laid the back's fur: the direction map is not neutral everywhere.
    let dir_map = fur.groom.direction.as_ref().unwrap();
    let combed = (dir_map.texels.chunks_exact(4))
        .filter(|t| t[0].abs_diff(128) > 40 || t[1].abs_diff(128) > 40)
        .count();
    assert!(combed > 50, "{combed} combed texels");
}

fn grooming_again_starts_from_the_carried_groom() {
    let dir = tempfile::tempdir().unwrap();
    let once = dir.path().join("once.glb");
    groomed_fox(dir.path(), &once, &[]);
    let clump = dir.path().join("clump.png");
    gray_png(&clump, 16, (0, 8, 0, 16));
    let twice = dir.path().join("twice.glb");
    let o = pelage([
        "groom".as_ref(),
        once.as_os_str(),
        "--out".as_ref(),
        twice.as_os_str(),
        "--clump-map".as_ref(),
        clump.as_os_str(),
    ]);
    ok(&o);
    let a = read_carried(&once).unwrap().unwrap();
    let b = read_carried(&twice).unwrap().unwrap();
    // The density map and the preset stay; the clump map is resampled to the groom's size.
    assert_eq!(a.groom.density, b.groom.density);
    assert_eq!(a.preset, b.preset);
    let c = b.groom.clump.as_ref().unwrap();
    assert_eq!((c.width, c.height), (64, 64));
    // (Bilinear and repeating, as the GPU samples: the edges blend with the other side.)
    let at = |x: usize, y: usize| c.texels[(y * 64 + x) * 4];
    assert_eq!((at(16, 10), at(48, 10)), (0, 255));
    // The replaced extension's images are dropped, not piled up.
    let size = |p: &Path| std::fs::metadata(p).unwrap().len();
    let thrice = dir.path().join("thrice.glb");
    let o = pelage([
        "groom".as_ref(),
        twice.as_os_str(),
        "--out".as_ref(),
        thrice.as_os_str(),
    ]);
    ok(&o);
    assert_eq!(
        std::fs::read(&thrice).unwrap(),
        std::fs::read(&twice).unwrap()
    );
    assert!(size(&twice) < size(&once) + 4096);
    pelage_test::assert_valid_gltf(&twice);
}

fn groom_with(args: &[&std::ffi::OsStr]) -> Output {
    let mut a: Vec<&std::ffi::OsStr> = vec!["groom".as_ref()];
    a.extend_from_slice(args);
    pelage(a)
}

fn bad_maps_are_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.glb");
    let gray = dir.path().join("comb.png");
    gray_png(&gray, 8, (0, 0, 0, 0));
    let e = failed(&groom_with(&[
        fox().as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--direction-map".as_ref(),
        gray.as_os_str(),
    ]));
    assert!(
        e.contains("comb.png") && e.contains("direction") && e.contains("1 channel (gray)"),
        "{e}"
    );
    let e = failed(&groom_with(&[
        fox().as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--color-map".as_ref(),
        gray.as_os_str(),
    ]));
    assert!(e.contains("comb.png") && e.contains("color"), "{e}");
    let text = dir.path().join("density.png");
    std::fs::write(&text, "this is not an image").unwrap();
    let e = failed(&groom_with(&[
        fox().as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--density-map".as_ref(),
        text.as_os_str(),
    ]));
    assert!(e.contains("density.png") && e.contains("not a PNG"), "{e}");
    assert!(!e.contains("panicked"), "{e}");
    assert!(!out.exists());
}

fn the_output_is_never_the_input() {
    let dir = tempfile::tempdir().unwrap();
    let once = dir.path().join("fox.glb");
    groomed_fox(dir.path(), &once, &[]);
    let before = std::fs::read(&once).unwrap();
    let same = dir.path().join(".").join("fox.glb");
    let e = failed(&groom_with(&[
        once.as_os_str(),
        "--out".as_ref(),
        same.as_os_str(),
    ]));
    assert!(
        e.contains("fox.glb") && e.contains("never overwritten"),
        "{e}"
    );
    assert_eq!(std::fs::read(&once).unwrap(), before);
}

/// `glb` with its JSON chunk changed by `f`.
fn edit_glb(glb: &[u8], f: impl FnOnce(&mut serde_json::Value)) -> Vec<u8> {
    let jl = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    let mut doc: serde_json::Value = serde_json::from_slice(&glb[20..20 + jl]).unwrap();
    f(&mut doc);
    let mut json = serde_json::to_vec(&doc).unwrap();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let rest = &glb[20 + jl..];
    let mut out = b"glTF".to_vec();
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&((20 + json.len() + rest.len()) as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(rest);
    out
}

fn a_broken_extension_is_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let good = dir.path().join("good.glb");
    groomed_fox(dir.path(), &good, &[]);
    let broken = dir.path().join("broken.glb");
    let bytes = edit_glb(&std::fs::read(&good).unwrap(), |d| {
        d["extensions"]["PELAGE_fur"]["groom"]["density"]["image"] = serde_json::json!(7);
    });
    std::fs::write(&broken, bytes).unwrap();
    let out = dir.path().join("out.glb");
    let expected =
        "broken.glb: extensions.PELAGE_fur.groom.density.image: 7 is out of range (2 images)";
    let e = failed(&groom_with(&[
        broken.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]));
    assert!(e.contains(expected), "{e}");
    assert!(!out.exists());
    let e = failed(&pelage(["info".as_ref(), broken.as_os_str()]));
    assert!(e.contains(expected), "{e}");
    // A wrong-typed lengthMax too.
    let bytes = edit_glb(&std::fs::read(&good).unwrap(), |d| {
        d["extensions"]["PELAGE_fur"]["groom"]["lengthMax"] = serde_json::json!("long");
    });
    std::fs::write(&broken, bytes).unwrap();
    let e = failed(&pelage(["info".as_ref(), broken.as_os_str()]));
    assert!(
        e.contains("broken.glb: extensions.PELAGE_fur.groom.lengthMax: \"long\" is a string"),
        "{e}"
    );
    assert!(!e.contains("panicked"), "{e}");
}

fn bad_strokes_are_refused_naming_the_stroke() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.glb");
    let strokes = dir.path().join("s.toml");
    for (text, expected) in [
        (
            "[[stroke]]\nbrush = \"comb\"\nat = [\"b_Head_05\"]\n",
            "stroke 1: a comb needs two or more points",
        ),
        (
            "[[stroke]]\nbrush = \"density\"\nvalue = 0.5\nat = [\"nobody\"]\n",
            "stroke 1: no node named \"nobody\"",
        ),
        (
            "[[stroke]]\nbrush = \"density\"\nvalue = 0.5\npoints = [[0, 0, 0]]\n\n\
             [[stroke]]\nbrush = \"density\"\nvalue = 3.0\npoints = [[0, 0, 0]]\n",
            "stroke 2: value 3 is out of range 0..=1",
        ),
        (
            "[[stroke]]\nbrush = \"paint\"\npoints = [[0, 0, 0]]\n",
            "stroke 1: unknown brush \"paint\"",
        ),
        ("[[stroke]]\nbrush = 4\n", "not a strokes file"),
    ] {
        std::fs::write(&strokes, text).unwrap();
        let e = failed(&groom_with(&[
            fox().as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
            "--strokes".as_ref(),
            strokes.as_os_str(),
        ]));
        assert!(
            e.contains("s.toml") && e.contains(expected),
            "{expected}: {e}"
        );
        assert!(!out.exists());
    }
}

/// `pelage render ASSET --size 64x64 --fur-mode shells --no-ground --out OUT EXTRA`, which must
/// succeed: what it printed.
fn render_small(asset: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args: Vec<std::ffi::OsString> = vec!["render".into(), asset.into()];
    for a in [
        "--size",
        "64x64",
        "--fur-mode",
        "shells",
        "--no-ground",
        "--out",
    ] {
        args.push(a.into());
    }
    args.push(out.into());
    args.extend(extra.iter().map(Into::into));
    ok(&pelage(args))
}

/// `pelage render` of a file that carries fur grows it without --fur; the plain Fox grows none.
fn render_grows_the_fur_the_file_carries() {
    let dir = tempfile::tempdir().unwrap();
    let groomed = dir.path().join("fox.glb");
    groomed_fox(dir.path(), &groomed, &[]);
    let render =
        |asset: &Path, extra: &[&str]| render_small(asset, &dir.path().join("frame.png"), extra);
    let shells = |said: &str| -> u32 {
        let (before, _) = said.split_once(" shells").expect("says its shells");
        before.rsplit(' ').next().unwrap().parse().unwrap()
    };
    let carried = render(&groomed, &[]);
    assert!(shells(&carried) > 0, "{carried}");
    let plain = render(&fox(), &[]);
    assert_eq!(shells(&plain), 0, "{plain}");
    // --fur wins over the carried preset: every one of its shells is drawn (no level of detail).
    let flag = render(&groomed, &["--fur", "sphere", "--lod", "off"]);
    let sphere = pelage_asset::fur_preset::load("sphere").unwrap();
    assert_eq!(shells(&flag), sphere.look.shells, "{flag}");
    let no_fur = render(&groomed, &["--no-fur"]);
    assert_eq!(shells(&no_fur), 0, "{no_fur}");
}

/// `pelage export-creature` writes the wolf as a user's groomed character: `pelage render` of
/// it with no --fur draws exactly what `--fur wolf` draws (its preset carried, its coat per
/// vertex), `--fur none` carries nothing, and a stroke painted in its groom UV set (TEXCOORD_1)
/// on one foreleg leaves the other alone, which set 0 (overlapping charts) cannot.
fn an_exported_creature_carries_its_fur_and_a_groom_uv_set() {
    let dir = tempfile::tempdir().unwrap();
    let (wolf, bare) = (dir.path().join("wolf.glb"), dir.path().join("bare.glb"));
    ok(&pelage([
        "export-creature".as_ref(),
        wolf.as_os_str(),
        "--detail".as_ref(),
        "0.4".as_ref(),
    ]));
    ok(&pelage([
        "export-creature".as_ref(),
        bare.as_os_str(),
        "--detail".as_ref(),
        "0.4".as_ref(),
        "--fur".as_ref(),
        "none".as_ref(),
    ]));
    let info = ok(&pelage(["info".as_ref(), wolf.as_os_str()]));
    assert!(
        info.contains("in TEXCOORD_1") && info.contains("`wolf`"),
        "{info}"
    );
    assert!(read_carried(&bare).unwrap().is_none());
    let render = |asset: &Path, name: &str, extra: &[&str]| -> Vec<u8> {
        let out = dir.path().join(name);
        render_small(asset, &out, extra);
        std::fs::read(out).unwrap()
    };
    let carried = render(&wolf, "carried.png", &[]);
    let flag = render(&bare, "flag.png", &["--fur", "wolf"]);
    let none = render(&bare, "none.png", &[]);
    assert!(
        carried == flag,
        "the carried preset draws other fur than --fur wolf"
    );
    assert!(carried != none, "the carried fur drew nothing");
    // One stroke on the left foreleg (the creature's +x side), in each UV set.
    let strokes = dir.path().join("leg.toml");
    std::fs::write(
        &strokes,
        "[[stroke]]\nbrush = \"density\"\nvalue = 0.0\nat = [\"hand_L\"]\nradius = 0.08\n",
    )
    .unwrap();
    let painted = |set: &str| -> (usize, usize, String) {
        let out = dir.path().join(format!("groomed{set}.glb"));
        let run = pelage([
            "groom".as_ref(),
            wolf.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
            "--strokes".as_ref(),
            strokes.as_os_str(),
            "--tex-coord".as_ref(),
            set.as_ref(),
            "--map-size".as_ref(),
            "512x512".as_ref(),
        ]);
        ok(&run);
        let groom = read_carried(&out).unwrap().unwrap().groom;
        assert_eq!(groom.tex_coord.to_string(), set);
        let model = pelage_asset::gltf::import(&out, &Default::default()).unwrap();
        let mesh = &model.meshes[0].primitives[0].mesh;
        // Bald vertices (density under a half) on each side of the body.
        let (mut left, mut right) = (0, 0);
        for (p, uv) in mesh.positions.iter().zip(groom.uvs(mesh)) {
            if groom.at(*uv).density < 0.5 {
                if p.x > 0.0 { left += 1 } else { right += 1 }
            }
        }
        (
            left,
            right,
            String::from_utf8_lossy(&run.stderr).into_owned(),
        )
    };
    let (l1, r1, said1) = painted("1");
    println!("bald vertices left/right in set 1: {l1}/{r1}");
    assert!(l1 > 3 && r1 == 0, "set 1: {l1} left, {r1} right");
    assert!(!said1.contains("covered twice"), "{said1}");
    // Set 0's charts (metres along each part, for the tiling fur) overlap: said so.
    let (_, _, said0) = painted("0");
    assert!(
        said0.contains("covered twice or more") && said0.contains("--tex-coord 1"),
        "{said0}"
    );
}
