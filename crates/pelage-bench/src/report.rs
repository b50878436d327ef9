//! What the suite reports: the timing of each scene and the figures derived from them. The
//! serialised field names are the JSON report's (`pelage bench --json`); the derived figures are
//! computed from scenes looked up by their names in [`SCENES`](crate::SCENES).

use crate::harness::fit;
use crate::scenes::{self, Draw};
use anyhow::Context;
use serde::Serialize;

/// Timing of one scene: `median_ms`, `min_ms` and `max_ms` in the report's clock.
#[derive(Debug, Clone, Serialize)]
pub struct SceneTiming {
    /// The scene's stable name in [`SCENES`](crate::SCENES) (not serialised: the report's
    /// `name` is the title).
    #[serde(skip)]
    pub key: &'static str,
    /// The scene's title as the table shows it (it may hold figures of the run, such as the
    /// level of detail's rate).
    pub name: String,
    /// Median frame time, ms.
    pub median_ms: f64,
    /// Shortest frame, ms.
    pub min_ms: f64,
    /// Longest frame, ms.
    pub max_ms: f64,
    /// Frames timed.
    pub frames: usize,
    /// Triangles drawn in the last frame.
    pub triangles: u64,
    /// Draw calls of the last frame.
    pub draw_calls: u32,
    /// Shells drawn in the last frame, summed over the furry objects (after the level of
    /// detail), and objects culled.
    pub shells: u32,
    /// Objects culled in the last frame.
    pub culled: u32,
    /// Median wall time of the whole frame (CPU work, submit, wait), ms.
    pub wall_median_ms: f64,
    /// Median per-pass times, ms, where measured (GPU timestamps; skinning by wall clock).
    pub passes: PassTimes,
    /// Median fragment-shader invocations of the fins and shells per frame, where counted, in
    /// the driver's unit (see `probe_invocations_per_pixel`).
    pub fur_fragments: Option<u64>,
    /// FLIP mean of the scene's image at the reference time against the reference image of
    /// the same frame (`--reference` of `pelage render`: 64 shells, 2x2 supersampled, deep
    /// shadows, two-lobe lighting); fur scenes only.
    pub flip_vs_reference: Option<f64>,
}

/// Median per-pass times of a scene, ms.
#[derive(Debug, Clone, Default, Serialize)]
pub struct PassTimes {
    /// The compute skinning, wall clock (submitted alone and waited for).
    pub skin_wall: Option<f64>,
    /// The fur simulation, wall clock as for skinning (scenes with dynamics on).
    pub dynamics_wall: Option<f64>,
    /// The shadow maps.
    pub shadow: Option<f64>,
    /// The opaque draws of the colour pass.
    pub opaque: Option<f64>,
    /// The fins.
    pub fins: Option<f64>,
    /// The shells.
    pub shells: Option<f64>,
}

