//! The Groom panel and the brush's mouse handling: painting the character's groom in the 3D
//! view (see [`crate::commands::view::brush`]), undo and redo, saving the groomed .glb and
//! exporting the maps.

use super::{FOV_Y, ViewerApp};
use crate::commands::groom::{self as groom_cmd, StrokeSpec};
use crate::commands::view::brush::{self, BrushKind, Hit};
use crate::commands::view::panel;
use crate::commands::view::script::named;
use egui::{Color32, RichText};
use glam::{Vec2, Vec4};
use pelage_asset::fur_extension::{self, CarriedFur};
use pelage_asset::fur_preset::FurPreset;
use pelage_core::groom::{Falloff, MapKind};
use pelage_core::mesh::Mesh;
use pelage_render::LineVertex;
use std::path::{Path, PathBuf};

/// The meshes the hit test last posed, and for which clip and time.
#[derive(Debug, Default)]
pub(super) struct PosedCache {
    key: Option<(Option<usize>, u32)>,
    meshes: Vec<Mesh>,
}

/// `<input>-groomed.glb` beside `input`.
pub fn default_groom_path(input: &Path) -> PathBuf {
    let stem = input
        .file_stem()
        .map_or_else(|| "model".into(), |s| s.to_string_lossy().into_owned());
    input.with_file_name(format!("{stem}-groomed.glb"))
}

impl ViewerApp {
    pub(super) fn groom_panel(&mut self, ui: &mut egui::Ui) {
        let Some(s) = &self.subject else {
            ui.label("open a model to groom it");
            return;
        };
        let g = &s.grooming;
        let length_max = g.groom.length_max;
        let (can_undo, can_redo) = (g.can_undo(), g.can_redo());
        if let Err(e) = &g.canvas {
            ui.colored_label(
                Color32::from_rgb(255, 110, 90),
                format!("cannot paint: {e}"),
            );
        }
        if let Some(w) = &g.overlap_warning {
            ui.colored_label(Color32::from_rgb(255, 200, 80), format!("warning: {w}"));
        }
        let maps: Vec<&str> = MapKind::ALL
            .iter()
            .filter(|&&k| g.groom.map(k).is_some())
            .map(|k| k.name())
            .collect();
        ui.label(
            RichText::new(if maps.is_empty() {
                "groom: no maps".to_owned()
            } else {
                format!("groom: {}", maps.join(", "))
            })
            .small(),
        );
        let r = ui.checkbox(&mut self.groom_tool, "paint with the brush");
        named(ui, "paint with the brush", &r);
        if self.groom_tool {
            ui.label(
                RichText::new("left-drag on the fur paints; a drag off it, or with Ctrl, orbits")
                    .small(),
            );
        }
        let b = &mut self.brush;
        ui.horizontal_wrapped(|ui| {
            for k in BrushKind::ALL {
                let r = ui.selectable_value(&mut b.kind, k, k.name());
                named(ui, &format!("brush {}", k.name()), &r);
            }
        });
        match b.kind {
            BrushKind::Comb => {
                ui.label(RichText::new("the drag lays the fur").small());
            }
            BrushKind::Length => {
                let hi = length_max.max(0.01);
                panel::f32_slider(ui, &mut b.length, 0.0, hi, "brush length (looks)", false);
            }
            BrushKind::Density => {
                panel::f32_slider(ui, &mut b.density, 0.0, 1.0, "brush density", false);
            }
            BrushKind::Clump => {
                panel::f32_slider(ui, &mut b.clump, 0.0, 1.0, "brush clump", false);
            }
            BrushKind::Color => {
                ui.horizontal(|ui| {
                    let r = ui.color_edit_button_rgb(&mut b.color);
                    named(ui, "brush colour", &r);
                    ui.label("brush colour");
                });
            }
            BrushKind::Smooth => {
                ui.horizontal_wrapped(|ui| {
                    ui.label("smooth");
                    for k in MapKind::ALL {
                        let r = ui.selectable_value(&mut b.smooth, k, k.name());
                        named(ui, &format!("smooth {}", k.name()), &r);
                    }
                });
            }
        }
        panel::f32_slider(ui, &mut b.radius, 0.005, 0.5, "brush radius", true);
        panel::f32_slider(ui, &mut b.strength, 0.0, 1.0, "brush strength", false);
        ui.horizontal(|ui| {
            ui.label("falloff");
            for (f, name) in [
                (Falloff::Constant, "constant"),
                (Falloff::Linear, "linear"),
                (Falloff::Smooth, "smooth"),
            ] {
                let r = ui.radio_value(&mut b.falloff, f, name);
                named(ui, &format!("falloff {name}"), &r);
            }
        });
        let r = ui.checkbox(&mut b.mirror_x, "mirror x");
        named(ui, "mirror x", &r);
        ui.horizontal(|ui| {
            let r = ui.add_enabled(can_undo, egui::Button::new("Undo"));
            named(ui, "Undo", &r);
            if r.clicked() {
                self.undo_groom(true);
            }
            let r = ui.add_enabled(can_redo, egui::Button::new("Redo"));
            named(ui, "Redo", &r);
            if r.clicked() {
                self.undo_groom(false);
            }
        });
        ui.label("Save the model with its groom and this fur (.glb) as");
        let r = ui.text_edit_singleline(&mut self.groom_path);
        named(ui, "groom path", &r);
        let r = ui.button("Save .glb");
        named(ui, "Save .glb", &r);
        if r.clicked() {
            self.save_groom();
        }
        ui.label("Export the groom's maps (PNG) to");
        let r = ui.text_edit_singleline(&mut self.maps_path);
        named(ui, "maps folder", &r);
        let r = ui.button("Export maps");
        named(ui, "Export maps", &r);
        if r.clicked() {
            self.export_groom_maps();
        }
    }

