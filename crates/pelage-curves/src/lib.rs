//! pelage-curves: hair curves in and out of USD. A groom made in Houdini, Maya (XGen), Blender or
//! Unreal travels as `UsdGeomBasisCurves`, the usual interchange for hair and fur; this crate
//! reads every `BasisCurves` prim of a composed stage (`.usda`, `.usdc`, `.usdz`, and `.usd` of
//! either kind, told apart by content) into [`Hair`] polylines, and writes a [`HairSet`] back as
//! one linear `BasisCurves` prim. It depends on no other pelage crate and on no GPU.
//!
//! USD itself is [openusd](https://docs.rs/openusd/0.6.0) 0.6, a pure-Rust USD: its composed
//! `Stage` (sublayers, references, payloads, variants, instances), its UsdGeom schema views
//! (`BasisCurves`, `Xformable`) and its `.usda`/`.usdc`/`.usdz` writers. Nothing here parses or
//! prints USD by hand. Three things openusd 0.6 lacks are done here, each in a few lines:
//!
//! - *local-to-world transforms*: openusd composes one prim's `xformOpOrder` into a
//!   local-to-parent matrix (translate, scale, rotateX/Y/Z, the six rotate orders, orient,
//!   transform, `!invert!`); this crate multiplies those up the ancestors, stopping at
//!   `!resetXformStack!` and skipping `Scope` and untyped prims (they are not Xformable).
//! - *primvars*: openusd has no `UsdGeomPrimvar` yet, so `interpolation`, `elementSize` and the
//!   `NAME:indices` companion of an indexed primvar are read as metadata and applied here.
//! - *schema fallbacks*: openusd has no schema registry, so the fallbacks (`type` cubic, `basis`
//!   bezier, `wrap` nonperiodic, `widths` vertex, `upAxis` Y, `metersPerUnit` 0.01) are here.
//!
//! Reading from memory ([`read_usd_bytes`]) goes through a small `ar::Resolver` that serves the
//! bytes (and, for a `.usdz`, the entries of the zip in them), so fuzzing and tests touch no
//! files.
//!
//! # Output space
//!
//! [`read_usd`] returns pelage's space: metres, Y up. Each prim's points go through its
//! local-to-world transform, then the stage's `metersPerUnit` (USD's fallback when unauthored is
//! 0.01, centimetres; it is applied and said in [`HairSet::notes`]), then a Z-up stage is turned Y
//! up with (x, y, z) -> (x, z, -y). Widths (diameters) scale with the transform's uniform scale
//! (the cube root of its determinant) and `metersPerUnit`.
//!
//! # Curves
//!
//! `type` is `linear` or `cubic`; a cubic `basis` is `bezier`, `bspline` or `catmullRom`
//! ([`Basis`]); `wrap` is `nonperiodic`, `periodic` or `pinned` ([`Wrap`]). A `hermite` basis,
//! `NurbsCurves` and `HermiteCurves` prims are refused with an error naming them. Each cubic
//! segment is sampled at [`ReadOptions::samples_per_segment`] points (root first, the curve's end
//! included); linear curves keep their control points. The vertex counts per curve follow the
//! BasisCurves schema (`vstep` 3 for bezier, 1 for bspline and catmullRom):
//!
//! | basis | nonperiodic | periodic | pinned |
//! |---|---|---|---|
//! | linear | n >= 2, n - 1 segments | n >= 2, n segments (closed) | as nonperiodic |
//! | bezier | n = 3s + 1 >= 4 | n = 3s >= 3 | as nonperiodic |
//! | bspline, catmullRom | n >= 4, n - 3 segments | n >= 3, n segments | n >= 2 |
//!
//! A bspline passes near, not through, its control points; a catmullRom passes through all but
//! its first and last; a bezier through every third. `pinned` makes a bspline or catmullRom start
//! and end at its end points: as Hydra's `HdsiPinnedCurveExpandingSceneIndex` does, a bspline's
//! end points are repeated twice more and a catmullRom's once, and `varying` primvars padded to
//! match. A periodic curve's polyline ends where it began.
//!
//! # Primvars and the groom schema
//!
//! Per-hair data follows the names of Unreal Engine's groom schema for USD, the de facto
//! convention for hair attributes in USD, alongside the standard primvars. A `groom_*` name is
//! looked up as `primvars:NAME` and then as a bare attribute `NAME`; the others as written:
//!
//! | [`Hair`] field | read from (first found) | written as |
//! |---|---|---|
//! | `widths` | `primvars:widths` (as Hydra prefers it), `widths`, `groom_width` | `widths`, vertex |
//! | `root_uv` | `groom_root_uv`, `primvars:st`, `primvars:uv`, `primvars:UVMap` | `primvars:groom_root_uv`, uniform `float2[]` |
//! | `color` | `groom_color`, `primvars:displayColor` | `primvars:groom_color` and `primvars:displayColor`, uniform `color3f[]` |
//! | `group` | `groom_group_id`, else the prim's index | `primvars:groom_group_id`, uniform `int[]` |
//! | `guide` | `groom_guide` (int or bool, nonzero is a guide) | `primvars:groom_guide`, uniform `int[]` |
//!
//! Every interpolation is honoured: `constant` (one value), `uniform` (one per curve), `vertex`
//! (one per control point, evaluated with the curve's basis), `varying` (one per segment end,
//! linear along each segment) and `faceVarying` (read as varying); so are indexed primvars
//! (`primvars:NAME:indices`). Widths are per polyline point; UVs and colours are the root's.
//! An attribute whose count does not fit its interpolation, whose indices fall outside its
//! values, or whose type is not the expected one is ignored with a note naming it; when it has
//! no `interpolation` at all and its count fits exactly one interpolation, that one is used, with
//! a note. With no widths, 0.1 mm is assumed (a note says so).
//!
//! # Bad input
//!
//! A file that is not USD, is truncated, or makes openusd panic (the read runs under
//! `catch_unwind`) gives a [`CurvesError`] naming the file; a structural fault in a prim
//! (negative or zero vertex counts, counts that do not sum to the points, a curve too short for
//! its basis or longer than [`ReadOptions::max_points_per_curve`], more than
//! [`ReadOptions::max_points`] in all) one naming the file and the prim. Curves with NaN or
//! infinite points are dropped with a note. No allocation here is sized by a count from the file
//! before that count has been checked against the data it describes.
//!
//! **Known limit (openusd 0.6):** its `.usdc` reader sizes buffers by counts read from the file
//! (`read_compressed`, `read_vec`, the path table) without checking them against the file's
//! length. A crafted or corrupt crate file with an absurd count makes the allocation fail, and
//! Rust aborts the process on a failed allocation: that is not a panic, and `catch_unwind` cannot
//! turn it into an error. Fuzzing found this within seconds (and one out-of-bounds index, which
//! is a panic and is caught). Until openusd checks those counts, read untrusted `.usdc` files in
//! a process that may die. Text `.usda` showed no such fault under fuzzing.
//!
//! # Writing
//!
//! [`write_usd`] writes one linear, nonperiodic `BasisCurves` prim (by default `/Groom/Hair`,
//! under an `Xform`, the default prim) with `curveVertexCounts`, `points`, vertex `widths`, an
//! `extent`, and the groom primvars above; the layer says `upAxis`, `metersPerUnit`, its
//! documentation string (openusd's text writer spells the field `documentation`) naming
//! pelage-curves, and `customLayerData = { string writer = "pelage-curves ..." }`.
//! The format follows the extension (`.usda` text, `.usdc` or `.usd` binary crate, `.usdz`
//! package); the bytes go to a temporary name in the same folder and are renamed over the
//! target, so a failed write never leaves a partial file.

