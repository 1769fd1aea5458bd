//! `vfm calibrate-camera`: intrinsics of a real camera from views of a printed chessboard, written
//! as the intrinsics file the tracker reads.

use std::path::PathBuf;

use clap::Args;
use nalgebra::{Rotation3, Vector3};

use vfm_vision::calibrate::{synthetic_view, Calibrator, Chessboard, MIN_VIEWS};
use vfm_vision::{CameraIntrinsics, VideoInput, VideoSource};

#[derive(Debug, Args)]
pub struct CalibrateCameraArgs {
    /// Camera index (e.g. 0 for /dev/video0), a video file, or an image sequence such as
    /// `views/%03d.png`.
    #[arg(long, conflicts_with = "synthetic")]
    pub input: Option<String>,
    /// Calibrate on generated views of the board seen by an ideal 640x480 camera (fovy 43 deg)
    /// instead of a camera: a check of the procedure without hardware.
    #[arg(long)]
    pub synthetic: bool,
    /// Inner corners of the chessboard along its width (where four squares meet).
    #[arg(long, default_value_t = 9)]
    pub cols: u32,
    /// Inner corners along its height.
    #[arg(long, default_value_t = 6)]
    pub rows: u32,
    /// Printed square size (mm): measure it on the print.
    #[arg(long, default_value_t = 25.0)]
    pub square_mm: f64,
    /// Stop after this many views with the board found.
    #[arg(long, default_value_t = 25)]
    pub views: usize,
    /// Use every Nth frame of the input (move the board between them).
    #[arg(long, default_value_t = 10)]
    pub every: usize,
    /// Requested camera resolution (devices only).
    #[arg(long, default_value_t = 640)]
    pub width: u32,
    #[arg(long, default_value_t = 480)]
    pub height: u32,
    /// Where to write the intrinsics file.
    #[arg(long, default_value = "intrinsics.json")]
    pub out: PathBuf,
}

pub fn run(args: CalibrateCameraArgs) -> anyhow::Result<()> {
    let board = Chessboard {
        inner_cols: args.cols,
        inner_rows: args.rows,
        square_mm: args.square_mm,
    };
    let mut calibrator = Calibrator::new(board)?;
    if args.views < MIN_VIEWS {
        anyhow::bail!("--views must be at least {MIN_VIEWS}");
    }
    let source_name;
    if args.synthetic {
        source_name = "synthetic views".to_string();
        let truth = CameraIntrinsics::from_fovy(640, 480, 43.0, "synthetic");
        for (r, t) in synthetic_poses(&board, args.views) {
            calibrator.add_frame(&synthetic_view(&board, &truth, &r, &t)?)?;
        }
    } else {
        let Some(input) = &args.input else {
            anyhow::bail!("give --input (camera index, video file or image pattern) or --synthetic")
        };
        source_name = input.clone();
        let mut source = VideoSource::open(
            VideoInput::parse(input),
            Some((args.width, args.height)),
            None,
        )?;
        let every = args.every.max(1);
        let bar = super::progress_bar(args.views as u64, "views");
        let mut index = 0usize;
        while calibrator.views() < args.views {
            let Some((frame, _)) = source.next_frame()? else {
                break;
            };
            index += 1;
            if !(index - 1).is_multiple_of(every) {
                continue;
            }
            if calibrator.add_frame(&frame)? {
                bar.inc(1);
            }
        }
        bar.finish_and_clear();
    }
    let intrinsics = calibrator.calibrate(&source_name)?;
    intrinsics.save(&args.out)?;
    println!(
        "{} views: fx {:.2} fy {:.2} cx {:.2} cy {:.2} px, distortion {:?}, RMS reprojection {:.3} px -> {}",
        calibrator.views(),
        intrinsics.fx,
        intrinsics.fy,
        intrinsics.cx,
        intrinsics.cy,
        intrinsics.distortion.map(|d| (d * 1e4).round() / 1e4),
        intrinsics.rms_reprojection_px.unwrap_or(f64::NAN),
        args.out.display()
    );
    Ok(())
}

/// Board poses spread over tilts and positions, 0.35-0.5 m from the camera, centred in view.
pub fn synthetic_poses(
    board: &Chessboard,
    n: usize,
) -> Vec<(nalgebra::Matrix3<f64>, Vector3<f64>)> {
    let w = f64::from(board.inner_cols - 1) * board.square_mm * 1e-3;
    let h = f64::from(board.inner_rows - 1) * board.square_mm * 1e-3;
    (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            let tilt = 0.35 * (1.0 + (i % 3) as f64) / 3.0;
            let r =
                Rotation3::from_euler_angles(tilt * a.cos(), tilt * a.sin(), 0.2 * (a * 2.0).sin());
            let z = 0.35 + 0.15 * ((i % 4) as f64 / 3.0);
            // put the board's centre on the optical axis, shifted a little each view
            let centre = Vector3::new(0.03 * (a * 3.0).cos(), 0.02 * (a * 3.0).sin(), z);
            let t = centre - r * Vector3::new(w / 2.0, h / 2.0, 0.0);
            (r.into_inner(), t)
        })
        .collect()
}