    /// The groom changed: the fur shows it from the next frame (its maps uploaded again, no
    /// bake); `regrow`: the strands root again where the density now says.
    fn groom_changed(&mut self, regrow: bool) {
        let (Some(s), Some(t)) = (self.subject.as_mut(), &self.textures) else {
            // No fur yet: it is grown with the groom when the bake arrives.
            return;
        };
        s.upload_groom(&self.gpu, &self.renderer, t);
        if regrow && self.look.strands > 0 {
            let params = self.bake.as_ref().map_or(&self.params, |b| &b.params);
            s.grow_strands(&self.gpu, &self.renderer, params, &self.look);
        }
    }

    /// Undo (`true`) or redo the last stroke.
    pub(super) fn undo_groom(&mut self, undo: bool) {
        let Some(s) = self.subject.as_mut() else {
            return;
        };
        let done = if undo {
            s.grooming.undo()
        } else {
            s.grooming.redo()
        };
        if done {
            self.status = format!("{} the last stroke", if undo { "undid" } else { "redid" });
            self.groom_changed(true);
        }
    }

    /// Ends the stroke under way, if any.
    fn end_stroke(&mut self) {
        let Some(s) = self.subject.as_mut() else {
            return;
        };
        if let Some(n) = s.grooming.end() {
            self.status = format!("stroke: {n} texels changed");
            self.groom_changed(true);
        }
    }

    /// Writes the model with its groom and the fur preset as the panel has it.
    fn save_groom(&mut self) {
        let Some(s) = self.subject.as_mut() else {
            self.error = Some("saving the groom: no model is open".into());
            return;
        };
        s.grooming.end();
        let Some(input) = s.path.clone() else {
            self.error = Some(
                "saving the groom: the built-in creature has no .glb to write it into (open a \
                 .glb)"
                    .into(),
            );
            return;
        };
        let out = PathBuf::from(self.groom_path.trim());
        if out.as_os_str().is_empty() {
            self.error = Some("saving the groom: give a file to write".into());
            return;
        }
        let fur = CarriedFur {
            groom: s.grooming.groom.clone(),
            preset: Some(FurPreset {
                source: "pelage view".into(),
                params: self.params.clone(),
                look: self.look.clone(),
                dynamics: self.dynamics.clone(),
            }),
        };
        match fur_extension::write_with_fur(&input, &out, &fur) {
            Ok(()) => {
                s.grooming.edited = false;
                self.status = format!("saved {} with its groom", out.display());
            }
            Err(e) => self.error = Some(format!("saving the groom: {e}")),
        }
    }

    fn export_groom_maps(&mut self) {
        let Some(s) = &self.subject else {
            return;
        };
        let dir = PathBuf::from(self.maps_path.trim());
        match groom_cmd::export_maps(&dir, &s.grooming.groom) {
            Ok(0) => self.status = "the groom has no maps to export".into(),
            Ok(n) => self.status = format!("exported {n} groom maps to {}", dir.display()),
            Err(e) => self.error = Some(format!("exporting the groom maps: {e:#}")),
        }
    }

    /// A script's stroke: the points it gives (or its nodes' at rest) go through the same
    /// calls as a drag's hits. Returns the line for the log; errors say what is wrong.
    pub(super) fn script_stroke(&mut self, spec: &StrokeSpec) -> Result<String, String> {
        let s = self.subject.as_mut().ok_or("no model is open")?;
        if let Err(e) = &s.grooming.canvas {
            return Err(format!("cannot paint: {e}"));
        }
        let world = s.model.evaluate(&s.model.pose(None, 0.0)).world;
        let g = &mut s.grooming;
        let stroke =
            groom_cmd::stroke_from_spec(spec, &s.model, &world, g.diagonal, g.groom.length_max)?;
        let points = stroke.points.clone();
        g.begin_stroke(stroke);
        for p in points {
            let s = self.subject.as_mut().ok_or("no model is open")?;
            if s.grooming.extend(p, true) {
                self.groom_changed(false);
            }
        }
        let s = self.subject.as_mut().ok_or("no model is open")?;
        let n = s.grooming.end().unwrap_or(0);
        self.groom_changed(true);
        Ok(format!(
            "painted a {} stroke: {n} texels changed",
            spec.brush
        ))
    }

