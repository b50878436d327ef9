//! `pelage pose`.

use clap::Args;

#[derive(Debug, Args)]
pub struct PoseArgs {}

pub fn run(_args: PoseArgs) -> anyhow::Result<()> {
    anyhow::bail!("pelage pose is not built yet")
}
