//! The fur design panel's widgets, generated from the field tables ([`FurParams::FIELDS`], the
//! bake, and [`FurLook::FIELDS`], how it is drawn): each field gets the widget its kind and
//! hint ask for (slider, drag value, power-of-two picker, colour picker, checkbox) with the
//! table's label, range and step, so an invalid value cannot be entered. A slider whose table
//! gives a narrower track (`FieldSpec::track`) still shows a loaded value outside the track
//! and accepts one typed in, up to the field's full range: a valid value is never clamped.
//! The joint limits that widgets cannot express (density x segments, slices x width x height)
//! are reported by `FurParams::validate`, which the caller shows.

use super::script::{named, named_slider};
use egui::emath::Numeric;
use egui::{ComboBox, DragValue, Slider, SliderClamping, Ui};
use pelage_core::dynamics::FurDynamics;
use pelage_core::field_table::{Access, FieldSpec, Hint, Range, Rule};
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

/// A power of two from `lo` to `hi`, picked from a list.
fn pow2_picker(ui: &mut Ui, v: &mut u32, lo: u32, hi: u32, label: &str) -> bool {
    let mut changed = false;
    let r = ComboBox::from_id_salt(label)
        .selected_text(v.to_string())
        .show_ui(ui, |ui| {
            let mut p = lo.max(1);
            while p <= hi {
                let item = ui.selectable_value(v, p, p.to_string());
                named(ui, &format!("{label} {p}"), &item);
                changed |= item.changed();
                match p.checked_mul(2) {
                    Some(next) => p = next,
                    None => break,
                }
            }
        });
    named(ui, label, &r.response);
    ui.label(label);
    changed
}

/// A number edited as its table entry says: a slider over the range (or over the entry's
/// track, showing and accepting values past it up to the range) or a drag value. A value typed
/// past the range is brought back into it; a typed NaN is refused.
fn number<N: Numeric>(ui: &mut Ui, spec: &FieldSpec<impl Sized>, label: &str, v: &mut N) -> bool {
    let Some((min, max)) = spec.bounds() else {
        return false;
    };
    let before = *v;
    let changed = match spec.hint {
        Hint::Drag | Hint::Color => {
            ui.horizontal(|ui| {
                let speed = if spec.step > 0.0 { spec.step } else { 1.0 };
                let r = ui.add(DragValue::new(v).range(min..=max).speed(speed));
                named(ui, label, &r);
                ui.label(label);
                r.changed()
            })
            .inner
        }
        Hint::Linear | Hint::Log => {
            let (lo, hi) = spec
                .track
                .map_or((min, max), |(lo, hi)| (f64::from(lo), f64::from(hi)));
            let mut slider = Slider::new(v, N::from_f64(lo)..=N::from_f64(hi))
                .text(label)
                .logarithmic(spec.hint == Hint::Log);
            if spec.track.is_some() {
                // The track is a working range, not a limit: keep what was loaded or typed.
                slider = slider.clamping(SliderClamping::Never);
            }
            if spec.step > 0.0 {
                slider = slider.step_by(spec.step);
            }
            let r = ui.add(slider);
            named_slider(ui, label, &r, v.to_f64());
            r.changed()
        }
    };
    let x = v.to_f64();
    if x.is_nan() {
        *v = before;
    } else if x < min || x > max {
        *v = N::from_f64(x.clamp(min, max));
    }
    changed
}

