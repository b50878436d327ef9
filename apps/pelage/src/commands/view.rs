//! `pelage view`: the interactive viewer and fur design tool. A window (eframe + egui on wgpu)
//! whose 3D view is drawn by the same [`pelage_render::Renderer`] as `pelage render`, on
//! eframe's own device wrapped in a [`pelage_render::GpuContext`]; a panel edits every fur
//! parameter and re-bakes on a background thread; presets save in the format `--fur` reads.
//!
//! `--frames N --screenshot FILE` runs it scripted (for tests): N frames after the first bake,
//! then a screenshot of the whole window, then exit.

mod app;
pub mod brush;
mod gpu;
pub mod load;
pub mod overlay;
pub mod panel;
pub mod rebake;
pub mod script;

use crate::cli::{Size, parse_size};
use anyhow::{Context, bail};
use pelage_asset::fur_preset;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

#[derive(Debug, clap::Args)]
pub struct ViewArgs {
    /// A glTF 2.0 asset (.gltf or .glb); without it, the built-in creature.
    pub asset: Option<PathBuf>,
    /// Fur preset to start from (as `pelage render --fur`).
    #[arg(long)]
    pub fur: Option<String>,
    /// Set a fur parameter before the first bake: KEY=VALUE (a FurParams field, or
    /// look.FIELD for the look), TOML value syntax; repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub settings: Vec<String>,
    /// Window size, WIDTHxHEIGHT.
    #[arg(long, value_parser = parse_size, default_value = "1100x700")]
    pub size: Size,
    /// Scripted run: draw this many frames after the first bake, save --screenshot, exit.
    #[arg(long, requires = "screenshot", conflicts_with = "script")]
    pub frames: Option<u32>,
    /// Where the scripted run writes its screenshot of the window (PNG).
    #[arg(long, requires = "frames")]
    pub screenshot: Option<PathBuf>,
    /// Scripted run: play the steps of this TOML file through the window's input (drag a
    /// slider, type, click, press a key, drop a file, take a screenshot, expect an error),
    /// print what each did, exit. See `view/script.rs` for the steps.
    #[arg(long, value_name = "FILE")]
    pub script: Option<PathBuf>,
}

/// The startup preset: `--fur`, else the wolf preset for the creature, else `guard`.
fn startup_preset(spec: Option<&str>, builtin: bool) -> anyhow::Result<fur_preset::FurPreset> {
    let spec = spec.unwrap_or(if builtin { "wolf" } else { "guard" });
    Ok(fur_preset::load(spec)?)
}

/// Adapter choice in eframe's setup: pelage's ranking and `WGPU_ADAPTER_NAME` filter.
fn select_adapter(
    adapters: &[wgpu::Adapter],
    surface: Option<&wgpu::Surface<'_>>,
) -> Result<wgpu::Adapter, String> {
    pelage_render::rank_adapters(adapters.iter().cloned(), surface)
        .into_iter()
        .next()
        .map(|(a, _)| a)
        .ok_or_else(|| "no GPU adapter can present to this window".to_owned())
}

fn native_options(size: Size) -> eframe::NativeOptions {
    let mut setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup.native_adapter_selector = Some(Arc::new(select_adapter));
    // The renderer's needs, as GpuContext::with_instance asks for them.
    setup.device_descriptor = Arc::new(|adapter| wgpu::DeviceDescriptor {
        label: Some("pelage view device"),
        required_features: wgpu::Features::empty(),
        required_limits: wgpu::Limits::default().using_resolution(adapter.limits()),
        ..Default::default()
    });
    eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("pelage view")
            .with_inner_size([size.width as f32, size.height as f32])
            .with_drag_and_drop(true),
        wgpu_options: egui_wgpu::WgpuConfiguration {
            wgpu_setup: setup.into(),
            ..Default::default()
        },
        ..Default::default()
    }
}

pub fn run(args: ViewArgs) -> anyhow::Result<()> {
    if let Some(n) = args.frames
        && !(1..=script::MAX_FRAMES).contains(&n)
    {
        bail!("--frames {n} is out of range 1..={}", script::MAX_FRAMES);
    }
    let steps = match (&args.script, args.frames, &args.screenshot) {
        (Some(file), _, _) => Some(script::load(file)?),
        (None, Some(frames), Some(path)) => Some(vec![
            script::Step::Wait(script::WaitFor::Bake),
            script::Step::Frames(frames),
            script::Step::Screenshot(path.clone()),
        ]),
        _ => None,
    };
    let scripted = steps.is_some();
    let builtin = args.asset.is_none();
    // A bad asset stops a scripted run before a window opens; interactively the window opens
    // and shows the error (another file can be dropped in).
    let mut loaded = load::load(args.asset.as_deref()).map_err(|e| format!("{e:#}"));
    if scripted && let Err(e) = &loaded {
        bail!("{e}");
    }
    // The fur preset a groomed file carries, unless --fur names another.
    let carried = match (&mut loaded, &args.fur) {
        (Ok(l), None) => l.carried.as_mut().and_then(|c| c.preset.take()),
        (Ok(l), Some(_)) => {
            if let Some(c) = l.carried.as_mut() {
                c.preset = None;
            }
            None
        }
        _ => None,
    };
    let mut preset = match carried {
        Some(p) => p,
        None => startup_preset(args.fur.as_deref(), builtin)?,
    };
    for s in &args.settings {
        panel::apply_setting(
            &mut preset.params,
            &mut preset.look,
            &mut preset.dynamics,
            s,
        )
        .map_err(anyhow::Error::msg)?;
    }
    let outcome = Arc::new(Mutex::new(None));
    let script = steps.map(|steps| app::Script {
        steps,
        outcome: outcome.clone(),
    });
    let startup = app::Startup {
        loaded,
        params: preset.params,
        look: preset.look,
        dynamics: preset.dynamics,
        preset_source: preset.source,
        script,
    };
    eframe::run_native(
        "pelage view",
        native_options(args.size),
        Box::new(move |cc| {
            let app = app::ViewerApp::new(cc, startup)?;
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| anyhow::anyhow!("the viewer window failed: {e}"))
    .context("pelage view needs a display (X11) and a GPU adapter that can present to it")?;
    if !scripted {
        return Ok(());
    }
    let result = outcome
        .lock()
        .map_err(|_| anyhow::anyhow!("the scripted run's result was lost"))?
        .take();
    match result {
        Some(Ok(r)) => {
            for line in &r.log {
                println!("{line}");
            }
            println!(
                "done after {} frames: {:.1} ms a frame, first bake {}, {} triangles, {} shells, {} fins",
                r.frames,
                r.mean_frame_ms,
                r.bake_ms
                    .map_or_else(|| "none".to_owned(), |ms| format!("{ms:.0} ms")),
                r.stats.triangles,
                r.stats.shells,
                r.stats.fins,
            );
            Ok(())
        }
        Some(Err(e)) => bail!("scripted view failed: {e}"),
        None => bail!("the viewer closed before the scripted run finished"),
    }
}
