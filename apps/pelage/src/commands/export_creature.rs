//! `pelage export-creature`: builds the procedural creature (pelage-core's `creature`) and
//! writes it as a glTF 2.0 binary with pelage-asset's GLB writer, atomically. Wiring only: no
//! geometry and no file format lives here.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use pelage_core::creature::{self, CreatureParams};

#[derive(Debug, Args)]
pub struct ExportCreatureArgs {
    /// The .glb file to write.
    pub out: PathBuf,
    /// Creature parameters as TOML (seed, detail, size, body_length, leg_length, neck_length,
    /// snout_length, tail_length, ear_size, girth, fps, root_motion); unset fields keep their
    /// defaults.
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Seed of the individual variations, replacing the parameters'.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Mesh density (about 20,000 x D^2 triangles, D in 0.25..=3), replacing the parameters'.
    #[arg(long)]
    pub detail: Option<f32>,
    /// Let walk and trot move the root along +Z (one stride per cycle).
    #[arg(long)]
    pub root_motion: bool,
}

pub fn run(args: ExportCreatureArgs) -> anyhow::Result<()> {
    let mut params = match &args.params {
        Some(path) => crate::cli::creature_params(path)?,
        None => CreatureParams::default(),
    };
    if let Some(seed) = args.seed {
        params.seed = seed;
    }
    if let Some(detail) = args.detail {
        params.detail = detail;
    }
    params.root_motion |= args.root_motion;
    let model = creature::build(&params).context("cannot build the creature")?;
    pelage_asset::glb_writer::write_glb(&args.out, &model)
        .with_context(|| format!("{}: cannot write the creature", args.out.display()))?;
    let clips: Vec<String> = model
        .clips
        .iter()
        .map(|c| format!("{} {:.2} s", c.name.as_deref().unwrap_or("?"), c.duration()))
        .collect();
    println!(
        "wrote {}: {} triangles, {} vertices, {} bones, clips: {}",
        args.out.display(),
        model.triangle_count(),
        model.vertex_count(),
        model.skins.iter().map(|s| s.joint_count()).sum::<usize>(),
        clips.join(", ")
    );
    Ok(())
}