/// Three components: a colour picker (plus drag values when the range goes past 1) or three
/// drag values, each limited to the entry's range.
fn vec3(ui: &mut Ui, spec: &FieldSpec<impl Sized>, label: &str, v: &mut [f32; 3]) -> bool {
    let Range::Float { min, max } = spec.range else {
        return false;
    };
    let speed = if spec.step > 0.0 { spec.step } else { 0.01 };
    let mut changed = false;
    ui.horizontal(|ui| {
        if spec.hint == Hint::Color {
            // The picker round-trips the colour through its own colour space on every frame:
            // only a change the user made is written back, so a loaded colour stays exact.
            let mut picked = *v;
            let r = ui.color_edit_button_rgb(&mut picked);
            named(ui, label, &r);
            if r.changed() {
                changed = true;
                for (c, p) in v.iter_mut().zip(picked) {
                    if !p.is_nan() {
                        *c = p.clamp(min, max);
                    }
                }
            }
        } else {
            ui.label(label);
        }
        // The colour picker edits 0..1; a range past that is reached by the drags.
        if spec.hint != Hint::Color || max > 1.0 {
            for (i, c) in v.iter_mut().enumerate() {
                let r = ui.add(DragValue::new(c).speed(speed).range(min..=max));
                named(ui, &format!("{label} {i}"), &r);
                changed |= r.changed();
            }
        }
        if spec.hint == Hint::Color {
            ui.label(label);
        }
    });
    changed
}

/// One field of `t`, with the widget its table entry asks for, labelled `label` (usually
/// `spec.label`). Returns true when it changed.
pub fn field_ui<T>(ui: &mut Ui, spec: &FieldSpec<T>, label: &str, t: &mut T) -> bool {
    match (spec.access, spec.rule, spec.range) {
        (Access::Bool(_, m), ..) => {
            let r = ui.checkbox(m(t), label);
            named(ui, label, &r);
            r.changed()
        }
        (Access::U32(_, m), Rule::PowerOfTwo, Range::Int { min, max }) => {
            let clamp = |x: u64| u32::try_from(x).unwrap_or(u32::MAX);
            ui.horizontal(|ui| pow2_picker(ui, m(t), clamp(min), clamp(max), label))
                .inner
        }
        (Access::U32(_, m), ..) => number(ui, spec, label, m(t)),
        (Access::U64(_, m), ..) => number(ui, spec, label, m(t)),
        (Access::F32(_, m), Rule::ZeroIsAuto { manual }, _) => {
            let v = m(t);
            ui.horizontal(|ui| {
                let mut auto = *v == 0.0;
                let auto_label = format!("auto {label}");
                let r = ui.checkbox(&mut auto, &auto_label);
                named(ui, &auto_label, &r);
                let mut changed = false;
                if r.changed() {
                    *v = if auto { 0.0 } else { manual };
                    changed = true;
                }
                if !auto {
                    changed |= number(ui, spec, label, v);
                }
                changed
            })
            .inner
        }
        (Access::F32(_, m), ..) => number(ui, spec, label, m(t)),
        (Access::Vec3(_, m), ..) => vec3(ui, spec, label, m(t)),
    }
}

/// Every field of a table, in its order, under the table's section headings. Returns true
/// when one changed.
pub fn table_ui<T>(ui: &mut Ui, table: &[FieldSpec<T>], t: &mut T) -> bool {
    let mut changed = false;
    for spec in table {
        if let Some(title) = spec.section {
            ui.label(title);
        }
        changed |= field_ui(ui, spec, spec.label, t);
    }
    changed
}

/// The bake parameters. Returns true when one changed.
pub fn params_ui(ui: &mut Ui, p: &mut FurParams) -> bool {
    table_ui(ui, FurParams::FIELDS, p)
}

/// The look (render-side) parameters. Returns true when one changed.
pub fn look_ui(ui: &mut Ui, l: &mut FurLook) -> bool {
    table_ui(ui, FurLook::FIELDS, l)
}

/// The dynamics' sliders (live: the simulation takes them from the next frame).
pub fn dynamics_ui(ui: &mut Ui, d: &mut FurDynamics) -> bool {
    table_ui(ui, FurDynamics::FIELDS, d)
}

