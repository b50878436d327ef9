//! Primvars of a curves prim: values read at the reader's time, their `interpolation`,
//! `elementSize` and `NAME:indices`, checked against the prim's topology, then evaluated at each
//! polyline sample. openusd 0.6 has no `UsdGeomPrimvar`, so this is the one place that knows
//! what the metadata means (UsdGeomPrimvar's documentation, "Interpolation of Geometric
//! Primitive Variables").

use std::ops::{Add, Mul};

use glam::{Vec2, Vec3};
use openusd::sdf::Value;
use openusd::usd::{Attribute, Prim, TimeCode};

use crate::basis::Sample;

/// How a primvar's values map onto the curves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Interp {
    /// One value for the prim.
    Constant,
    /// One value per curve.
    Uniform,
    /// One value per segment end (faceVarying reads the same way on curves).
    Varying,
    /// One value per control point, interpolated with the curve's basis.
    Vertex,
}

impl Interp {
    fn from_token(token: &str) -> Option<Self> {
        Some(match token {
            "constant" => Self::Constant,
            "uniform" => Self::Uniform,
            "varying" | "faceVarying" => Self::Varying,
            "vertex" => Self::Vertex,
            _ => return None,
        })
    }

    fn name(self) -> &'static str {
        match self {
            Self::Constant => "constant",
            Self::Uniform => "uniform",
            Self::Varying => "varying",
            Self::Vertex => "vertex",
        }
    }
}

/// The element counts of one prim that each interpolation expects.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Counts {
    pub curves: usize,
    pub vertices: usize,
    pub varying: usize,
}

impl Counts {
    fn expected(&self, interp: Interp) -> usize {
        match interp {
            Interp::Constant => 1,
            Interp::Uniform => self.curves,
            Interp::Varying => self.varying,
            Interp::Vertex => self.vertices,
        }
    }
}

/// Values that blend linearly (the evaluated primvars: f32, Vec2, Vec3).
pub(crate) trait Blend: Copy + Mul<f32, Output = Self> + Add<Output = Self> {}
impl<T: Copy + Mul<f32, Output = T> + Add<Output = T>> Blend for T {}

/// A primvar whose values fit the topology, indices resolved.
#[derive(Debug, Clone)]
pub(crate) struct Primvar<T> {
    pub interp: Interp,
    pub values: Vec<T>,
}

/// Where one curve's data starts in the prim's arrays.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CurveAt {
    pub index: usize,
    pub vertex: usize,
    pub varying: usize,
}

impl<T: Blend> Primvar<T> {
    /// The value at polyline sample `s` of curve `c`.
    pub fn at(&self, c: CurveAt, s: &Sample) -> T {
        let v = &self.values;
        match self.interp {
            Interp::Constant => v[0],
            Interp::Uniform => v[c.index],
            Interp::Vertex => {
                let mut sum = v[c.vertex + s.idx[0]] * s.w[0];
                for i in 1..4 {
                    sum = sum + v[c.vertex + s.idx[i]] * s.w[i];
                }
                sum
            }
            Interp::Varying => {
                let (a, b, t) = s.var;
                v[c.varying + a] * (1.0 - t) + v[c.varying + b] * t
            }
        }
    }
}

/// The value of `attr` at the reader's time: at `time` when given (a time sample, else the
/// default); with no time, the default value, else the earliest time sample. `None` when
/// unauthored or blocked.
///
/// openusd 0.6 keeps a layer's time samples in file order and binary-searches them, so samples
/// written out of order resolve wrongly; those are sorted here and the held sample at `time`
/// used (exact at each sample's time, not interpolated between), with a note.
pub(crate) fn value_at(
    attr: &Attribute,
    time: Option<f64>,
    notes: &mut Vec<String>,
) -> Result<Option<Value>, String> {
    let err = |e| format!("{}: {}", attr.path(), message(e));
    let clean = |v: Option<Value>| v.filter(|v| !matches!(v, Value::ValueBlock | Value::None));
    let default = || attr.get::<Value>().map(clean).map_err(err);
    let times = attr.time_sample_times().map_err(err)?;
    if times.is_empty() {
        return default();
    }
    if times.windows(2).all(|w| w[0] < w[1]) {
        return match time {
            Some(t) => attr
                .get_at::<Value>(TimeCode::new(t))
                .map(clean)
                .map_err(err),
            None => match default()? {
                Some(v) => Ok(Some(v)),
                None => attr
                    .get_at::<Value>(TimeCode::EARLIEST)
                    .map(clean)
                    .map_err(err),
            },
        };
    }
    let mut samples = attr.time_samples().map_err(err)?.unwrap_or_default();
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    notes.push(format!(
        "{}: timeSamples out of order in the file: sorted, and the held sample used",
        attr.path()
    ));
    let held = |t: f64| {
        let i = samples.partition_point(|(s, _)| *s <= t);
        samples.get(i.saturating_sub(1)).map(|(_, v)| v.clone())
    };
    match time {
        Some(t) => Ok(clean(held(t))),
        None => match default()? {
            Some(v) => Ok(Some(v)),
            None => Ok(clean(samples.first().map(|(_, v)| v.clone()))),
        },
    }
}

