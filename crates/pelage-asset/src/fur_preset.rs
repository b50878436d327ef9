//! Fur presets: which baked volume to use and how to draw it.
//!
//! A spec (`pelage render --fur SPEC`) is a fur preset file, a bare FurParams TOML file (as
//! `pelage bake` reads), the name of a built-in fur preset ([`builtin`]: `wolf`, `fox`,
//! `sphere`, embedded in the binary so they work from any directory), or the name of a built-in
//! bake preset (`pelage_core::fur::presets`: `underfur`, `guard`, ...). A preset file ties a
//! bake to a look:
//!
//! ```toml
//! bake = "guard"        # a built-in bake preset, or a FurParams file relative to this one
//! [params]              # optional: FurParams fields overriding the bake preset
//! seed = 7
//! [look]                # optional: FurLook fields (shells, length, tiling, comb, ...)
//! shells = 16
//! length = 0.03
//! [dynamics]            # optional: FurDynamics fields (enabled, stiffness, wind, ...)
//! enabled = true
//! wind = [2.0, 0.0, 0.0]
//! ```

use pelage_core::dynamics::{DynamicsError, FurDynamics};
use pelage_core::fur::{FurParams, presets};
use pelage_core::fur_look::{FurLook, LookError};
use std::path::{Path, PathBuf};

/// The built-in fur presets, by name: the files under `presets/` at the repository root.
const BUILTIN: &[(&str, &str)] = &[
    ("wolf", include_str!("../../../presets/wolf.toml")),
    ("fox", include_str!("../../../presets/fox.toml")),
    ("sphere", include_str!("../../../presets/sphere.toml")),
    ("cream", include_str!("../../../presets/cream.toml")),
];

/// The TOML text of the built-in fur preset `name` (bake + look), if there is one.
pub fn builtin(name: &str) -> Option<&'static str> {
    BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Names of the built-in fur presets.
pub fn builtin_names() -> impl Iterator<Item = &'static str> {
    BUILTIN.iter().map(|(n, _)| *n)
}

/// A resolved fur preset.
#[derive(Debug, Clone, PartialEq)]
pub struct FurPreset {
    /// Where it came from, for messages.
    pub source: String,
    /// The bake.
    pub params: FurParams,
    /// How it is drawn.
    pub look: FurLook,
    /// How it moves.
    pub dynamics: FurDynamics,
}

/// A preset that could not be resolved. Each variant names where the problem is; the cause, if
/// any, is its [`std::error::Error::source`] (never repeated in the message).
#[derive(Debug, thiserror::Error)]
pub enum FurPresetError {
    /// A file could not be read.
    #[error("{}: cannot read", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// Neither a file nor a built-in name.
    #[error(
        "{spec}: no such fur preset file, and no built-in preset of that name (built-ins: {builtins})"
    )]
    Unknown {
        /// What was asked for.
        spec: String,
        /// The built-in names, comma-separated.
        builtins: String,
    },
    /// Not TOML, or not a fur preset (an unknown key, a wrong type).
    #[error("{source_name}: {what}")]
    Toml {
        /// The file or built-in.
        source_name: String,
        /// "not valid TOML" or "not a fur preset".
        what: &'static str,
        /// Line, column and field.
        #[source]
        source: Box<toml::de::Error>,
    },
    /// The bake parameters are wrong.
    #[error("{source_name}: invalid fur parameters")]
    Params {
        /// The file or built-in.
        source_name: String,
        /// Which field and why.
        #[source]
        source: Box<pelage_core::fur::PresetError>,
    },
    /// A `[look]` field is out of range.
    #[error("{source_name}: [look]")]
    Look {
        /// The file or built-in.
        source_name: String,
        /// Which field and its range.
        #[source]
        source: LookError,
    },
    /// A `[dynamics]` field is out of range.
    #[error("{source_name}: [dynamics]")]
    Dynamics {
        /// The file or built-in.
        source_name: String,
        /// Which field and its range.
        #[source]
        source: DynamicsError,
    },
    /// The `bake` the preset names could not be resolved.
    #[error("{source_name}: bake")]
    Bake {
        /// The preset file.
        source_name: String,
        /// Why the bake failed to resolve.
        #[source]
        source: Box<FurPresetError>,
    },
    /// The preset could not be written as TOML.
    #[error("writing the fur preset")]
    Write(#[source] Box<toml::ser::Error>),
}

#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct PresetFile {
    bake: Option<String>,
    params: Option<toml::Table>,
    #[serde(default)]
    look: FurLook,
    #[serde(default)]
    dynamics: FurDynamics,
}

