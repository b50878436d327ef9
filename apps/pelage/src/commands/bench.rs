//! `pelage bench`: the frame benchmarks of pelage-bench on the current adapter, printed as a
//! table or as one JSON object. The scenes, the clock and the derived figures are described in
//! the pelage-bench crate.

use crate::cli::{self, Size, parse_size};
use indicatif::ProgressBar;
use pelage_bench::{Options, Progress, REFERENCE_TIME};
use std::path::PathBuf;

pub use pelage_bench::{BenchReport, HERD, SceneTiming};

#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Fewer frames per scene (a smoke run: a few minutes at most on a software driver).
    #[arg(long)]
    pub quick: bool,
    /// Target size, WIDTHxHEIGHT.
    #[arg(long, value_parser = parse_size, default_value = "640x360")]
    pub size: Size,
    /// The character: a glTF file. Default: the built-in creature (about 20,000 triangles, 47
    /// bones), as in `pelage demo`.
    #[arg(long)]
    pub asset: Option<PathBuf>,
    /// Clip played while timing (name or index; default: the first).
    #[arg(long)]
    pub clip: Option<String>,
    /// Mesh detail of the built-in creature (about 20,000 x D^2 triangles).
    #[arg(long, default_value_t = 1.0)]
    pub detail: f32,
    /// Fur preset (as `pelage render --fur`; `wolf` is built in).
    #[arg(long, default_value = "wolf")]
    pub fur: String,
    /// Make no GPU queries (timestamps, pipeline statistics): wall clock only, no fragment
    /// counts. For checking that the queries do not change the times.
    #[arg(long)]
    pub no_queries: bool,
    /// Level of detail in the scenes that use it (the level-of-detail, herd and headline
    /// scenes; the shell sweep and the 2002 comparison always draw every shell): `off` draws
    /// every shell and fin at every size there too.
    #[arg(long, value_enum, default_value = "on")]
    pub lod: cli::Lod,
}

