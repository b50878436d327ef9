//! The browser glue: a [`Viewer`] on a canvas through WebGPU, exported to the page's script
//! (`www/main.js`) with wasm-bindgen. The script owns the event loop (requestAnimationFrame),
//! the pointer and the panel; it calls [`Page::frame`] once a frame and the setters when a
//! control moves. Every failure comes back to the script as an `Error` with a message to show.

use crate::viewer::{BrushKind, Controls, Viewer};
use pelage_render::GpuContext;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

/// Log lines and panics go to the browser's console.
#[wasm_bindgen(start)]
fn main() {
    std::panic::set_hook(Box::new(|info| {
        web_sys::console::error_1(&format!("pelage panicked: {info}").into());
    }));
    let _ = log::set_logger(&ConsoleLog).map(|()| log::set_max_level(log::LevelFilter::Info));
}

struct ConsoleLog;

impl log::Log for ConsoleLog {
    fn enabled(&self, m: &log::Metadata<'_>) -> bool {
        m.level() <= log::Level::Info || m.target().starts_with("pelage")
    }

    fn log(&self, r: &log::Record<'_>) {
        if !self.enabled(r.metadata()) {
            return;
        }
        let line = JsValue::from(format!("{} {}: {}", r.level(), r.target(), r.args()));
        match r.level() {
            log::Level::Error => web_sys::console::error_1(&line),
            log::Level::Warn => web_sys::console::warn_1(&line),
            _ => web_sys::console::log_1(&line),
        }
    }

    fn flush(&self) {}
}

fn js_error(message: impl std::fmt::Display) -> JsError {
    JsError::new(&message.to_string())
}

/// The viewer on a canvas.
#[wasm_bindgen]
pub struct Page {
    viewer: Viewer,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    canvas: HtmlCanvasElement,
    /// The frame's resolve target, copied to the canvas: see [`Frame`].
    frame: Option<Frame>,
    /// Set when the GPU has finished the work watched by [`Page::watch_gpu`].
    gpu_done: Arc<AtomicBool>,
}

/// A real sRGB texture the frame resolves into before it is copied to the canvas. Resolving
/// straight into the canvas's sRGB *view* left the colour unencoded (too dark) under Chrome's
/// WebGPU on SwiftShader; a copy between formats that differ only in sRGB-ness moves the
/// encoded bytes as they are, which every implementation must do alike.
struct Frame {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
}

impl Frame {
    fn new(device: &wgpu::Device, format: wgpu::TextureFormat, width: u32, height: u32) -> Frame {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("pelage-web::Frame"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        Frame { texture, view }
    }
}

/// Opens WebGPU on `canvas` and builds the scene (the creature, its fur bake, the pipelines).
/// Fails with a message when the browser has no WebGPU adapter.
#[wasm_bindgen]
pub async fn start(canvas: HtmlCanvasElement) -> Result<Page, JsError> {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::BROWSER_WEBGPU;
    let instance = wgpu::Instance::new(desc);
    let surface = (instance.create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone())))
        .map_err(|e| js_error(format!("cannot draw on the canvas: {e}")))?;
    let adapter = (instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        compatible_surface: Some(&surface),
        ..Default::default()
    }))
    .await
    .map_err(|e| js_error(format!("this browser offers no WebGPU adapter: {e}")))?;
    let limits = wgpu::Limits::default().using_resolution(adapter.limits());
    let (device, queue) = (adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("pelage-web::device"),
        required_features: adapter.features() & GpuContext::OPTIONAL_FEATURES,
        required_limits: limits,
        ..Default::default()
    }))
    .await
    .map_err(|e| js_error(format!("the WebGPU adapter refused a device: {e}")))?;
    let ctx = GpuContext::from_parts(instance, adapter, device, queue);
    ctx.install_error_handler();
    let (width, height) = (canvas.width().max(1), canvas.height().max(1));
    let mut config = (surface.get_default_config(&ctx.adapter, width, height))
        .ok_or_else(|| js_error("the canvas offers no surface format"))?;
    // The renderer writes linear colour into the sRGB twin of the canvas's (plain) format,
    // copied to the canvas as it is (see `Frame`).
    let view_format = config.format.add_srgb_suffix();
    config.usage |= wgpu::TextureUsages::COPY_DST;
    config.present_mode = wgpu::PresentMode::Fifo;
    surface.configure(&ctx.device, &config);
    let viewer = Viewer::new(ctx, view_format).map_err(js_error)?;
    Ok(Page {
        viewer,
        surface,
        config,
        canvas,
        frame: None,
        gpu_done: Arc::new(AtomicBool::new(false)),
    })
}