fn parse_params(text: &str, source: &str) -> Result<FurParams, FurPresetError> {
    FurParams::from_toml_str(text).map_err(|e| FurPresetError::Params {
        source_name: source.to_owned(),
        source: Box::new(e),
    })
}

fn toml_error(source: &str, what: &'static str) -> impl FnOnce(toml::de::Error) -> FurPresetError {
    let source_name = source.to_owned();
    move |e| FurPresetError::Toml {
        source_name,
        what,
        source: Box::new(e),
    }
}

fn unknown(spec: &str) -> FurPresetError {
    let names: Vec<&str> = builtin_names().chain(presets::builtin_names()).collect();
    FurPresetError::Unknown {
        spec: spec.to_owned(),
        builtins: names.join(", "),
    }
}

/// Bake parameters named by `name` (a built-in bake) or read from `base`/`name`.
fn bake_params(name: &str, base: Option<&Path>) -> Result<(String, String), FurPresetError> {
    if let Some(text) = presets::builtin(name) {
        return Ok((format!("built-in preset `{name}`"), text.to_owned()));
    }
    let Some(path) = base.map(|b| b.join(name)).filter(|p| p.is_file()) else {
        return Err(unknown(name));
    };
    let text = std::fs::read_to_string(&path).map_err(|e| FurPresetError::Read {
        path: path.clone(),
        source: e,
    })?;
    Ok((path.display().to_string(), text))
}

/// Resolves `spec` (see the module docs): a file first, then a built-in fur preset, then a
/// built-in bake preset.
pub fn load(spec: &str) -> Result<FurPreset, FurPresetError> {
    let path = Path::new(spec);
    if path.is_file() {
        let text = std::fs::read_to_string(path).map_err(|e| FurPresetError::Read {
            path: path.to_owned(),
            source: e,
        })?;
        return parse(
            &text,
            &path.display().to_string(),
            path.parent().or(Some(Path::new("."))),
        );
    }
    if let Some(text) = builtin(spec) {
        return parse(text, &format!("built-in fur preset `{spec}`"), None);
    }
    let (source, text) = bake_params(spec, None)?;
    Ok(FurPreset {
        params: parse_params(&text, &source)?,
        source,
        look: FurLook::default(),
        dynamics: FurDynamics::default(),
    })
}

/// Resolves the TOML `text` of a preset file (or of a bare FurParams file) read from `source`;
/// a `bake` file name is looked up relative to `base` (built-in bakes only when `None`).
pub fn parse(text: &str, source: &str, base: Option<&Path>) -> Result<FurPreset, FurPresetError> {
    let table: toml::Table = toml::from_str(text).map_err(toml_error(source, "not valid TOML"))?;
    let is_preset =
        table.contains_key("bake") || table.contains_key("look") || table.contains_key("params");
    if !is_preset {
        return Ok(FurPreset {
            params: parse_params(text, source)?,
            source: source.to_owned(),
            look: FurLook::default(),
            dynamics: FurDynamics::default(),
        });
    }
    let file: PresetFile = toml::from_str(text).map_err(toml_error(source, "not a fur preset"))?;
    let mut params_table: toml::Table = match &file.bake {
        Some(name) => {
            let (from, text) = bake_params(name, base).map_err(|e| FurPresetError::Bake {
                source_name: source.to_owned(),
                source: Box::new(e),
            })?;
            toml::from_str(&text).map_err(toml_error(&from, "not valid TOML"))?
        }
        None => toml::Table::new(),
    };
    if let Some(over) = file.params {
        params_table.extend(over);
    }
    let merged = toml::to_string(&params_table).map_err(|e| FurPresetError::Write(Box::new(e)))?;
    let params = parse_params(&merged, source)?;
    file.look.validate().map_err(|e| FurPresetError::Look {
        source_name: source.to_owned(),
        source: e,
    })?;
    file.dynamics
        .validate()
        .map_err(|e| FurPresetError::Dynamics {
            source_name: source.to_owned(),
            source: e,
        })?;
    Ok(FurPreset {
        source: source.to_owned(),
        params,
        look: file.look,
        dynamics: file.dynamics,
    })
}

