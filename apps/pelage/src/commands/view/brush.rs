//! Grooming in the viewer: the brush the Groom panel sets, the character's groom with its undo
//! and redo stacks, the canvas strokes paint through (`pelage groom`'s, of the furry
//! primitives at rest), and the hit test that turns the cursor into a stroke point.
//!
//! The hit test casts the cursor's ray against the furry primitives at the *current* pose and
//! carries the hit (triangle and barycentrics) over to the same triangle at rest, where the
//! canvas lies: a moving character can be painted as it is shown. Consecutive points of one
//! drag are one stroke: each new point repaints the stroke so far from the groom as it was
//! when the drag began (so a drag paints what a `[[stroke]]` of `pelage groom` with the same
//! points paints, and a brush weaker than 1 does not pile up where the points overlap).

use crate::commands::groom::{self as groom_cmd};
use glam::{Vec3, Vec4};
use pelage_core::groom::{Brush, Falloff, Groom, GroomCanvas, MapKind, Stroke};
use pelage_core::groom_pick;
use pelage_core::mesh::Mesh;
use pelage_core::model::Model;
use pelage_render::LineVertex;

/// Groom snapshots the undo stack keeps.
pub const UNDO_DEPTH: usize = 32;
/// A new stroke point is taken when the cursor's hit has moved this fraction of the radius.
const POINT_SPACING: f32 = 0.2;
/// Most points one stroke takes: each new point repaints the stroke so far, so a longer drag
/// ends its stroke and goes on as another from its last point (where a brush weaker than 1
/// then paints twice).
const MAX_STROKE_POINTS: usize = 64;

/// The brushes the panel offers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BrushKind {
    Comb,
    Length,
    Density,
    Clump,
    Color,
    Smooth,
}

impl BrushKind {
    pub const ALL: [BrushKind; 6] = [
        BrushKind::Comb,
        BrushKind::Length,
        BrushKind::Density,
        BrushKind::Clump,
        BrushKind::Color,
        BrushKind::Smooth,
    ];

    pub fn name(self) -> &'static str {
        match self {
            BrushKind::Comb => "comb",
            BrushKind::Length => "length",
            BrushKind::Density => "density",
            BrushKind::Clump => "clump",
            BrushKind::Color => "colour",
            BrushKind::Smooth => "smooth",
        }
    }
}

/// What the Groom panel sets: the brush and its value, size and strength.
#[derive(Debug, Clone, PartialEq)]
pub struct BrushSettings {
    pub kind: BrushKind,
    /// Length in look lengths (up to the groom's `length_max`).
    pub length: f32,
    /// Density 0 (bald) .. 1.
    pub density: f32,
    /// Clump strength 0..1.
    pub clump: f32,
    /// Linear RGB tint.
    pub color: [f32; 3],
    /// The map a smoothing brush smooths.
    pub smooth: MapKind,
    /// Fraction of the model's rest diagonal.
    pub radius: f32,
    pub strength: f32,
    pub falloff: Falloff,
    pub mirror_x: bool,
}

impl Default for BrushSettings {
    fn default() -> BrushSettings {
        BrushSettings {
            kind: BrushKind::Density,
            length: 1.0,
            density: 0.0,
            clump: 0.8,
            color: [0.8, 0.5, 0.3],
            smooth: MapKind::Density,
            radius: 0.05,
            strength: 1.0,
            falloff: Falloff::Smooth,
            mirror_x: false,
        }
    }
}

impl BrushSettings {
    /// The brush, its value clamped to what the groom takes.
    pub fn brush(&self, length_max: f32) -> Brush {
        match self.kind {
            BrushKind::Comb => Brush::Comb,
            BrushKind::Length => Brush::Length(self.length.clamp(0.0, length_max)),
            BrushKind::Density => Brush::Density(self.density.clamp(0.0, 1.0)),
            BrushKind::Clump => Brush::Clump(self.clump.clamp(0.0, 1.0)),
            BrushKind::Color => Brush::Color(self.color.map(|c| c.clamp(0.0, 1.0))),
            BrushKind::Smooth => Brush::Smooth(self.smooth),
        }
    }
}

/// The cursor's hit on the model (pelage-core's, shared with the web page).
pub use pelage_core::groom_pick::{Hit, pick_ray};

/// A drag under way: the groom before it and the stroke so far.
#[derive(Debug)]
struct Active {
    before: Groom,
    stroke: Stroke,
    /// Texels the stroke has changed so far.
    changed: usize,
}

/// The character's groom and everything painting it needs.
#[derive(Debug)]
pub struct Grooming {
    pub groom: Groom,
    /// The furry primitives at rest (the canvas's surface and the hit test's rest side).
    rest_meshes: Vec<Mesh>,
    /// What strokes paint through; `Err` says why the model cannot be painted.
    pub canvas: Result<GroomCanvas, String>,
    /// The canvas overlap warning, when over 5%.
    pub overlap_warning: Option<String>,
    /// The rest diagonal a brush radius is a fraction of.
    pub diagonal: f32,
    undo: Vec<Groom>,
    redo: Vec<Groom>,
    active: Option<Active>,
    /// Whether the groom changed since it was loaded or saved.
    pub edited: bool,
}

