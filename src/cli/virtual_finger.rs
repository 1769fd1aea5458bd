//! `vfm virtual-finger`: the finger's firmware logic on a pseudo-terminal, so the hardware path
//! (`--rig FILE.toml`, `vfm rig check`) can be tried with no hardware. With the twin as its world
//! (the default), the finger's simulated shaft and ERM drive the twin's object, and the twin's
//! overhead camera is served as an MJPEG stream, the way an IP camera serves its frames.

use std::io::Write;
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use clap::{Args, ValueEnum};
use serde::Serialize;

use vfm_core::Clock;
use vfm_link::virtual_finger::{self, VirtualFingerConfig};
use vfm_twin::camera::TwinCamera;
use vfm_twin::{PoseMode, SceneKind, Twin, TwinRig};
use vfm_vision::mjpeg::MjpegServer;

use super::camera_check::Realism;
use super::rig_args::{interrupt_flag, RigArgs};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum World {
    /// The twin: its object moves as the finger drives it; its camera is served over HTTP.
    Twin,
    /// The finger alone (steering and ERM, no object, no camera).
    None,
}

#[derive(Debug, Args)]
pub struct VirtualFingerArgs {
    /// What the finger moves.
    #[arg(long, value_enum, default_value_t = World::Twin)]
    pub world: World,
    /// Where the twin's camera stream listens (port 0: any free port).
    #[arg(long, default_value = "127.0.0.1:8554")]
    pub camera_addr: String,
    /// The twin's object.
    #[arg(long, default_value = RigArgs::DEFAULT_OBJECT)]
    pub object: String,
    /// The twin's scene (`finger` runs ~2.5x faster than `full`).
    #[arg(long, value_enum, default_value_t = SceneKind::Full)]
    pub scene: SceneKind,
    /// Grip preload f_b (N) [default: the parameter file's, 0.5 N].
    #[arg(long)]
    pub grip_n: Option<f64>,
    /// Gripper inclination (deg), set through the twin's arm.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub inclination_deg: f64,
    /// The twin's pad contact (`exact`: the pad stays on the object; see `vfm goto --help`).
    #[arg(long, value_enum, default_value_t = vfm_twin::PadContact::Mujoco)]
    pub pad_contact: vfm_twin::PadContact,
    /// Realism of the served frames.
    #[arg(long, value_enum, default_value_t = Realism::Webcam)]
    pub realism: Realism,
    /// Stop after this long (s of wall time) [default: until Ctrl-C].
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Also write the port and the camera URL to this JSON file (for scripts).
    #[arg(long)]
    pub info: Option<PathBuf>,
}

#[derive(Debug, Serialize)]
struct Info {
    port: String,
    camera: Option<String>,
    world: String,
    object: Option<String>,
}

pub fn run(args: VirtualFingerArgs) -> anyhow::Result<()> {
    let stop = interrupt_flag();
    // The world is built before the finger starts: a bad object fails with nothing running.
    let mut world = match args.world {
        World::Twin => Some(build_world(&args)?),
        World::None => None,
    };
    let mut device = virtual_finger::spawn(VirtualFingerConfig::default())?;
    // The host end is opened by path by whoever connects; the pty lives as long as the device.
    drop(device.take_port());
    let server = match world {
        Some(_) => Some(MjpegServer::bind(&args.camera_addr)?),
        None => None,
    };
    let info = Info {
        port: device.path().to_string(),
        camera: server.as_ref().map(MjpegServer::url),
        world: format!("{:?}", args.world).to_lowercase(),
        object: world.as_ref().map(|_| args.object.clone()),
    };
    println!("port    {}", info.port);
    if let Some(url) = &info.camera {
        println!(
            "camera  {url}   (the twin's overhead camera, {} frames, intrinsics: `vfm rig init`'s)",
            format!("{:?}", args.realism).to_lowercase()
        );
    }
    println!(
        "set `port` (and `camera`) in the rig file to these; Ctrl-C stops the finger{}",
        args.duration_s
            .map(|d| format!(" (or after {d} s)"))
            .unwrap_or_default()
    );
    std::io::stdout().flush()?;
    if let Some(path) = &args.info {
        super::write_json_atomically(path, &info)?;
    }
    let wall_start = Instant::now();
    let done = || {
        stop.load(Ordering::SeqCst)
            || args
                .duration_s
                .is_some_and(|d| wall_start.elapsed().as_secs_f64() >= d)
    };
    match (&mut world, &server) {
        (Some((rig, camera, degradation)), Some(server)) => {
            let sim_start_s = rig.now_s();
            let mut frames = 0u64;
            let mut next_rate_note_s = 5.0;
            while !done() {
                // The world follows the firmware's simulated plant, 1 ms at a time, never ahead of
                // the finger's real-time clock (a slower machine runs the world slower than real
                // time).
                vfm_hw::follow_plant(rig, &device.plant())?;
                let now = rig.now_s();
                if let Err(e) = rig.wait_until(now + 1e-3) {
                    anyhow::bail!("the twin stopped: {e} (restart `vfm virtual-finger` to put the object back)");
                }
                if let Some((frame, _)) = camera.render_if_due(rig.twin_mut())? {
                    frames += 1;
                    if server.clients() > 0 {
                        let frame = degradation.apply(&frame, frames)?;
                        server.publish(&frame, 95)?;
                    }
                }
                let wall_s = wall_start.elapsed().as_secs_f64();
                if wall_s >= next_rate_note_s {
                    next_rate_note_s += 30.0;
                    let factor = (rig.now_s() - sim_start_s) / wall_s;
                    if factor < 0.95 {
                        eprintln!(
                            "note: the twin runs at {factor:.2}x real time on this machine, so its 30 Hz camera \
                             delivers ~{:.0} frames per wall second: set frame_hz = {:.0} in the rig file",
                            30.0 * factor,
                            (30.0 * factor).floor().max(1.0)
                        );
                    }
                }
                let ahead = (rig.now_s() - sim_start_s) - wall_start.elapsed().as_secs_f64();
                if ahead > 0.0 {
                    std::thread::sleep(Duration::from_secs_f64(ahead));
                }
            }
            let simulated = rig.now_s() - sim_start_s;
            let wall = wall_start.elapsed().as_secs_f64();
            eprintln!(
                "virtual finger stopped: {simulated:.1} s simulated in {wall:.1} s ({:.2}x real time), {frames} camera frames served",
                simulated / wall.max(1e-9)
            );
        }
        _ => {
            while !done() {
                std::thread::sleep(Duration::from_millis(20));
            }
            eprintln!("virtual finger stopped");
        }
    }
    device.shutdown();
    Ok(())
}

type TwinWorld = (TwinRig, TwinCamera, vfm_vision::Degradation);

fn build_world(args: &VirtualFingerArgs) -> anyhow::Result<TwinWorld> {
    let world_args = RigArgs {
        object: args.object.clone(),
        scene: args.scene,
        grip_n: args.grip_n,
        inclination_deg: args.inclination_deg,
        pad_contact: args.pad_contact,
        ..RigArgs::default()
    };
    let twin = Twin::new(world_args.twin_config()?)?;
    let camera = TwinCamera::new(&twin)?;
    let rig = TwinRig::new(twin, PoseMode::Truth, 30.0, [0.0, 0.0]);
    let degradation = match args.realism {
        Realism::Clean => vfm_vision::Degradation::CLEAN,
        Realism::Webcam => vfm_vision::Degradation::WEBCAM,
    };
    Ok((rig, camera, degradation))
}
