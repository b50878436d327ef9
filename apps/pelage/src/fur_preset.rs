//! Fur presets for rendering: which baked volume to use and how to draw it.
//!
//! `--fur SPEC` takes a built-in bake preset name (`pelage bake --list`), a FurParams TOML file
//! (as `pelage bake` reads), or a fur preset file that ties the two together:
//!
//! ```toml
//! bake = "guard"        # a built-in bake preset, or a FurParams file relative to this one
//! [params]              # optional: FurParams fields overriding the bake preset
//! seed = 7
//! [look]                # optional: FurLook fields (shells, length, tiling, comb, ...)
//! shells = 16
//! length = 0.03
//! ```

use anyhow::{Context, bail};
use indicatif::{ProgressBar, ProgressStyle};
use pelage_core::fur::{FurBake, FurParams, presets};
use pelage_core::fur_look::FurLook;
use std::path::Path;

/// A resolved fur preset.
#[derive(Debug, Clone)]
pub struct FurPreset {
    /// Where it came from, for messages.
    pub source: String,
    pub params: FurParams,
    pub look: FurLook,
}

#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct PresetFile {
    bake: Option<String>,
    params: Option<toml::Table>,
    #[serde(default)]
    look: FurLook,
}

fn parse_params(text: &str, source: &str) -> anyhow::Result<FurParams> {
    FurParams::from_toml_str(text).with_context(|| format!("{source}: invalid fur parameters"))
}

/// Bake parameters named by `name` (a built-in) or read from `path`.
fn bake_params(name: &str, base: &Path) -> anyhow::Result<(String, String)> {
    if let Some(text) = presets::builtin(name) {
        return Ok((format!("built-in preset `{name}`"), text.to_owned()));
    }
    let path = base.join(name);
    if path.is_file() {
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("{}: cannot read", path.display()))?;
        return Ok((path.display().to_string(), text));
    }
    let names: Vec<&str> = presets::builtin_names().collect();
    bail!(
        "{name}: no such fur preset file, and no built-in preset of that name (built-ins: {})",
        names.join(", ")
    )
}

/// Resolves `spec` (see the module docs).
pub fn load(spec: &str) -> anyhow::Result<FurPreset> {
    let path = Path::new(spec);
    if !path.is_file() {
        let (source, text) = bake_params(spec, Path::new("."))?;
        return Ok(FurPreset {
            params: parse_params(&text, &source)?,
            source,
            look: FurLook::default(),
        });
    }
    let source = path.display().to_string();
    let text = std::fs::read_to_string(path).with_context(|| format!("{source}: cannot read"))?;
    parse(&text, &source, path.parent().unwrap_or(Path::new(".")))
}

/// Resolves the TOML `text` of a preset file (or of a bare FurParams file) read from `source`;
/// a `bake` file name is looked up relative to `base`.
pub fn parse(text: &str, source: &str, base: &Path) -> anyhow::Result<FurPreset> {
    let source = source.to_owned();
    let table: toml::Table =
        toml::from_str(text).with_context(|| format!("{source}: not valid TOML"))?;
    let is_preset =
        table.contains_key("bake") || table.contains_key("look") || table.contains_key("params");
    if !is_preset {
        return Ok(FurPreset {
            params: parse_params(text, &source)?,
            source,
            look: FurLook::default(),
        });
    }
    let file: PresetFile =
        toml::from_str(text).with_context(|| format!("{source}: not a fur preset"))?;
    let mut params_table: toml::Table = match &file.bake {
        Some(name) => {
            let (from, text) =
                bake_params(name, base).with_context(|| format!("{source}: bake"))?;
            toml::from_str(&text).with_context(|| format!("{from}: not valid TOML"))?
        }
        None => toml::Table::new(),
    };
    if let Some(over) = file.params {
        params_table.extend(over);
    }
    let params = parse_params(&toml::to_string(&params_table)?, &source)?;
    file.look
        .validate()
        .with_context(|| format!("{source}: [look]"))?;
    Ok(FurPreset {
        source,
        params,
        look: file.look,
    })
}

/// A self-contained preset file for `params` and `look`: every field written under `[params]`
/// and `[look]` and no `bake`, so [`load`] (and `pelage render --fur`) reads back exactly these.
pub fn to_toml(params: &FurParams, look: &FurLook) -> anyhow::Result<String> {
    #[derive(serde::Serialize)]
    struct Out<'a> {
        params: &'a FurParams,
        look: &'a FurLook,
    }
    let body = toml::to_string(&Out { params, look }).context("writing the fur preset")?;
    Ok(format!(
        "# Fur preset written by `pelage view`: [params] are the bake, [look] how it is drawn.\n{body}"
    ))
}

/// Bakes the preset's volume with a progress bar on stderr.
pub fn bake(preset: &FurPreset) -> anyhow::Result<FurBake> {
    let bar = ProgressBar::new(preset.params.bake_steps());
    bar.set_style(
        ProgressStyle::with_template("baking fur {bar:30} {pos}/{len} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(preset.source.clone());
    let result = pelage_core::fur::bake_with_progress(&preset.params, &|_| bar.inc(1));
    bar.finish_and_clear();
    result.with_context(|| format!("{}: invalid fur parameters", preset.source))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_builtin_name_resolves() {
        let p = load("underfur").unwrap();
        assert!(p.source.contains("underfur"));
        assert_eq!(p.look, FurLook::default());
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
        std::fs::write(&f, to_toml(&params, &look).unwrap()).unwrap();
        let p = load(f.to_str().unwrap()).unwrap();
        assert_eq!(p.params, params);
        assert_eq!(p.look, look);
    }

    #[test]
    fn errors_name_the_file_and_problem() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("bad.toml");
        std::fs::write(&f, "bake = \"guard\"\n[look]\nshells = 500\n").unwrap();
        let e = format!("{:#}", load(f.to_str().unwrap()).unwrap_err());
        assert!(
            e.contains("bad.toml") && e.contains("shells") && e.contains("1..=64"),
            "{e}"
        );
        let e = format!("{:#}", load("no-such-preset").unwrap_err());
        assert!(
            e.contains("no-such-preset") && e.contains("built-ins"),
            "{e}"
        );
        std::fs::write(&f, "bake = \"nope\"\n").unwrap();
        let e = format!("{:#}", load(f.to_str().unwrap()).unwrap_err());
        assert!(e.contains("bad.toml") && e.contains("nope"), "{e}");
    }
}
