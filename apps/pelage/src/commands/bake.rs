//! `pelage bake`.

use clap::Args;

#[derive(Debug, Args)]
pub struct BakeArgs {}

pub fn run(_args: BakeArgs) -> anyhow::Result<()> {
    anyhow::bail!("pelage bake is not built yet")
}
