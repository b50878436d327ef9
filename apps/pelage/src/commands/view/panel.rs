//! The fur design panel's widgets: every [`FurParams`] field (the bake) and every [`FurLook`]
//! field (how it is drawn) as a slider, picker or checkbox limited to the field's valid
//! range, so an invalid value cannot be entered; the joint limits that sliders cannot express
//! (density x segments, slices x width x height) are reported by `FurParams::validate`, which
//! the caller shows.

use super::script::{named, named_slider};
use egui::{ComboBox, DragValue, Slider, Ui};
use pelage_core::fur::FurParams;
use pelage_core::fur_look::FurLook;

/// What an edit touched.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Edited {
    /// A bake parameter: the volume must be re-baked.
    pub bake: bool,
    /// A look parameter: only uniforms change.
    pub look: bool,
}

pub fn f32_slider(ui: &mut Ui, v: &mut f32, lo: f32, hi: f32, label: &str, log: bool) -> bool {
    let r = ui.add(Slider::new(v, lo..=hi).text(label).logarithmic(log));
    named_slider(ui, label, &r, *v as f64);
    r.changed()
}

pub fn u32_slider(ui: &mut Ui, v: &mut u32, lo: u32, hi: u32, label: &str, log: bool) -> bool {
    let r = ui.add(Slider::new(v, lo..=hi).text(label).logarithmic(log));
    named_slider(ui, label, &r, *v as f64);
    r.changed()
}

/// A power of two from `lo` to `hi`, picked from a list.
fn pow2_picker(ui: &mut Ui, v: &mut u32, lo: u32, hi: u32, label: &str) -> bool {
    let mut changed = false;
    let r = ComboBox::from_id_salt(label)
        .selected_text(v.to_string())
        .show_ui(ui, |ui| {
            let mut p = lo;
            while p <= hi {
                let item = ui.selectable_value(v, p, p.to_string());
                named(ui, &format!("{label} {p}"), &item);
                changed |= item.changed();
                p *= 2;
            }
        });
    named(ui, label, &r.response);
    ui.label(label);
    changed
}

/// The bake parameters. Returns true when one changed.
pub fn params_ui(ui: &mut Ui, p: &mut FurParams) -> bool {
    let mut c = false;
    ui.horizontal(|ui| {
        c |= ui
            .add(DragValue::new(&mut p.seed).range(0..=i64::MAX as u64))
            .changed();
        ui.label("seed");
    });
    ui.label("Hairs");
    c |= u32_slider(
        ui,
        &mut p.density,
        1,
        1_000_000,
        "density (hairs/tile)",
        true,
    );
    c |= u32_slider(ui, &mut p.segments, 1, 64, "segments", false);
    c |= f32_slider(ui, &mut p.length, 0.01, 4.0, "length", false);
    c |= f32_slider(ui, &mut p.length_jitter, 0.0, 1.0, "length jitter", false);
    c |= f32_slider(ui, &mut p.thickness, 0.0001, 0.05, "thickness", true);
    c |= f32_slider(
        ui,
        &mut p.thickness_jitter,
        0.0,
        1.0,
        "thickness jitter",
        false,
    );
    c |= f32_slider(ui, &mut p.taper, 0.0, 1.0, "taper", false);
    ui.label("Direction");
    c |= f32_slider(
        ui,
        &mut p.inclination,
        0.0,
        90.0,
        "inclination (deg)",
        false,
    );
    c |= f32_slider(ui, &mut p.azimuth, -360.0, 360.0, "azimuth (deg)", false);
    c |= f32_slider(ui, &mut p.spread, 0.0, 90.0, "spread (deg)", false);
    ui.label("Shape");
    c |= f32_slider(
        ui,
        &mut p.curl_radius,
        0.0,
        0.1,
        "curliness (curl radius)",
        false,
    );
    c |= f32_slider(ui, &mut p.curl_turns, 0.0, 32.0, "curl turns", false);
    c |= f32_slider(ui, &mut p.clumping, 0.0, 1.0, "clumping", false);
    c |= f32_slider(ui, &mut p.clump_size, 0.005, 0.5, "clump size", true);
    c |= f32_slider(ui, &mut p.stiffness, 0.0, 1.0, "stiffness", false);
    c |= f32_slider(ui, &mut p.gravity, 0.0, 1.0, "gravity", false);
    ui.horizontal(|ui| {
        c |= ui.color_edit_button_rgb(&mut p.root_color).changed();
        ui.label("root colour");
        c |= ui.color_edit_button_rgb(&mut p.tip_color).changed();
        ui.label("tip colour");
    });
    ui.label("Volume");
    c |= f32_slider(ui, &mut p.shell_height, 0.005, 1.0, "shell height", true);
    c |= u32_slider(ui, &mut p.slices, 1, 64, "slices", false);
    ui.horizontal(|ui| {
        c |= pow2_picker(ui, &mut p.width, 4, 4096, "width");
        c |= pow2_picker(ui, &mut p.height, 4, 4096, "height");
    });
    c |= u32_slider(ui, &mut p.fin_width, 4, 4096, "fin width", true);
    c |= u32_slider(ui, &mut p.fin_height, 4, 4096, "fin height", true);
    ui.horizontal(|ui| {
        let mut auto = p.fin_depth == 0.0;
        if ui.checkbox(&mut auto, "auto fin depth").changed() {
            p.fin_depth = if auto { 0.0 } else { 0.05 };
            c = true;
        }
        if !auto {
            c |= ui
                .add(Slider::new(&mut p.fin_depth, 0.001..=1.0).logarithmic(true))
                .changed();
        }
    });
    c |= u32_slider(ui, &mut p.preview_size, 32, 2048, "preview size", true);
    c
}

