//! The viewer's session script (`pelage view --script FILE`) from arbitrary TOML text: parsing
//! and checking the steps must not panic; a refused script says why.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(why) = pelage::commands::view::script::parse(text) {
        assert!(!why.is_empty(), "a refused script must say why");
    }
});