/// What the benchmark reports.
#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    /// The adapter the suite ran on.
    pub adapter: String,
    /// Target width, pixels.
    pub width: u32,
    /// Target height, pixels.
    pub height: u32,
    /// The character: its file, or "the built-in creature".
    pub asset: String,
    /// "gpu-timestamps" or "wall" (see the crate docs).
    pub clock: String,
    /// How fur fragments were counted: "pipeline-statistics", or "none" on devices without
    /// pipeline-statistics queries (then the fragment figures are null).
    pub fragment_counter: String,
    /// Every scene, in the order of [`SCENES`](crate::SCENES).
    pub scenes: Vec<SceneTiming>,
    /// (fur on) / (fur off).
    pub fur_overhead: f64,
    /// (2002 way) / (skin once + instanced), both at 16 shells without fins (the same work).
    pub speedup_over_2002: f64,
    /// (2002 way, no fins) / (skin once + instanced with fins): the conservative ratio.
    pub speedup_over_2002_with_fins: f64,
    /// FLIP mean of the 2002 way's frame against the reference.
    pub flip_2002: Option<f64>,
    /// The headline: (2002 way) / (the fastest of our scenes at the usual distance, the shell
    /// sweep's, the ray march and the level-of-detail ones, whose FLIP is no worse than the 2002
    /// way's), and that scene's name.
    pub speedup_at_equal_quality: Option<f64>,
    /// The title of the headline's scene.
    pub equal_quality_scene: Option<String>,
    /// Shells a pixel of fur length of the level-of-detail scenes (0 with `--lod off`).
    pub lod_shells_per_pixel: f32,
    /// The level-of-detail scenes: (name, median ms, shells drawn, FLIP where scored).
    pub lod: Vec<(String, f64, u32, Option<f64>)>,
    /// The herd scenes (1, 10, 50 creatures) and the ratios of their frames to one creature's.
    pub herd: Vec<HerdFigure>,
    /// (10 creatures) / (1 creature).
    pub herd_10_over_1: f64,
    /// (50 creatures) / (1 creature).
    pub herd_50_over_1: f64,
    /// Blended pixels per second of the fill probe.
    pub probe_pixels_per_second: f64,
    /// Fragment-shader invocations of the fill probe per covered pixel, as the driver counts
    /// (1 where it counts pixels, about 1/16 where it counts 4x4 blocks).
    pub probe_invocations_per_pixel: Option<f64>,
    /// Fragment-shader invocations of the fins and shells of scene (1) per frame, as counted.
    pub fur_fragment_invocations: Option<u64>,
    /// The same in pixels (divided by `probe_invocations_per_pixel`).
    pub fur_fragments: Option<u64>,
    /// (fur fragments of (1) / probe rate) / time of (1).
    pub fill_efficiency: Option<f64>,
    /// (fur fragments of (1) / probe rate) / (time of (1) - time of (2)): the same for the
    /// time the fur adds to the frame, how close the fur's own draws come to pure blended fill.
    pub fur_fill_efficiency: Option<f64>,
    /// Milliseconds per extra shell (least-squares slope over 8..64 shells) and the fit's R^2.
    pub ms_per_shell: f64,
    /// R^2 of the fit of `ms_per_shell`.
    pub shell_fit_r2: f64,
    /// What this version's hair lighting (two-lobe model, coat occlusion, soft body shadow) adds
    /// to the 2002 lighting, ms: (two-lobe, hashed) - (Kajiya-Kay, hashed).
    pub lighting_cost_ms: f64,
    /// What the deep opacity map adds, ms: (two-lobe, deep: the 16-shell scene of the shell
    /// sweep) - (two-lobe, hashed).
    pub deep_shadow_cost_ms: f64,
    /// Both, as a share of the 2002-lit fur frame: ((two-lobe, deep) - (Kajiya-Kay, hashed)) /
    /// (Kajiya-Kay, hashed).
    pub lighting_share: f64,
    /// Whether the deep opacity map was drawn ("deep opacity map"), or why not.
    pub fur_shadows: String,
    /// The fur simulation's median time in the dynamics scene (DynamicsPass alone, wall clock),
    /// ms, and as a share of that scene's frame.
    pub dynamics_ms: Option<f64>,
    /// `dynamics_ms` over the dynamics scene's frame.
    pub dynamics_share: Option<f64>,
    /// What a full groom (five 512x512 maps) adds to scene (1)'s frame, as a share of it:
    /// (groomed - fur) / fur.
    pub groom_share: f64,
    /// The ray-marched fur's frame over the 16- and the 32-shell frame (each with fins).
    pub raymarch_over_16_shells: f64,
    /// The ray-marched fur's frame over the 32-shell frame.
    pub raymarch_over_32_shells: f64,
    /// Strands grown on the character for the strand scenes.
    pub strand_count: u32,
    /// (hybrid) / (shells and fins alone) at the same distance: close up, mid, far.
    pub strands_close_ratio: f64,
    /// The same at the usual distance.
    pub strands_mid_ratio: f64,
    /// The same far away.
    pub strands_far_ratio: f64,
    /// The simulation alone on spheres of growing vertex count: (vertices, median ms), the
    /// least-squares time per vertex (ns) and the fit's R^2.
    pub dynamics_scaling: Vec<(u32, f64)>,
    /// The least-squares time per vertex of `dynamics_scaling`, ns.
    pub dynamics_ns_per_vertex: f64,
    /// R^2 of that fit.
    pub dynamics_fit_r2: f64,
}

