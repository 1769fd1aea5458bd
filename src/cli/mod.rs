//! The `vfm` command line: one subcommand per user task; parsing here, work in the library.

mod bench;
mod bench_rerun;
mod calibrate;
mod calibrate_camera;
mod camera_check;
mod control;
mod demo;
mod experiment;
mod export_model;
mod make_markers;
mod mechanism;
mod rig_args;
mod rig_cmd;
mod rig_file;
mod sim;
mod track_camera;
mod view;
mod virtual_finger;

use std::io::Write;
use std::path::Path;

use anyhow::Context;
use clap::{Parser, Subcommand};

/// Digital twin and rig software for the Vibratory Finger Manipulator.
#[derive(Debug, Parser)]
#[command(name = "vfm", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// The twin, camera in the loop, drives the disk to a goal and around a circle; one Rerun
    /// recording (out/demo.rrd) and a summary (out/demo.json).
    Demo(demo::DemoArgs),
    /// Run the twin open-loop at a fixed steering angle and report how the object drifts.
    Sim(Box<sim::SimArgs>),
    /// Measure stepping speed: our loop against raw mj_step, finger-only and full scene.
    Bench(bench::BenchArgs),
    /// Drive the object to a goal with control law (4.20), directly or via the origin.
    Goto(control::GotoArgs),
    /// Track a path by follow-the-carrot.
    Track(control::TrackArgs),
    /// Fit the unstated twin parameters to measured data: pad friction per object (Table 5.3
    /// speeds), fig. 5.5's two grips, and with --frequency-targets the ERM and the bending plate
    /// (fig. 5.4 curves).
    Calibrate(calibrate::CalibrateArgs),
    /// The thesis' experiments.
    #[command(subcommand)]
    Experiment(experiment::ExperimentCommand),
    /// Render the twin's overhead camera at random object poses, track the markers, compare with
    /// MuJoCo.
    CameraCheck(camera_check::CameraCheckArgs),
    /// Compute a real camera's intrinsics from views of a printed chessboard and write the
    /// intrinsics file.
    CalibrateCamera(calibrate_camera::CalibrateCameraArgs),
    /// Write the ArUco marker labels (PNG) the models and the printed rig use.
    MakeMarkers(make_markers::MakeMarkersArgs),
    /// Write the twin's model for MuJoCo's own tools: one self-contained MJCF with the parameter
    /// file's values written in, its textures, the compiled .mjb, and the `vfm_sim` keyframe.
    ExportModel(export_model::ExportModelArgs),
    /// The twin live in MuJoCo's interactive viewer: keys and a panel steer θ, switch the ERM and
    /// its spin, change the frequency and the grip, and tilt the arm.
    View(view::ViewArgs),
    /// The real rig: `init` writes a rig file and what goes with it, `check` tests every part.
    #[command(subcommand)]
    Rig(rig_cmd::RigCommand),
    /// Run the finger's firmware logic on a pseudo-terminal (the twin as its world, its camera as
    /// an MJPEG stream): the hardware path with no hardware.
    VirtualFinger(virtual_finger::VirtualFingerArgs),
    /// Track the object from a camera, a video file or an image sequence, with no finger: poses to
    /// CSV/JSON (with per-frame not-tracked reasons) and to Rerun.
    TrackCamera(track_camera::TrackCameraArgs),
}

pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Demo(args) => demo::run(args),
        Command::Sim(args) => sim::run(*args),
        Command::Bench(args) => bench::run(args),
        Command::Goto(args) => control::goto(args),
        Command::Track(args) => control::track(args),
        Command::Experiment(command) => experiment::run(command),
        Command::Calibrate(args) => calibrate::run(args),
        Command::CameraCheck(args) => camera_check::run(args),
        Command::CalibrateCamera(args) => calibrate_camera::run(args),
        Command::MakeMarkers(args) => make_markers::run(args),
        Command::ExportModel(args) => export_model::run(args),
        Command::View(args) => view::run(args),
        Command::Rig(command) => rig_cmd::run(command),
        Command::VirtualFinger(args) => virtual_finger::run(args),
        Command::TrackCamera(args) => track_camera::run(args),
    }
}

