//! `pelage groom`: puts a groom (length, density, direction, clump and colour maps) and a fur
//! preset into a .glb as its `PELAGE_fur` extension. It starts from the fur the input carries,
//! sets the maps given as PNG files (resampled to the groom's size), paints the brush strokes
//! of a TOML file through a [`GroomCanvas`] of the model's furry primitives at rest, and writes
//! a new .glb (never the input) atomically; `--export-maps` writes each map as PNG too.
//!
//! A strokes file:
//!
//! ```toml
//! [[stroke]]
//! brush = "density"        # comb, length, density, clump, color, smooth
//! value = 0.0              # density/clump 0..1, length in look lengths, color [r, g, b]
//!                          # (linear 0..1), smooth: the map's name; comb takes none
//! at = ["b_Head_05"]       # node (joint) names, at the rest pose ...
//! points = [[0.0, 1.0, 0.2]] # ... or points, model space at rest (one of the two)
//! radius = 0.1             # fraction of the model's rest bounding-box diagonal
//! strength = 1.0           # 0..1
//! falloff = "smooth"       # constant, linear, smooth
//! mirror_x = false         # also paint the stroke mirrored in x
//! ```
//!
//! A comb lays the fur along its path, from the first point to the last: it needs two or more.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::Args;
use glam::{Mat4, Vec3};
use pelage_asset::fur_extension::{self, CarriedFur};
use pelage_asset::fur_preset;
use pelage_asset::gltf::{ImportOptions, TangentPolicy};
use pelage_asset::groom_maps;
use pelage_core::groom::{
    Brush, Falloff, Groom, GroomCanvas, MAX_LENGTH_SCALE, MAX_MAP_SIZE, MapKind, Stroke,
};
use pelage_core::groom_pick::{rest_diagonal, rest_meshes};
use pelage_core::guides::{DensitySource, Guide, GuideGroom, GuideOptions, groom_from_guides};
use pelage_core::model::Model;

use crate::cli::{Size, parse_size};

/// Map size when neither `--map-size` nor the input's groom nor a given map says one.
pub const DEFAULT_MAP_SIZE: u32 = 512;
/// Overlap (fraction of covered texels two triangles share) above which `groom` warns.
pub const OVERLAP_WARNING: f32 = 0.05;

