//! `pelage bench`: frame benchmarks on the current adapter, with their baselines measured in
//! the same run. Every frame is timed by wall clock with full synchronisation (submit, then
//! wait for the GPU), after a warm-up; the table gives medians, minima and maxima. The derived
//! figures are ratios of scenes measured side by side, which hold on noisy machines where
//! absolute times do not.

use crate::commands::render::{Size, parse_size};
use crate::fur_preset;
use anyhow::{Context, bail};
use glam::{Mat4, Vec3};
use pelage_asset::gltf::ImportOptions;
use pelage_core::camera::Camera;
use pelage_core::mesh::Aabb;
use pelage_core::model::Model;
use pelage_render::passes::probe::FillProbe;
use pelage_render::{
    FrameScene, GpuContext, GpuFurTextures, GpuMesh, GpuModel, OffscreenTarget, Renderer,
    RendererSettings, SceneObject, posed_bounds,
};
use serde::Serialize;
use std::path::PathBuf;

// The 2002 path draws the shadow map from the vertex buffers without re-skinning them (the
// 2002 renderer re-skinned there too), so its time is an underestimate: the speed-up it gives
// is conservative.
use std::time::Instant;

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
    /// Fur preset (as `pelage render --fur`).
    #[arg(long, default_value = "presets/wolf.toml")]
    pub fur: String,
}

/// Timing of one scene.
#[derive(Debug, Clone, Serialize)]
pub struct SceneTiming {
    pub name: String,
    pub median_ms: f64,
    pub min_ms: f64,
    pub max_ms: f64,
    pub frames: usize,
    pub triangles: u64,
    pub draw_calls: u32,
}

/// What the benchmark reports.
#[derive(Debug, Clone, Serialize)]
pub struct BenchReport {
    pub adapter: String,
    pub width: u32,
    pub height: u32,
    pub asset: String,
    pub scenes: Vec<SceneTiming>,
    /// (fur on) / (fur off).
    pub fur_overhead: f64,
    /// (2002 way) / (skin once + instanced), both at 16 shells without fins (the same work).
    pub speedup_over_2002: f64,
    /// (2002 way, no fins) / (skin once + instanced with fins): the conservative ratio.
    pub speedup_over_2002_with_fins: f64,
    /// Blended pixels per second of the fill probe.
    pub probe_pixels_per_second: f64,
    /// Milliseconds per extra shell (least-squares slope over 8..64 shells) and the fit's R^2.
    pub ms_per_shell: f64,
    pub shell_fit_r2: f64,
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) * 0.5
    }
}

/// Least-squares line through (x, y): (slope, r^2).
fn fit(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / n;
    let my = points.iter().map(|p| p.1).sum::<f64>() / n;
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let syy: f64 = points.iter().map(|p| (p.1 - my).powi(2)).sum();
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let r2 = if sxx > 0.0 && syy > 0.0 {
        sxy * sxy / (sxx * syy)
    } else {
        1.0
    };
    (slope, r2)
}

struct Bench<'a> {
    ctx: &'a GpuContext,
    ground: GpuMesh,
    ground_at: Mat4,
    shadows: Aabb,
    renderer: Renderer,
    target: OffscreenTarget,
    model: &'a Model,
    gpu: GpuModel,
    clip: Option<usize>,
    camera: Camera,
    warmup: usize,
    frames: usize,
}