/// The look (render-side) parameters. Returns true when one changed.
pub fn look_ui(ui: &mut Ui, l: &mut FurLook) -> bool {
    let mut c = false;
    c |= u32_slider(ui, &mut l.shells, 1, FurLook::MAX_SHELLS, "shells", false);
    c |= f32_slider(ui, &mut l.length, 0.0, 0.2, "fur length (x size)", false);
    c |= f32_slider(ui, &mut l.tiling, 0.01, 1000.0, "tiling", true);
    c |= f32_slider(ui, &mut l.density, 0.0, 10.0, "density", false);
    c |= f32_slider(ui, &mut l.spacing, 0.1, 10.0, "spacing", true);
    c |= f32_slider(ui, &mut l.root_darkening, 0.0, 1.0, "root darkening", false);
    ui.horizontal(|ui| {
        ui.label("comb");
        for v in &mut l.comb {
            c |= ui
                .add(DragValue::new(v).speed(0.02).range(-100.0..=100.0))
                .changed();
        }
    });
    c |= f32_slider(ui, &mut l.comb_strength, 0.0, 10.0, "comb strength", false);
    ui.horizontal(|ui| {
        // The colour picker edits 0..1; the tint's range (up to 10) is reached by the drags.
        c |= ui.color_edit_button_rgb(&mut l.tint).changed();
        for v in &mut l.tint {
            c |= ui
                .add(DragValue::new(v).speed(0.01).range(0.0..=10.0))
                .changed();
        }
        ui.label("tint");
    });
    ui.label("Kajiya-Kay");
    c |= f32_slider(ui, &mut l.ka, 0.0, 10.0, "ka (ambient)", false);
    c |= f32_slider(ui, &mut l.kd, 0.0, 10.0, "kd (diffuse)", false);
    c |= f32_slider(ui, &mut l.ks, 0.0, 10.0, "ks (specular)", false);
    c |= f32_slider(ui, &mut l.exponent, 1.0, 1000.0, "exponent", true);
    ui.label("Fins");
    c |= ui.checkbox(&mut l.fins, "fins").changed();
    c |= f32_slider(ui, &mut l.fin_opacity, 0.0, 1.0, "fin opacity", false);
    c |= f32_slider(ui, &mut l.fin_fade, 0.01, 1.0, "fin fade (|N.V|)", false);
    c |= ui
        .checkbox(&mut l.alpha_to_coverage, "alpha to coverage")
        .changed();
    c
}

/// Applies `key=value` (TOML value syntax) to the preset: `params.KEY` or a bare FurParams key
/// for the bake, `look.KEY` for the look. The result is validated; an unknown key, a wrong type
/// or a value out of range is an error naming the key.
pub fn apply_setting(
    params: &mut FurParams,
    look: &mut FurLook,
    setting: &str,
) -> Result<(), String> {
    let (key, value) = setting
        .split_once('=')
        .ok_or_else(|| format!("--set {setting}: expected KEY=VALUE (for example curl_turns=3)"))?;
    let key = key.trim();
    let (section, field) = match key.split_once('.') {
        Some((s, f)) => (s, f),
        None => ("params", key),
    };
    let value: toml::Value = toml::from_str::<toml::Table>(&format!("v = {}", value.trim()))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .ok_or_else(|| format!("--set {setting}: '{}' is not a TOML value", value.trim()))?;
    fn set<T: serde::Serialize + serde::de::DeserializeOwned>(
        target: &mut T,
        field: &str,
        value: toml::Value,
    ) -> Result<(), String> {
        let text = toml::to_string(&*target).map_err(|e| e.to_string())?;
        let mut table: toml::Table = toml::from_str(&text).map_err(|e| e.to_string())?;
        table.insert(field.to_owned(), value);
        let text = toml::to_string(&table).map_err(|e| e.to_string())?;
        *target = toml::from_str(&text).map_err(|e| e.to_string())?;
        Ok(())
    }
    match section {
        "params" => {
            let mut p = params.clone();
            set(&mut p, field, value).map_err(|e| format!("--set {setting}: {e}"))?;
            p.validate().map_err(|e| format!("--set {setting}: {e}"))?;
            *params = p;
        }
        "look" => {
            let mut l = look.clone();
            set(&mut l, field, value).map_err(|e| format!("--set {setting}: {e}"))?;
            l.validate().map_err(|e| format!("--set {setting}: {e}"))?;
            *look = l;
        }
        other => {
            return Err(format!(
                "--set {setting}: unknown section '{other}' (use params.KEY or look.KEY)"
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_apply_and_bad_ones_are_refused() {
        let mut p = FurParams::default();
        let mut l = FurLook::default();
        apply_setting(&mut p, &mut l, "curl_turns=3.5").unwrap();
        apply_setting(&mut p, &mut l, "params.seed = 9").unwrap();
        apply_setting(&mut p, &mut l, "look.shells=8").unwrap();
        apply_setting(&mut p, &mut l, "root_color=[0.1, 0.2, 0.3]").unwrap();
        assert_eq!((p.curl_turns, p.seed, l.shells), (3.5, 9, 8));
        assert_eq!(p.root_color, [0.1, 0.2, 0.3]);
        let before = (p.clone(), l.clone());
        for bad in [
            "curliness=0.8",
            "slices=1000",
            "look.shells=0",
            "length=\"long\"",
            "nothing",
            "x.y=1",
        ] {
            let e = apply_setting(&mut p, &mut l, bad).unwrap_err();
            assert!(
                e.contains(bad.split('=').next().unwrap().trim()),
                "{bad}: {e}"
            );
        }
        // A refused setting changes nothing.
        assert_eq!((p, l), before);
    }
}
