//! `pelage bake`: the fur design tool's command line. Reads a preset (a TOML file or a
//! built-in name), bakes it with pelage-core's fur engine under a progress bar and writes the
//! folder with pelage-asset's `fur_output`. This module only wires those together: no fur
//! logic and no file format lives here.

use anyhow::bail;
use clap::Args;
use pelage_asset::{fur_output, fur_preset};
use pelage_core::fur::{self, BakeStep, presets};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct BakeArgs {
    /// Preset to bake: a TOML file of fur parameters, or the name of a built-in preset.
    #[arg(required_unless_present = "list")]
    pub preset: Option<String>,
    /// Folder to write the bake into (created if missing).
    #[arg(long, short, required_unless_present = "list")]
    pub out: Option<PathBuf>,
    /// Overwrite an output folder that already holds files.
    #[arg(long)]
    pub force: bool,
    /// Seed of the hair particle system, replacing the preset's.
    #[arg(long)]
    pub seed: Option<u64>,
    /// List the built-in presets and exit.
    #[arg(long)]
    pub list: bool,
}

/// The first comment line of a preset, as its one-line description.
fn describe(text: &str) -> &str {
    text.lines()
        .find_map(|l| l.strip_prefix('#'))
        .map(str::trim)
        .unwrap_or("")
}

pub fn run(args: BakeArgs) -> anyhow::Result<()> {
    if args.list {
        for (name, text) in presets::BUILTIN {
            println!("{name:<10} {}", describe(text));
        }
        // Fur presets tie a bake to a look (`--fur NAME`); baking one bakes its bake.
        for name in fur_preset::builtin_names() {
            let text = fur_preset::builtin(name).unwrap_or_default();
            println!("{name:<10} (fur preset) {}", describe(text));
        }
        return Ok(());
    }
    let (Some(preset), Some(out)) = (args.preset.as_deref(), args.out.as_deref()) else {
        bail!("pelage bake needs a PRESET and --out DIR (or --list)");
    };
    // A built-in name, a FurParams file, or a fur preset (`[params]`, `bake`, `[look]`, as
    // `pelage view` saves): its bake is what is baked.
    let fur_preset::FurPreset {
        source, mut params, ..
    } = fur_preset::load(preset)?;
    if let Some(seed) = args.seed {
        params.seed = seed;
    }
    params
        .validate()
        .map_err(|e| anyhow::anyhow!("{source}: {e}"))?;
    // Refuse a non-empty folder before the work, not after it.
    fur_output::prepare_dir(out, args.force)?;

    let bar = crate::cli::progress(params.bake_steps(), "baking", "steps");
    bar.set_message("starting");
    let started = std::time::Instant::now();
    let baked = fur::bake_with_progress(&params, &|step| {
        // Steps finish in parallel (the fin and preview beside the slices): show the latest.
        bar.set_message(match step {
            BakeStep::Hairs => "hairs",
            BakeStep::Slice => "slices",
            BakeStep::Mips => "mips",
            BakeStep::Fin => "fin",
            BakeStep::Preview => "preview",
        });
        bar.inc(1);
    })
    .map_err(|e| anyhow::anyhow!("{source}: {e}"))?;
    let files = fur_output::write_bake(out, &baked, args.force)?;
    bar.finish_and_clear();
    println!(
        "baked {source}: {} hairs into {} slices of {}x{} in {:.2} s; wrote {} files to {}",
        params.density,
        params.slices,
        params.width,
        params.height,
        started.elapsed().as_secs_f64(),
        files.len(),
        out.display()
    );
    Ok(())
}