/// A closed-loop command ran to its end without reaching its goal or completing its path: exit code
/// [`NotReached::EXIT_CODE`], distinct from an error's 1 and a usage error's 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct NotReached(pub String);

impl NotReached {
    pub const EXIT_CODE: u8 = 3;
}

/// Writes JSON through a temporary file and a rename, so a failed run never leaves half a file.
pub fn write_json_atomically(path: &Path, value: &impl serde::Serialize) -> anyhow::Result<()> {
    let text = serde_json::to_string_pretty(value)?;
    write_atomically(path, text.as_bytes())
}

/// Writes an experiment's outputs into `out`: the table as `csv_name`, `results.json`, `report.md`,
/// and a copy of the JSON where `--json` asked for one.
pub fn write_report_set(
    out: &Path,
    csv_name: &str,
    csv: &str,
    json: &impl serde::Serialize,
    report: &str,
    json_copy: Option<&std::path::PathBuf>,
) -> anyhow::Result<()> {
    write_atomically(&out.join(csv_name), csv.as_bytes())?;
    write_json_atomically(&out.join("results.json"), json)?;
    write_atomically(&out.join("report.md"), report.as_bytes())?;
    if let Some(path) = json_copy {
        write_json_atomically(path, json)?;
    }
    Ok(())
}

/// Writes `bytes` to `path` so that a failed write never leaves half a file: a regular file (or a
/// new one) through a temporary file beside it and a rename; a symlink's target the same way, the
/// link kept; a FIFO or a device (`/dev/stdout`, `/dev/null`) directly, since replacing it would
/// break what the user pointed there. Errors name `path` as the user gave it.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let fail =
        |what: &str, e: std::io::Error| anyhow::anyhow!("cannot {what} {}: {e}", path.display());
    let target = match std::fs::symlink_metadata(path) {
        Ok(meta) if meta.file_type().is_symlink() => {
            std::fs::canonicalize(path).map_err(|e| fail("follow the link", e))?
        }
        Ok(_) | Err(_) => path.to_path_buf(),
    };
    match std::fs::metadata(&target) {
        Ok(meta) if meta.is_dir() => {
            anyhow::bail!("cannot write {}: it is a directory", path.display())
        }
        Ok(meta) if !meta.is_file() => {
            // a FIFO, a terminal or a device: written in place
            let mut file = std::fs::OpenOptions::new()
                .write(true)
                .open(&target)
                .map_err(|e| fail("write", e))?;
            return file.write_all(bytes).map_err(|e| fail("write", e));
        }
        _ => {}
    }
    if let Some(dir) = target.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create {} for {}", dir.display(), path.display()))?;
    }
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = target.with_file_name(format!(".{name}.{}.partial", std::process::id()));
    let written = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&tmp, &target)
    })();
    if let Err(e) = written {
        std::fs::remove_file(&tmp).ok();
        return Err(fail("write", e));
    }
    Ok(())
}

/// Checks before a long run that its output folder can be written, so results are not computed
/// and then lost. A folder it had to make is removed again: a run refused later leaves nothing.
pub fn check_output_dir(dir: &Path) -> anyhow::Result<()> {
    // the outermost folder that does not exist yet: what the check makes, and takes away again
    let made = dir
        .ancestors()
        .take_while(|a| !a.as_os_str().is_empty() && !a.exists())
        .last()
        .map(Path::to_path_buf);
    let probe = dir.join(format!(".vfm-write-check-{}", std::process::id()));
    let checked = std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))
        .and_then(|()| {
            std::fs::write(&probe, b"")
                .with_context(|| format!("cannot write into the output folder {}", dir.display()))
        });
    std::fs::remove_file(&probe).ok();
    if let Some(made) = made {
        std::fs::remove_dir_all(made).ok();
    }
    checked
}

/// A progress bar on stderr for long work (hidden when stderr is not a terminal).
pub fn progress_bar(len: u64, message: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(len);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg:>12} [{bar:40}] {percent:>3}% {elapsed_precise} eta {eta}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    bar.set_message(message.to_string());
    bar
}
