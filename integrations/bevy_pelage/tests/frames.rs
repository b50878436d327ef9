//! The example's headless frames on this machine's adapter (lavapipe here): the Fox with the
//! `Fur` component differs from the Fox without it where the fur is (around the body and at its
//! outline), and is not an empty frame.

#[allow(dead_code)]
#[path = "../examples/fox.rs"]
mod fox;

fn frame(dir: &std::path::Path, fur: bool) -> image::RgbaImage {
    let mut args: Vec<String> = [
        "--out",
        dir.to_str().unwrap(),
        "--frames",
        "1",
        "--size",
        "128x128",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    if !fur {
        args.push("--no-fur".into());
    }
    let options = fox::options(&args).expect("the shared Fox (PELAGE_GLTF_ASSETS)");
    let exit = fox::run(options);
    assert!(exit.is_success(), "{exit:?}");
    image::open(dir.join("frame-000.png")).unwrap().to_rgba8()
}

#[test]
fn the_fur_component_adds_fur_to_the_frame() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("bare"), dir.path().join("furry"));
    let bare = frame(&a, false);
    let furry = frame(&b, true);
    // Not an empty frame: the ground and the sky differ.
    let luma = |p: &image::Rgba<u8>| p[0] as u32 + p[1] as u32 + p[2] as u32;
    let (top, bottom) = (luma(bare.get_pixel(64, 2)), luma(bare.get_pixel(64, 125)));
    assert!(top.abs_diff(bottom) > 30, "sky {top}, ground {bottom}");
    let changed = (bare.pixels().zip(furry.pixels()))
        .filter(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > 12))
        .count();
    println!("{changed} of {} pixels changed by the fur", 128 * 128);
    // The Fox covers about a tenth of the frame; its fur changes a good part of that.
    assert!(changed > 128 * 128 / 40, "{changed} pixels changed");
    // Far from the Fox (the corners) nothing changes.
    for (x, y) in [(2, 2), (125, 2), (2, 125), (125, 125)] {
        let (p, q) = (bare.get_pixel(x, y), furry.get_pixel(x, y));
        assert!(
            (0..3).all(|c| p[c].abs_diff(q[c]) <= 2),
            "({x}, {y}): {p:?} {q:?}"
        );
    }
}