impl Bench<'_> {
    /// Times `frames` frames (after `warmup`), the clip advancing 1/30 s a frame.
    fn scene(
        &mut self,
        name: &str,
        fur: bool,
        legacy: bool,
        fins: bool,
    ) -> anyhow::Result<SceneTiming> {
        let mut times = Vec::with_capacity(self.frames);
        let mut last = None;
        for f in 0..self.warmup + self.frames {
            let t = f as f32 / 30.0;
            let start = Instant::now();
            self.gpu
                .update(self.ctx, self.model, &self.model.pose(self.clip, t));
            let mut scene = FrameScene::new(self.camera);
            scene.legacy_2002 = legacy;
            scene.fur.fins = fins;
            scene.shadows = Some(self.shadows);
            scene
                .objects
                .push(SceneObject::new(&self.ground, self.ground_at));
            self.gpu.add_to(&mut scene, fur);
            let stats = self
                .renderer
                .render(self.ctx, &scene, (&self.target).into())?;
            self.ctx.wait_idle()?;
            if f >= self.warmup {
                times.push(start.elapsed().as_secs_f64() * 1e3);
            }
            last = Some(stats);
        }
        self.ctx.check()?;
        let stats = last.unwrap_or_default();
        let (min, max) = times
            .iter()
            .fold((f64::MAX, 0f64), |(a, b), &t| (a.min(t), b.max(t)));
        Ok(SceneTiming {
            name: name.to_owned(),
            median_ms: median(&mut times),
            min_ms: min,
            max_ms: max,
            frames: self.frames,
            triangles: stats.triangles,
            draw_calls: stats.draw_calls,
        })
    }

    fn set_shells(&mut self, shells: u32) {
        for part in &mut self.gpu.parts {
            if let Some(fur) = &mut part.fur {
                let mut look = fur.look.clone();
                look.shells = shells;
                fur.set_shells(&self.ctx.queue, &look);
            }
        }
    }
}