    /// The furry primitives at the pose shown (posed again when the clip or time moved).
    fn posed_meshes(&mut self) {
        let key = (self.clip, self.time.to_bits());
        if let Some(s) = &self.subject
            && self.posed.key != Some(key)
        {
            let pose = s.model.pose(self.clip, self.time);
            self.posed.meshes = pelage_core::groom_pick::posed_furry_meshes(&s.model, &pose);
            self.posed.key = Some(key);
        }
    }

    /// The model under `pos` (a point of the 3D view `rect`).
    fn hit_at(&mut self, rect: egui::Rect, pos: egui::Pos2) -> Option<Hit> {
        if !rect.contains(pos) || rect.width() <= 0.0 || rect.height() <= 0.0 {
            return None;
        }
        let ndc = Vec2::new(
            (pos.x - rect.left()) / rect.width() * 2.0 - 1.0,
            1.0 - (pos.y - rect.top()) / rect.height() * 2.0,
        );
        let vp = self
            .orbit
            .camera(FOV_Y)
            .view_projection(rect.width() / rect.height());
        let (o, d) = brush::pick_ray(vp, ndc)?;
        self.posed_meshes();
        self.subject
            .as_ref()?
            .grooming
            .hit(&self.posed.meshes, o, d)
    }

    /// The brush's handling of the 3D view's pointer; true when it took the primary drag
    /// (which then does not orbit).
    pub(super) fn groom_pointer(&mut self, ui: &egui::Ui, response: &egui::Response) -> bool {
        if !self.groom_tool || self.subject.is_none() {
            self.brush_hit = None;
            self.end_stroke();
            return false;
        }
        let rect = response.rect;
        let (ctrl, shift, origin) = ui.input(|i| {
            (
                i.modifiers.command || i.modifiers.ctrl,
                i.modifiers.shift,
                i.pointer.press_origin(),
            )
        });
        let pos = response.hover_pos().or(response.interact_pointer_pos());
        self.brush_hit = pos.and_then(|p| self.hit_at(rect, p));
        let painting = self.subject.as_ref().is_some_and(|s| s.grooming.painting());
        let primary = response.dragged_by(egui::PointerButton::Primary);
        if !painting && primary && response.drag_started() && !ctrl && !shift {
            let start = origin.and_then(|p| self.hit_at(rect, p)).or(self.brush_hit);
            if let Some(h) = start {
                let settings = self.brush.clone();
                if let Some(s) = self.subject.as_mut() {
                    s.grooming.begin(&settings);
                    if s.grooming.extend(h.rest, true) {
                        self.groom_changed(false);
                    }
                }
            }
        }
        let painting = self.subject.as_ref().is_some_and(|s| s.grooming.painting());
        if painting {
            if primary {
                if let Some(h) = self.brush_hit
                    && let Some(s) = self.subject.as_mut()
                    && s.grooming.extend(h.rest, false)
                {
                    self.groom_changed(false);
                }
            } else {
                self.end_stroke();
            }
            return true;
        }
        // A click on the fur is a dab (a comb needs a drag).
        if response.clicked_by(egui::PointerButton::Primary)
            && !ctrl
            && !shift
            && self.brush.kind != BrushKind::Comb
            && let Some(h) = self.brush_hit
        {
            let settings = self.brush.clone();
            if let Some(s) = self.subject.as_mut() {
                s.grooming.begin(&settings);
                s.grooming.extend(h.rest, true);
            }
            self.end_stroke();
            return true;
        }
        false
    }

    /// The brush's circle where the cursor is on the fur.
    pub(super) fn brush_lines(&self) -> Vec<LineVertex> {
        let mut out = Vec::new();
        let (Some(h), Some(s)) = (self.brush_hit.filter(|_| self.groom_tool), &self.subject) else {
            return out;
        };
        let r = s.grooming.radius(&self.brush);
        brush::circle(
            h.posed,
            h.normal,
            r,
            Vec4::new(1.0, 0.85, 0.2, 1.0),
            &mut out,
        );
        if self.brush.mirror_x {
            let m = glam::Vec3::new(-1.0, 1.0, 1.0);
            brush::circle(
                h.posed * m,
                h.normal * m,
                r,
                Vec4::new(1.0, 0.85, 0.2, 0.5),
                &mut out,
            );
        }
        out
    }
}