/// One herd scene's figures.
#[derive(Debug, Clone, Serialize)]
pub struct HerdFigure {
    /// Creatures in the scene, the subject included.
    pub creatures: u32,
    /// Median frame time, ms.
    pub median_ms: f64,
    /// Shells drawn in a frame, over every creature (after the level of detail).
    pub shells: u32,
    /// Objects culled in a frame.
    pub culled: u32,
}

impl BenchReport {
    /// The timing of the scene named `name` in [`SCENES`](crate::SCENES).
    pub fn scene(&self, name: &str) -> Option<&SceneTiming> {
        self.scenes.iter().find(|s| s.key == name)
    }
}

/// Everything a run measured, before the derived figures.
#[derive(Debug, Clone)]
pub(crate) struct Measured {
    pub adapter: String,
    pub width: u32,
    pub height: u32,
    pub asset: String,
    pub gpu_clock: bool,
    /// Fragments were counted (pipeline-statistics queries).
    pub counted: bool,
    /// Every scene of the table, scored.
    pub scenes: Vec<SceneTiming>,
    /// Fragment-shader invocations of the fill probe's last frame, as counted.
    pub probe_invocations: Option<u64>,
    pub lod_rate: f32,
    pub fur_shadows: String,
    pub strand_count: u32,
    pub dynamics_scaling: Vec<(u32, f64)>,
}