pub fn run(args: BenchArgs) -> anyhow::Result<()> {
    let options = Options {
        width: args.size.width,
        height: args.size.height,
        quick: args.quick,
        asset: args.asset,
        clip: args.clip,
        detail: args.detail,
        fur: args.fur,
        no_queries: args.no_queries,
        lod: args.lod == cli::Lod::On,
        default_strands: crate::commands::render::DEFAULT_STRANDS,
    };
    // One progress bar on stderr at a time: the fur bake's, then the scenes'.
    let mut bar: Option<ProgressBar> = None;
    let mut on_progress = |p: Progress<'_>| match p {
        Progress::Begin { what, unit, steps } => bar = Some(cli::progress(steps, what, unit)),
        Progress::Message(m) => {
            if let Some(b) = &bar {
                b.set_message(m.to_owned());
            }
        }
        Progress::Step => {
            if let Some(b) = &bar {
                b.inc(1);
            }
        }
        Progress::Finish => {
            if let Some(b) = bar.take() {
                b.finish_and_clear();
            }
        }
    };
    let report = pelage_bench::run(&options, &mut on_progress)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!(
        "pelage bench on {} at {}x{} ({}); clock: {}",
        report.adapter, report.width, report.height, report.asset, report.clock
    );
    println!(
        "{:<52} {:>9} {:>9} {:>9} {:>9} {:>7} {:>10} {:>6} {:>7}",
        "scene", "median ms", "min", "max", "wall ms", "frames", "triangles", "draws", "FLIP"
    );
    for s in &report.scenes {
        println!(
            "{:<52} {:>9.2} {:>9.2} {:>9.2} {:>9.2} {:>7} {:>10} {:>6} {:>7}",
            s.name,
            s.median_ms,
            s.min_ms,
            s.max_ms,
            s.wall_median_ms,
            s.frames,
            s.triangles,
            s.draw_calls,
            s.flip_vs_reference
                .map_or_else(|| "-".to_owned(), |f| format!("{f:.4}"))
        );
    }
    println!(
        "FLIP: mean against the reference frame (64 shells, 2x2 supersampled) at t = {REFERENCE_TIME} s; fur shadows: {}",
        report.fur_shadows
    );
    let ms = |v: Option<f64>| v.map_or_else(|| "-".to_owned(), |v| format!("{v:.2}"));
    println!(
        "{:<52} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>12}",
        "per-pass medians, ms",
        "skin",
        "dynamics",
        "shadow",
        "opaque",
        "fins",
        "shells",
        "fur invoc."
    );
    for s in report.scenes.iter().filter(|s| s.passes.shadow.is_some()) {
        let p = &s.passes;
        println!(
            "{:<52} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>12}",
            s.name,
            ms(p.skin_wall),
            ms(p.dynamics_wall),
            ms(p.shadow),
            ms(p.opaque),
            ms(p.fins),
            ms(p.shells),
            s.fur_fragments
                .map_or_else(|| "-".to_owned(), |n| n.to_string())
        );
    }
    println!(
        "fur overhead (fur / no fur):          {:.2}x",
        report.fur_overhead
    );
    println!(
        "speed-up over the 2002 way:           {:.2}x (same work; {:.2}x with our fins on top)",
        report.speedup_over_2002, report.speedup_over_2002_with_fins
    );
    match (&report.equal_quality_scene, report.speedup_at_equal_quality) {
        (Some(name), Some(x)) => println!(
            "speed-up over the 2002 way at equal quality: {x:.2}x ({name}; FLIP no worse than the 2002 way's {:.4})",
            report.flip_2002.unwrap_or_default()
        ),
        _ => println!(
            "speed-up over the 2002 way at equal quality: - (no scene as close to the reference as the 2002 way's {})",
            report
                .flip_2002
                .map_or_else(|| "-".to_owned(), |f| format!("{f:.4}"))
        ),
    }
    println!(
        "herd (culled, LOD {} shells/px): {}; 10 / 1 = {:.2}x, 50 / 1 = {:.2}x",
        report.lod_shells_per_pixel,
        (report.herd.iter())
            .map(|h| format!(
                "{} {:.1} ms ({} shells, {} culled)",
                h.creatures, h.median_ms, h.shells, h.culled
            ))
            .collect::<Vec<_>>()
            .join(", "),
        report.herd_10_over_1,
        report.herd_50_over_1
    );
    println!(
        "fill probe:                           {:.0} Mpixel/s blended",
        report.probe_pixels_per_second / 1e6
    );
    match (report.fur_fragments, report.fill_efficiency) {
        (Some(n), Some(e)) => println!(
            "fill efficiency:                      {e:.2} ({n} fur fragments in (1), {} invocations a pixel as counted; {} of the time the fur adds)",
            report
                .probe_invocations_per_pixel
                .map_or_else(|| "-".to_owned(), |k| format!("{k:.4}")),
            report
                .fur_fill_efficiency
                .map_or_else(|| "-".to_owned(), |e| format!("{e:.2}"))
        ),
        _ => println!(
            "fill efficiency:                      - (no pipeline-statistics queries on this device)"
        ),
    }
    println!(
        "time per shell (8..64 shells):        {:.3} ms (R^2 {:.3})",
        report.ms_per_shell, report.shell_fit_r2
    );
    println!(
        "new lighting over the 2002 lighting:  {:+.1}% of the fur frame (hair model {:+.2} ms, deep opacity map {:+.2} ms)",
        report.lighting_share * 100.0,
        report.lighting_cost_ms,
        report.deep_shadow_cost_ms
    );
    println!(
        "ray-marched fur over 16 / 32 shells:  {:.2}x / {:.2}x of the frame",
        report.raymarch_over_16_shells, report.raymarch_over_32_shells
    );
    println!(
        "a full groom (five 512x512 maps):     {:+.1}% of the 16-shell frame",
        report.groom_share * 100.0
    );
    println!(
        "strands (hybrid / shells at the same distance): close up {:.2}x, mid {:.2}x, far {:.2}x ({} strands)",
        report.strands_close_ratio,
        report.strands_mid_ratio,
        report.strands_far_ratio,
        report.strand_count
    );
    println!(
        "fur dynamics:                         {} ms a frame, {} of the moving fur frame; {:.1} ns a vertex (R^2 {:.3} over {})",
        ms(report.dynamics_ms),
        report
            .dynamics_share
            .map_or_else(|| "-".to_owned(), |s| format!("{:.2}%", s * 100.0)),
        report.dynamics_ns_per_vertex,
        report.dynamics_fit_r2,
        (report.dynamics_scaling.iter())
            .map(|(n, ms)| format!("{n} vertices {ms:.2} ms"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}
