//! The example runs, and its fur shows: the furry image covers more of the frame than the bare
//! sphere (hair stands out past the silhouette) and differs from it inside the silhouette too.

use std::process::Command;

fn render(dir: &std::path::Path, name: &str, extra: &[&str]) -> image::RgbaImage {
    let out = dir.join(name);
    let o = Command::new(env!("CARGO_BIN_EXE_fur-in-your-pass"))
        .arg(&out)
        .args(extra)
        .output()
        .expect("the example runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    image::open(&out).expect("a PNG").to_rgba8()
}

#[test]
fn the_example_draws_fur_into_its_own_pass() {
    let dir = tempfile::tempdir().unwrap();
    let bare = render(dir.path(), "bare.png", &["--no-fur"]);
    let furry = render(dir.path(), "furry.png", &[]);
    // Pixels that are not the background (the corner's colour).
    let lit = |img: &image::RgbaImage| {
        let bg = *img.get_pixel(0, 0);
        let off = |p: &image::Rgba<u8>| (0..3).map(|c| p[c].abs_diff(bg[c]) as u32).sum::<u32>();
        img.pixels().filter(|p| off(p) > 24).count()
    };
    assert!(
        lit(&furry) > lit(&bare) * 11 / 10,
        "fur should stand out past the sphere: {} vs {} pixels",
        lit(&furry),
        lit(&bare)
    );
    let changed = (bare.pixels().zip(furry.pixels()))
        .filter(|(a, b)| a[0].abs_diff(b[0]) > 10)
        .count();
    assert!(changed > (256 * 256) / 10, "{changed} pixels changed");
}

/// Runs the example with `extra` and returns its image and what it printed.
fn run(dir: &std::path::Path, name: &str, extra: &[&str]) -> (image::RgbaImage, String) {
    let out = dir.join(name);
    let o = Command::new(env!("CARGO_BIN_EXE_fur-in-your-pass"))
        .arg(&out)
        .args(extra)
        .output()
        .expect("the example runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(&out).expect("a PNG").to_rgba8();
    (img, String::from_utf8_lossy(&o.stdout).into_owned())
}

/// Pixels whose red differs by more than 10 between two images.
fn changed(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
    (a.pixels().zip(b.pixels()))
        .filter(|(a, b)| a[0].abs_diff(b[0]) > 10)
        .count()
}

#[test]
fn every_technique_draws_through_the_four_phases() {
    let dir = tempfile::tempdir().unwrap();
    let count = |key: &str, said: &str| -> u64 {
        let before = said.split(key).next().unwrap_or("");
        before
            .rsplit(|c: char| !c.is_ascii_digit())
            .find(|w| !w.is_empty())
            .and_then(|w| w.parse().ok())
            .unwrap_or(0)
    };
    // Shells: several (as many as the level of detail draws at this size), no strands.
    let (shells, said) = run(dir.path(), "shells.png", &["--technique", "shells"]);
    assert!(count(" shells", &said) > 1, "{said}");
    assert_eq!(count(" strands", &said), 0, "{said}");
    // Strands: single hairs drawn (their geometry is a pre-pass), the picture changes.
    let (strands, said) = run(dir.path(), "strands.png", &["--technique", "strands"]);
    assert!(count(" strands", &said) > 0, "{said}");
    assert!(
        changed(&shells, &strands) > 200,
        "strands changed too little"
    );
    // The ray march: one layer a fur instead of 16 shells (its exits are a pre-pass).
    let (march, said) = run(dir.path(), "march.png", &["--technique", "raymarch"]);
    assert_eq!(count(" shells", &said), 1, "{said}");
    assert!(
        changed(&shells, &march) > 200,
        "the ray march changed too little"
    );
    // Shadows from the host's own map: the far side of the coat darkens.
    let (shadowed, said) = run(dir.path(), "shadowed.png", &["--shadows"]);
    assert!(said.contains("shadows"), "{said}");
    let mean = |img: &image::RgbaImage| img.pixels().map(|p| p[0] as f64).sum::<f64>();
    assert!(
        mean(&shadowed) < mean(&shells) * 0.98,
        "the shadowed coat should be darker: {} vs {}",
        mean(&shadowed),
        mean(&shells)
    );
    // A technique the example does not know is refused by name.
    let o = Command::new(env!("CARGO_BIN_EXE_fur-in-your-pass"))
        .arg(dir.path().join("x.png"))
        .args(["--technique", "felt"])
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("felt"));
}

#[test]
fn a_host_with_reversed_depth_gets_the_same_fur() {
    // The host clears its depth to 0 and tests with Greater (1 near, 0 far); the fur, told so by
    // TargetFormat::reversed_depth, draws the same picture for every technique (within the
    // depth buffer's rounding, which now favours other distances).
    let dir = tempfile::tempdir().unwrap();
    for technique in ["shells", "strands", "raymarch"] {
        let (plain, _) = run(dir.path(), "plain.png", &["--technique", technique]);
        let (reversed, _) = run(
            dir.path(),
            "reversed.png",
            &["--technique", technique, "--reversed-depth"],
        );
        let (bare, _) = run(dir.path(), "bare.png", &["--no-fur", "--reversed-depth"]);
        let differ = changed(&plain, &reversed);
        println!("{technique}: {differ} pixels differ with reversed depth");
        assert!(
            differ < 256 * 256 / 200,
            "{technique}: {differ} pixels differ"
        );
        // And the fur is drawn at all (a fur that failed every depth test would equal bare).
        assert!(
            changed(&bare, &reversed) > 256 * 256 / 10,
            "{technique}: no fur"
        );
    }
}
