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
