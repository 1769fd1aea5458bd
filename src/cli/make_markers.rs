//! `vfm make-markers`: writes the ArUco labels (DICT_4X4_50, white quiet zone) the model textures
//! and the printed rig use.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;

use vfm_vision::markers;

#[derive(Debug, Args)]
pub struct MakeMarkersArgs {
    /// Directory to write `aruco_4x4_50_id<N>.png` into.
    #[arg(long, default_value = "models/assets")]
    pub out: PathBuf,
}

pub fn run(args: MakeMarkersArgs) -> anyhow::Result<()> {
    for id in markers::GENERATED_IDS {
        let path = args.out.join(markers::label_file_name(id));
        let png = markers::label_png(id)?;
        super::write_atomically(&path, &png)
            .with_context(|| format!("writing {}", path.display()))?;
        println!("{}", path.display());
    }
    Ok(())
}
