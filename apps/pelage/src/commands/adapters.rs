//! `pelage adapters`: what wgpu sees, in the order pelage prefers, after WGPU_BACKEND and
//! WGPU_ADAPTER_NAME filtering.

use clap::Args;

#[derive(Debug, Args)]
pub struct AdaptersArgs {}

pub fn run(_args: AdaptersArgs) -> anyhow::Result<()> {
    let instance = wgpu::Instance::new(pelage_render::instance_descriptor());
    let ranked = pelage_render::ranked_adapters(&instance, None);
    if ranked.is_empty() {
        return Err(pelage_render::RenderError::NoAdapter {
            tried: "listing adapters".into(),
        }
        .into());
    }
    for (i, (adapter, c)) in ranked.iter().enumerate() {
        let mark = if i == 0 { "*" } else { " " };
        // pelage's devices ask for no format features beyond the optional queries.
        let features = adapter.features() & pelage_render::GpuContext::OPTIONAL_FEATURES;
        let fur_shadows = match pelage_render::deep_opacity_support(adapter, features) {
            Ok(()) => "fur shadows: deep opacity map".to_owned(),
            Err(why) => format!("fur shadows: hashed casters ({why})"),
        };
        println!("{mark} {c}; {fur_shadows}");
    }
    Ok(())
}