#[derive(Debug, Args)]
pub struct GroomArgs {
    /// The .glb to groom (read only; a groom it carries is the starting point).
    pub asset: PathBuf,
    /// The .glb to write (must not be the input).
    #[arg(long, short)]
    pub out: PathBuf,
    /// Length map (PNG, r: fraction of the groom's lengthMax).
    #[arg(long)]
    pub length_map: Option<PathBuf>,
    /// Density map (PNG, r: 0 bald .. 1).
    #[arg(long)]
    pub density_map: Option<PathBuf>,
    /// Direction map (RGB(A) PNG, a flow map: rg centred on 128 in the tangent frame).
    #[arg(long)]
    pub direction_map: Option<PathBuf>,
    /// Clump map (PNG, r: clump strength).
    #[arg(long)]
    pub clump_map: Option<PathBuf>,
    /// Colour map (RGB(A) PNG, sRGB tint).
    #[arg(long)]
    pub color_map: Option<PathBuf>,
    /// A fur preset TOML file to carry (replacing the input's).
    #[arg(long, conflicts_with = "fur")]
    pub preset: Option<PathBuf>,
    /// A built-in fur preset (or any spec `pelage render --fur` takes) to carry.
    #[arg(long)]
    pub fur: Option<String>,
    /// Brush strokes to paint (TOML, `[[stroke]]` tables; see `pelage groom --help`).
    #[arg(long)]
    pub strokes: Option<PathBuf>,
    /// Size of the groom's maps, WIDTHxHEIGHT (default: the input groom's, else the first
    /// given map's, else 512x512); maps of another size are resampled.
    #[arg(long, value_parser = parse_size)]
    pub map_size: Option<Size>,
    /// The longest the length map makes the fur, in look lengths (1..=16; default: the input
    /// groom's, else 2).
    #[arg(long)]
    pub length_max: Option<f32>,
    /// The UV set the maps are in: 0 (TEXCOORD_0) or 1 (TEXCOORD_1, a second UV set made for
    /// the groom, where set 0 mirrors or overlaps islands). Default: the input groom's, else 0.
    /// Changing it keeps the maps' texels (they are not moved between the sets).
    #[arg(long, value_parser = clap::value_parser!(u32).range(0..=1))]
    pub tex_coord: Option<u32>,
    /// Also write each map of the result as PNG into this folder (length.png, density.png,
    /// ...).
    #[arg(long)]
    pub export_maps: Option<PathBuf>,
    /// Hair curves groomed in another tool (USD: .usda, .usdc, .usdz; BasisCurves of any basis,
    /// in the model's space after the stage's upAxis and metersPerUnit): each is bound to the
    /// furry surface at rest by its root, and the direction, length and density maps (clump
    /// where guides and the hairs grown from them both come; colour with --guide-colors) are
    /// interpolated from the nearest ones. The preset's length becomes the curves' median
    /// length (the length map holds the rest); its own comb, the bake's lean (inclination) and
    /// droop (gravity) are turned off, as the curves give them. Given maps and strokes apply on
    /// top.
    #[arg(long, conflicts_with = "length_max")]
    pub guides: Option<PathBuf>,
    /// Curves blended at each texel of the maps (--guides).
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u32).range(1..=64))]
    pub guide_neighbours: u32,
    /// Where the density map comes from (--guides): auto (the roots' own density for a full
    /// groom, coverage when curves are marked guides), coverage (fur wherever a curve is near),
    /// roots.
    #[arg(long, value_enum, default_value_t = GuideDensity::Auto)]
    pub guide_density: GuideDensity,
    /// The farthest a root may lie from the surface, a fraction of the model's rest diagonal
    /// (--guides); curves rooted farther are dropped, and said.
    #[arg(long, default_value_t = 0.02)]
    pub max_root_distance: f32,
    /// Tint the coat with the curves' colours (groom_color or displayColor) as a colour map
    /// (--guides).
    #[arg(long)]
    pub guide_colors: bool,
}

/// `--guide-density`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum GuideDensity {
    /// Roots for a full groom, coverage for guides.
    Auto,
    /// Fur wherever a curve is near.
    Coverage,
    /// The roots' own density.
    Roots,
}

/// One `[[stroke]]` of a strokes file (and of a viewer script's `stroke` step).
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StrokeSpec {
    pub brush: String,
    pub value: Option<toml::Value>,
    pub at: Option<Vec<String>>,
    pub points: Option<Vec<[f32; 3]>>,
    #[serde(default = "default_radius")]
    pub radius: f32,
    #[serde(default = "default_strength")]
    pub strength: f32,
    #[serde(default)]
    pub falloff: Falloff,
    #[serde(default)]
    pub mirror_x: bool,
}

fn default_radius() -> f32 {
    0.1
}

fn default_strength() -> f32 {
    1.0
}

#[derive(Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct StrokesFile {
    #[serde(default)]
    stroke: Vec<StrokeSpec>,
}

/// Where each map's file was given.
fn map_args(args: &GroomArgs) -> Vec<(MapKind, &Path)> {
    [
        (MapKind::Length, &args.length_map),
        (MapKind::Density, &args.density_map),
        (MapKind::Direction, &args.direction_map),
        (MapKind::Clump, &args.clump_map),
        (MapKind::Color, &args.color_map),
    ]
    .into_iter()
    .filter_map(|(k, p)| p.as_deref().map(|p| (k, p)))
    .collect()
}

/// The size of the first map `groom` has.
fn groom_size(groom: &Groom) -> Option<(u32, u32)> {
    MapKind::ALL
        .iter()
        .find_map(|&k| groom.map(k).map(|m| (m.width, m.height)))
}