#![warn(missing_docs)]

mod basis;
mod error;
mod memory;
mod primvar;
mod read;
mod write;

pub use basis::{Basis, Wrap};
pub use error::CurvesError;
pub use read::{read_usd, read_usd_bytes};
pub use write::write_usd;

use glam::{Vec2, Vec3};

/// One hair, evaluated to a polyline, in the reader's output space (metres, Y up).
#[derive(Debug, Clone, PartialEq)]
pub struct Hair {
    /// The polyline, root first: a linear curve's control points, or each cubic segment sampled.
    pub points: Vec<Vec3>,
    /// The diameter at each polyline point (metres), as many as `points`.
    pub widths: Vec<f32>,
    /// Where the root sits in the emitting surface's UV set (`groom_root_uv`, `st`, `uv`,
    /// `UVMap`), when the file says.
    pub root_uv: Option<Vec2>,
    /// Linear RGB at the root (`groom_color`, else `displayColor`), when the file says.
    pub color: Option<Vec3>,
    /// The groom group (`groom_group_id`), else the index of the curves prim it came from.
    pub group: u32,
    /// A guide hair (`groom_guide` nonzero) rather than a rendered one.
    pub guide: bool,
}

/// The hairs of one file, with what was repaired or assumed on the way.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HairSet {
    /// Every hair read, prim by prim in stage order, curve by curve.
    pub hairs: Vec<Hair>,
    /// Each repair or assumption in one line ("3 curves with NaN points dropped", "no widths:
    /// 0.1 mm assumed", "upAxis Z turned to Y up", ...), prefixed by the prim where there is one.
    pub notes: Vec<String>,
    /// The file's name, for messages.
    pub source: String,
    /// The paths of the BasisCurves prims read, in order (a hair's `group` indexes this unless
    /// the file gave `groom_group_id`).
    pub prims: Vec<String>,
}

/// How [`read_usd`] reads.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadOptions {
    /// The time code to read at. `None`: each attribute's default value, else its earliest time
    /// sample.
    pub time: Option<f64>,
    /// The most control points in the whole file (every prim together); past it, an error.
    pub max_points: usize,
    /// The most control points in one curve; past it, an error.
    pub max_points_per_curve: usize,
    /// Polyline points per cubic segment (1 to 64; the curve's end point is added once).
    pub samples_per_segment: usize,
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self {
            time: None,
            max_points: 50_000_000,
            max_points_per_curve: 10_000,
            samples_per_segment: 6,
        }
    }
}

/// How [`write_usd`] writes.
#[derive(Debug, Clone, PartialEq)]
pub struct WriteOptions {
    /// Write Z up (`upAxis = "Z"`, points turned with (x, y, z) -> (x, -z, y)) rather than Y up.
    pub up_axis_z: bool,
    /// The file's unit in metres (`metersPerUnit`); points and widths are divided by it.
    pub meters_per_unit: f64,
    /// The absolute path of the BasisCurves prim; its ancestors are written as `Xform`s.
    pub prim_path: String,
}

impl Default for WriteOptions {
    fn default() -> Self {
        Self {
            up_axis_z: false,
            meters_per_unit: 1.0,
            prim_path: "/Groom/Hair".to_owned(),
        }
    }
}

/// The width assumed when a file gives none: 0.1 mm, a fine human or animal hair.
pub const DEFAULT_WIDTH: f32 = 1.0e-4;
