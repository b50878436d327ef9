//! `pelage export-creature`: builds the procedural creature (pelage-core's `creature`) and
//! writes it as a glTF 2.0 binary with pelage-asset's GLB writer, atomically, carrying its fur
//! as a user's groomed character does: the fur preset in the `PELAGE_fur` extension (so that
//! `pelage render wolf.glb` with no `--fur` draws the demo's fur), its per-vertex groom in
//! standard attributes (COLOR_0: coat colour and alpha the fur length; TANGENT: the way the hair
//! lies) and a second UV set (TEXCOORD_1) with every body part apart, in which `pelage groom
//! --tex-coord 1` paints maps over it. Wiring only: no geometry and no file format lives here.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use pelage_asset::fur_extension::{self, CarriedFur};
use pelage_core::creature::{self, CreatureParams};
use pelage_core::groom::Groom;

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
    /// The fur preset the file carries (as `pelage render --fur`: a built-in name or a TOML
    /// file), or `none` for a file without the PELAGE_fur extension.
    #[arg(long, default_value = "wolf")]
    pub fur: String,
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
    let preset = match args.fur.as_str() {
        "none" => None,
        spec => Some(pelage_asset::fur_preset::load(spec)?),
    };
    let glb = pelage_asset::glb_writer::to_glb(&model)
        .with_context(|| format!("{}: cannot write the creature", args.out.display()))?;
    let glb = match preset {
        None => glb,
        Some(preset) => {
            let fur = CarriedFur {
                // No maps: the coat's regions and flow are per vertex, as the demo draws them.
                groom: Groom {
                    tex_coord: 1,
                    ..Groom::default()
                },
                preset: Some(preset),
            };
            fur_extension::with_fur(&glb, &fur).map_err(|problem| {
                anyhow::anyhow!("{}: cannot write its fur: {problem}", args.out.display())
            })?
        }
    };
    pelage_asset::output::write_atomic(&args.out, &glb)?;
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