/// openusd's error (an `anyhow::Error`) as one line with its causes.
pub(crate) fn message(e: impl std::fmt::Display) -> String {
    format!("{e:#}")
}

/// Reads the primvars of one prim, noting each one it has to ignore.
pub(crate) struct PrimvarReader<'a> {
    pub prim: &'a Prim,
    pub time: Option<f64>,
    pub counts: Counts,
    pub notes: &'a mut Vec<String>,
}

impl PrimvarReader<'_> {
    fn note(&mut self, line: String) {
        self.notes.push(format!("{}: {line}", self.prim.path()));
    }

    /// The first of `names` that is authored and fits, converted by `convert`. `fallback` is
    /// the interpolation when none is authored (vertex for the built-in `widths`, constant for
    /// primvars).
    pub fn first<T: Copy>(
        &mut self,
        names: &[(&str, Interp)],
        convert: fn(&Value) -> Option<Vec<T>>,
        what: &str,
    ) -> Option<Primvar<T>> {
        names
            .iter()
            .find_map(|&(name, fallback)| self.load(name, fallback, convert, what))
    }

    fn load<T: Copy>(
        &mut self,
        name: &str,
        fallback: Interp,
        convert: fn(&Value) -> Option<Vec<T>>,
        what: &str,
    ) -> Option<Primvar<T>> {
        let attr = self.prim.attribute(name);
        let value = match value_at(&attr, self.time, self.notes) {
            Ok(Some(v)) => v,
            Ok(None) => return None,
            Err(e) => {
                self.note(format!("{name} ignored: {e}"));
                return None;
            }
        };
        let Some(values) = convert(&value) else {
            let kind: &'static str = (&value).into();
            self.note(format!("{name} ignored: {kind} is not {what}"));
            return None;
        };
        let element_size = match attr.get_metadata::<Value>("elementSize") {
            Ok(Some(Value::Int(n))) => n as i64,
            Ok(Some(Value::Int64(n))) => n,
            _ => 1,
        };
        if element_size != 1 {
            self.note(format!(
                "{name} ignored: elementSize {element_size} (only 1 is read)"
            ));
            return None;
        }
        let values = match self.indices(name, &values)? {
            Some(indexed) => indexed,
            None => values,
        };
        let authored = match attr.get_metadata::<Value>("interpolation") {
            Ok(Some(Value::Token(t))) => Some(t.as_str().to_owned()),
            Ok(Some(Value::String(s))) => Some(s),
            _ => None,
        };
        let interp = match authored {
            Some(token) => match Interp::from_token(&token) {
                Some(interp) => interp,
                None => {
                    self.note(format!("{name} ignored: unknown interpolation {token:?}"));
                    return None;
                }
            },
            None if values.len() == self.counts.expected(fallback) => fallback,
            None => {
                // No interpolation said and the fallback does not fit: a count that fits one
                // of the others is taken as that one, and said.
                let guess = [
                    Interp::Uniform,
                    Interp::Vertex,
                    Interp::Varying,
                    Interp::Constant,
                ]
                .into_iter()
                .find(|&i| values.len() == self.counts.expected(i));
                match guess {
                    Some(interp) => {
                        self.note(format!(
                            "{name} has no interpolation and {} values: read as {}",
                            values.len(),
                            interp.name()
                        ));
                        interp
                    }
                    None => {
                        self.note(format!(
                            "{name} ignored: {} values fit no interpolation ({} curves, {} points)",
                            values.len(),
                            self.counts.curves,
                            self.counts.vertices
                        ));
                        return None;
                    }
                }
            }
        };
        let expected = self.counts.expected(interp);
        if values.len() != expected {
            self.note(format!(
                "{name} ignored: {} values for {expected} ({} interpolation)",
                values.len(),
                interp.name()
            ));
            return None;
        }
        Some(Primvar { interp, values })
    }

    /// `NAME:indices` applied to `values`: `Some(Some(..))` indexed, `Some(None)` not indexed,
    /// `None` ignored (with a note).
    fn indices<T: Copy>(&mut self, name: &str, values: &[T]) -> Option<Option<Vec<T>>> {
        let attr = self.prim.attribute(format!("{name}:indices").as_str());
        let indices = match value_at(&attr, self.time, self.notes) {
            Ok(Some(v)) => v,
            Ok(None) => return Some(None),
            Err(e) => {
                self.note(format!("{name} ignored: {e}"));
                return None;
            }
        };
        let Some(indices) = ints(&indices) else {
            self.note(format!("{name} ignored: {name}:indices is not int[]"));
            return None;
        };
        if let Some(bad) = indices
            .iter()
            .find(|&&i| i < 0 || i as u64 >= values.len() as u64)
        {
            self.note(format!(
                "{name} ignored: index {bad} in {name}:indices is outside its {} values",
                values.len()
            ));
            return None;
        }
        Some(Some(indices.iter().map(|&i| values[i as usize]).collect()))
    }
}