/// The report of a run: its scenes and the figures derived from them, each from scenes looked
/// up by name (an error names a scene missing from the run).
pub(crate) fn derive(m: Measured) -> anyhow::Result<BenchReport> {
    let scenes = m.scenes;
    let get = |name: &str| {
        scenes
            .iter()
            .find(|s| s.key == name)
            .with_context(|| format!("the benchmark has no scene named {name:?}"))
    };
    let ms = |name: &str| get(name).map(|s| s.median_ms);
    let spec = |s: &SceneTiming| scenes::find(s.key);
    let legacy = get("legacy_2002")?;
    let fur = get("fur")?;
    // The headline: the fastest of our scenes at the usual distance (shadows and our lighting
    // on) whose picture is no further from the reference than the 2002 way's.
    let flip_2002 = legacy.flip_vs_reference;
    let equal = flip_2002.and_then(|limit| {
        (scenes.iter())
            .filter(|s| spec(s).is_some_and(|c| c.headline))
            .filter(|s| s.flip_vs_reference.is_some_and(|f| f <= limit))
            .min_by(|a, b| a.median_ms.total_cmp(&b.median_ms))
    });
    let in_group = |g: scenes::Group| {
        let scenes = &scenes;
        scenes
            .iter()
            .filter(move |s| spec(s).is_some_and(|c| c.group == g))
    };
    let lod = in_group(scenes::Group::Lod)
        .map(|s| (s.name.clone(), s.median_ms, s.shells, s.flip_vs_reference))
        .collect();
    let herd: Vec<HerdFigure> = in_group(scenes::Group::Herd)
        .map(|s| HerdFigure {
            creatures: spec(s).and_then(|c| c.street()).map_or(0, |t| t.herd) as u32,
            median_ms: s.median_ms,
            shells: s.shells,
            culled: s.culled,
        })
        .collect();
    let shell_points: Vec<(f64, f64)> = in_group(scenes::Group::ShellSweep)
        .filter_map(|s| Some((spec(s)?.street()?.look.shell_count()? as f64, s.median_ms)))
        .collect();
    let probe = get("fill_probe")?;
    let layers = match scenes::find(probe.key).map(|c| &c.draw) {
        Some(Draw::Probe { layers }) => *layers,
        _ => anyhow::bail!("the scene \"fill_probe\" is not the fill probe"),
    };
    let pixels = m.width as f64 * m.height as f64;
    let (ms_per_shell, shell_fit_r2) = fit(&shell_points);
    let probe_rate = pixels * layers as f64 / (probe.median_ms / 1e3);
    let per_pixel = (m.probe_invocations)
        .filter(|&n| n > 0)
        .map(|n| n as f64 / (pixels * layers as f64));
    let fur_invocations = fur.fur_fragments;
    let fur_fragments = fur_invocations
        .zip(per_pixel)
        .map(|(n, k)| (n as f64 / k).round() as u64);
    // Seconds the fur's fragments would take at the probe's blended rate.
    let fill_seconds = fur_fragments.map(|n| n as f64 / probe_rate);
    let fur_ms = fur.median_ms - ms("no_fur")?;
    let dynamics = get("dynamics")?;
    let dynamics_ms = dynamics.passes.dynamics_wall;
    let (slope, dynamics_fit_r2) = fit(&(m.dynamics_scaling.iter())
        .map(|&(n, ms)| (f64::from(n), ms))
        .collect::<Vec<_>>());
    let herd_1 = ms("herd_1")?;
    let raymarch = ms("raymarch")?;
    let kajiya_kay = ms("kajiya_kay_hashed")?;
    let report = BenchReport {
        adapter: m.adapter,
        width: m.width,
        height: m.height,
        asset: m.asset,
        clock: if m.gpu_clock {
            "gpu-timestamps"
        } else {
            "wall"
        }
        .to_owned(),
        fragment_counter: if m.counted {
            "pipeline-statistics"
        } else {
            "none"
        }
        .to_owned(),
        probe_invocations_per_pixel: per_pixel,
        fur_fragment_invocations: fur_invocations,
        fur_fragments,
        fill_efficiency: fill_seconds.map(|t| t / (fur.median_ms / 1e3)),
        fur_fill_efficiency: fill_seconds
            .filter(|_| fur_ms > 0.0)
            .map(|t| t / (fur_ms / 1e3)),
        fur_overhead: fur.median_ms / ms("no_fur")?,
        speedup_over_2002: legacy.median_ms / ms("fur_no_fins")?,
        speedup_over_2002_with_fins: legacy.median_ms / fur.median_ms,
        flip_2002,
        speedup_at_equal_quality: equal.map(|s| legacy.median_ms / s.median_ms),
        equal_quality_scene: equal.map(|s| s.name.clone()),
        lod_shells_per_pixel: m.lod_rate,
        lod,
        herd_50_over_1: ms("herd_50")? / herd_1,
        herd_10_over_1: ms("herd_10")? / herd_1,
        herd,
        probe_pixels_per_second: probe_rate,
        ms_per_shell,
        shell_fit_r2,
        // The lit scenes measured one after the other (the first scene of a run, right after the
        // reference frame, runs slow on the software driver: its twin in the shell sweep is
        // the one compared).
        lighting_cost_ms: ms("two_lobe_hashed")? - kajiya_kay,
        deep_shadow_cost_ms: ms("shells_16")? - ms("two_lobe_hashed")?,
        lighting_share: (ms("shells_16")? - kajiya_kay) / kajiya_kay,
        fur_shadows: m.fur_shadows,
        dynamics_ms,
        dynamics_share: dynamics_ms.map(|d| d / dynamics.median_ms),
        groom_share: (ms("fur_groomed")? - ms("fur")?) / ms("fur")?,
        raymarch_over_16_shells: raymarch / ms("shells_16")?,
        raymarch_over_32_shells: raymarch / ms("shells_32")?,
        strand_count: m.strand_count,
        strands_close_ratio: ms("hybrid_close")? / ms("shells_close")?,
        strands_mid_ratio: ms("hybrid_mid")? / ms("shells_mid")?,
        strands_far_ratio: ms("hybrid_far")? / ms("shells_far")?,
        dynamics_scaling: m.dynamics_scaling,
        dynamics_ns_per_vertex: slope * 1e6,
        dynamics_fit_r2,
        scenes: Vec::new(),
    };
    Ok(BenchReport { scenes, ..report })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SCENES;

    /// A run of every scene of the table, with made-up figures: scene `i` takes `10 + i` ms.
    fn measured() -> Measured {
        let scenes = (SCENES.iter().enumerate())
            .map(|(i, s)| SceneTiming {
                key: s.name,
                name: s.title(0.5, 1000),
                median_ms: 10.0 + i as f64,
                min_ms: 9.0 + i as f64,
                max_ms: 11.0 + i as f64,
                frames: 4,
                triangles: 1000,
                draw_calls: 10,
                shells: 16,
                culled: 0,
                wall_median_ms: 12.0 + i as f64,
                passes: PassTimes {
                    dynamics_wall: (s.name == "dynamics").then_some(2.0),
                    ..PassTimes::default()
                },
                fur_fragments: Some(64 * 48 * 4),
                // The 2002 way's picture is the furthest from the reference.
                flip_vs_reference: s.scored.then_some(if i == 2 {
                    0.5
                } else {
                    0.1 + 0.01 * i as f64
                }),
            })
            .collect();
        Measured {
            adapter: "test".to_owned(),
            width: 64,
            height: 48,
            asset: "the built-in creature".to_owned(),
            gpu_clock: true,
            counted: true,
            scenes,
            probe_invocations: Some(64 * 48 * 16 / 16),
            lod_rate: 0.5,
            fur_shadows: "deep opacity map".to_owned(),
            strand_count: 1000,
            dynamics_scaling: vec![(2500, 1.25), (10_000, 2.0), (40_000, 5.0)],
        }
    }

    #[test]
    fn every_derived_figure_finds_its_scenes_by_name() {
        let r = derive(measured()).expect("every name the figures use is in the table");
        let ms = |name: &str| r.scene(name).expect(name).median_ms;
        assert_eq!(r.scenes.len(), SCENES.len());
        assert_eq!(r.fur_overhead, ms("fur") / ms("no_fur"));
        assert_eq!(r.speedup_over_2002, ms("legacy_2002") / ms("fur_no_fins"));
        assert_eq!(r.speedup_over_2002_with_fins, ms("legacy_2002") / ms("fur"));
        assert_eq!(
            r.flip_2002,
            r.scene("legacy_2002").unwrap().flip_vs_reference
        );
        // The fastest headline scene no further from the reference: the 8-shell one.
        assert_eq!(
            r.equal_quality_scene.as_deref(),
            Some("fur: 8 shells + fins")
        );
        assert_eq!(
            r.speedup_at_equal_quality,
            Some(ms("legacy_2002") / ms("shells_8"))
        );
        assert_eq!(r.herd_10_over_1, ms("herd_10") / ms("herd_1"));
        assert_eq!(r.herd_50_over_1, ms("herd_50") / ms("herd_1"));
        let herd: Vec<u32> = r.herd.iter().map(|h| h.creatures).collect();
        assert_eq!(herd, [1, 10, 50]);
        assert_eq!(r.lod.len(), 8);
        assert_eq!(r.lod[0].0, "fur: 16-shell look, LOD 0.5 shells/px + fins");
        // The shell sweep takes 1 ms more per step of 8, 16, 32, 64 shells: not a line.
        assert!(r.ms_per_shell > 0.0 && r.shell_fit_r2 < 1.0);
        assert_eq!(
            r.lighting_cost_ms,
            ms("two_lobe_hashed") - ms("kajiya_kay_hashed")
        );
        assert_eq!(
            r.deep_shadow_cost_ms,
            ms("shells_16") - ms("two_lobe_hashed")
        );
        assert_eq!(
            r.lighting_share,
            (ms("shells_16") - ms("kajiya_kay_hashed")) / ms("kajiya_kay_hashed")
        );
        assert_eq!(r.raymarch_over_16_shells, ms("raymarch") / ms("shells_16"));
        assert_eq!(r.raymarch_over_32_shells, ms("raymarch") / ms("shells_32"));
        assert_eq!(
            r.strands_close_ratio,
            ms("hybrid_close") / ms("shells_close")
        );
        assert_eq!(r.strands_mid_ratio, ms("hybrid_mid") / ms("shells_mid"));
        assert_eq!(r.strands_far_ratio, ms("hybrid_far") / ms("shells_far"));
        assert_eq!(r.dynamics_ms, Some(2.0));
        assert_eq!(r.dynamics_share, Some(2.0 / ms("dynamics")));
        assert_eq!(r.groom_share, (ms("fur_groomed") - ms("fur")) / ms("fur"));
        // The probe counts one invocation a pixel: the fur's fragments are its counted ones.
        assert_eq!(r.probe_invocations_per_pixel, Some(1.0 / 16.0));
        assert_eq!(r.fur_fragments, Some(64 * 48 * 4 * 16));
        let probe_rate = 64.0 * 48.0 * 16.0 / (ms("fill_probe") / 1e3);
        assert_eq!(r.probe_pixels_per_second, probe_rate);
        let fill = (64.0 * 48.0 * 4.0 * 16.0) / probe_rate;
        assert_eq!(r.fill_efficiency, Some(fill / (ms("fur") / 1e3)));
        assert!((r.dynamics_ns_per_vertex - 1e-4 * 1e6).abs() < 1e-6);
        assert!((r.dynamics_fit_r2 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_missing_scene_is_an_error_that_names_it() {
        let mut m = measured();
        m.scenes.retain(|s| s.key != "no_fur");
        let err = derive(m).unwrap_err().to_string();
        assert!(err.contains("\"no_fur\""), "{err}");
    }

    #[test]
    fn the_json_fields_are_the_report_s() {
        let v = serde_json::to_value(derive(measured()).unwrap()).unwrap();
        let keys = |v: &serde_json::Value| -> Vec<String> {
            v.as_object().unwrap().keys().cloned().collect()
        };
        let mut top = [
            "adapter",
            "width",
            "height",
            "asset",
            "clock",
            "fragment_counter",
            "scenes",
            "fur_overhead",
            "speedup_over_2002",
            "speedup_over_2002_with_fins",
            "flip_2002",
            "speedup_at_equal_quality",
            "equal_quality_scene",
            "lod_shells_per_pixel",
            "lod",
            "herd",
            "herd_10_over_1",
            "herd_50_over_1",
            "probe_pixels_per_second",
            "probe_invocations_per_pixel",
            "fur_fragment_invocations",
            "fur_fragments",
            "fill_efficiency",
            "fur_fill_efficiency",
            "ms_per_shell",
            "shell_fit_r2",
            "lighting_cost_ms",
            "deep_shadow_cost_ms",
            "lighting_share",
            "fur_shadows",
            "dynamics_ms",
            "dynamics_share",
            "groom_share",
            "raymarch_over_16_shells",
            "raymarch_over_32_shells",
            "strand_count",
            "strands_close_ratio",
            "strands_mid_ratio",
            "strands_far_ratio",
            "dynamics_scaling",
            "dynamics_ns_per_vertex",
            "dynamics_fit_r2",
        ];
        // serde_json's map sorts its keys.
        top.sort_unstable();
        assert_eq!(keys(&v), top);
        let mut scene = [
            "name",
            "median_ms",
            "min_ms",
            "max_ms",
            "frames",
            "triangles",
            "draw_calls",
            "shells",
            "culled",
            "wall_median_ms",
            "passes",
            "fur_fragments",
            "flip_vs_reference",
        ];
        scene.sort_unstable();
        assert_eq!(keys(&v["scenes"][0]), scene);
        let mut passes = [
            "skin_wall",
            "dynamics_wall",
            "shadow",
            "opaque",
            "fins",
            "shells",
        ];
        passes.sort_unstable();
        assert_eq!(keys(&v["scenes"][0]["passes"]), passes);
        let mut herd = ["creatures", "median_ms", "shells", "culled"];
        herd.sort_unstable();
        assert_eq!(keys(&v["herd"][0]), herd);
        // (name, median ms, shells, FLIP)
        assert_eq!(v["lod"][0].as_array().map(Vec::len), Some(4));
        assert_eq!(v["dynamics_scaling"][0], serde_json::json!([2500, 1.25]));
    }
}
