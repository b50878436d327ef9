//! The viewer's controls: the panel on the left (view toggles, the fur look and bake, presets
//! and export) and the bar below (clips, timeline, counters, status and errors).

use super::ViewerApp;
use crate::commands::view::panel;
use crate::commands::view::script::named;
use egui::{Color32, RichText};
use pelage_core::field_table;
use pelage_core::fur_look::FurLook;
use std::time::Instant;

impl ViewerApp {
    pub(super) fn side_panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("pelage view");
        if let Some(s) = &self.subject {
            ui.label(format!("{} ({} triangles)", s.name, s.gpu.triangle_count()));
        }
        ui.label(RichText::new(self.gpu.choice.to_string()).small());
        ui.separator();
        egui::CollapsingHeader::new("View")
            .default_open(true)
            .show(ui, |ui| {
                let t = &mut self.show;
                ui.horizontal_wrapped(|ui| {
                    for (v, label) in [
                        (&mut t.fur, "fur"),
                        (&mut t.shells, "shells"),
                        (&mut t.fins, "fins"),
                        (&mut t.strands, "strands"),
                        (&mut t.shadows, "shadows"),
                        (&mut t.deep_shadows, "deep fur shadows"),
                        (&mut t.fog, "fog"),
                        (&mut t.ground, "ground"),
                        (&mut t.wireframe, "wireframe"),
                        (&mut t.skeleton, "skeleton"),
                        (&mut t.hairs, "tile hairs"),
                    ] {
                        let r = ui.checkbox(v, label);
                        named(ui, label, &r);
                    }
                });
                // The look's shell count again, where the view toggles are.
                if let Some(spec) = field_table::find(FurLook::FIELDS, "shells")
                    && panel::field_ui(ui, spec, "shell count", &mut self.look)
                    && let Some(s) = self.subject.as_mut()
                {
                    s.set_look(&self.gpu, &self.look);
                }
                panel::f32_slider(
                    ui,
                    &mut self.light_azimuth,
                    -180.0,
                    180.0,
                    "light azimuth",
                    false,
                );
                panel::f32_slider(
                    ui,
                    &mut self.light_elevation,
                    5.0,
                    90.0,
                    "light elevation",
                    false,
                );
            });
        egui::CollapsingHeader::new("Fur look")
            .default_open(false)
            .show(ui, |ui| {
                let before = (self.look.strands, self.look.strand_segments);
                if panel::look_ui(ui, &mut self.look)
                    && let Some(s) = self.subject.as_mut()
                {
                    s.set_look(&self.gpu, &self.look);
                    // A new strand count or segment count grows the strands again.
                    if before != (self.look.strands, self.look.strand_segments) {
                        s.grow_strands(&self.gpu, &self.renderer, &self.params, &self.look);
                    }
                }
            });
        egui::CollapsingHeader::new("Fur dynamics")
            .default_open(false)
            .show(ui, |ui| {
                if panel::dynamics_ui(ui, &mut self.dynamics) {
                    self.apply_dynamics();
                }
            });
        egui::CollapsingHeader::new("Fur bake")
            .default_open(true)
            .show(ui, |ui| {
                if panel::params_ui(ui, &mut self.params) {
                    let now = Instant::now();
                    self.debounce.touch(now);
                    self.edited_at = Some(now);
                    self.params_error = self.params.validate().err().map(|e| e.to_string());
                }
            });
        if let Some(e) = &self.params_error {
            ui.colored_label(Color32::from_rgb(255, 110, 90), e);
        }
        egui::CollapsingHeader::new("Groom")
            .default_open(true)
            .show(ui, |ui| self.groom_panel(ui));
        ui.horizontal(|ui| {
            if self.rebaker.pending.is_some() || self.debounce.remaining(Instant::now()).is_some() {
                ui.spinner();
                ui.label("baking...");
            } else if let Some(ms) = self.bake_ms {
                ui.label(format!("baked in {ms:.0} ms"));
            }
            if let Some(ms) = self.edit_to_fur_ms {
                ui.label(format!("(edit to fur {ms:.0} ms)"));
            }
        });
        ui.separator();
        ui.label("Preset (TOML)");
        let r = ui.text_edit_singleline(&mut self.preset_path);
        named(ui, "preset path", &r);
        ui.horizontal(|ui| {
            let r = ui.button("Save");
            named(ui, "Save", &r);
            if r.clicked() {
                self.save_preset();
            }
            let r = ui.button("Load");
            named(ui, "Load", &r);
            if r.clicked() {
                self.load_preset();
            }
        });
        ui.label("Export the bake (KTX2 + PNG + TOML) to");
        let r = ui.text_edit_singleline(&mut self.export_path);
        named(ui, "export path", &r);
        ui.horizontal(|ui| {
            let busy = self.export.is_some();
            let r = ui.add_enabled(!busy, egui::Button::new("Export"));
            named(ui, "Export", &r);
            if r.clicked() {
                self.export_bake(ui.ctx());
            }
            if busy {
                ui.spinner();
            }
            let r = ui.checkbox(&mut self.export_force, "overwrite");
            named(ui, "overwrite", &r);
        });
    }

    pub(super) fn timeline(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let clips: Vec<String> = self
                .subject
                .as_ref()
                .map(|s| s.clips.clone())
                .unwrap_or_default();
            let label = self
                .clip
                .and_then(|c| clips.get(c).cloned())
                .unwrap_or_else(|| "rest pose".into());
            let before = self.clip;
            // Named for scripts: "clip" opens the list, "clip NAME" (or "clip rest pose") picks.
            let combo = egui::ComboBox::from_id_salt("clip")
                .selected_text(label)
                .show_ui(ui, |ui| {
                    let r = ui.selectable_value(&mut self.clip, None, "rest pose");
                    named(ui, "clip rest pose", &r);
                    for (i, name) in clips.iter().enumerate() {
                        let r = ui.selectable_value(&mut self.clip, Some(i), name);
                        named(ui, &format!("clip {name}"), &r);
                    }
                });
            named(ui, "clip", &combo.response);
            if self.clip != before {
                self.time_jumped();
            }
            let label = if self.playing { "Pause" } else { "Play" };
            let r = ui.button(label);
            named(ui, label, &r);
            if r.clicked() {
                self.playing = !self.playing;
            }
            let duration = self
                .subject
                .as_ref()
                .zip(self.clip)
                .and_then(|(s, c)| s.model.clips.get(c))
                .map_or(0.0, |c| c.duration());
            let scrub = ui.add(
                egui::Slider::new(&mut self.time, 0.0..=duration.max(1e-3))
                    .text("s")
                    .max_decimals(2),
            );
            if scrub.changed() {
                self.time_jumped();
            }
            ui.add(
                egui::Slider::new(&mut self.speed, 0.05..=4.0)
                    .text("speed")
                    .logarithmic(true),
            );
        });
        ui.horizontal(|ui| {
            let s = &self.stats;
            ui.label(format!(
                "frame {:.1} ms ({:.1} fps), render {:.1} ms | {} triangles, {} draw calls, {} shells, {} fins, {} culled, fur shadows: {}",
                self.frame_ms,
                if self.frame_ms > 0.0 { 1e3 / self.frame_ms } else { 0.0 },
                self.render_ms,
                s.triangles,
                s.draw_calls,
                s.shells,
                s.fins,
                s.culled,
                if s.deep_fur_shadows { "deep opacity map" } else { "shadow map" }
            ));
        });
        ui.label(RichText::new(&self.status).small());
        if let Some(e) = self.error.clone() {
            ui.horizontal(|ui| {
                ui.colored_label(Color32::from_rgb(255, 110, 90), format!("error: {e}"));
                let r = ui.small_button("dismiss");
                named(ui, "dismiss", &r);
                if r.clicked() {
                    self.error = None;
                }
            });
        }
    }
}
