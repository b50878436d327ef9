//! The check `pelage render --frames` makes of a frame already in its folder before keeping it
//! (`pelage_asset::output::decode_png`: the whole image decoded, its text chunks read) over
//! arbitrary bytes, and a frame written with text chunks read back as written. It may refuse
//! the bytes; it may not panic, hang or allocate past the pixel limit.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pelage_asset::output::{decode_png, encode_png_rgba8_with_text};
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let _ = decode_png(data, 1 << 20);
    // A small frame of these bytes (as pixels and as text) reads back as written.
    let (w, h) = (3u32, 2u32);
    let mut rgba = data.iter().copied().cycle().take(24).collect::<Vec<u8>>();
    rgba.resize(24, 0);
    let text: String = data.iter().take(64).map(|&b| (b % 95 + 32) as char).collect();
    let bytes = encode_png_rgba8_with_text(Path::new("fuzz.png"), w, h, &rgba, &[("pelage:x", &text)])
        .expect("a 3x2 frame encodes");
    let back = decode_png(&bytes, 1 << 20).expect("its own frame decodes");
    assert_eq!((back.width, back.height), (w, h));
    assert_eq!(back.rgba, rgba);
    assert_eq!(back.text, [("pelage:x".to_string(), text)]);
});
