//! Scripted runs of the viewer (`pelage view --script FILE`): a list of steps played through
//! egui's input as a person would work the window (a slider dragged, a field typed into, a
//! button clicked, a key pressed, a file dropped on it), with screenshots and checks between
//! them. Every step goes through the same widgets and handlers as real mouse and keyboard
//! input: the events are added to the frame's [`egui::RawInput`] before egui sees it.
//!
//! The widgets a script can name are the labelled ones the panels register with [`named`]
//! (their label text: "curl radius", "Save", "preset path", ...). A widget scrolled out of
//! view is first scrolled to, with the mouse wheel over its panel.

use egui::{Event, Modifiers, PointerButton, Pos2, RawInput, Rect, Response, Ui, Vec2};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One step of a script (a `[[step]]` table of the script file with one key).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Step {
    /// Draw this many frames.
    Frames(u32),
    /// Wait for background work to finish: `"bake"` or `"export"`.
    Wait(WaitFor),
    /// Press on a slider's track at `to` (0 = left end, 1 = right end), drag, release.
    Drag { widget: String, to: f32 },
    /// Click a button, checkbox or field.
    Click(String),
    /// Click a text field, select all that is in it and type `text` in its place.
    Type { widget: String, text: String },
    /// Press and release a key (egui's key names: "Space", "P", "F12", ...).
    Key(String),
    /// Drop a file on the window.
    Drop(PathBuf),
    /// Save a screenshot of the window (PNG).
    Screenshot(PathBuf),
    /// The window must be showing an error containing this text (compared ignoring case).
    ExpectError(String),
    /// The window must be showing the widget of this name (the "Play" button after a pause).
    Shows(String),
    /// Resize the window's inner area to [width, height] (as a person dragging its border).
    Resize([u32; 2]),
    /// Paint a brush stroke on the groom, as a drag of the brush over these points would
    /// (after its hit test): `{ brush = "density", value = 0.0, points = [[x, y, z], ...] }`
    /// (model space at rest) or `at = ["node name", ...]`, with `radius` (a fraction of the
    /// rest diagonal), `strength`, `falloff` and `mirror_x` as in a `pelage groom` strokes file.
    Stroke(crate::commands::groom::StrokeSpec),
    /// Drag with the left mouse button across the 3D view, from `from` to `to` (fractions of
    /// the view: [0, 0] its top left, [1, 1] its bottom right), in a few moves: with the
    /// Groom panel's brush on, a stroke painted through the hit test.
    DragView { from: [f32; 2], to: [f32; 2] },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WaitFor {
    /// The fur bake in flight (and any edit still being debounced) has arrived and been drawn.
    Bake,
    /// The export under way has been written.
    Export,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScriptFile {
    step: Vec<Step>,
}

/// Largest window side a `resize` step may ask for.
const MAX_WINDOW_SIDE: u32 = 8192;
/// Frames a `resize` step waits for the window to take its new size.
const RESIZE_FRAMES: u32 = 30;
/// Largest script file read.
const MAX_SCRIPT_BYTES: u64 = 4 << 20;
/// Most steps a script may hold, and most frames a `frames` step may ask for.
pub const MAX_STEPS: usize = 10_000;
pub const MAX_FRAMES: u32 = 10_000;
/// Frames a step may take before the run gives up (a widget that never shows, a bake that
/// never arrives).
const STEP_FRAME_LIMIT: u32 = 3_000;
/// The name the 3D view is registered under (for `drag_view`).
pub const VIEW: &str = "3D view";
/// Pointer moves a `drag_view` step takes from its start to its end (one a frame).
const DRAG_VIEW_MOVES: u32 = 6;
/// Frames a step waits for a widget it names to be drawn.
const MISSING_WIDGET_FRAMES: u32 = 10;

/// Reads a script file; errors name the file and the problem.
pub fn load(path: &Path) -> anyhow::Result<Vec<Step>> {
    let len = std::fs::metadata(path)
        .map_err(|e| anyhow::anyhow!("reading the script {}: {e}", path.display()))?
        .len();
    if len > MAX_SCRIPT_BYTES {
        anyhow::bail!(
            "the script {} is {len} bytes, more than the {MAX_SCRIPT_BYTES} allowed",
            path.display()
        );
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| anyhow::anyhow!("reading the script {}: {e}", path.display()))?;
    parse(&text).map_err(|e| anyhow::anyhow!("the script {}: {e}", path.display()))
}

/// Parses a script (`[[step]]` tables) and checks its limits. Relative paths in `drop` steps
/// stay relative to the working directory, like every other path the viewer is given.
pub fn parse(text: &str) -> Result<Vec<Step>, String> {
    let f: ScriptFile = toml::from_str(text).map_err(|e| e.to_string())?;
    if f.step.is_empty() {
        return Err("it has no [[step]]".into());
    }
    if f.step.len() > MAX_STEPS {
        return Err(format!(
            "{} steps, more than the {MAX_STEPS} allowed",
            f.step.len()
        ));
    }
    for (i, s) in f.step.iter().enumerate() {
        let bad = match s {
            Step::Frames(n) if !(1..=MAX_FRAMES).contains(n) => {
                Some(format!("frames = {n} is out of range 1..={MAX_FRAMES}"))
            }
            Step::Drag { to, .. } if !(0.0..=1.0).contains(to) => {
                Some(format!("drag to = {to} is outside 0..=1"))
            }
            Step::Key(k) if egui::Key::from_name(k).is_none() => {
                Some(format!("key \"{k}\" is not a key name egui knows"))
            }
            Step::Resize([w, h])
                if !(1..=MAX_WINDOW_SIDE).contains(w) || !(1..=MAX_WINDOW_SIDE).contains(h) =>
            {
                Some(format!(
                    "resize to {w}x{h} is outside 1..={MAX_WINDOW_SIDE} a side"
                ))
            }
            Step::Stroke(st) => check_stroke(st).err(),
            Step::DragView { from, to }
                if from.iter().chain(to).any(|x| !(0.0..=1.0).contains(x)) =>
            {
                Some(format!(
                    "drag_view from {from:?} to {to:?}: fractions of the view are 0..=1"
                ))
            }
            _ => None,
        };
        if let Some(b) = bad {
            return Err(format!("step {}: {b}", i + 1));
        }
    }
    Ok(f.step)
}

/// What can be checked of a stroke step before a model is loaded (its nodes and the groom's
/// length scale are checked when it is painted).
fn check_stroke(st: &crate::commands::groom::StrokeSpec) -> Result<(), String> {
    use crate::commands::groom as g;
    let bad = |e: String| format!("stroke: {e}");
    g::brush_from_spec(
        &st.brush,
        st.value.as_ref(),
        pelage_core::groom::MAX_LENGTH_SCALE,
    )
    .map_err(bad)?;
    g::check_radius_strength(st.radius, st.strength).map_err(bad)?;
    match (&st.at, &st.points) {
        (Some(_), Some(_)) => Err(bad("give `at` or `points`, not both".into())),
        (None, None) => Err(bad("give `at` (node names) or `points`".into())),
        _ => Ok(()),
    }
}

/// Where a named widget was drawn last frame, the part of it that was visible, and for a
/// slider its value.
#[derive(Debug, Clone, Copy)]
struct Placed {
    rect: Rect,
    clip: Rect,
    value: Option<f64>,
    /// The pass that drew it: a widget not drawn in the last pass is gone (a panel closed).
    pass: u64,
}

fn widget_id(name: &str) -> egui::Id {
    egui::Id::unique(("pelage-view-widget", name))
}

/// Registers a labelled widget so that scripts can find it by `name`.
pub fn named(ui: &Ui, name: &str, response: &Response) {
    register(ui, name, response, None);
}

/// [`named`] for a slider, with its value (for the script's log).
pub fn named_slider(ui: &Ui, name: &str, response: &Response, value: f64) {
    register(ui, name, response, Some(value));
}

fn register(ui: &Ui, name: &str, response: &Response, value: Option<f64>) {
    let placed = Placed {
        rect: response.rect,
        clip: ui.clip_rect(),
        value,
        pass: ui.ctx().cumulative_pass_nr(),
    };
    ui.ctx()
        .data_mut(|d| d.insert_temp(widget_id(name), placed));
}

fn placed(ctx: &egui::Context, name: &str) -> Option<Placed> {
    let now = ctx.cumulative_pass_nr();
    ctx.data(|d| d.get_temp::<Placed>(widget_id(name)))
        .filter(|p| p.pass + 1 >= now)
}

/// A file dropped by a script (what winit's drop gives egui, for a path).
#[derive(Debug)]
struct ScriptedDrop(PathBuf);

impl egui::DroppedFile for ScriptedDrop {
    fn path(&self) -> &Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

/// What the app tells the runner after a frame.
#[derive(Debug, Clone)]
pub struct Observed {
    /// The 3D view was drawn this frame.
    pub drawn: bool,
    /// No bake is in flight or waiting out its debounce, and the first one has arrived.
    pub bake_idle: bool,
    /// No export is being written.
    pub export_idle: bool,
    /// Time from the last bake edit to its fur being drawn, ms (the window shows it too).
    pub edit_to_fur_ms: Option<f64>,
    /// The error the window shows, if any.
    pub error: Option<String>,
}

/// What the runner wants from the app after a frame.
#[derive(Debug, PartialEq)]
pub enum Request {
    Nothing,
    Screenshot(PathBuf),
    Resize([u32; 2]),
    /// Paint this stroke; the app answers with [`Runner::stroke_done`].
    Stroke(Box<crate::commands::groom::StrokeSpec>),
    /// The script ended (Ok) or failed (Err): close the window.
    Finish(Result<(), String>),
}

/// Plays a script, a step at a time, one input event a frame.
#[derive(Debug)]
pub struct Runner {
    steps: Vec<Step>,
    at: usize,
    /// The input event sequence's position within the current step.
    phase: u32,
    /// Frames spent in the current step.
    frames_in_step: u32,
    /// The value of the slider being dragged before the drag.
    before: Option<f64>,
    /// An error a script's `expect_error` has seen (it no longer fails the run).
    acknowledged: Option<String>,
    shot_pending: Option<PathBuf>,
    /// One line per step done.
    pub log: Vec<String>,
    /// Frames drawn while the script ran.
    pub frames: u32,
}

impl Runner {
    pub fn new(steps: Vec<Step>) -> Runner {
        Runner {
            steps,
            at: 0,
            phase: 0,
            frames_in_step: 0,
            before: None,
            acknowledged: None,
            shot_pending: None,
            log: Vec::new(),
            frames: 0,
        }
    }

    fn step(&self) -> Option<&Step> {
        self.steps.get(self.at)
    }

    fn next(&mut self, line: String) {
        self.log.push(format!("step {}: {line}", self.at + 1));
        self.at += 1;
        self.phase = 0;
        self.frames_in_step = 0;
        self.before = None;
    }

    /// Adds this frame's events for the current step to `raw` (before egui reads it).
    pub fn input(&mut self, ctx: &egui::Context, raw: &mut RawInput) {
        let Some(step) = self.step().cloned() else {
            return;
        };
        if let Step::DragView { from, to } = &step {
            if let Some(v) = placed(ctx, VIEW) {
                let at = |f: [f32; 2]| v.rect.lerp_inside(Vec2::new(f[0], f[1]));
                let (a, b) = (at(*from), at(*to));
                let press = |pressed: bool, pos: Pos2| Event::PointerButton {
                    pos,
                    button: PointerButton::Primary,
                    pressed,
                    modifiers: Modifiers::NONE,
                };
                match self.phase {
                    0 => raw.events.push(Event::PointerMoved(a)),
                    1 => raw.events.push(press(true, a)),
                    k if k < 2 + DRAG_VIEW_MOVES => {
                        let t = (k - 1) as f32 / DRAG_VIEW_MOVES as f32;
                        raw.events.push(Event::PointerMoved(a.lerp(b, t)));
                    }
                    k if k == 2 + DRAG_VIEW_MOVES => raw.events.push(press(false, b)),
                    _ => {}
                }
                self.phase += 1;
            }
            return;
        }
        let widget = match &step {
            Step::Drag { widget, .. } | Step::Type { widget, .. } => Some(widget.as_str()),
            Step::Click(w) => Some(w.as_str()),
            _ => None,
        };
        let press = |pos: Pos2, pressed: bool| Event::PointerButton {
            pos,
            button: PointerButton::Primary,
            pressed,
            modifiers: Modifiers::NONE,
        };
        if let Some(name) = widget {
            // Find it, and scroll it into view first.
            let Some(p) = placed(ctx, name) else {
                return;
            };
            if !p.clip.contains_rect(p.rect) {
                let over = p.clip.center();
                let dy = if p.rect.top() < p.clip.top() {
                    p.clip.top() - p.rect.top() + 8.0
                } else {
                    p.clip.bottom() - p.rect.bottom() - 8.0
                };
                raw.events.push(Event::PointerMoved(over));
                raw.events.push(Event::MouseWheel {
                    unit: egui::MouseWheelUnit::Point,
                    delta: Vec2::new(0.0, dy.clamp(-200.0, 200.0)),
                    phase: egui::TouchPhase::Move,
                    source: egui::MouseWheelSource::Unknown,
                    modifiers: Modifiers::NONE,
                });
                return;
            }
            let at = match &step {
                Step::Drag { to, .. } => {
                    // The track is the slider's first `slider_width` points, less the handle.
                    let w = ctx.global_style().spacing.slider_width;
                    let r = p.rect.height() / 2.5;
                    let x = p.rect.left() + r + (w - 2.0 * r).max(0.0) * to;
                    Pos2::new(x, p.rect.center().y)
                }
                _ => p.rect.center(),
            };
            // A click's press and release come in one frame: at a software rasteriser's frame
            // rate a person's click is over before the next frame, and egui takes a press
            // held longer than `max_click_duration` for something else.
            match (self.phase, &step) {
                (0, _) => {
                    self.before = p.value;
                    raw.events
                        .push(Event::PointerMoved(at - Vec2::new(12.0, 0.0)));
                }
                (1, Step::Drag { .. }) => {
                    raw.events.push(Event::PointerMoved(at));
                    raw.events.push(press(at, true));
                }
                (1, _) => {
                    raw.events.push(Event::PointerMoved(at));
                    raw.events.push(press(at, true));
                    raw.events.push(press(at, false));
                }
                (2, Step::Drag { .. }) => {
                    raw.events
                        .push(Event::PointerMoved(at + Vec2::new(0.5, 0.0)));
                    raw.events.push(Event::PointerMoved(at));
                }
                (3, Step::Drag { .. }) => raw.events.push(press(at, false)),
                (2, Step::Type { .. }) => raw.events.push(Event::Key {
                    key: egui::Key::A,
                    physical_key: None,
                    pressed: true,
                    repeat: false,
                    modifiers: Modifiers::COMMAND,
                }),
                (3, Step::Type { text, .. }) => {
                    raw.events.push(Event::Text(text.clone()));
                    raw.events.push(Event::Key {
                        key: egui::Key::Enter,
                        physical_key: None,
                        pressed: true,
                        repeat: false,
                        modifiers: Modifiers::NONE,
                    });
                }
                _ => {}
            }
            self.phase += 1;
            return;
        }
        match step {
            Step::Key(name) => {
                if let Some(key) = egui::Key::from_name(&name) {
                    raw.events.push(Event::Key {
                        key,
                        physical_key: None,
                        pressed: self.phase == 0,
                        repeat: false,
                        modifiers: Modifiers::NONE,
                    });
                }
                self.phase += 1;
            }
            Step::Drop(path) if self.phase == 0 => {
                raw.dropped_files.push(Arc::new(ScriptedDrop(path)));
                self.phase += 1;
            }
            _ => {}
        }
    }

    /// Moves the script on after a frame; says what the app must do.
    pub fn after_frame(&mut self, ctx: &egui::Context, seen: &Observed) -> Request {
        if seen.drawn {
            self.frames += 1;
        }
        let Some(step) = self.step().cloned() else {
            return Request::Finish(Ok(()));
        };
        // An error fails the run unless the step expects it; an input step under way may
        // cause one (a dropped file that will not load): the step after it judges.
        let causing = self.phase > 0
            && matches!(
                step,
                Step::Drag { .. }
                    | Step::DragView { .. }
                    | Step::Click(_)
                    | Step::Type { .. }
                    | Step::Key(_)
                    | Step::Drop(_)
            );
        if let Some(e) = &seen.error
            && self.acknowledged.as_ref() != Some(e)
            && !causing
            && !matches!(step, Step::ExpectError(_))
        {
            return Request::Finish(Err(format!(
                "step {}: the window shows an error: {e}",
                self.at + 1
            )));
        }
        self.frames_in_step += 1;
        if self.frames_in_step > STEP_FRAME_LIMIT {
            return Request::Finish(Err(format!(
                "step {} ({step:?}) did not finish in {STEP_FRAME_LIMIT} frames",
                self.at + 1
            )));
        }
        // A widget may take a frame or two to appear (a panel opening, a first layout).
        let give_up = self.frames_in_step > MISSING_WIDGET_FRAMES;
        let widget_missing = |name: &str| {
            if give_up {
                Request::Finish(Err(format!(
                    "step {}: no widget \"{name}\" in the window",
                    self.at + 1
                )))
            } else {
                Request::Nothing
            }
        };
        match &step {
            Step::Frames(n) => {
                if seen.drawn {
                    self.phase += 1;
                }
                if self.phase >= *n {
                    self.next(format!("drew {n} frames"));
                }
            }
            Step::Wait(WaitFor::Bake) => {
                if seen.bake_idle && seen.drawn {
                    let line = match seen.edit_to_fur_ms {
                        Some(ms) => {
                            format!("the bake has arrived ({ms:.0} ms from the edit to the fur)")
                        }
                        None => "the bake has arrived".into(),
                    };
                    self.next(line);
                }
            }
            Step::Wait(WaitFor::Export) => {
                if seen.export_idle {
                    self.next("the export is written".into());
                }
            }
            Step::Drag { widget, to } => {
                let Some(p) = placed(ctx, widget) else {
                    return widget_missing(widget);
                };
                if self.phase >= 4 {
                    let show = |v: Option<f64>| v.map_or_else(|| "?".into(), |v| format!("{v:.4}"));
                    let line = format!(
                        "dragged \"{widget}\" to {to:.2} of its track: {} -> {}",
                        show(self.before),
                        show(p.value)
                    );
                    self.next(line);
                }
            }
            Step::Click(name) => {
                if placed(ctx, name).is_none() {
                    return widget_missing(name);
                }
                if self.phase >= 2 {
                    self.next(format!("clicked \"{name}\""));
                }
            }
            Step::Type { widget, text } => {
                if placed(ctx, widget).is_none() {
                    return widget_missing(widget);
                }
                if self.phase >= 4 {
                    self.next(format!("typed \"{text}\" into \"{widget}\""));
                }
            }
            Step::Key(name) => {
                if self.phase >= 2 {
                    self.next(format!("pressed {name}"));
                }
            }
            Step::Drop(path) => {
                if self.phase >= 1 {
                    self.next(format!("dropped {}", path.display()));
                }
            }
            Step::Screenshot(path) => {
                if self.phase == 0 {
                    self.phase = 1;
                    self.shot_pending = Some(path.clone());
                    return Request::Screenshot(path.clone());
                }
                self.phase += 1;
            }
            Step::Resize([w, h]) => {
                if self.phase == 0 {
                    self.phase = 1;
                    return Request::Resize([*w, *h]);
                }
                self.phase += 1;
                let size = ctx.content_rect().size() * ctx.pixels_per_point();
                let now = [size.x.round() as u32, size.y.round() as u32];
                // The 3D view may be squeezed to nothing at a small size: not drawn, no error.
                if now == [*w, *h] {
                    self.next(format!("resized the window to {w}x{h}"));
                } else if self.phase > RESIZE_FRAMES {
                    return Request::Finish(Err(format!(
                        "step {}: the window did not take the size {w}x{h} (it is {}x{})",
                        self.at + 1,
                        now[0],
                        now[1]
                    )));
                }
            }
            Step::DragView { from, to } => {
                if placed(ctx, VIEW).is_none() {
                    return widget_missing(VIEW);
                }
                if self.phase > 2 + DRAG_VIEW_MOVES {
                    self.next(format!(
                        "dragged across the 3D view from {from:?} to {to:?}"
                    ));
                }
            }
            Step::Stroke(spec) => {
                if self.phase == 0 {
                    self.phase = 1;
                    return Request::Stroke(Box::new(spec.clone()));
                }
            }
            Step::Shows(name) => {
                if placed(ctx, name).is_none() {
                    return widget_missing(name);
                }
                self.next(format!("the window shows \"{name}\""));
            }
            Step::ExpectError(text) => match &seen.error {
                Some(e) if e.to_lowercase().contains(&text.to_lowercase()) => {
                    self.acknowledged = Some(e.clone());
                    self.next(format!("the window shows the error: {e}"));
                }
                other => {
                    // The error may take a frame to show (a drop is handled in the next
                    // frame); after that it must be there.
                    self.phase += 1;
                    if self.phase > 3 {
                        return Request::Finish(Err(format!(
                            "step {}: expected an error containing \"{text}\"; the window shows {}",
                            self.at + 1,
                            other
                                .as_ref()
                                .map_or_else(|| "none".to_owned(), |e| format!("\"{e}\""))
                        )));
                    }
                }
            },
        }
        if self.at >= self.steps.len() {
            Request::Finish(Ok(()))
        } else {
            Request::Nothing
        }
    }

    /// The stroke a [`Request::Stroke`] asked for was painted (the log's line) or refused.
    pub fn stroke_done(&mut self, result: Result<String, String>) -> Request {
        match result {
            Ok(line) => {
                self.next(line);
                if self.at >= self.steps.len() {
                    Request::Finish(Ok(()))
                } else {
                    Request::Nothing
                }
            }
            Err(e) => Request::Finish(Err(format!("step {}: {e}", self.at + 1))),
        }
    }

    /// A screenshot arrived and was written (or not).
    pub fn screenshot_saved(
        &mut self,
        path: &Path,
        size: [usize; 2],
        result: &Result<(), String>,
    ) -> Option<Request> {
        if self.shot_pending.as_deref() != Some(path) {
            return None;
        }
        self.shot_pending = None;
        if let Err(e) = result {
            return Some(Request::Finish(Err(e.clone())));
        }
        self.next(format!(
            "wrote the screenshot {} ({}x{})",
            path.display(),
            size[0],
            size[1]
        ));
        (self.at >= self.steps.len()).then_some(Request::Finish(Ok(())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scripts_parse_and_bad_ones_are_refused() {
        let steps = parse(
            r#"
            [[step]]
            wait = "bake"
            [[step]]
            drag = { widget = "curl radius", to = 0.8 }
            [[step]]
            type = { widget = "preset path", text = "a.toml" }
            [[step]]
            click = "Save"
            [[step]]
            shows = "Play"
            [[step]]
            key = "Space"
            [[step]]
            drop = "x.glb"
            [[step]]
            expect_error = "x.glb"
            [[step]]
            frames = 2
            [[step]]
            resize = [320, 200]
            [[step]]
            screenshot = "s.png"
            [[step]]
            stroke = { brush = "density", value = 0.0, at = ["head"], radius = 0.2 }
            [[step]]
            drag_view = { from = [0.2, 0.5], to = [0.4, 0.5] }
            "#,
        )
        .unwrap();
        assert_eq!(steps.len(), 13);
        assert!(matches!(&steps[11], Step::Stroke(s) if s.brush == "density" && s.radius == 0.2));
        assert_eq!(
            steps[1],
            Step::Drag {
                widget: "curl radius".into(),
                to: 0.8
            }
        );
        assert_eq!(steps[9], Step::Resize([320, 200]));
        assert_eq!(steps[10], Step::Screenshot("s.png".into()));
        for (bad, says) in [
            ("", "step"),
            ("[[step]]\nclik = \"Save\"", "clik"),
            ("[[step]]\nframes = 0", "out of range"),
            ("[[step]]\ndrag = { widget = \"a\", to = 2.0 }", "outside"),
            (
                "[[step]]\ndrag = { widget = \"a\", to = 0.5, by = 1 }",
                "by",
            ),
            ("[[step]]\nkey = \"Sapce\"", "Sapce"),
            ("[[step]]\nwait = \"forever\"", "forever"),
            ("[[step]]\nresize = [0, 100]", "outside"),
            ("[[step]]\nresize = [100]", "resize"),
            (
                "[[step]]\nframes = 1\n[[step]]\nstroke = { brush = \"fur\", points = [[0, 0, 0]] }",
                "step 2: stroke: unknown brush",
            ),
            (
                "[[step]]\nstroke = { brush = \"density\", value = 2.0, points = [[0, 0, 0]] }",
                "out of range",
            ),
            (
                "[[step]]\ndrag_view = { from = [0.2, 1.5], to = [0.4, 0.5] }",
                "fractions",
            ),
            (
                "[[step]]\nstroke = { brush = \"clump\", value = 0.5 }",
                "give `at`",
            ),
            (
                "[[step]]\nstroke = { brush = \"comb\", points = [[0, 0, 0]], radius = 0.0 }",
                "radius",
            ),
        ] {
            let e = parse(bad).unwrap_err();
            assert!(e.contains(says), "{bad:?}: {e}");
        }
    }

    #[test]
    fn the_runner_waits_then_finishes() {
        let ctx = egui::Context::default();
        let mut r = Runner::new(vec![Step::Wait(WaitFor::Bake), Step::Frames(2)]);
        let busy = Observed {
            drawn: true,
            bake_idle: false,
            export_idle: true,
            edit_to_fur_ms: None,
            error: None,
        };
        let idle = Observed {
            bake_idle: true,
            ..busy.clone()
        };
        assert_eq!(r.after_frame(&ctx, &busy), Request::Nothing);
        assert_eq!(r.after_frame(&ctx, &idle), Request::Nothing);
        assert_eq!(r.log.len(), 1);
        assert_eq!(r.after_frame(&ctx, &idle), Request::Nothing);
        assert_eq!(r.after_frame(&ctx, &idle), Request::Finish(Ok(())));
        assert_eq!(r.log.len(), 2);
    }

    #[test]
    fn an_unexpected_error_fails_the_run_and_an_expected_one_does_not() {
        let ctx = egui::Context::default();
        let shown = Observed {
            drawn: true,
            bake_idle: true,
            export_idle: true,
            edit_to_fur_ms: None,
            error: Some("loading bad.glb: not a glTF".into()),
        };
        let mut r = Runner::new(vec![Step::Frames(1)]);
        assert!(
            matches!(r.after_frame(&ctx, &shown), Request::Finish(Err(e)) if e.contains("bad.glb"))
        );
        let mut r = Runner::new(vec![Step::ExpectError("BAD.GLB".into()), Step::Frames(2)]);
        assert_eq!(r.after_frame(&ctx, &shown), Request::Nothing);
        assert_eq!(r.after_frame(&ctx, &shown), Request::Nothing);
        assert_eq!(r.after_frame(&ctx, &shown), Request::Finish(Ok(())));
        let mut r = Runner::new(vec![Step::ExpectError("missing".into())]);
        let none = Observed {
            error: None,
            ..shown
        };
        let mut last = Request::Nothing;
        for _ in 0..5 {
            last = r.after_frame(&ctx, &none);
        }
        assert!(matches!(last, Request::Finish(Err(e)) if e.contains("missing")));
    }

    #[test]
    fn a_missing_widget_fails_the_step() {
        let ctx = egui::Context::default();
        let mut r = Runner::new(vec![Step::Click("Nowhere".into())]);
        let seen = Observed {
            drawn: true,
            bake_idle: true,
            export_idle: true,
            edit_to_fur_ms: None,
            error: None,
        };
        for _ in 0..MISSING_WIDGET_FRAMES {
            assert_eq!(r.after_frame(&ctx, &seen), Request::Nothing);
        }
        assert!(
            matches!(r.after_frame(&ctx, &seen), Request::Finish(Err(e)) if e.contains("Nowhere"))
        );
    }
}