/// A self-contained preset file for `params`, `look` and `dynamics`: every field written under
/// `[params]`, `[look]` and `[dynamics]` and no `bake`, so [`load`] reads back exactly these.
pub fn to_toml(
    params: &FurParams,
    look: &FurLook,
    dynamics: &FurDynamics,
) -> Result<String, FurPresetError> {
    #[derive(serde::Serialize)]
    struct Out<'a> {
        params: &'a FurParams,
        look: &'a FurLook,
        dynamics: &'a FurDynamics,
    }
    let body = toml::to_string(&Out {
        params,
        look,
        dynamics,
    })
    .map_err(|e| FurPresetError::Write(Box::new(e)))?;
    Ok(format!(
        "# Fur preset: [params] are the bake, [look] how it is drawn, [dynamics] how it moves.\n{body}"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The error and its causes, as the CLI prints them.
    fn chain(e: &dyn std::error::Error) -> String {
        let mut out = e.to_string();
        let mut cause = e.source();
        while let Some(c) = cause {
            out.push_str(": ");
            out.push_str(&c.to_string());
            cause = c.source();
        }
        out
    }

    #[test]
    fn builtin_names_resolve() {
        let p = load("underfur").unwrap();
        assert!(p.source.contains("underfur"));
        assert_eq!(p.look, FurLook::default());
        for name in builtin_names() {
            let p = load(name).unwrap_or_else(|e| panic!("{name}: {}", chain(&e)));
            assert!(p.source.contains(name));
        }
        assert_eq!(load("wolf").unwrap().look.shells, 16);
    }

    #[test]
    fn a_preset_file_combines_bake_params_and_look() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("wolf.toml");
        std::fs::write(
            &f,
            "bake = \"guard\"\n[params]\nseed = 9\nslices = 8\n[look]\nshells = 8\n",
        )
        .unwrap();
        let p = load(f.to_str().unwrap()).unwrap();
        assert_eq!(p.params.seed, 9);
        assert_eq!(p.params.slices, 8);
        assert_eq!(p.look.shells, 8);
        let guard = FurParams::from_toml_str(presets::builtin("guard").unwrap()).unwrap();
        assert_eq!(p.params.inclination, guard.inclination);
    }

    #[test]
    fn a_written_preset_loads_back_the_same() {
        let params = FurParams {
            seed: 42,
            curl_turns: 2.5,
            root_color: [0.1, 0.2, 0.3],
            ..FurParams::default()
        };
        let look = FurLook {
            shells: 24,
            comb: [0.0, -0.5, -1.0],
            fins: false,
            ..FurLook::default()
        };
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("saved.toml");
        let dynamics = FurDynamics {
            enabled: true,
            wind: [1.5, 0.0, -2.0],
            ..FurDynamics::default()
        };
        std::fs::write(&f, to_toml(&params, &look, &dynamics).unwrap()).unwrap();
        let p = load(f.to_str().unwrap()).unwrap();
        assert_eq!(p.params, params);
        assert_eq!(p.look, look);
        assert_eq!(p.dynamics, dynamics);
    }

    #[test]
    fn errors_name_the_file_and_problem() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("bad.toml");
        std::fs::write(&f, "bake = \"guard\"\n[look]\nshells = 500\n").unwrap();
        let e = chain(&load(f.to_str().unwrap()).unwrap_err());
        assert!(
            e.contains("bad.toml") && e.contains("shells") && e.contains("1..=64"),
            "{e}"
        );
        let e = chain(&load("no-such-preset").unwrap_err());
        assert!(
            e.contains("no-such-preset") && e.contains("built-ins") && e.contains("wolf"),
            "{e}"
        );
        std::fs::write(&f, "bake = \"guard\"\n[dynamics]\nstiffness = 500\n").unwrap();
        let e = chain(&load(f.to_str().unwrap()).unwrap_err());
        assert!(
            e.contains("bad.toml") && e.contains("[dynamics]") && e.contains("stiffness"),
            "{e}"
        );
        assert!(e.contains("0.2..=50"), "{e}");
        std::fs::write(&f, "bake = \"nope\"\n").unwrap();
        let e = chain(&load(f.to_str().unwrap()).unwrap_err());
        assert!(e.contains("bad.toml") && e.contains("nope"), "{e}");
    }

    #[test]
    fn a_toml_error_is_reported_once_with_line_and_field() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("typo.toml");
        std::fs::write(&f, "seed = 3\ndensity = \"lots\"\n").unwrap();
        let e = chain(&load(f.to_str().unwrap()).unwrap_err());
        assert!(e.contains("typo.toml") && e.contains("line 2"), "{e}");
        assert!(e.contains("density"), "{e}");
        assert_eq!(e.matches("line 2").count(), 1, "reported twice: {e}");
    }
}
