//! `eel optimize`: placeholder until the optimiser branch replaces this file.
use std::path::PathBuf;

use clap::Args;

#[derive(Args)]
pub struct OptimizeArgs {
    /// Directory for the results.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

pub fn run(_args: OptimizeArgs) -> anyhow::Result<()> {
    anyhow::bail!("eel optimize is not built yet")
}
