//! glTF import of arbitrary bytes, as given (GLB or JSON) and wrapped as the JSON chunk of a
//! GLB, then every clip posed at a few times; and the `PELAGE_fur` reader (groom maps and fur
//! preset carried by the file) over the same bytes, then writing the fur it read back into
//! them. Either may refuse the bytes; neither may panic, hang or allocate without bound, and a
//! caught panic inside a dependency is a finding too.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pelage_asset::gltf::{ImportOptions, Problem, import_slice};
use std::path::PathBuf;

fn options() -> ImportOptions {
    ImportOptions {
        max_image_side: 1024,
        ..Default::default()
    }
}

/// An empty folder: relative URIs resolve to nothing.
fn base() -> PathBuf {
    let dir = std::env::temp_dir().join("pelage-fuzz-empty");
    let _ = std::fs::create_dir_all(&dir);
    dir
}

fn glb_of(json: &[u8]) -> Vec<u8> {
    let mut chunk = json.to_vec();
    while chunk.len() % 4 != 0 {
        chunk.push(b' ');
    }
    let mut out = Vec::with_capacity(chunk.len() + 20);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&((chunk.len() + 20) as u32).to_le_bytes());
    out.extend_from_slice(&(chunk.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&chunk);
    out
}

fn run(bytes: &[u8]) {
    if let Ok(Some(fur)) = pelage_asset::fur_extension::read_carried_slice(bytes, &base(), "fuzz")
    {
        let _ = pelage_asset::fur_extension::with_fur(bytes, &fur);
    }
    match import_slice(bytes, &base(), &options()) {
        Ok(model) => {
            let nodes = model.drawn_nodes();
            for clip in (0..model.clips.len()).map(Some).take(4).chain([None]) {
                for t in [0.0, 0.37, 1e6] {
                    let pose = model.pose(clip, t);
                    let mats = model.evaluate(&pose);
                    for &n in nodes.iter().take(16) {
                        let _ = model.pose_node(n, &mats);
                    }
                }
            }
        }
        Err(Problem::Panicked { message }) => panic!("import panicked inside: {message}"),
        Err(_) => {}
    }
}

fuzz_target!(|data: &[u8]| {
    run(data);
    if !data.starts_with(b"glTF") {
        run(&glb_of(data));
    }
});