/// Scalars: float[], double[], half[], or one of them (a constant).
pub(crate) fn floats(v: &Value) -> Option<Vec<f32>> {
    Some(match v {
        Value::FloatVec(a) => a.clone(),
        Value::DoubleVec(a) => a.iter().map(|&x| x as f32).collect(),
        Value::HalfVec(a) => a.iter().map(|x| x.to_f32()).collect(),
        Value::Float(x) => vec![*x],
        Value::Double(x) => vec![*x as f32],
        Value::Half(x) => vec![x.to_f32()],
        _ => return None,
    })
}

/// Pairs: float2[] / texCoord2f[] and their double and half forms, or one of them.
pub(crate) fn vec2s(v: &Value) -> Option<Vec<Vec2>> {
    Some(match v {
        Value::Vec2fVec(a) => a.iter().map(|p| Vec2::new(p.x, p.y)).collect(),
        Value::Vec2dVec(a) => a
            .iter()
            .map(|p| Vec2::new(p.x as f32, p.y as f32))
            .collect(),
        Value::Vec2hVec(a) => a
            .iter()
            .map(|p| Vec2::new(p.x.to_f32(), p.y.to_f32()))
            .collect(),
        Value::Vec2f(p) => vec![Vec2::new(p.x, p.y)],
        Value::Vec2d(p) => vec![Vec2::new(p.x as f32, p.y as f32)],
        Value::Vec2h(p) => vec![Vec2::new(p.x.to_f32(), p.y.to_f32())],
        _ => return None,
    })
}

/// Triples: point3f[] / color3f[] / float3[] and their double and half forms.
pub(crate) fn vec3_array(v: &Value) -> Option<Vec<Vec3>> {
    Some(match v {
        Value::Vec3fVec(a) => a.iter().map(|p| Vec3::new(p.x, p.y, p.z)).collect(),
        Value::Vec3dVec(a) => a
            .iter()
            .map(|p| Vec3::new(p.x as f32, p.y as f32, p.z as f32))
            .collect(),
        Value::Vec3hVec(a) => a
            .iter()
            .map(|p| Vec3::new(p.x.to_f32(), p.y.to_f32(), p.z.to_f32()))
            .collect(),
        _ => return None,
    })
}

/// Triples, or one of them (a constant colour).
pub(crate) fn vec3s(v: &Value) -> Option<Vec<Vec3>> {
    vec3_array(v).or_else(|| {
        Some(match v {
            Value::Vec3f(p) => vec![Vec3::new(p.x, p.y, p.z)],
            Value::Vec3d(p) => vec![Vec3::new(p.x as f32, p.y as f32, p.z as f32)],
            Value::Vec3h(p) => vec![Vec3::new(p.x.to_f32(), p.y.to_f32(), p.z.to_f32())],
            _ => return None,
        })
    })
}

/// Integers (int[], int64[], uint[], uchar[], bool[]), or one of them.
pub(crate) fn ints(v: &Value) -> Option<Vec<i64>> {
    Some(match v {
        Value::IntVec(a) => a.iter().map(|&x| x as i64).collect(),
        Value::Int64Vec(a) => a.clone(),
        Value::UintVec(a) => a.iter().map(|&x| x as i64).collect(),
        Value::UcharVec(a) => a.iter().map(|&x| x as i64).collect(),
        Value::BoolVec(a) => a.iter().map(|&x| x as i64).collect(),
        Value::Int(x) => vec![*x as i64],
        Value::Int64(x) => vec![*x],
        Value::Uint(x) => vec![*x as i64],
        Value::Uchar(x) => vec![*x as i64],
        Value::Bool(x) => vec![*x as i64],
        _ => return None,
    })
}