/// The strokes of `path`, in model space (radius from a fraction of `diagonal`).
fn read_strokes(
    path: &Path,
    model: &Model,
    diagonal: f32,
    length_max: f32,
) -> anyhow::Result<Vec<Stroke>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read the strokes", path.display()))?;
    let file: StrokesFile =
        toml::from_str(&text).with_context(|| format!("{}: not a strokes file", path.display()))?;
    let world = model.evaluate(&model.pose(None, 0.0)).world;
    let mut out = Vec::new();
    for (i, s) in file.stroke.iter().enumerate() {
        let stroke = stroke_from_spec(s, model, &world, diagonal, length_max)
            .map_err(|msg| anyhow::anyhow!("{}: stroke {}: {msg}", path.display(), i + 1))?;
        out.push(stroke);
    }
    Ok(out)
}

/// The brush of a stroke's `brush` and `value` (`length_max`: the groom's, the longest a
/// length brush may paint); errors say what is wrong.
pub fn brush_from_spec(
    brush: &str,
    value: Option<&toml::Value>,
    length_max: f32,
) -> Result<Brush, String> {
    let number = |range: std::ops::RangeInclusive<f32>| -> Result<f32, String> {
        let v = value
            .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
            .ok_or_else(|| format!("brush {brush} needs a number `value`"))? as f32;
        if !(v.is_finite() && range.contains(&v)) {
            return Err(format!(
                "value {v} is out of range {}..={}",
                range.start(),
                range.end()
            ));
        }
        Ok(v)
    };
    Ok(match brush {
        "comb" => {
            if value.is_some() {
                return Err("a comb takes no `value` (it follows its points)".into());
            }
            Brush::Comb
        }
        "length" => Brush::Length(number(0.0..=length_max)?),
        "density" => Brush::Density(number(0.0..=1.0)?),
        "clump" => Brush::Clump(number(0.0..=1.0)?),
        "color" => {
            let c: Option<[f32; 3]> = value.cloned().and_then(|v| v.try_into().ok());
            let c = c.ok_or_else(|| "brush color needs `value = [r, g, b]`".to_owned())?;
            if c.iter()
                .any(|x| !(x.is_finite() && (0.0..=1.0).contains(x)))
            {
                return Err(format!("colour {c:?} is out of range 0..=1"));
            }
            Brush::Color(c)
        }
        "smooth" => {
            let name = value.and_then(|v| v.as_str()).unwrap_or("");
            let kind = MapKind::ALL.into_iter().find(|k| k.name() == name);
            Brush::Smooth(kind.ok_or_else(|| {
                format!(
                    "brush smooth needs `value` = the map to smooth (length, density, \
                     direction, clump, color), not {:?}",
                    value.map(ToString::to_string).unwrap_or_default()
                )
            })?)
        }
        other => {
            return Err(format!(
                "unknown brush {other:?} (comb, length, density, clump, color, smooth)"
            ));
        }
    })
}

/// Checks a stroke's radius (a fraction of the diagonal) and strength.
pub fn check_radius_strength(radius: f32, strength: f32) -> Result<(), String> {
    if !(radius.is_finite() && radius > 0.0 && radius <= 10.0) {
        return Err(format!(
            "radius {radius} is out of range (0, 10] (a fraction of the bounding-box diagonal)"
        ));
    }
    if !(strength.is_finite() && (0.0..=1.0).contains(&strength)) {
        return Err(format!("strength {strength} is out of range 0..=1"));
    }
    Ok(())
}

