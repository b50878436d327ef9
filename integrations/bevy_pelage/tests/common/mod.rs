//! What the plugin's tests share: a Bevy app without a GPU (no render backend) that loads
//! assets from a folder and runs the plugin's main-world systems.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::time::Duration;

use bevy::app::ScheduleRunnerPlugin;
use bevy::prelude::*;
use bevy::render::RenderPlugin;
use bevy::render::settings::{RenderCreation, WgpuSettings};
use bevy::time::TimeUpdateStrategy;
use bevy::window::ExitCondition;
#[cfg(feature = "window")]
use bevy::winit::WinitPlugin;
use bevy_pelage::FurPlugin;

/// The shared Khronos Fox (`PELAGE_GLTF_ASSETS`, else `../shared/assets/gltf` beside the
/// checkout).
pub fn fox() -> PathBuf {
    std::env::var_os("PELAGE_GLTF_ASSETS")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/assets/gltf")
        })
        .join("Fox/Fox.glb")
}

/// A headless Bevy app with the default plugins but no GPU, assets from `root`, time that
/// does not move, and the [`FurPlugin`]; finished and cleaned up, ready for `app.update()`.
pub fn app_without_gpu(root: &Path) -> App {
    let mut app = App::new();
    let plugins = DefaultPlugins
        .set(AssetPlugin {
            file_path: root.display().to_string(),
            ..default()
        })
        .set(WindowPlugin {
            primary_window: None,
            exit_condition: ExitCondition::DontExit,
            ..default()
        })
        .set(RenderPlugin {
            render_creation: RenderCreation::Automatic(Box::new(WgpuSettings {
                backends: None,
                ..default()
            })),
            ..default()
        });
    #[cfg(feature = "window")]
    let plugins = plugins.disable::<WinitPlugin>();
    app.add_plugins(plugins)
        .add_plugins(ScheduleRunnerPlugin::run_once())
        .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::ZERO))
        .add_plugins(FurPlugin);
    // Driven by hand rather than by App::run: the plugins' finish and clean-up steps first.
    app.finish();
    app.cleanup();
    app
}
