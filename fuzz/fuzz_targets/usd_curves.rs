//! USD hair curves from arbitrary bytes (text, binary crate or zip package, told by content):
//! `pelage_curves::read_usd_bytes` may refuse them with an error, never panic, hang or allocate
//! without bound. openusd panics are caught inside the reader and become an error, but
//! libFuzzer's panic hook aborts first, so a panic in openusd is reported here as a crash too.
//! What it returns holds together: a width per polyline point, every point finite.
//!
//! openusd 0.6's `.usdc` reader allocates by counts in the file (see pelage-curves' crate
//! documentation), so mutated crate files hit an allocation-size crash within seconds; to fuzz
//! past it, run with `-fork=1 -ignore_crashes=1 -malloc_limit_mb=1024` and sort the artifacts.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pelage_curves::{ReadOptions, read_usd_bytes};

fuzz_target!(|data: &[u8]| {
    let opts = ReadOptions {
        max_points: 1_000_000,
        max_points_per_curve: 10_000,
        ..ReadOptions::default()
    };
    if let Ok(set) = read_usd_bytes(data, "fuzz.usd", &opts) {
        assert!(!set.prims.is_empty());
        for hair in &set.hairs {
            assert!(hair.points.len() >= 2);
            assert_eq!(hair.points.len(), hair.widths.len());
            assert!(hair.points.iter().all(|p| p.is_finite()));
            assert!(hair.widths.iter().all(|w| w.is_finite() && *w >= 0.0));
        }
    }
});