/// The stroke `s` asks for, in model space at rest: its node names found in `model` (whose
/// rest-pose world matrices are `world`), its radius a fraction of `diagonal`. Errors say what
/// is wrong (the caller names the stroke).
pub fn stroke_from_spec(
    s: &StrokeSpec,
    model: &Model,
    world: &[Mat4],
    diagonal: f32,
    length_max: f32,
) -> Result<Stroke, String> {
    let brush = brush_from_spec(&s.brush, s.value.as_ref(), length_max)?;
    let points: Vec<Vec3> = match (&s.at, &s.points) {
        (Some(_), Some(_)) => return Err("give `at` or `points`, not both".into()),
        (None, None) => return Err("give `at` (node names) or `points`".into()),
        (Some(names), None) => {
            let mut v = Vec::new();
            for name in names {
                let nodes = model.hierarchy.nodes();
                let k = nodes
                    .iter()
                    .position(|n| n.name.as_deref() == Some(name.as_str()))
                    .ok_or_else(|| {
                        let some: Vec<&str> = nodes
                            .iter()
                            .filter_map(|n| n.name.as_deref())
                            .take(8)
                            .collect();
                        format!(
                            "no node named {name:?} (the model's nodes include: {}{})",
                            some.join(", "),
                            if nodes.len() > 8 { ", ..." } else { "" }
                        )
                    })?;
                let at = world
                    .get(k)
                    .ok_or_else(|| format!("node {name:?} is not posed"))?;
                v.push(at.w_axis.truncate());
            }
            v
        }
        (None, Some(p)) => {
            let v: Vec<Vec3> = p.iter().map(|&p| Vec3::from(p)).collect();
            if v.iter().any(|p| !p.is_finite()) {
                return Err("a point is not finite".into());
            }
            v
        }
    };
    if points.is_empty() {
        return Err("no points".into());
    }
    if brush == Brush::Comb && points.len() < 2 {
        return Err(format!(
            "a comb needs two or more points (it lays the fur from the first to the \
             last); got {}",
            points.len()
        ));
    }
    check_radius_strength(s.radius, s.strength)?;
    Ok(Stroke {
        brush,
        points,
        radius: s.radius * diagonal,
        strength: s.strength,
        falloff: s.falloff,
        mirror_x: s.mirror_x,
    })
}

/// The overlap warning for `canvas` when over [`OVERLAP_WARNING`].
pub fn overlap_warning(canvas: &GroomCanvas) -> Option<String> {
    (canvas.overlap() > OVERLAP_WARNING).then(|| {
        format!(
            "{:.0}% of the texels the mesh covers are covered twice or more (mirrored or \
             overlapping UV islands): both sides share texels, so a stroke on one side paints \
             the other too (a second UV set with the islands apart, TEXCOORD_1, and \
             --tex-coord 1 groom them apart)",
            canvas.overlap() * 100.0
        )
    })
}

/// Writes each map of `groom` as `<map>.png` into `dir` (made if missing); returns how many.
pub fn export_maps(dir: &Path, groom: &Groom) -> anyhow::Result<usize> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut n = 0;
    for kind in MapKind::ALL {
        if let Some(m) = groom.map(kind) {
            groom_maps::write_map(&dir.join(format!("{}.png", kind.name())), m)?;
            n += 1;
        }
    }
    Ok(n)
}

/// The size of the groom's maps, or [`DEFAULT_MAP_SIZE`] square when it has none.
pub fn map_size(groom: &Groom) -> (u32, u32) {
    groom_size(groom).unwrap_or((DEFAULT_MAP_SIZE, DEFAULT_MAP_SIZE))
}

/// The curves of the USD file `path` (read in a child process:
/// [`crate::commands::read_curves`]) as the guides pelage-core binds and interpolates; the
/// reader's notes (repairs, assumptions) go to stderr.
pub fn read_guides(path: &Path) -> anyhow::Result<Vec<Guide>> {
    let set = crate::commands::read_curves::read_curves(path)?;
    for n in &set.notes {
        eprintln!("note: {}: {n}", path.display());
    }
    Ok((set.hairs.into_iter())
        .map(|h| Guide {
            points: h.points,
            color: h.color,
            group: h.group,
            guide: h.guide,
        })
        .collect())
}

