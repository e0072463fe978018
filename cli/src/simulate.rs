//! `eel simulate`: one swim driven exactly as an FMI master drives the FMU.
use clap::Args;

#[derive(Args)]
pub struct SimulateArgs {
    /// Stop time, s.
    #[arg(long, default_value_t = 20.0)]
    pub stop: f64,
}

pub fn run(_args: SimulateArgs) -> anyhow::Result<()> {
    anyhow::bail!("eel simulate is not built yet")
}