pub fn run(args: BenchArgs) -> anyhow::Result<()> {
    let (model, asset) = match &args.asset {
        Some(path) => {
            if !path.is_file() {
                bail!("{}: no such asset", path.display());
            }
            (
                pelage_asset::gltf::import(path, &ImportOptions::default())?,
                path.display().to_string(),
            )
        }
        None => (
            pelage_core::creature::build(&pelage_core::creature::CreatureParams {
                detail: args.detail,
                ..Default::default()
            })
            .context("cannot build the creature")?,
            "the built-in creature".to_owned(),
        ),
    };
    let clip = match &args.clip {
        Some(k) => {
            Some(crate::commands::pose::find_clip(&model, k).with_context(|| asset.clone())?)
        }
        None if model.clips.is_empty() => None,
        None => Some(0),
    };
    let ctx = GpuContext::headless()?;
    let renderer = Renderer::new(&ctx, RendererSettings::default());
    let mut gpu = GpuModel::new(&ctx, &renderer, &model, true);
    let preset = fur_preset::load(&args.fur)?;
    let bake = fur_preset::bake(&preset)?;
    let textures = GpuFurTextures::new(&ctx.device, &ctx.queue, &bake);
    let rest = model.pose(clip, 0.0);
    let bounds = posed_bounds(&model, &rest);
    let mut look = preset.look.clone();
    look.shells = 16;
    gpu.add_fur(
        &ctx,
        &renderer,
        &model,
        &textures,
        &look,
        look.length * bounds.diagonal(),
    );
    let camera = Camera::framing(&bounds, Vec3::new(1.0, 0.35, 0.8), 40f32.to_radians());
    let (warmup, frames) = if args.quick { (2, 5) } else { (5, 30) };
    let target = OffscreenTarget::new(&ctx, args.size.width, args.size.height)?;
    let size = bounds.diagonal();
    let ground = GpuMesh::new(
        &ctx.device,
        &pelage_core::procedural::ground(size * 8.0, 8, 16.0),
    );
    let ground_at = Mat4::from_translation(Vec3::new(
        bounds.center().x,
        bounds.min.y,
        bounds.center().z,
    ));
    let r = Vec3::new(size, 0.0, size);
    let shadows = Aabb {
        min: bounds.min - r,
        max: bounds.max + r,
    };
    let mut b = Bench {
        ctx: &ctx,
        ground,
        ground_at,
        shadows,
        renderer,
        target,
        model: &model,
        gpu,
        clip,
        camera,
        warmup,
        frames,
    };

    let progress = indicatif::ProgressBar::new(9);
    progress.set_style(
        indicatif::ProgressStyle::with_template("benchmarking {bar:30} {pos}/{len} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let mut scenes = Vec::new();
    let mut step = |name: &str, s: SceneTiming| {
        progress.set_message(name.to_owned());
        progress.inc(1);
        scenes.push(s);
    };
    step(
        "fur16",
        b.scene("fur: 16 shells + fins + shadows", true, false, true)?,
    );
    step("nofur", b.scene("no fur", false, false, true)?);
    step(
        "legacy",
        b.scene(
            "fur the 2002 way: 16 shells, re-skinned per shell",
            true,
            true,
            false,
        )?,
    );
    step(
        "nofins",
        b.scene(
            "fur: 16 shells, no fins (the 2002 way's work)",
            true,
            false,
            false,
        )?,
    );
    let mut shell_points = Vec::new();
    for n in [8u32, 16, 32, 64] {
        b.set_shells(n);
        let s = b.scene(&format!("fur: {n} shells + fins"), true, false, true)?;
        shell_points.push((n as f64, s.median_ms));
        step("shells", s);
    }
    b.set_shells(16);
    // Fill probe: 16 full-screen blended layers, the same count of blended layers as the fur.
    let probe = FillProbe::new(&ctx.device, pelage_render::COLOR_FORMAT);
    let layers = 16u32;
    let mut times = Vec::new();
    for f in 0..warmup + frames {
        let start = Instant::now();
        probe.draw(&ctx, (&b.target).into(), layers)?;
        ctx.wait_idle()?;
        if f >= warmup {
            times.push(start.elapsed().as_secs_f64() * 1e3);
        }
    }
    let (min, max) = times
        .iter()
        .fold((f64::MAX, 0f64), |(a, c), &t| (a.min(t), c.max(t)));
    let probe_ms = median(&mut times);
    step(
        "probe",
        SceneTiming {
            name: format!("fill probe: {layers} blended full-screen layers"),
            median_ms: probe_ms,
            min_ms: min,
            max_ms: max,
            frames,
            triangles: layers as u64,
            draw_calls: 1,
        },
    );
    progress.finish_and_clear();

    let pixels = args.size.width as f64 * args.size.height as f64;
    let (ms_per_shell, shell_fit_r2) = fit(&shell_points);
    let report = BenchReport {
        adapter: ctx.choice.to_string(),
        width: args.size.width,
        height: args.size.height,
        asset,
        fur_overhead: scenes[0].median_ms / scenes[1].median_ms,
        speedup_over_2002: scenes[2].median_ms / scenes[3].median_ms,
        speedup_over_2002_with_fins: scenes[2].median_ms / scenes[0].median_ms,
        probe_pixels_per_second: pixels * layers as f64 / (probe_ms / 1e3),
        ms_per_shell,
        shell_fit_r2,
        scenes,
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!(
        "pelage bench on {} at {}x{} ({})",
        report.adapter, report.width, report.height, report.asset
    );
    println!(
        "{:<52} {:>9} {:>9} {:>9} {:>7} {:>10} {:>6}",
        "scene", "median ms", "min", "max", "frames", "triangles", "draws"
    );
    for s in &report.scenes {
        println!(
            "{:<52} {:>9.2} {:>9.2} {:>9.2} {:>7} {:>10} {:>6}",
            s.name, s.median_ms, s.min_ms, s.max_ms, s.frames, s.triangles, s.draw_calls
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
    println!(
        "fill probe:                           {:.0} Mpixel/s blended",
        report.probe_pixels_per_second / 1e6
    );
    println!(
        "time per shell (8..64 shells):        {:.3} ms (R^2 {:.3})",
        report.ms_per_shell, report.shell_fit_r2
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_and_fits() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
        let (slope, r2) = fit(&[(8.0, 10.0), (16.0, 18.0), (32.0, 34.0), (64.0, 66.0)]);
        assert!((slope - 1.0).abs() < 1e-9 && (r2 - 1.0).abs() < 1e-9);
    }
}
