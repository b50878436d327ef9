//! The built-in presets, TOML files in `crates/pelage-core/presets/` embedded in the binary so
//! `pelage bake NAME` works without the source tree.

/// (name, TOML text) of every built-in preset.
pub const BUILTIN: &[(&str, &str)] = &[
    ("underfur", include_str!("../../presets/underfur.toml")),
    ("guard", include_str!("../../presets/guard.toml")),
    ("curly", include_str!("../../presets/curly.toml")),
    ("wolfman", include_str!("../../presets/wolfman.toml")),
];

/// The TOML text of the built-in preset `name`.
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Names of the built-in presets, in listing order.
pub fn builtin_names() -> impl Iterator<Item = &'static str> {
    BUILTIN.iter().map(|(n, _)| *n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fur::FurParams;

    #[test]
    fn every_builtin_parses_and_validates() {
        assert!(BUILTIN.len() >= 4);
        for (name, text) in BUILTIN {
            let p = FurParams::from_toml_str(text).unwrap_or_else(|e| panic!("preset {name}: {e}"));
            assert_eq!(
                FurParams::from_toml_str(&p.to_toml_string()).unwrap(),
                p,
                "preset {name}"
            );
        }
        let wolf = FurParams::from_toml_str(builtin("wolfman").unwrap()).unwrap();
        assert_eq!((wolf.slices, wolf.width, wolf.height), (8, 256, 256));
        assert!(builtin("nope").is_none());
    }
}
