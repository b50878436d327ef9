//! `FurParams` from arbitrary TOML text: parsing and validation must not panic, and accepted
//! parameters must survive a round trip through `to_toml_string` unchanged.
#![no_main]

use libfuzzer_sys::fuzz_target;
use pelage_core::fur::FurParams;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(params) = FurParams::from_toml_str(text) {
        let again = FurParams::from_toml_str(&params.to_toml_string())
            .unwrap_or_else(|e| panic!("written parameters do not read back: {e}"));
        assert_eq!(again, params, "round trip changed the parameters");
    }
});
