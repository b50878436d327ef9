//! `pelage pose`: the posed meshes of a glTF asset in world space, as JSON.
//!
//! One entry per node of the default scene (else scene 0) that has a mesh, in depth-first
//! traversal order (children in listed order); each primitive's positions in its POSITION
//! accessor order. Skinned nodes are skinned with their skin's joint matrices (the node's own
//! transform is not applied, glTF 2.0 §3.7.3.1); other nodes are placed by their world matrix.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use pelage_asset::gltf::{ImportOptions, TangentPolicy};
use pelage_core::model::Model;
use serde::Serialize;

#[derive(Debug, Args)]
pub struct PoseArgs {
    /// The .gltf or .glb file.
    pub asset: PathBuf,
    /// Clip to sample, by name or index; without it the rest pose is written.
    #[arg(long)]
    pub clip: Option<String>,
    /// Time in seconds (default 0); clamped to the clip's keys.
    #[arg(long, allow_negative_numbers = true)]
    pub time: Option<f32>,
    /// Write the JSON here (atomically) instead of to stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
pub struct PoseOutput {
    pub model: String,
    pub clip: Option<usize>,
    pub clip_name: Option<String>,
    pub time: Option<f32>,
    pub nodes: Vec<PosedNode>,
}

#[derive(Debug, Serialize)]
pub struct PosedNode {
    pub node: usize,
    pub mesh: usize,
    pub skin: Option<usize>,
    pub primitives: Vec<PosedPrimitive>,
}

#[derive(Debug, Serialize)]
pub struct PosedPrimitive {
    pub primitive: usize,
    pub positions: Vec<f32>,
}

/// Poses `model` and collects the output document.
pub fn pose(
    model: &Model,
    model_name: String,
    clip: Option<usize>,
    time: Option<f32>,
) -> PoseOutput {
    let t = if clip.is_some() {
        Some(time.unwrap_or(0.0))
    } else {
        None
    };
    let pose = model.pose(clip, t.unwrap_or(0.0));
    let matrices = model.evaluate(&pose);
    let nodes = model
        .drawn_nodes()
        .into_iter()
        .filter_map(|node| {
            let n = &model.hierarchy.nodes()[node];
            let mesh = n.mesh?;
            let primitives = model
                .pose_node(node, &matrices)
                .into_iter()
                .enumerate()
                .map(|(primitive, v)| PosedPrimitive {
                    primitive,
                    positions: v.positions.iter().flat_map(|p| p.to_array()).collect(),
                })
                .collect();
            Some(PosedNode {
                node,
                mesh,
                skin: n.skin,
                primitives,
            })
        })
        .collect();
    PoseOutput {
        model: model_name,
        clip,
        clip_name: clip.and_then(|c| model.clips[c].name.clone()),
        time: t,
        nodes,
    }
}

pub fn run(args: PoseArgs) -> anyhow::Result<()> {
    let options = ImportOptions {
        load_images: false,
        tangents: TangentPolicy::Never,
        ..Default::default()
    };
    let model = pelage_asset::gltf::import(&args.asset, &options)?;
    let clip = args
        .clip
        .as_deref()
        .map(|k| model.find_clip(k))
        .transpose()
        .with_context(|| args.asset.display().to_string())?;
    if clip.is_none() && args.time.is_some() {
        log::warn!("--time without --clip: writing the rest pose");
    }
    if let Some(t) = args.time
        && !t.is_finite()
    {
        anyhow::bail!("--time must be a finite number of seconds, not {t}");
    }
    let name = args
        .asset
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let out = pose(&model, name, clip, args.time);
    let json = serde_json::to_string(&out)?;
    match &args.out {
        Some(path) => pelage_asset::output::write_atomic(path, json.as_bytes())?,
        None => {
            use std::io::Write;
            let mut stdout = std::io::stdout().lock();
            stdout.write_all(json.as_bytes())?;
            stdout.write_all(b"\n")?;
        }
    }
    Ok(())
}
