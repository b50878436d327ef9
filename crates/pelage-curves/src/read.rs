//! Reading: open the stage with openusd (from a file, or from memory through
//! [`crate::memory`]), walk every prim, and turn each BasisCurves prim into hairs. Every call
//! into openusd runs under `catch_unwind`, so a panic in it becomes [`CurvesError::Panicked`].

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use glam::{DMat4, DVec3, Vec3};
use openusd::gf::Matrix4d;
use openusd::schemas::geom::{Imageable, Xformable};
use openusd::sdf::Value;
use openusd::usd::{Prim, PrimPredicate, SchemaBase, SchemaKind, Stage, TimeCode};

use crate::basis::{Basis, CurvePlan, Sample, Wrap};
use crate::memory::MemoryResolver;
use crate::primvar::{self, CurveAt, Interp, Primvar, PrimvarReader, message, value_at};
use crate::{CurvesError, DEFAULT_WIDTH, Hair, HairSet, ReadOptions};

/// Reads every BasisCurves prim of the stage in the file at `path` (`.usda`, `.usdc`, `.usdz`,
/// or `.usd` of either kind) into hairs in metres, Y up. See the [crate] documentation for the
/// conventions and for what is refused.
pub fn read_usd(path: &Path, opts: &ReadOptions) -> Result<HairSet, CurvesError> {
    let file = path.display().to_string();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    if !matches!(ext.as_str(), "usda" | "usdc" | "usd" | "usdz") {
        return Err(CurvesError::Extension { file, ext });
    }
    std::fs::metadata(path).map_err(|source| CurvesError::Io {
        path: path.to_owned(),
        source,
    })?;
    let Some(path_str) = path.to_str() else {
        return Err(CurvesError::Open {
            file,
            message: "the path is not UTF-8, which openusd needs".to_owned(),
        });
    };
    guarded(&file, || {
        let stage = Stage::open(path_str).map_err(|e| open_error(&file, e))?;
        read_stage(&stage, &file, opts)
    })
}

/// [`read_usd`] from bytes in memory: the format is told by content (`PXR-USDC` binary, a zip
/// package, else text); `name` is only for messages. References to other files do not resolve
/// (a note says so).
pub fn read_usd_bytes(
    bytes: &[u8],
    name: &str,
    opts: &ReadOptions,
) -> Result<HairSet, CurvesError> {
    guarded(name, || {
        let resolver = MemoryResolver::new(bytes);
        let root = resolver.root().to_owned();
        let stage = Stage::builder()
            .resolver(resolver)
            .open(&root)
            .map_err(|e| open_error(name, e))?;
        read_stage(&stage, name, opts)
    })
}

fn open_error(file: &str, e: impl std::fmt::Display) -> CurvesError {
    CurvesError::Open {
        file: file.to_owned(),
        message: message(e),
    }
}

/// `f`, with a panic in it turned into an error naming `file`.
fn guarded<T>(file: &str, f: impl FnOnce() -> Result<T, CurvesError>) -> Result<T, CurvesError> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".to_owned());
        Err(CurvesError::Panicked {
            file: file.to_owned(),
            message,
        })
    })
}

