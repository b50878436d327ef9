//! The `pelage` command-line application as a library: one module per subcommand, each a thin
//! layer over pelage-core, pelage-asset and pelage-render. Errors travel as `anyhow::Error`;
//! [`exit_code`] maps the few that have their own exit status.

use clap::{Parser, Subcommand};
use std::ffi::OsString;
use std::process::ExitCode;

pub mod cli;
pub mod commands;
pub mod soak;

/// Real-time fur on animated characters.
#[derive(Debug, Parser)]
#[command(name = "pelage", version, about, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render a built-in mesh or a glTF asset to a PNG image.
    Render(commands::render::RenderArgs),
    /// Bake a fur preset into a tiling fur volume, fin texture and preview.
    Bake(commands::bake::BakeArgs),
    /// Describe a glTF asset: meshes, skins, clips, materials and warnings.
    Info(commands::info::InfoArgs),
    /// Write the posed meshes of a glTF asset in world space as JSON.
    Pose(commands::pose::PoseArgs),
    /// The built-in furry creature walking down a street: PNG frames and an animated GIF.
    Demo(commands::demo::DemoArgs),
    /// Time frames on the current adapter: fur on/off, the 2002 way, shell counts, fill rate.
    Bench(commands::bench::BenchArgs),
    /// How far one picture is from another: FLIP over the frame and the subject's footprint,
    /// and the mean colour of each there.
    Compare(commands::compare::CompareArgs),
    /// List the GPU adapters wgpu can see and which one pelage would choose.
    Adapters(commands::adapters::AdaptersArgs),
    /// Write the built-in procedural creature (skinned mesh, skeleton, clips) as a .glb file.
    ExportCreature(commands::export_creature::ExportCreatureArgs),
    /// Put a groom (length, density, direction, clump, colour maps) and a fur preset into a
    /// .glb (the PELAGE_fur extension): from PNG maps and brush strokes.
    Groom(commands::groom::GroomArgs),
    /// Open the interactive viewer and fur design tool (a window).
    #[cfg(feature = "viewer")]
    View(commands::view::ViewArgs),
    /// Read a USD curve file and write its hairs to standard output (the child process that
    /// `groom --guides` and `render --hair-curves` read curves in).
    #[command(hide = true)]
    ReadCurves(commands::read_curves::ReadCurvesArgs),
}

/// Exit status when no GPU adapter could be had (2 is clap's, for usage errors).
pub const EXIT_NO_ADAPTER: u8 = 3;

/// Exit status for an error: [`EXIT_NO_ADAPTER`] when no GPU adapter could be had, 1 otherwise.
pub fn exit_code(err: &anyhow::Error) -> u8 {
    for cause in err.chain() {
        if let Some(pelage_render::RenderError::NoAdapter { .. }) = cause.downcast_ref() {
            return EXIT_NO_ADAPTER;
        }
    }
    1
}

/// Runs one subcommand.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Render(a) => commands::render::run(a),
        Command::Bake(a) => commands::bake::run(a),
        Command::Info(a) => commands::info::run(a),
        Command::Pose(a) => commands::pose::run(a),
        Command::Compare(a) => commands::compare::run(a),
        Command::Adapters(a) => commands::adapters::run(a),
        Command::Bench(a) => commands::bench::run(a),
        Command::Demo(a) => commands::demo::run(a),
        Command::ExportCreature(a) => commands::export_creature::run(a),
        Command::Groom(a) => commands::groom::run(a),
        Command::ReadCurves(a) => commands::read_curves::run(a),
        #[cfg(feature = "viewer")]
        Command::View(a) => commands::view::run(a),
    }
}

/// Keeps headless runs quiet on a machine without a desktop session. Mesa's Vulkan driver
/// (lavapipe links libwayland-client) tries to connect to a Wayland compositor while wgpu
/// enumerates adapters; with neither `WAYLAND_DISPLAY` nor `XDG_RUNTIME_DIR` set, libwayland
/// prints "error: XDG_RUNTIME_DIR is invalid or not set in the environment." for each try. A
/// `WAYLAND_DISPLAY` that is an absolute path needs no runtime folder (libwayland 1.15+): one
/// that names nothing makes the connection fail silently. Only for commands that open no
/// window, and only when the user set neither variable.
fn quiet_wayland_probe() {
    let unset = |v| std::env::var_os(v).is_none_or(|s| s.is_empty());
    if unset("WAYLAND_DISPLAY") && unset("XDG_RUNTIME_DIR") {
        // SAFETY: called from `main_with_args` before any thread is started (the logger
        // starts none), so no other thread reads the environment while it changes.
        #[allow(unsafe_code)]
        unsafe {
            std::env::set_var("WAYLAND_DISPLAY", "/nonexistent/pelage-headless-no-wayland");
        }
    }
}

/// Parses `args`, runs the command and reports errors on stderr; the process's entry point.
pub fn main_with_args(args: impl IntoIterator<Item = OsString>) -> ExitCode {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            // clap prints help/version to stdout with exit 0, usage errors to stderr with 2.
            let _ = e.print();
            return ExitCode::from(e.exit_code().clamp(0, 255) as u8);
        }
    };
    env_logger::Builder::from_env(
        env_logger::Env::default().default_filter_or("warn,wgpu_hal::gles::egl=off"),
    )
    .init();
    #[cfg(feature = "viewer")]
    let headless = !matches!(cli.command, Command::View(_));
    #[cfg(not(feature = "viewer"))]
    let headless = true;
    if headless {
        quiet_wayland_probe();
    }
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            for cause in e.chain().skip(1) {
                eprintln!("  caused by: {cause}");
            }
            ExitCode::from(exit_code(&e))
        }
    }
}
