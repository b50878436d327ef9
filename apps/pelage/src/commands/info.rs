//! `pelage info`.

use clap::Args;

#[derive(Debug, Args)]
pub struct InfoArgs {}

pub fn run(_args: InfoArgs) -> anyhow::Result<()> {
    anyhow::bail!("pelage info is not built yet")
}