fn read_stage(stage: &Stage, file: &str, opts: &ReadOptions) -> Result<HairSet, CurvesError> {
    let mut set = HairSet {
        source: file.to_owned(),
        ..HairSet::default()
    };
    let mut paths = Vec::new();
    stage
        .traverse(PrimPredicate::DEFAULT_PROXIES, |p| paths.push(p.clone()))
        .map_err(|e| open_error(file, e))?;
    for error in stage.composition_errors() {
        set.notes.push(format!("composition: {error}"));
    }
    let space = OutputSpace::of(stage, &mut set.notes);
    let mut total = 0u64;
    for path in paths {
        let prim = stage.prim(path);
        let usd = |e| CurvesError::Usd {
            file: file.to_owned(),
            prim: prim.path().to_string(),
            message: message(e),
        };
        let type_name = prim.type_name().map_err(usd)?;
        match type_name.as_ref().map(|t| t.as_str()) {
            Some("BasisCurves") => {
                let index = set.prims.len() as u32;
                let mut reader = PrimReader {
                    prim: &prim,
                    file,
                    opts,
                    space,
                    notes: &mut set.notes,
                };
                reader.read(index, &mut total, &mut set.hairs)?;
                set.prims.push(prim.path().to_string());
            }
            Some(t @ ("NurbsCurves" | "HermiteCurves")) => {
                return Err(CurvesError::UnsupportedPrim {
                    file: file.to_owned(),
                    prim: prim.path().to_string(),
                    type_name: t.to_owned(),
                });
            }
            _ => {}
        }
    }
    if set.prims.is_empty() {
        return Err(CurvesError::NoCurves {
            file: file.to_owned(),
        });
    }
    Ok(set)
}

/// The stage's units and up axis, as one matrix from world space to pelage's (metres, Y up).
#[derive(Debug, Clone, Copy)]
struct OutputSpace {
    to_pelage: DMat4,
    meters_per_unit: f64,
}

impl OutputSpace {
    fn of(stage: &Stage, notes: &mut Vec<String>) -> Self {
        let meters_per_unit = match stage.stage_metadata("metersPerUnit") {
            Ok(Some(v)) => match number(&v) {
                Some(m) if m.is_finite() && m > 0.0 => {
                    if m != 1.0 {
                        notes.push(format!("metersPerUnit {m}: scaled to metres"));
                    }
                    m
                }
                _ => {
                    notes.push(format!(
                        "metersPerUnit {v:?} is not a positive number: USD's fallback 0.01 assumed, scaled to metres"
                    ));
                    0.01
                }
            },
            _ => {
                notes.push("metersPerUnit not authored: USD's fallback 0.01 (centimetres) assumed, scaled to metres".to_owned());
                0.01
            }
        };
        let up = match stage.stage_metadata("upAxis") {
            Ok(Some(Value::Token(t))) => t.as_str().to_owned(),
            Ok(Some(Value::String(s))) => s,
            _ => "Y".to_owned(),
        };
        let turn = match up.as_str() {
            "Z" => {
                notes.push("upAxis Z turned to Y up".to_owned());
                // (x, y, z) -> (x, z, -y), a rotation of -90 degrees about X.
                DMat4::from_cols(
                    [1.0, 0.0, 0.0, 0.0].into(),
                    [0.0, 0.0, -1.0, 0.0].into(),
                    [0.0, 1.0, 0.0, 0.0].into(),
                    [0.0, 0.0, 0.0, 1.0].into(),
                )
            }
            "Y" => DMat4::IDENTITY,
            other => {
                notes.push(format!("upAxis {other:?} is neither Y nor Z: read as Y"));
                DMat4::IDENTITY
            }
        };
        Self {
            to_pelage: turn * DMat4::from_scale(DVec3::splat(meters_per_unit)),
            meters_per_unit,
        }
    }
}

fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Double(x) => Some(*x),
        Value::Float(x) => Some(*x as f64),
        Value::Int(x) => Some(*x as f64),
        Value::Int64(x) => Some(*x as f64),
        _ => None,
    }
}

/// Any prim, viewed as Xformable to compose its `xformOpOrder` (openusd's view types need a
/// typed prim; the ops are the same on every Xformable type).
struct AnyXformable(Prim);

impl SchemaBase for AnyXformable {
    const KIND: SchemaKind = SchemaKind::AbstractTyped;

    fn prim(&self) -> &Prim {
        &self.0
    }
}

impl Imageable for AnyXformable {}
impl Xformable for AnyXformable {}

