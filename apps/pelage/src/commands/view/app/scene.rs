//! The 3D view: the scene drawn by pelage's renderer into a texture shown in the central
//! panel, with the orbit camera's mouse handling.

use super::{CLEAR, FOV_Y, LIGHT_COLOR, ViewerApp, light_direction};
use crate::commands::view::gpu::ViewTarget;
use crate::commands::view::overlay;
use egui::Color32;
use glam::{Vec3, Vec4};
use pelage_core::camera::DirectionalLight;
use pelage_render::{FrameScene, RenderError, SceneObject, Stage};
use std::time::Instant;

impl ViewerApp {
    /// Draws the scene into the view target of `width` x `height` pixels.
    pub(super) fn render_scene(&mut self, width: u32, height: u32) -> Result<bool, RenderError> {
        if self
            .target
            .as_ref()
            .is_none_or(|t| t.size() != (width, height))
        {
            let target = ViewTarget::new(&self.gpu, width, height)?;
            let mut egui_renderer = self.rs.renderer.write();
            match self.texture {
                Some(id) => egui_renderer.update_egui_texture_from_wgpu_texture(
                    &self.rs.device,
                    &target.egui_view,
                    wgpu::FilterMode::Linear,
                    id,
                ),
                None => {
                    self.texture = Some(egui_renderer.register_native_texture(
                        &self.rs.device,
                        &target.egui_view,
                        wgpu::FilterMode::Linear,
                    ))
                }
            }
            self.target = Some(target);
        }
        let brush = self.brush_lines();
        let (Some(target), Some(subject)) = (&self.target, self.subject.as_mut()) else {
            return Ok(false);
        };
        let pose = subject.model.pose(self.clip, self.time);
        subject.gpu.update(&self.gpu, &subject.model, &pose);
        subject.gpu.advance_dynamics(&self.gpu, self.sim_time);
        let subject = &*subject;
        self.lines.clear();
        self.lines.extend(brush);
        if self.show.hairs {
            self.lines.extend_from_slice(&self.hair_lines);
        }
        if self.show.wireframe || self.show.skeleton {
            let m = subject.model.evaluate(&pose);
            if self.show.wireframe {
                overlay::wireframe(
                    &subject.model,
                    &subject.edges,
                    &m,
                    Vec4::new(0.3, 0.9, 1.0, 0.5),
                    &mut self.lines,
                );
            }
            if self.show.skeleton {
                overlay::skeleton(&subject.model, &m, &mut self.lines);
            }
        }
        let rest = subject.rest;
        let mut scene = FrameScene::new(self.orbit.camera(FOV_Y));
        scene.clear = CLEAR;
        scene.time = self.time;
        let stage = Stage::around(rest)
            .shadows(self.show.shadows)
            .fog(CLEAR, if self.show.fog { 0.3 } else { 0.0 })
            .light(DirectionalLight {
                direction: light_direction(self.light_azimuth, self.light_elevation),
                color: Vec3::splat(LIGHT_COLOR),
            });
        stage.apply(&mut scene);
        scene.fur.shells = self.show.shells;
        scene.fur.fins = self.show.fins;
        scene.fur.strands = self.show.strands;
        scene.fur.deep_shadows = self.show.deep_shadows;
        if let Some(g) = self.ground.as_ref().filter(|_| self.show.ground) {
            let mut o = SceneObject::new(&g.mesh, stage.ground_transform());
            o.material = Some(&g.material);
            scene.objects.push(o);
        }
        // Skinned parts move with the clip: left unculled (no posed bounds per frame).
        subject.gpu.add_to(&mut scene, self.show.fur);
        scene.lines = &self.lines;
        let started = Instant::now();
        self.stats = self.renderer.render(&self.gpu, &scene, target.views())?;
        target.present_to_egui(&self.gpu);
        self.render_ms = started.elapsed().as_secs_f64() * 1e3;
        Ok(true)
    }

    pub(super) fn central(&mut self, ui: &mut egui::Ui) -> bool {
        let size = ui.available_size();
        let (rect, response) = ui.allocate_exact_size(size, egui::Sense::click_and_drag());
        crate::commands::view::script::named(ui, crate::commands::view::script::VIEW, &response);
        let shift = ui.input(|i| i.modifiers.shift);
        let delta = response.drag_delta();
        let painting = self.groom_pointer(ui, &response);
        if painting {
            // The brush took the drag.
        } else if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
            || (response.dragged_by(egui::PointerButton::Primary) && shift)
        {
            self.orbit.pan(delta.x, delta.y, rect.height(), FOV_Y);
        } else if response.dragged_by(egui::PointerButton::Primary) {
            self.orbit.orbit(delta.x, delta.y);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.orbit.zoom(scroll / 40.0);
            }
        }
        let ppp = ui.pixels_per_point();
        let (w, h) = (
            (rect.width() * ppp).round() as u32,
            (rect.height() * ppp).round() as u32,
        );
        if self.gpu_failed || w == 0 || h == 0 {
            // Minimised or squeezed to nothing: nothing to draw.
            return false;
        }
        let drawn = match self.render_scene(w, h) {
            Ok(d) => d,
            Err(e) => {
                if matches!(e, RenderError::DeviceLost(_)) {
                    self.gpu_failed = true;
                }
                self.error = Some(format!("rendering: {e}"));
                false
            }
        };
        if let (true, Some(id)) = (drawn, self.texture) {
            ui.painter().image(
                id,
                rect,
                egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                Color32::WHITE,
            );
        } else if self.subject.is_none() {
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "drop a .gltf or .glb file here",
                egui::FontId::proportional(18.0),
                Color32::GRAY,
            );
        }
        drawn
    }
}