/// The groom the curves of `path` make on the furry meshes of `model` (`furry`, at rest), in
/// maps of `size` in UV set `tex_coord`; prints the reader's notes and timing.
fn groom_from_curves(
    args: &GroomArgs,
    path: &Path,
    model: &Model,
    furry: &[pelage_core::mesh::Mesh],
    size: (u32, u32),
    tex_coord: u32,
) -> anyhow::Result<GuideGroom> {
    if !(args.max_root_distance.is_finite() && args.max_root_distance > 0.0) {
        bail!(
            "--max-root-distance {} must be above 0 (a fraction of the rest diagonal)",
            args.max_root_distance
        );
    }
    let start = std::time::Instant::now();
    let guides = read_guides(path)?;
    let read = start.elapsed();
    let canvas = pelage_core::groom_pick::canvas(
        furry,
        size.0,
        size.1,
        tex_coord,
        &args.asset.display().to_string(),
    )
    .map_err(anyhow::Error::msg)?;
    let options = GuideOptions {
        neighbours: args.guide_neighbours as usize,
        max_root_distance: args.max_root_distance,
        density: match args.guide_density {
            GuideDensity::Auto => DensitySource::Auto,
            GuideDensity::Coverage => DensitySource::Coverage,
            GuideDensity::Roots => DensitySource::Roots,
        },
        colors: args.guide_colors,
    };
    let g = groom_from_guides(
        furry,
        &canvas,
        tex_coord,
        &guides,
        rest_diagonal(model),
        &options,
    )
    .with_context(|| format!("{}: {} curves", path.display(), guides.len()))?;
    for n in &g.notes {
        eprintln!("note: {}: {n}", path.display());
    }
    eprintln!(
        "read {} curves from {} in {:.2} s, groomed in {:.2} s",
        guides.len(),
        path.display(),
        read.as_secs_f64(),
        (start.elapsed() - read).as_secs_f64()
    );
    Ok(g)
}

/// Whether `a` and `b` are the same file (or, for one that does not exist yet, the same path).
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