/// The prim's local-to-world matrix (row vectors: `p_world = p * M`), the product of each
/// Xformable ancestor's local-to-parent matrix up to the root or a `!resetXformStack!`. openusd
/// 0.6 composes one prim's ops; the walk up is here (C++ `ComputeLocalToWorldTransform`).
fn local_to_world(prim: &Prim, time: TimeCode) -> Result<Matrix4d, String> {
    let stage = prim.stage();
    let mut m = Matrix4d::IDENTITY;
    let mut path = Some(prim.path().clone());
    while let Some(p) = path.filter(|p| !p.is_abs_root()) {
        let ancestor = stage.prim(p.clone());
        let type_name = ancestor.type_name().map_err(message)?;
        // Scope and untyped prims are not Xformable: their ops, if any, do not apply.
        let xformable = !matches!(
            type_name.as_ref().map(|t| t.as_str()),
            None | Some("" | "Scope")
        );
        if xformable {
            let view = AnyXformable(ancestor);
            m = m * view.local_to_parent_transform(time).map_err(message)?;
            if view.resets_xform_stack().map_err(message)? {
                break;
            }
        }
        path = p.parent();
    }
    Ok(m)
}

/// Reads one BasisCurves prim.
struct PrimReader<'a> {
    prim: &'a Prim,
    file: &'a str,
    opts: &'a ReadOptions,
    space: OutputSpace,
    notes: &'a mut Vec<String>,
}

