//! Writing: a [`HairSet`] as one linear BasisCurves prim in an `sdf::Data` layer, serialised by
//! openusd's own format writers (text, crate, package), then put in place atomically.

use std::io::{Cursor, Write};
use std::path::Path;

use glam::Vec3;
use openusd::gf;
use openusd::sdf::{self, ChildrenKey, FieldKey, SpecType, Specifier, Value, Variability};
use openusd::tf::Token;

use crate::primvar::message;
use crate::{CurvesError, HairSet, WriteOptions};

/// Writes `hairs` to `path` as a linear, nonperiodic BasisCurves prim at
/// [`WriteOptions::prim_path`]: `.usda` as text, `.usdc` or `.usd` as a binary crate, `.usdz` as
/// a package. The file is written to a temporary name in the same folder and renamed over
/// `path`, so a failure leaves any earlier file as it was. See the [crate] documentation for the
/// attributes written.
pub fn write_usd(path: &Path, hairs: &HairSet, opts: &WriteOptions) -> Result<(), CurvesError> {
    let invalid = |message: String| CurvesError::Invalid {
        path: path.to_owned(),
        message,
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let format = match ext.as_str() {
        "usda" | "usdc" | "usd" | "usdz" => sdf::LayerRegistry::find_by_extension(&ext),
        _ => None,
    }
    .ok_or_else(|| CurvesError::Extension {
        file: path.display().to_string(),
        ext: ext.clone(),
    })?;
    if !(opts.meters_per_unit.is_finite() && opts.meters_per_unit > 0.0) {
        return Err(invalid(format!(
            "metersPerUnit {} is not a positive number",
            opts.meters_per_unit
        )));
    }
    let prim_path = sdf::path(&opts.prim_path)
        .ok()
        .filter(|p| {
            p.is_abs()
                && !p.is_abs_root()
                && !p.is_property_path()
                && !p.is_prim_variant_selection_path()
        })
        .ok_or_else(|| invalid(format!("{:?} is not an absolute prim path", opts.prim_path)))?;
    for (i, hair) in hairs.hairs.iter().enumerate() {
        if hair.points.len() < 2 {
            return Err(invalid(format!(
                "hair {i} has {} points (2 at least)",
                hair.points.len()
            )));
        }
        if hair.points.len() > i32::MAX as usize {
            return Err(invalid(format!(
                "hair {i} has more points than USD's int counts hold"
            )));
        }
        if hair.widths.len() != hair.points.len() {
            return Err(invalid(format!(
                "hair {i} has {} widths for {} points",
                hair.widths.len(),
                hair.points.len()
            )));
        }
        if !hair.points.iter().all(|p| p.is_finite()) || !hair.widths.iter().all(|w| w.is_finite())
        {
            return Err(invalid(format!(
                "hair {i} has a NaN or infinite point or width"
            )));
        }
    }

    let data = layer(hairs, opts, &prim_path);
    let mut bytes = Cursor::new(Vec::new());
    format
        .write(&data, &mut bytes)
        .map_err(|e| CurvesError::Write {
            path: path.to_owned(),
            message: message(e),
        })?;
    write_atomic(path, bytes.get_ref())
}

/// The layer: stage metadata, the ancestors as Xforms, the curves prim and its attributes.
fn layer(hairs: &HairSet, opts: &WriteOptions, prim_path: &sdf::Path) -> sdf::Data {
    let names: Vec<&str> = prim_path
        .as_str()
        .trim_start_matches('/')
        .split('/')
        .collect();
    let mut data = sdf::Data::new();

    let root = data.create_spec(sdf::Path::abs_root(), SpecType::PseudoRoot);
    root.add(
        ChildrenKey::PrimChildren,
        Value::TokenVec(vec![names[0].into()]),
    );
    root.add(FieldKey::DefaultPrim, Value::Token(names[0].into()));
    root.add(
        FieldKey::Documentation,
        Value::String(format!(
            "Hair curves written by pelage-curves {} (pelage, a real-time fur renderer); groom \
             attributes follow Unreal's groom schema names",
            env!("CARGO_PKG_VERSION")
        )),
    );
    root.add(
        "upAxis",
        Value::Token(if opts.up_axis_z { "Z" } else { "Y" }.into()),
    );
    root.add("metersPerUnit", Value::Double(opts.meters_per_unit));
    root.add(
        FieldKey::CustomLayerData,
        Value::Dictionary(
            [(
                "writer".to_owned(),
                Value::String(format!("pelage-curves {}", env!("CARGO_PKG_VERSION"))),
            )]
            .into(),
        ),
    );

    let mut path = String::new();
    for (depth, name) in names.iter().enumerate() {
        path.push('/');
        path.push_str(name);
        let last = depth + 1 == names.len();
        let spec_path = sdf::path(&path).expect("a prefix of a valid prim path");
        let spec = data.create_spec(spec_path, SpecType::Prim);
        spec.add(FieldKey::Specifier, Value::Specifier(Specifier::Def));
        spec.add(
            FieldKey::TypeName,
            Value::Token(if last { "BasisCurves" } else { "Xform" }.into()),
        );
        if !last {
            spec.add(
                ChildrenKey::PrimChildren,
                Value::TokenVec(vec![names[depth + 1].into()]),
            );
        }
    }

    // Pelage space (metres, Y up) to the file's: (x, y, z) -> (x, -z, y) for Z up, the inverse
    // of the reader's turn; then units.
    let scale = (1.0 / opts.meters_per_unit) as f32;
    let to_file = |p: Vec3| {
        let p = if opts.up_axis_z {
            Vec3::new(p.x, -p.z, p.y)
        } else {
            p
        };
        p * scale
    };
    let hairs = &hairs.hairs;
    let total: usize = hairs.iter().map(|h| h.points.len()).sum();
    let mut points = Vec::with_capacity(total);
    let mut widths = Vec::with_capacity(total);
    let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for hair in hairs {
        for (&p, &w) in hair.points.iter().zip(&hair.widths) {
            let (p, w) = (to_file(p), w * scale);
            // The extent bounds the swept curve: each point grown by its radius.
            lo = lo.min(p - Vec3::splat(w * 0.5));
            hi = hi.max(p + Vec3::splat(w * 0.5));
            points.push(gf::Vec3f::from(p.to_array()));
            widths.push(w);
        }
    }
    if hairs.is_empty() {
        (lo, hi) = (Vec3::ZERO, Vec3::ZERO);
    }

    let mut attrs = Attrs {
        data: &mut data,
        prim: prim_path.clone(),
        names: Vec::new(),
    };
    attrs.add("type", "token", Value::Token("linear".into()), true, None);
    attrs.add(
        "wrap",
        "token",
        Value::Token("nonperiodic".into()),
        true,
        None,
    );
    attrs.add(
        "curveVertexCounts",
        "int[]",
        Value::IntVec(hairs.iter().map(|h| h.points.len() as i32).collect()),
        false,
        None,
    );
    attrs.add("points", "point3f[]", Value::Vec3fVec(points), false, None);
    attrs.add(
        "widths",
        "float[]",
        Value::FloatVec(widths),
        false,
        Some("vertex"),
    );
    attrs.add(
        "extent",
        "float3[]",
        Value::Vec3fVec(vec![lo.to_array().into(), hi.to_array().into()]),
        false,
        None,
    );
    let uniform = Some("uniform");
    if !hairs.is_empty() && hairs.iter().all(|h| h.root_uv.is_some()) {
        let uvs = hairs
            .iter()
            .map(|h| gf::Vec2f::from(h.root_uv.unwrap_or_default().to_array()))
            .collect();
        attrs.add(
            "primvars:groom_root_uv",
            "float2[]",
            Value::Vec2fVec(uvs),
            false,
            uniform,
        );
    }
    if !hairs.is_empty() && hairs.iter().all(|h| h.color.is_some()) {
        let colors: Vec<gf::Vec3f> = hairs
            .iter()
            .map(|h| gf::Vec3f::from(h.color.unwrap_or_default().to_array()))
            .collect();
        attrs.add(
            "primvars:displayColor",
            "color3f[]",
            Value::Vec3fVec(colors.clone()),
            false,
            uniform,
        );
        attrs.add(
            "primvars:groom_color",
            "color3f[]",
            Value::Vec3fVec(colors),
            false,
            uniform,
        );
    }
    let groups = hairs
        .iter()
        .map(|h| h.group.min(i32::MAX as u32) as i32)
        .collect();
    attrs.add(
        "primvars:groom_group_id",
        "int[]",
        Value::IntVec(groups),
        false,
        uniform,
    );
    let guides = hairs.iter().map(|h| h.guide as i32).collect();
    attrs.add(
        "primvars:groom_guide",
        "int[]",
        Value::IntVec(guides),
        false,
        uniform,
    );
    let names = std::mem::take(&mut attrs.names);
    let prim = attrs.prim.clone();
    if let Some(spec) = data.spec_mut(&prim) {
        spec.add(ChildrenKey::PropertyChildren, Value::TokenVec(names));
    }
    data
}

/// Attribute specs on one prim, their names gathered for `properties`.
struct Attrs<'a> {
    data: &'a mut sdf::Data,
    prim: sdf::Path,
    names: Vec<Token>,
}

impl Attrs<'_> {
    fn add(
        &mut self,
        name: &str,
        type_name: &str,
        value: Value,
        uniform: bool,
        interpolation: Option<&str>,
    ) {
        let path = self
            .prim
            .append_property(name)
            .expect("a valid property name");
        let spec = self.data.create_spec(path, SpecType::Attribute);
        spec.add(FieldKey::TypeName, Value::Token(type_name.into()));
        spec.add(FieldKey::Custom, Value::Bool(false));
        if uniform {
            spec.add(
                FieldKey::Variability,
                Value::Variability(Variability::Uniform),
            );
        }
        spec.add(FieldKey::Default, value);
        if let Some(interp) = interpolation {
            spec.add("interpolation", Value::Token(interp.into()));
        }
        self.names.push(name.into());
    }
}

/// `bytes` to `path` through a temporary file in the same folder (`tempfile`, removed if the
/// write fails) and a rename.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CurvesError> {
    let io = |source| CurvesError::Io {
        path: path.to_owned(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::Builder::new()
        .prefix(".pelage-curves-")
        .suffix(".tmp")
        .tempfile_in(dir)
        .map_err(io)?;
    tmp.write_all(bytes).map_err(io)?;
    tmp.as_file().sync_all().map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}
