//! A fur preset (`bake` + `[params]` + `[look]`, or a bare FurParams file) from arbitrary TOML
//! text: resolving it must not panic, and an accepted preset written back with `to_toml` must
//! resolve to the same parameters and look.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pelage_asset::fur_preset::{parse, to_toml};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // Built-in bakes only: no file is read relative to anything.
    if let Ok(p) = parse(text, "fuzz.toml", None) {
        let written = to_toml(&p.params, &p.look).expect("an accepted preset can be written");
        let again = parse(&written, "again.toml", None)
            .unwrap_or_else(|e| panic!("a written preset does not read back: {e}"));
        assert_eq!((again.params, again.look), (p.params, p.look));
    }
});
