//! The fuzz target's seeds (fuzz/seeds/usd_curves) are real grooms: each reads.

use pelage_curves::{ReadOptions, read_usd};

#[test]
fn every_seed_reads() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds/usd_curves");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let set = read_usd(&path, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            set.hairs.len() >= 2,
            "{}: {} hairs",
            path.display(),
            set.hairs.len()
        );
        n += 1;
    }
    assert!(n >= 2, "seeds in {}", dir.display());
}