#[wasm_bindgen]
impl Page {
    /// Draws a frame `dt` seconds after the last, at the canvas's current size.
    pub fn frame(&mut self, dt: f32) -> Result<(), JsError> {
        let (w, h) = (self.canvas.width().max(1), self.canvas.height().max(1));
        if (w, h) != (self.config.width, self.config.height) {
            self.config.width = w;
            self.config.height = h;
            self.surface
                .configure(&self.viewer.context().device, &self.config);
        }
        let texture = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(());
            }
            other => {
                // Outdated or lost: configure again and draw the next frame.
                log::warn!("canvas texture: {other:?}");
                self.surface
                    .configure(&self.viewer.context().device, &self.config);
                return Ok(());
            }
        };
        let device = &self.viewer.context().device;
        let format = self.config.format.add_srgb_suffix();
        let frame = match self.frame.take() {
            Some(f) if f.texture.size() == texture.texture.size() => f,
            _ => Frame::new(device, format, w, h),
        };
        let frame = self.frame.insert(frame);
        self.viewer.frame(dt, &frame.view, w, h).map_err(js_error)?;
        let ctx = self.viewer.context();
        let mut enc = ctx.device.create_command_encoder(&Default::default());
        enc.copy_texture_to_texture(
            frame.texture.as_image_copy(),
            texture.texture.as_image_copy(),
            texture.texture.size(),
        );
        ctx.queue.submit([enc.finish()]);
        ctx.queue.present(texture);
        Ok(())
    }

    /// Watches the work submitted so far: [`Page::gpu_caught_up`] turns true once the GPU has
    /// finished it (how the page times its first frame as drawn, not merely submitted).
    pub fn watch_gpu(&mut self) {
        let done = Arc::new(AtomicBool::new(false));
        self.gpu_done = done.clone();
        (self.viewer.context().queue)
            .on_submitted_work_done(move || done.store(true, Ordering::Relaxed));
    }

    /// Whether the GPU has finished the work [`Page::watch_gpu`] watched.
    pub fn gpu_caught_up(&self) -> bool {
        self.gpu_done.load(Ordering::Relaxed)
    }

    /// Turns the camera by a drag of `dx`, `dy` CSS pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.viewer.orbit.orbit(dx, dy);
    }

    /// Moves the camera's target by a drag of `dx`, `dy` pixels in a view `height` tall.
    pub fn pan(&mut self, dx: f32, dy: f32, height: f32) {
        self.viewer.orbit.pan(dx, dy, height, crate::viewer::FOV_Y);
    }

    /// Zooms by wheel `steps` (positive is closer).
    pub fn zoom(&mut self, steps: f32) {
        self.viewer.orbit.zoom(steps);
    }

    /// Plays or pauses the clip.
    pub fn set_playing(&mut self, playing: bool) {
        self.viewer.set_playing(playing);
    }

    /// Jumps to `time` seconds into the clip.
    pub fn seek(&mut self, time: f32) {
        self.viewer.seek(time);
    }

    /// The controls in effect, as JSON (see [`Controls`]).
    pub fn controls(&self) -> String {
        serde_json::to_string(&self.viewer.controls()).unwrap_or_default()
    }

    /// Sets the controls from JSON (see [`Controls`]); returns whether the fur was re-baked.
    pub fn set_controls(&mut self, json: &str) -> Result<bool, JsError> {
        let controls: Controls =
            serde_json::from_str(json).map_err(|e| js_error(format!("controls: {e}")))?;
        self.viewer.set_controls(controls).map_err(js_error)
    }

    /// Shows the glTF/GLB file `bytes` named `name` with the default fur.
    pub fn load_gltf(&mut self, name: &str, bytes: &[u8]) -> Result<(), JsError> {
        self.viewer.load_gltf(name, bytes).map_err(js_error)
    }

    /// Starts a stroke of the brush `kind` ("comb" or "length") at the pointer's NDC `x`, `y`
    /// (right and up, -1..1): `value` is a length in look lengths (a comb ignores it),
    /// `radius` a fraction of the subject's size. Returns whether the groom changed.
    pub fn brush_begin(
        &mut self,
        kind: &str,
        value: f32,
        radius: f32,
        x: f32,
        y: f32,
    ) -> Result<bool, JsError> {
        let kind = match kind {
            "comb" => BrushKind::Comb,
            "length" => BrushKind::Length,
            other => return Err(js_error(format!("unknown brush {other:?} (comb, length)"))),
        };
        let ndc = glam::Vec2::new(x, y);
        (self.viewer.brush_begin(kind, value, radius, ndc)).map_err(js_error)
    }

    /// Carries the stroke under way on to the pointer's NDC `x`, `y`.
    pub fn brush_move(&mut self, x: f32, y: f32) -> Result<bool, JsError> {
        (self.viewer.brush_move(glam::Vec2::new(x, y))).map_err(js_error)
    }

    /// Ends the stroke under way.
    pub fn brush_end(&mut self) {
        self.viewer.brush_end();
    }

    /// The opened .glb with the painted groom and the current fur as its `PELAGE_fur`
    /// extension; an error for the built-in creature, which has no file.
    pub fn groomed_glb(&self) -> Result<Vec<u8>, JsError> {
        self.viewer.groomed_glb().map_err(js_error)
    }

    /// Frames, bakes, the last frame's counts and the clip's time, as JSON (see
    /// [`crate::viewer::Report`]).
    pub fn report(&self) -> String {
        serde_json::to_string(&self.viewer.report()).unwrap_or_default()
    }
}

/// Every WGSL module pelage composes, as JSON `[[name, source], ...]`: the page `shaders.html`
/// compiles each with the browser's own WGSL compiler, which is stricter than naga in places
/// (uniformity of derivatives), so the browser test catches what the native tests cannot.
#[wasm_bindgen]
pub fn shader_sources() -> String {
    serde_json::to_string(&pelage_render::shaders::all()).unwrap_or_default()
}