pub fn run(args: GroomArgs) -> anyhow::Result<()> {
    let input = &args.asset;
    if same_file(input, &args.out) {
        bail!(
            "{}: --out is the input; write the groomed file elsewhere (inputs are never \
             overwritten)",
            args.out.display()
        );
    }
    if let Some(s) = args.map_size
        && (s.width > MAX_MAP_SIZE || s.height > MAX_MAP_SIZE)
    {
        bail!(
            "--map-size {}x{}: a groom map is at most {MAX_MAP_SIZE} a side",
            s.width,
            s.height
        );
    }
    if let Some(l) = args.length_max
        && !(l.is_finite() && (1.0..=MAX_LENGTH_SCALE).contains(&l))
    {
        bail!("--length-max {l} is out of range 1..={MAX_LENGTH_SCALE}");
    }
    let options = ImportOptions {
        load_images: false,
        tangents: TangentPolicy::Always,
        ..Default::default()
    };
    let model = pelage_asset::gltf::import(input, &options)?;
    let carried = fur_extension::read_carried(input)?;
    let (mut groom, mut preset) = match carried {
        Some(c) => (c.groom, c.preset),
        None => (Groom::default(), None),
    };
    if let Some(l) = args.length_max {
        groom.length_max = l;
    }
    if let Some(set) = args.tex_coord {
        groom.tex_coord = set;
    }
    let furry = rest_meshes(&model);
    if !furry.is_empty() && furry.iter().all(|m| groom.uvs(m).is_empty()) {
        bail!(
            "{}: the groom's maps are in UV set {set}, but no furry primitive has \
             TEXCOORD_{set}",
            input.display(),
            set = groom.tex_coord
        );
    }
    let mut given = Vec::new();
    for (kind, path) in map_args(&args) {
        given.push((kind, groom_maps::read_map(path, kind)?));
    }
    let size = args
        .map_size
        .map(|s| (s.width, s.height))
        .or_else(|| groom_size(&groom))
        .or_else(|| given.first().map(|(_, m)| (m.width, m.height)));
    if args.map_size.is_some()
        && let Some(size) = size
    {
        // The whole groom at the size asked for.
        for kind in MapKind::ALL {
            if let Some(m) = groom.map_mut(kind).take() {
                groom.set_map(kind, m, Some(size));
            }
        }
    }
    let preset_spec = match (&args.preset, &args.fur) {
        (Some(p), _) => Some(p.display().to_string()),
        (None, Some(f)) => Some(f.clone()),
        (None, None) => None,
    };
    if let Some(spec) = preset_spec {
        preset = Some(fur_preset::load(&spec)?);
    }
    let mut guided = None;
    if let Some(path) = &args.guides {
        let Some(p) = preset.as_mut() else {
            bail!(
                "{}: --guides sets the fur preset's length, and the file carries no preset: give \
                 --fur NAME or --preset FILE",
                input.display()
            );
        };
        let (w, h) = size.unwrap_or((DEFAULT_MAP_SIZE, DEFAULT_MAP_SIZE));
        let g = groom_from_curves(&args, path, &model, &furry, (w, h), groom.tex_coord)?;
        p.look.length = g.look_length;
        p.look.comb_strength = 0.0;
        p.look.groom = 0.0;
        // The curves lean and bend the hair: the bake's own lean and droop would add to them.
        p.params.inclination = 0.0;
        p.params.gravity = 0.0;
        groom.length_max = g.groom.length_max;
        for kind in MapKind::ALL {
            if let Some(m) = g.groom.map(kind) {
                *groom.map_mut(kind) = Some(m.clone());
            }
        }
        guided = Some(g);
    }
    for (kind, map) in given {
        groom.set_map(kind, map, size);
    }
    let mut painted = Vec::new();
    if let Some(strokes_path) = &args.strokes {
        let strokes = read_strokes(
            strokes_path,
            &model,
            rest_diagonal(&model),
            groom.length_max,
        )?;
        let (w, h) = size.unwrap_or((DEFAULT_MAP_SIZE, DEFAULT_MAP_SIZE));
        let canvas = pelage_core::groom_pick::canvas(
            &furry,
            w,
            h,
            groom.tex_coord,
            &input.display().to_string(),
        )
        .map_err(anyhow::Error::msg)?;
        if let Some(warning) = overlap_warning(&canvas) {
            eprintln!("warning: {}: {warning}", input.display());
        }
        for s in &strokes {
            painted.push((s.brush.map(), canvas.paint(&mut groom, s)));
        }
    }
    let fur = CarriedFur { groom, preset };
    fur_extension::write_with_fur(input, &args.out, &fur)?;
    if let Some(dir) = &args.export_maps {
        export_maps(dir, &fur.groom)?;
    }
    if let Some(g) = &guided {
        println!(
            "guides: {} curves bound (median root distance {:.2e}, spacing {:.2e}), median \
             length {:.4} ({:.4} of the rest diagonal, the preset's length now; lengthMax {:.2}), \
             median angle from the normal {:.1} degrees, density from {}; the maps grow the \
             curves within {:.1} degrees (median; 95% within {:.1}) and {:.1}% of their length \
             (95% within {:.1}%)",
            g.bound,
            g.median_root_distance,
            g.spacing,
            g.median_length,
            g.look_length,
            g.groom.length_max,
            g.median_angle,
            match g.density {
                DensitySource::Roots => "the roots (a full groom)",
                _ => "the guides' coverage",
            },
            g.fit.median_angle,
            g.fit.p95_angle,
            g.fit.median_length_error * 100.0,
            g.fit.p95_length_error * 100.0
        );
    }
    let maps: Vec<String> = MapKind::ALL
        .iter()
        .filter_map(|&k| {
            fur.groom
                .map(k)
                .map(|m| format!("{} {}x{}", k.name(), m.width, m.height))
        })
        .collect();
    println!(
        "wrote {}: groom [{}], lengthMax {}, preset {}{}",
        args.out.display(),
        if maps.is_empty() {
            "no maps".to_owned()
        } else {
            maps.join(", ")
        },
        fur.groom.length_max,
        fur.preset.as_ref().map_or("none", |p| p.source.as_str()),
        if painted.is_empty() {
            String::new()
        } else {
            let s: Vec<String> = painted
                .iter()
                .map(|(k, n)| format!("{} {n} texels", k.name()))
                .collect();
            format!("; {} stroke(s): {}", painted.len(), s.join(", "))
        }
    );
    Ok(())
}