impl PrimReader<'_> {
    fn path(&self) -> String {
        self.prim.path().to_string()
    }

    fn usd_error(&self, message: String) -> CurvesError {
        CurvesError::Usd {
            file: self.file.to_owned(),
            prim: self.path(),
            message,
        }
    }

    fn value(&mut self, name: &str) -> Result<Option<Value>, CurvesError> {
        value_at(&self.prim.attribute(name), self.opts.time, self.notes)
            .map_err(|m| self.usd_error(m))
    }

    fn token(&mut self, attr: &'static str) -> Result<Option<String>, CurvesError> {
        Ok(match self.value(attr)? {
            Some(Value::Token(t)) => Some(t.as_str().to_owned()),
            Some(Value::String(s)) => Some(s),
            Some(other) => return Err(self.wrong_type(attr, "a token", &other)),
            None => None,
        })
    }

    fn wrong_type(&self, attr: &'static str, expected: &'static str, found: &Value) -> CurvesError {
        let kind: &'static str = found.into();
        CurvesError::WrongType {
            file: self.file.to_owned(),
            prim: self.path(),
            attr,
            expected,
            found: kind.to_owned(),
        }
    }

    fn unsupported(
        &self,
        attr: &'static str,
        token: String,
        supported: &'static str,
    ) -> CurvesError {
        CurvesError::UnsupportedToken {
            file: self.file.to_owned(),
            prim: self.path(),
            attr,
            token,
            supported,
        }
    }

    /// `type` and `basis`, with the schema's fallbacks (cubic, bezier).
    fn basis(&mut self) -> Result<Basis, CurvesError> {
        let curve_type = self.token("type")?.unwrap_or_else(|| "cubic".to_owned());
        match curve_type.as_str() {
            "linear" => Ok(Basis::Linear),
            "cubic" => {
                let basis = self.token("basis")?.unwrap_or_else(|| "bezier".to_owned());
                match basis.as_str() {
                    "bezier" => Ok(Basis::Bezier),
                    "bspline" => Ok(Basis::BSpline),
                    "catmullRom" => Ok(Basis::CatmullRom),
                    _ => Err(self.unsupported("basis", basis, "bezier, bspline, catmullRom")),
                }
            }
            _ => Err(self.unsupported("type", curve_type, "linear, cubic")),
        }
    }

    fn wrap(&mut self) -> Result<Wrap, CurvesError> {
        let wrap = self
            .token("wrap")?
            .unwrap_or_else(|| "nonperiodic".to_owned());
        match wrap.as_str() {
            "nonperiodic" => Ok(Wrap::Nonperiodic),
            "periodic" => Ok(Wrap::Periodic),
            "pinned" => Ok(Wrap::Pinned),
            _ => Err(self.unsupported("wrap", wrap, "nonperiodic, periodic, pinned")),
        }
    }

    fn read(
        &mut self,
        index: u32,
        total: &mut u64,
        hairs: &mut Vec<Hair>,
    ) -> Result<(), CurvesError> {
        let (file, prim) = (self.file.to_owned(), self.path());
        let basis = self.basis()?;
        let wrap = self.wrap()?;
        let counts = match self.value("curveVertexCounts")? {
            Some(v) => primvar::ints(&v)
                .ok_or_else(|| self.wrong_type("curveVertexCounts", "int[]", &v))?,
            None => {
                return Err(CurvesError::Missing {
                    file,
                    prim,
                    attr: "curveVertexCounts",
                });
            }
        };
        let local = match self.value("points")? {
            Some(v) => {
                primvar::vec3_array(&v).ok_or_else(|| self.wrong_type("points", "point3f[]", &v))?
            }
            None => {
                return Err(CurvesError::Missing {
                    file,
                    prim,
                    attr: "points",
                });
            }
        };
        *total += local.len() as u64;
        if *total > self.opts.max_points as u64 {
            return Err(CurvesError::TooManyPoints {
                file,
                prim,
                total: *total,
                max: self.opts.max_points,
            });
        }

        // Topology first, against the points already in memory: nothing below is sized by a
        // count that has not been checked.
        let mut sum = 0u64;
        for (curve, &count) in counts.iter().enumerate() {
            if count <= 0 {
                return Err(CurvesError::BadCount {
                    file,
                    prim,
                    curve,
                    count,
                });
            }
            if count as u64 > self.opts.max_points_per_curve as u64 {
                return Err(CurvesError::CurveTooLong {
                    file,
                    prim,
                    curve,
                    count: count as usize,
                    max: self.opts.max_points_per_curve,
                });
            }
            sum += count as u64;
        }
        if sum != local.len() as u64 {
            return Err(CurvesError::CountMismatch {
                file,
                prim,
                sum,
                points: local.len(),
            });
        }
        let mut plans = Vec::with_capacity(counts.len());
        for (curve, &count) in counts.iter().enumerate() {
            let count = count as usize;
            let plan =
                CurvePlan::new(basis, wrap, count).map_err(|rule| CurvesError::BadCurveLength {
                    file: file.clone(),
                    prim: prim.clone(),
                    curve,
                    count,
                    rule,
                })?;
            plans.push((count, plan));
        }
        let topology = primvar::Counts {
            curves: counts.len(),
            vertices: local.len(),
            varying: plans.iter().map(|(_, p)| p.varying_count()).sum(),
        };

        // Local to pelage space: the prim's world matrix, then units and up axis.
        let time = self.opts.time.map_or(TimeCode::EARLIEST, TimeCode::new);
        let world = local_to_world(self.prim, time).map_err(|m| self.usd_error(m))?;
        // gf::Matrix4d is row-major for row vectors; read as columns it is the column-vector
        // matrix glam uses.
        let to_pelage = self.space.to_pelage * DMat4::from_cols_array(&world.0);
        let det = DMat4::from_cols_array(&world.0).determinant();
        let width_scale = (self.space.meters_per_unit * det.abs().cbrt()) as f32;
        let points: Vec<Vec3> = local
            .iter()
            .map(|p| to_pelage.transform_point3(p.as_dvec3()).as_vec3())
            .collect();

        let mut pv = PrimvarReader {
            prim: self.prim,
            time: self.opts.time,
            counts: topology,
            notes: self.notes,
        };
        use Interp::{Constant, Vertex};
        let widths = pv.first(
            &[
                ("primvars:widths", Constant),
                ("widths", Vertex),
                ("primvars:groom_width", Constant),
                ("groom_width", Constant),
            ],
            primvar::floats,
            "float[]",
        );
        let uvs = pv.first(
            &[
                ("primvars:groom_root_uv", Constant),
                ("groom_root_uv", Constant),
                ("primvars:st", Constant),
                ("primvars:uv", Constant),
                ("primvars:UVMap", Constant),
            ],
            primvar::vec2s,
            "float2[]",
        );
        let colors = pv.first(
            &[
                ("primvars:groom_color", Constant),
                ("groom_color", Constant),
                ("primvars:displayColor", Constant),
            ],
            primvar::vec3s,
            "color3f[]",
        );
        let groups = pv.first(
            &[
                ("primvars:groom_group_id", Constant),
                ("groom_group_id", Constant),
            ],
            primvar::ints,
            "int[]",
        );
        let guides = pv.first(
            &[
                ("primvars:groom_guide", Constant),
                ("groom_guide", Constant),
            ],
            primvar::ints,
            "int[] or bool[]",
        );
        if widths.is_none() {
            self.note("no widths: 0.1 mm assumed".to_owned());
        }

        let k = self.opts.samples_per_segment;
        let (mut dropped, mut bad_widths, mut bad_groups) = (0usize, 0usize, 0usize);
        let mut at = CurveAt {
            index: 0,
            vertex: 0,
            varying: 0,
        };
        let mut samples: Vec<Sample> = Vec::new();
        for (c, (count, plan)) in plans.iter().enumerate() {
            at.index = c;
            let control = &points[at.vertex..at.vertex + count];
            let skip = !control.iter().all(|p| p.is_finite());
            if skip {
                dropped += 1;
            } else {
                samples.clear();
                samples.reserve(plan.sample_count(k));
                samples.extend(plan.samples(k));
                let hair_points = samples
                    .iter()
                    .map(|s| (0..4).fold(Vec3::ZERO, |sum, i| sum + control[s.idx[i]] * s.w[i]))
                    .collect();
                let hair_widths = samples
                    .iter()
                    .map(|s| {
                        let w = widths
                            .as_ref()
                            .map_or(DEFAULT_WIDTH, |p| p.at(at, s) * width_scale);
                        if w.is_finite() && w >= 0.0 {
                            w
                        } else {
                            bad_widths += 1;
                            DEFAULT_WIDTH
                        }
                    })
                    .collect();
                let root = &samples[0];
                let group = match groups.as_ref().map(|g| root_value(g, at)) {
                    Some(g) if (0..=u32::MAX as i64).contains(&g) => g as u32,
                    Some(_) => {
                        bad_groups += 1;
                        index
                    }
                    None => index,
                };
                hairs.push(Hair {
                    points: hair_points,
                    widths: hair_widths,
                    root_uv: uvs
                        .as_ref()
                        .map(|p| p.at(at, root))
                        .filter(|uv| uv.is_finite()),
                    color: colors
                        .as_ref()
                        .map(|p| p.at(at, root))
                        .filter(|c| c.is_finite()),
                    group,
                    guide: guides.as_ref().is_some_and(|g| root_value(g, at) != 0),
                });
            }
            at.vertex += count;
            at.varying += plan.varying_count();
        }
        if dropped > 0 {
            self.note(format!(
                "{dropped} curves with NaN or infinite points dropped"
            ));
        }
        if bad_widths > 0 {
            self.note(format!(
                "{bad_widths} widths not finite or negative: 0.1 mm used"
            ));
        }
        if bad_groups > 0 {
            self.note(format!(
                "{bad_groups} groom_group_id values outside 0..2^32: the prim's index {index} used"
            ));
        }
        Ok(())
    }

    fn note(&mut self, line: String) {
        self.notes.push(format!("{}: {line}", self.prim.path()));
    }
}

/// An integer primvar's value for a curve: per prim, per curve, or at its first control point
/// or varying value.
fn root_value(p: &Primvar<i64>, at: CurveAt) -> i64 {
    match p.interp {
        Interp::Constant => p.values[0],
        Interp::Uniform => p.values[at.index],
        Interp::Vertex => p.values[at.vertex],
        Interp::Varying => p.values[at.varying],
    }
}
