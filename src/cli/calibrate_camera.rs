//! stub
use clap::Args;
#[derive(Debug, Args)]
pub struct CalibrateCameraArgs {}
pub fn run(_args: CalibrateCameraArgs) -> anyhow::Result<()> { Ok(()) }
