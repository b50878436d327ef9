//! `pelage render`: one still image of a built-in mesh (later: a glTF character, with fur).

use anyhow::Context;
use clap::{Args, ValueEnum};
use glam::Vec3;
use pelage_core::camera::{Camera, DirectionalLight};
use pelage_core::procedural::Shape;
use pelage_render::{
    FrameScene, GpuContext, GpuMesh, MaterialDesc, OffscreenTarget, Renderer, RendererSettings,
    SceneObject,
};
use std::path::PathBuf;

/// The built-in meshes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MeshArg {
    Sphere,
    Torus,
    Cube,
}

impl From<MeshArg> for Shape {
    fn from(m: MeshArg) -> Shape {
        match m {
            MeshArg::Sphere => Shape::Sphere,
            MeshArg::Torus => Shape::Torus,
            MeshArg::Cube => Shape::Cube,
        }
    }
}

/// An image size written WIDTHxHEIGHT.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Size {
    pub width: u32,
    pub height: u32,
}

/// Largest side `--size` accepts.
pub const MAX_SIDE: u32 = 16384;

/// Parses "WIDTHxHEIGHT" with both sides in 1..=16384.
pub fn parse_size(s: &str) -> Result<Size, String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("'{s}' is not WIDTHxHEIGHT (for example 256x256)"))?;
    let side = |v: &str, what: &str| -> Result<u32, String> {
        let n: u64 = v
            .trim()
            .parse()
            .map_err(|_| format!("{what} '{v}' in '{s}' is not a whole number"))?;
        if n == 0 || n > MAX_SIDE as u64 {
            return Err(format!(
                "{what} {n} in '{s}' is out of range 1..={MAX_SIDE}"
            ));
        }
        Ok(n as u32)
    };
    Ok(Size {
        width: side(w, "width")?,
        height: side(h, "height")?,
    })
}

/// Parses "X,Y,Z" as a non-zero direction.
pub fn parse_direction(s: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("'{s}' is not X,Y,Z (for example -0.4,0.8,0.6)"));
    }
    let mut v = [0f32; 3];
    for (i, p) in parts.iter().enumerate() {
        v[i] = p
            .trim()
            .parse()
            .map_err(|_| format!("'{p}' in '{s}' is not a number"))?;
        if !v[i].is_finite() {
            return Err(format!("'{p}' in '{s}' is not finite"));
        }
    }
    Vec3::from(v)
        .try_normalize()
        .ok_or_else(|| format!("direction '{s}' has zero length"))
}

#[derive(Debug, Args)]
pub struct RenderArgs {
    /// Built-in mesh to render.
    #[arg(long, value_enum, default_value = "sphere")]
    pub mesh: MeshArg,
    /// Output PNG file.
    #[arg(long, short, default_value = "pelage.png")]
    pub out: PathBuf,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, value_parser = parse_size, default_value = "512x512")]
    pub size: Size,
    /// Direction toward the light, X,Y,Z (world space, +Y up).
    #[arg(long, value_parser = parse_direction, allow_hyphen_values = true)]
    pub light: Option<Vec3>,
    /// Direction from the object toward the camera, X,Y,Z.
    #[arg(long, value_parser = parse_direction, allow_hyphen_values = true, default_value = "0.9,0.55,1.6")]
    pub view: Vec3,
}

/// Renders a built-in shape into an RGBA8 image (shared with tests and the viewer).
pub fn render_shape(
    ctx: &GpuContext,
    shape: Shape,
    size: Size,
    light: Option<Vec3>,
    view: Vec3,
) -> anyhow::Result<Vec<u8>> {
    let mesh = shape.build();
    let gpu_mesh = GpuMesh::new(&ctx.device, &mesh);
    let mut renderer = Renderer::new(ctx, RendererSettings::default());
    let material = renderer.material(
        ctx,
        &MaterialDesc {
            base_color: glam::Vec4::new(0.75, 0.42, 0.22, 1.0),
            specular: Vec3::splat(0.35),
            shininess: 48.0,
        },
        None,
    );
    let camera = Camera::framing(&gpu_mesh.bounds, view, 40f32.to_radians());
    let mut scene = FrameScene::new(camera);
    if let Some(dir) = light {
        scene.light = DirectionalLight {
            direction: dir,
            ..scene.light
        };
    }
    scene.objects.push(SceneObject {
        mesh: &gpu_mesh,
        material: Some(&material),
        transform: glam::Mat4::IDENTITY,
    });
    let target = OffscreenTarget::new(ctx, size.width, size.height)?;
    Ok(renderer.render_to_rgba8(ctx, &scene, &target)?)
}

pub fn run(args: RenderArgs) -> anyhow::Result<()> {
    let ctx = GpuContext::headless()?;
    log::info!("rendering on {}", ctx.choice);
    let rgba = render_shape(&ctx, args.mesh.into(), args.size, args.light, args.view)?;
    pelage_asset::output::write_png_rgba8(&args.out, args.size.width, args.size.height, &rgba)
        .with_context(|| format!("writing {}", args.out.display()))?;
    println!(
        "wrote {} ({}x{}, {})",
        args.out.display(),
        args.size.width,
        args.size.height,
        ctx.choice
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_bad_ones_say_why() {
        assert_eq!(
            parse_size("256x128"),
            Ok(Size {
                width: 256,
                height: 128
            })
        );
        assert!(parse_size("256").unwrap_err().contains("WIDTHxHEIGHT"));
        assert!(parse_size("0x5").unwrap_err().contains("out of range"));
        assert!(
            parse_size("99999999999x5")
                .unwrap_err()
                .contains("out of range")
        );
        assert!(
            parse_size("ax5")
                .unwrap_err()
                .contains("not a whole number")
        );
    }

    #[test]
    fn directions_parse_normalised() {
        let d = parse_direction("0,2,0").unwrap();
        assert!((d - Vec3::Y).length() < 1e-6);
        assert!(
            parse_direction("0,0,0")
                .unwrap_err()
                .contains("zero length")
        );
        assert!(parse_direction("1,2").is_err());
        assert!(parse_direction("1,nan,2").is_err());
    }
}