impl Grooming {
    /// The groom of `model` (`groom`: the one its file carries), with its canvas at the size
    /// of the groom's maps (512 square when it has none).
    pub fn new(model: &Model, groom: Groom, name: &str) -> Grooming {
        let rest_meshes = groom_pick::rest_meshes(model);
        let (w, h) = groom_cmd::map_size(&groom);
        let canvas = groom_pick::canvas(&rest_meshes, w, h, groom.tex_coord, name);
        let overlap_warning = canvas.as_ref().ok().and_then(groom_cmd::overlap_warning);
        Grooming {
            groom,
            rest_meshes,
            canvas,
            overlap_warning,
            diagonal: groom_pick::rest_diagonal(model),
            undo: Vec::new(),
            redo: Vec::new(),
            active: None,
            edited: false,
        }
    }

    /// The groom to grow the fur with (`None` when it has no map: the preset's fur alike).
    pub fn coat_groom(&self) -> Option<&Groom> {
        (!self.groom.is_empty()).then_some(&self.groom)
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    pub fn painting(&self) -> bool {
        self.active.is_some()
    }

    /// Starts a stroke of `settings`; its points come with [`Self::extend`].
    pub fn begin(&mut self, settings: &BrushSettings) {
        let stroke = Stroke {
            brush: settings.brush(self.groom.length_max),
            points: Vec::new(),
            radius: settings.radius.max(1e-6) * self.diagonal,
            strength: settings.strength.clamp(0.0, 1.0),
            falloff: settings.falloff,
            mirror_x: settings.mirror_x,
        };
        self.begin_stroke(stroke);
    }

    /// Starts `stroke` (its points, if any, are ignored: they come with [`Self::extend`]).
    pub fn begin_stroke(&mut self, mut stroke: Stroke) {
        self.end();
        stroke.points.clear();
        self.active = Some(Active {
            before: self.groom.clone(),
            stroke,
            changed: 0,
        });
    }

    /// Adds `point` (rest space) to the stroke under way and paints the stroke so far; returns
    /// whether the groom changed (the GPU's copy must be updated). A point too close to the
    /// last is skipped, unless `force`; a comb paints from its second point on.
    pub fn extend(&mut self, point: Vec3, force: bool) -> bool {
        let Ok(canvas) = &self.canvas else {
            return false;
        };
        let Some(a) = self.active.as_mut() else {
            return false;
        };
        if !point.is_finite() {
            return false;
        }
        if let Some(last) = a.stroke.points.last()
            && !force
            && last.distance(point) < a.stroke.radius * POINT_SPACING
        {
            return false;
        }
        if a.stroke.points.len() >= MAX_STROKE_POINTS {
            // A very long drag: this part is done, the rest is a new stroke from here.
            let mut next = a.stroke.clone();
            let last = next.points.last().copied();
            self.end();
            next.points.clear();
            self.begin_stroke(next);
            if let (Some(l), Some(a)) = (last, self.active.as_mut()) {
                a.stroke.points.push(l);
            }
            return self.extend(point, true);
        }
        a.stroke.points.push(point);
        if a.stroke.brush == Brush::Comb && a.stroke.points.len() < 2 {
            return false;
        }
        let mut g = a.before.clone();
        a.changed = canvas.paint(&mut g, &a.stroke);
        self.groom = g;
        true
    }

    /// Ends the stroke under way: one undo step when it changed anything. Returns the texels
    /// it changed.
    pub fn end(&mut self) -> Option<usize> {
        let a = self.active.take()?;
        if self.groom != a.before {
            self.undo.push(a.before);
            if self.undo.len() > UNDO_DEPTH {
                self.undo.remove(0);
            }
            self.redo.clear();
            self.edited = true;
        }
        Some(a.changed)
    }

    /// Back to the groom before the last stroke; false when there is none.
    pub fn undo(&mut self) -> bool {
        self.end();
        let Some(g) = self.undo.pop() else {
            return false;
        };
        self.redo.push(std::mem::replace(&mut self.groom, g));
        self.edited = true;
        true
    }

    /// Again the stroke undone last; false when there is none.
    pub fn redo(&mut self) -> bool {
        self.end();
        let Some(g) = self.redo.pop() else {
            return false;
        };
        self.undo.push(std::mem::replace(&mut self.groom, g));
        self.edited = true;
        true
    }

    /// The radius in world units for `settings`.
    pub fn radius(&self, settings: &BrushSettings) -> f32 {
        settings.radius * self.diagonal
    }

    /// The nearest hit of the ray from `origin` along `dir` on the furry primitives at the pose
    /// whose meshes are `posed` (from [`groom_pick::posed_furry_meshes`]), carried to rest.
    pub fn hit(&self, posed: &[Mesh], origin: Vec3, dir: Vec3) -> Option<Hit> {
        groom_pick::hit(posed, &self.rest_meshes, origin, dir)
    }
}

/// A circle of `radius` around `centre` in the plane across `normal`, as line segments.
pub fn circle(centre: Vec3, normal: Vec3, radius: f32, color: Vec4, out: &mut Vec<LineVertex>) {
    let n = normal.normalize_or(Vec3::Y);
    let (u, v) = n.any_orthonormal_pair();
    // Lifted off the surface a little so that the fur does not hide it all.
    let c = centre + n * radius * 0.05;
    const SEGMENTS: usize = 48;
    let at = |k: usize| {
        let a = k as f32 / SEGMENTS as f32 * std::f32::consts::TAU;
        c + (u * a.cos() + v * a.sin()) * radius
    };
    for k in 0..SEGMENTS {
        out.push(LineVertex::new(at(k), color));
        out.push(LineVertex::new(at(k + 1), color));
    }
    // The normal, a short tick.
    out.push(LineVertex::new(c, color));
    out.push(LineVertex::new(c + n * radius * 0.5, color));
}