/// Applies `key=value` (TOML value syntax) to the preset: `params.KEY` or a bare FurParams key
/// for the bake, `look.KEY` for the look. The result is validated; an unknown key, a wrong type
/// or a value out of range is an error naming the key.
pub fn apply_setting(
    params: &mut FurParams,
    look: &mut FurLook,
    dynamics: &mut FurDynamics,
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
        "dynamics" => {
            let mut d = dynamics.clone();
            set(&mut d, field, value).map_err(|e| format!("--set {setting}: {e}"))?;
            d.validate().map_err(|e| format!("--set {setting}: {e}"))?;
            *dynamics = d;
        }
        other => {
            return Err(format!(
                "--set {setting}: unknown section '{other}' (use params.KEY, look.KEY or dynamics.KEY)"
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
        let mut d = FurDynamics::default();
        apply_setting(&mut p, &mut l, &mut d, "curl_turns=3.5").unwrap();
        apply_setting(&mut p, &mut l, &mut d, "params.seed = 9").unwrap();
        apply_setting(&mut p, &mut l, &mut d, "look.shells=8").unwrap();
        apply_setting(&mut p, &mut l, &mut d, "root_color=[0.1, 0.2, 0.3]").unwrap();
        apply_setting(&mut p, &mut l, &mut d, "dynamics.wind=[2.0, 0.0, 0.0]").unwrap();
        assert_eq!(d.wind, [2.0, 0.0, 0.0]);
        assert!(apply_setting(&mut p, &mut l, &mut d, "dynamics.damping=9").is_err());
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
            let e = apply_setting(&mut p, &mut l, &mut d, bad).unwrap_err();
            assert!(
                e.contains(bad.split('=').next().unwrap().trim()),
                "{bad}: {e}"
            );
        }
        // A refused setting changes nothing.
        assert_eq!((p, l), before);
    }

    /// Draws `ui` over `t` for a few frames with no input, as a window does before anyone
    /// touches it; returns whether any frame reported a change.
    fn show<T>(t: &mut T, ui: impl Fn(&mut Ui, &mut T) -> bool) -> bool {
        let ctx = egui::Context::default();
        let mut changed = false;
        for _ in 0..3 {
            ctx.run_ui(egui::RawInput::default(), |u| {
                egui::ScrollArea::vertical().show(u, |u| changed |= ui(u, t));
            })
            .drop_without_applying_deltas();
        }
        changed
    }

    #[test]
    fn a_loaded_value_past_the_sliders_track_is_kept() {
        // look.length is valid up to 1, its slider's track runs to 0.2.
        let spec = pelage_core::field_table::find(FurLook::FIELDS, "length").unwrap();
        let track = spec.track.unwrap();
        assert!(0.5 > track.1, "{track:?}");
        let mut l = FurLook {
            length: 0.5,
            shells: 64,
            tiling: 900.0,
            ..FurLook::default()
        };
        l.validate().unwrap();
        let loaded = l.clone();
        assert!(!show(&mut l, look_ui), "drawing the panel reported an edit");
        assert_eq!(l, loaded);
        // The view section's shell count, drawn from the same entry.
        let shells = pelage_core::field_table::find(FurLook::FIELDS, "shells").unwrap();
        show(&mut l, |ui, l| field_ui(ui, shells, "shell count", l));
        assert_eq!(l, loaded);
    }

    #[test]
    fn drawing_the_panels_changes_no_valid_value() {
        // Each end of every range, and the small bake's sizes: nothing is moved by a widget.
        let mut p = FurParams {
            seed: i64::MAX as u64,
            density: 1,
            thickness: 0.05,
            azimuth: -360.0,
            width: 4096,
            height: 4,
            fin_depth: 0.001,
            preview_size: 2048,
            ..FurParams::small()
        };
        p.validate().unwrap();
        let loaded = p.clone();
        assert!(!show(&mut p, params_ui));
        assert_eq!(p, loaded);
        let mut l = FurLook {
            comb: [-100.0, 0.0, 100.0],
            tint: [10.0, 0.0, 2.5],
            exponent: 1000.0,
            fins: false,
            ..FurLook::default()
        };
        l.validate().unwrap();
        let loaded = l.clone();
        show(&mut l, look_ui);
        assert_eq!(l, loaded);
    }
}
