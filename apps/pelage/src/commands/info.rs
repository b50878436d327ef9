//! `pelage info`: what a glTF asset holds — meshes, primitives, triangles, vertices, skins,
//! joints, clips with durations, materials, textures, cameras, lights — the extensions the file
//! uses and those pelage ignores, the fur the file carries (PELAGE_fur: the groom's maps and
//! sizes, lengthMax, the preset), and the importer's repairs and warnings, as text or (with
//! --json) as a JSON object.

use std::path::PathBuf;

use clap::Args;
use pelage_asset::gltf::ImportOptions;
use pelage_core::material::AlphaMode;
use pelage_core::model::Model;
use serde::Serialize;

#[derive(Debug, Args)]
pub struct InfoArgs {
    /// The .gltf or .glb file.
    pub asset: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

#[derive(Debug, Serialize)]
pub struct Info {
    pub model: String,
    pub nodes: usize,
    pub scenes: usize,
    pub meshes: Vec<MeshInfo>,
    pub primitives: usize,
    pub triangles: usize,
    pub vertices: usize,
    /// Triangles over every scene node that draws a mesh.
    pub drawn_triangles: usize,
    pub skins: Vec<SkinInfo>,
    pub joints: usize,
    pub clips: Vec<ClipInfo>,
    pub materials: Vec<MaterialInfo>,
    pub textures: usize,
    pub images: Vec<[u32; 2]>,
    pub cameras: usize,
    pub lights: usize,
    /// Every extension the file uses.
    pub extensions_used: Vec<String>,
    /// Those the model was imported without.
    pub extensions_ignored: Vec<String>,
    /// Invalid data the importer repaired.
    pub repairs: Vec<String>,
    pub warnings: Vec<String>,
    /// The fur the file carries (its PELAGE_fur extension), if any.
    pub fur: Option<FurInfo>,
}

/// The fur a file carries.
#[derive(Debug, Serialize)]
pub struct FurInfo {
    /// The groom's maps: name, width and height.
    pub maps: Vec<MapInfo>,
    /// The longest the length map makes the fur, in look lengths.
    pub length_max: f32,
    /// The UV set the maps are in (0: TEXCOORD_0, 1: TEXCOORD_1).
    pub uv_set: u32,
    /// The carried preset, if any.
    pub preset: Option<PresetInfo>,
}

#[derive(Debug, Serialize)]
pub struct MapInfo {
    pub map: String,
    pub width: u32,
    pub height: u32,
}

#[derive(Debug, Serialize)]
pub struct PresetInfo {
    /// Where the preset came from when the file was groomed.
    pub name: String,
    pub shells: u32,
    /// Fur length, fraction of the rest bounding-box diagonal.
    pub length: f32,
    pub strands: u32,
    pub density: u32,
    pub dynamics: bool,
}

/// What `fur` holds, for [`Info::fur`].
pub fn describe_fur(fur: &pelage_asset::fur_extension::CarriedFur) -> FurInfo {
    FurInfo {
        maps: pelage_core::groom::MapKind::ALL
            .iter()
            .filter_map(|&k| {
                fur.groom.map(k).map(|m| MapInfo {
                    map: k.name().to_owned(),
                    width: m.width,
                    height: m.height,
                })
            })
            .collect(),
        length_max: fur.groom.length_max,
        uv_set: fur.groom.tex_coord,
        preset: fur.preset.as_ref().map(|p| PresetInfo {
            name: p.source.clone(),
            shells: p.look.shells,
            length: p.look.length,
            strands: p.look.strands,
            density: p.params.density,
            dynamics: p.dynamics.enabled,
        }),
    }
}

#[derive(Debug, Serialize)]
pub struct MeshInfo {
    pub name: Option<String>,
    pub primitives: usize,
    pub triangles: usize,
    pub vertices: usize,
    pub skinned: bool,
}

#[derive(Debug, Serialize)]
pub struct SkinInfo {
    pub name: Option<String>,
    pub joints: usize,
}

#[derive(Debug, Serialize)]
pub struct ClipInfo {
    pub name: Option<String>,
    pub channels: usize,
    pub duration: f32,
}

#[derive(Debug, Serialize)]
pub struct MaterialInfo {
    pub name: Option<String>,
    pub alpha_mode: String,
    pub base_color_texture: bool,
    pub normal_texture: bool,
    pub metallic_roughness_texture: bool,
}

pub fn describe(model: &Model, name: String) -> Info {
    let meshes: Vec<MeshInfo> = model
        .meshes
        .iter()
        .map(|m| MeshInfo {
            name: m.name.clone(),
            primitives: m.primitives.len(),
            triangles: m.primitives.iter().map(|p| p.mesh.triangle_count()).sum(),
            vertices: m.primitives.iter().map(|p| p.mesh.vertex_count()).sum(),
            skinned: m.primitives.iter().any(|p| !p.mesh.joints.is_empty()),
        })
        .collect();
    let drawn_triangles = model
        .drawn_nodes()
        .iter()
        .filter_map(|&n| model.hierarchy.nodes()[n].mesh)
        .map(|m| meshes[m].triangles)
        .sum();
    Info {
        model: name,
        nodes: model.hierarchy.len(),
        scenes: model.scenes.len(),
        primitives: meshes.iter().map(|m| m.primitives).sum(),
        triangles: model.triangle_count(),
        vertices: model.vertex_count(),
        drawn_triangles,
        meshes,
        skins: model
            .skins
            .iter()
            .map(|s| SkinInfo {
                name: s.name.clone(),
                joints: s.joint_count(),
            })
            .collect(),
        joints: model.skins.iter().map(|s| s.joint_count()).sum(),
        clips: model
            .clips
            .iter()
            .map(|c| ClipInfo {
                name: c.name.clone(),
                channels: c.channels.len(),
                duration: c.duration(),
            })
            .collect(),
        materials: model
            .materials
            .iter()
            .map(|m| MaterialInfo {
                name: m.name.clone(),
                alpha_mode: match m.alpha_mode {
                    AlphaMode::Opaque => "opaque".into(),
                    AlphaMode::Mask { cutoff } => format!("mask {cutoff}"),
                    AlphaMode::Blend => "blend".into(),
                },
                base_color_texture: m.base_color_texture.is_some(),
                normal_texture: m.normal_texture.is_some(),
                metallic_roughness_texture: m.metallic_roughness_texture.is_some(),
            })
            .collect(),
        textures: model.textures.len(),
        images: model.images.iter().map(|i| [i.width, i.height]).collect(),
        cameras: model.cameras.len(),
        lights: model.lights.len(),
        extensions_used: model.notes.extensions_used.clone(),
        extensions_ignored: model.notes.extensions_ignored.clone(),
        repairs: model.notes.repairs.clone(),
        warnings: model.warnings.clone(),
        fur: None,
    }
}

fn text(i: &Info) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let name = |n: &Option<String>| n.clone().unwrap_or_else(|| "(unnamed)".into());
    let _ = writeln!(s, "model      {}", i.model);
    let _ = writeln!(s, "nodes      {} in {} scene(s)", i.nodes, i.scenes);
    let _ = writeln!(
        s,
        "meshes     {} ({} primitives, {} triangles, {} vertices; {} triangles drawn)",
        i.meshes.len(),
        i.primitives,
        i.triangles,
        i.vertices,
        i.drawn_triangles
    );
    for (k, m) in i.meshes.iter().enumerate() {
        let skinned = if m.skinned { ", skinned" } else { "" };
        let _ = writeln!(
            s,
            "  {k}: {}: {} primitives, {} triangles, {} vertices{skinned}",
            name(&m.name),
            m.primitives,
            m.triangles,
            m.vertices
        );
    }
    let _ = writeln!(s, "skins      {} ({} joints)", i.skins.len(), i.joints);
    for (k, sk) in i.skins.iter().enumerate().take(16) {
        let _ = writeln!(s, "  {k}: {}: {} joints", name(&sk.name), sk.joints);
    }
    if i.skins.len() > 16 {
        let _ = writeln!(s, "  ... {} more", i.skins.len() - 16);
    }
    let _ = writeln!(s, "clips      {}", i.clips.len());
    for (k, c) in i.clips.iter().enumerate() {
        let _ = writeln!(
            s,
            "  {k}: {}: {:.6} s, {} channels",
            name(&c.name),
            c.duration,
            c.channels
        );
    }
    let _ = writeln!(s, "materials  {}", i.materials.len());
    for (k, m) in i.materials.iter().enumerate() {
        let maps: Vec<&str> = [
            (m.base_color_texture, "base colour"),
            (m.normal_texture, "normal"),
            (m.metallic_roughness_texture, "metallic-roughness"),
        ]
        .into_iter()
        .filter(|(on, _)| *on)
        .map(|(_, n)| n)
        .collect();
        let _ = writeln!(
            s,
            "  {k}: {}: {}, maps: [{}]",
            name(&m.name),
            m.alpha_mode,
            maps.join(", ")
        );
    }
    let _ = writeln!(s, "textures   {} ({} images)", i.textures, i.images.len());
    let _ = writeln!(s, "cameras    {}", i.cameras);
    let _ = writeln!(s, "lights     {}", i.lights);
    let list = |v: &[String]| {
        if v.is_empty() {
            "none".to_owned()
        } else {
            v.join(", ")
        }
    };
    let _ = writeln!(
        s,
        "extensions {} used: {}; ignored: {}",
        i.extensions_used.len(),
        list(&i.extensions_used),
        list(&i.extensions_ignored)
    );
    match &i.fur {
        None => {
            let _ = writeln!(s, "fur        none carried");
        }
        Some(f) => {
            let maps: Vec<String> = (f.maps.iter())
                .map(|m| format!("{} {}x{}", m.map, m.width, m.height))
                .collect();
            let _ = writeln!(
                s,
                "fur        PELAGE_fur: groom maps [{}] in TEXCOORD_{}, lengthMax {}",
                if maps.is_empty() {
                    "none".to_owned()
                } else {
                    maps.join(", ")
                },
                f.uv_set,
                f.length_max
            );
            match &f.preset {
                None => {
                    let _ = writeln!(s, "  preset: none");
                }
                Some(p) => {
                    let _ = writeln!(
                        s,
                        "  preset: {}: {} shells, length {}, {} strands, {} hairs/tile, \
                         dynamics {}",
                        p.name,
                        p.shells,
                        p.length,
                        p.strands,
                        p.density,
                        if p.dynamics { "on" } else { "off" }
                    );
                }
            }
        }
    }
    let _ = writeln!(s, "repairs    {}", i.repairs.len());
    for r in &i.repairs {
        let _ = writeln!(s, "  {r}");
    }
    let _ = writeln!(s, "warnings   {}", i.warnings.len());
    for w in &i.warnings {
        let _ = writeln!(s, "  {w}");
    }
    s
}

pub fn run(args: InfoArgs) -> anyhow::Result<()> {
    let model = pelage_asset::gltf::import(&args.asset, &ImportOptions::default())?;
    let name = args
        .asset
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut info = describe(&model, name);
    info.fur = pelage_asset::fur_extension::read_carried(&args.asset)?
        .as_ref()
        .map(describe_fur);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&info)?);
    } else {
        print!("{}", text(&info));
    }
    Ok(())
}
