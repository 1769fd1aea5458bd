//! `vfm bench`: steps per second of the twin's stepping loop against raw `mj_step` on the same
//! model and state, for the finger-only and the full scene. Reports ratios measured in one run.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use serde::Serialize;

use vfm_core::Spin;
use vfm_experiments::cpu_time::process_cpu_s;
use vfm_twin::{ArmMode, PadContact, SceneKind, Twin, TwinConfig};

#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Simulated seconds per measurement (at most 1.5: the ERM drives the disk out of the grasp
    /// beyond).
    #[arg(long, default_value_t = 0.5)]
    pub duration_s: f64,
    /// Measurements per loop (the fastest counts: least disturbed by the rest of the machine).
    #[arg(long, default_value_t = 3)]
    pub repeats: usize,
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Measure Rerun logging's cost instead: full-scene drift runs without and with logging (to a
    /// temporary .rrd) of 30 Hz 640x480 images, 1 kHz scalars and the twin's streams (bodies 30 Hz,
    /// poses 100 Hz).
    #[arg(long)]
    pub rerun: bool,
    /// Also time one camera frame of the twin (640×480, webcam realism) through the tracker,
    /// stage by stage: render and read-back, the realism, detection, the pose fit.
    #[arg(long)]
    pub camera: bool,
}

#[derive(Debug, Serialize)]
struct SceneBench {
    scene: String,
    timestep_s: f64,
    steps: usize,
    loop_steps_per_s: f64,
    raw_steps_per_s: f64,
    /// Simulated seconds per wall second of our loop, on one core.
    real_time_factor: f64,
    /// Our loop's time over raw mj_step's, minus one (0.03 = 3 % slower). With the exact pad
    /// contact, over raw mj_step on the shipped MJCF (MuJoCo's cone): the exact contact's cost
    /// included.
    loop_overhead: f64,
    /// Its cost per simulated second over the finger scene's, in this run.
    vs_finger_scene: f64,
}

pub fn run(args: BenchArgs) -> anyhow::Result<()> {
    if !(args.duration_s > 0.0 && args.duration_s <= 1.5) {
        anyhow::bail!(
            "--duration-s must be in (0, 1.5] s (got {}): longer drives the disk out of the grasp",
            args.duration_s
        );
    }
    if args.rerun {
        return super::bench_rerun::run(&args);
    }
    let mut results = Vec::new();
    let mut raw_of_previous = f64::NAN;
    for (scene, arm, pad_contact) in [
        (SceneKind::Finger, ArmMode::Servoed, PadContact::Mujoco),
        (SceneKind::Full, ArmMode::Servoed, PadContact::Mujoco),
        (SceneKind::Full, ArmMode::Fixed, PadContact::Mujoco),
        (SceneKind::Full, ArmMode::Fixed, PadContact::Exact),
    ] {
        let mut twin = Twin::new(TwinConfig {
            scene,
            arm,
            pad_contact,
            ..TwinConfig::default()
        })?;
        twin.set_erm(200.0, Spin::Ccw);
        twin.step_n(twin.steps_for(0.05))?; // past the spin-up transient
        let steps = twin.steps_for(args.duration_s);
        let (mut best_loop, mut best_raw) = (f64::INFINITY, f64::INFINITY);
        // Alternate which loop goes first, keep the fastest of each: the least disturbed by the
        // machine.
        for round in 0..args.repeats.max(1) * 2 {
            // Reverse the spin every round so the disk drifts back and forth inside the grasp.
            twin.set_erm(200.0, if round % 2 == 0 { Spin::Ccw } else { Spin::Cw });
            let ours_first = round % 2 == 0;
            for ours in [ours_first, !ours_first] {
                let t = Instant::now();
                if ours {
                    twin.step_n(steps)?;
                    best_loop = best_loop.min(t.elapsed().as_secs_f64());
                } else if pad_contact == PadContact::Mujoco {
                    let data = twin.data_mut();
                    for _ in 0..steps {
                        data.step();
                    }
                    best_raw = best_raw.min(t.elapsed().as_secs_f64());
                }
            }
        }
        twin.check_health()?;
        if pad_contact == PadContact::Exact {
            // Plain MuJoCo has no exact contact: its baseline is plain mj_step on the shipped
            // MJCF (the row before, the same scene with MuJoCo's cone), timed in this run.
            best_raw = raw_of_previous;
        }
        raw_of_previous = best_raw;
        let result = SceneBench {
            scene: match (scene, arm, pad_contact) {
                (SceneKind::Full, ArmMode::Fixed, PadContact::Exact) => {
                    "full, arm fixed, exact pad contact".to_string()
                }
                (SceneKind::Full, ArmMode::Fixed, _) => "full, arm fixed".to_string(),
                _ => format!("{scene:?}").to_lowercase(),
            },
            timestep_s: twin.timestep_s(),
            steps,
            loop_steps_per_s: steps as f64 / best_loop,
            raw_steps_per_s: steps as f64 / best_raw,
            real_time_factor: args.duration_s / best_loop,
            loop_overhead: best_loop / best_raw - 1.0,
            vs_finger_scene: results
                .first()
                .map(|f: &SceneBench| f.real_time_factor / (args.duration_s / best_loop))
                .unwrap_or(1.0),
        };
        println!(
            "{:>15} scene: {:>8.0} steps/s (raw mj_step {:>8.0}), {:.2}x real time, loop overhead {:+.1} %, {:.2}x the finger scene's cost",
            result.scene,
            result.loop_steps_per_s,
            result.raw_steps_per_s,
            result.real_time_factor,
            result.loop_overhead * 100.0,
            result.vs_finger_scene
        );
        results.push(result);
    }
    let reduced = bench_reduced(&args, results[0].real_time_factor)?;
    println!(
        "reduced model: {:.0}x real time ({:.0}x MuJoCo's finger scene), {:.1} s simulated",
        reduced.real_time_factor, reduced.vs_mujoco_finger, reduced.simulated_s
    );
    let camera = if args.camera {
        Some(bench_camera()?)
    } else {
        None
    };
    let closed_loop = if args.camera {
        Some(bench_closed_loop()?)
    } else {
        None
    };
    if let Some(path) = &args.json {
        super::write_json_atomically(
            path,
            &BenchResults {
                machine: Machine::this(),
                scenes: results,
                reduced,
                camera,
                closed_loop,
            },
        )?;
    }
    Ok(())
}

#[derive(Debug, Serialize)]
struct BenchResults {
    /// Where and from what it ran: figures of different machines do not compare.
    machine: Machine,
    scenes: Vec<SceneBench>,
    reduced: ReducedBench,
    camera: Option<CameraBench>,
    closed_loop: Option<ClosedLoopBench>,
}

/// One goal (to (14, −12) mm, the full scene with the arm welded, as `vfm goto` runs it) run three
/// ways, wall seconds per simulated second, and CPU seconds (all threads) per simulated second:
/// the wall time one core would take.
#[derive(Debug, Serialize)]
struct ClosedLoopBench {
    /// MuJoCo's ground truth at the frame times.
    truth_s_per_s: f64,
    /// The camera (webcam realism, one frame of delay) on the stepping thread.
    camera_one_thread_s_per_s: f64,
    /// The same with the delayed frame rendered and tracked on a second thread.
    camera_two_threads_s_per_s: f64,
    /// What the camera adds to a truth run, on one thread and on two (0.45 = 45 %).
    camera_cost_one_thread: f64,
    camera_cost_two_threads: f64,
    truth_cpu_s_per_s: f64,
    camera_one_thread_cpu_s_per_s: f64,
    camera_two_threads_cpu_s_per_s: f64,
}

fn bench_closed_loop() -> anyhow::Result<ClosedLoopBench> {
    use vfm_core::control::{GoalController, GOAL_TOLERANCE_M};
    use vfm_twin::{PoseMode, TwinRig};
    let goal = [14e-3, -12e-3];
    let run = |mode: PoseMode, threaded: bool| -> anyhow::Result<(f64, f64)> {
        // as `vfm goto` runs it: the arm welded at its pose
        let twin = Twin::new(TwinConfig {
            arm: ArmMode::Fixed,
            ..TwinConfig::default()
        })?;
        let rig = TwinRig::with_camera(
            twin,
            mode,
            30.0,
            [0.0, 0.0],
            vfm_vision::Degradation::WEBCAM,
            1,
        )?
        .with_camera_latency_frames(1);
        let mut rig = if threaded {
            rig.with_camera_thread()?
        } else {
            rig
        };
        let (t, cpu) = (Instant::now(), process_cpu_s());
        let report = vfm_core::run_controller(
            &mut rig,
            &mut GoalController::direct(goal, GOAL_TOLERANCE_M),
            goal,
            &vfm_core::RunSettings::default(),
            |_| {},
        )?;
        // the whole run on the rig's clock: the rest frames, the drive, the settle
        let simulated_s = report.time_s.max(1e-9);
        Ok((
            t.elapsed().as_secs_f64() / simulated_s,
            (process_cpu_s() - cpu) / simulated_s,
        ))
    };
    let (truth, truth_cpu) = run(PoseMode::Truth, false)?;
    let (one, one_cpu) = run(PoseMode::Camera, false)?;
    let (two, two_cpu) = run(PoseMode::Camera, true)?;
    let bench = ClosedLoopBench {
        truth_s_per_s: truth,
        camera_one_thread_s_per_s: one,
        camera_two_threads_s_per_s: two,
        camera_cost_one_thread: one / truth - 1.0,
        camera_cost_two_threads: two / truth - 1.0,
        truth_cpu_s_per_s: truth_cpu,
        camera_one_thread_cpu_s_per_s: one_cpu,
        camera_two_threads_cpu_s_per_s: two_cpu,
    };
    println!(
        "closed loop (goal (14, -12) mm, full scene, arm fixed): truth {:.2} s per simulated s \
         ({:.2}x real time); camera {:.2} on one thread (+{:.0} %, {:.2}x real time), {:.2} with the \
         delayed frame on a second thread (+{:.0} %); CPU s per simulated s (one core's time): \
         truth {:.2}, camera {:.2} ({:.2}x real time on one core), {:.2} on two threads",
        truth,
        1.0 / truth,
        one,
        bench.camera_cost_one_thread * 100.0,
        1.0 / one,
        two,
        bench.camera_cost_two_threads * 100.0,
        truth_cpu,
        one_cpu,
        1.0 / one_cpu,
        two_cpu
    );
    Ok(bench)
}

/// The machine and the build a benchmark ran on.
#[derive(Debug, Serialize)]
struct Machine {
    hostname: String,
    cpu: String,
    cores: usize,
    /// The commit the binary was built from (`-dirty`: with uncommitted changes).
    commit: &'static str,
    /// When it ran (UTC, RFC 3339).
    date: String,
}

impl Machine {
    fn this() -> Self {
        let read = |path: &str| std::fs::read_to_string(path).unwrap_or_default();
        let cpu = read("/proc/cpuinfo")
            .lines()
            .find_map(|l| {
                l.strip_prefix("model name")
                    .map(|v| v.trim_start_matches([' ', '\t', ':']).to_string())
            })
            .unwrap_or_else(|| "unknown".into());
        let date = std::process::Command::new("date")
            .args(["-u", "+%Y-%m-%dT%H:%M:%SZ"])
            .output()
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
            .unwrap_or_default();
        Self {
            hostname: read("/proc/sys/kernel/hostname").trim().to_string(),
            cpu,
            cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
            commit: env!("VFM_BUILD_COMMIT"),
            date,
        }
    }
}

/// One camera frame's cost (ms, means over the frames), stage by stage.
#[derive(Debug, Serialize)]
struct CameraBench {
    frames: usize,
    /// Sync, draw and read-back of the 640×480 frame.
    render_ms: f64,
    /// Blur, noise, exposure and JPEG (webcam realism).
    degrade_ms: f64,
    /// ArUco detection (our wrapper; OpenCV's own `detectMarkers` alone below).
    detect_ms: f64,
    opencv_detect_ms: f64,
    /// The rest of the tracker: grey conversion, the markers' poses, the plane fit, frame O.
    fit_ms: f64,
    total_ms: f64,
    /// CPU time on all threads: the render (llvmpipe rasterises on several threads, so its wall
    /// time above undercounts it) and the whole frame (what the 10 ms is about).
    render_cpu_ms: f64,
    total_cpu_ms: f64,
    /// The check's accuracy on these frames (the same figures `vfm camera-check` reports).
    position_error_mean_mm: f64,
}

fn bench_camera() -> anyhow::Result<CameraBench> {
    use vfm_experiments::camera_check::{run_camera_check, CameraCheckConfig};
    let config = CameraCheckConfig {
        // enough that the window renderer's few re-makes at the start weigh little
        frames: 200,
        degradation: vfm_vision::Degradation::WEBCAM,
        ..CameraCheckConfig::default()
    };
    let report = run_camera_check(&config, |_, _, _| {})?;
    let fit_ms = (report.detect_ms - report.wrapper_detect_ms).max(0.0);
    let bench = CameraBench {
        frames: config.frames,
        render_ms: report.render_ms,
        degrade_ms: report.degrade_ms,
        detect_ms: report.wrapper_detect_ms,
        opencv_detect_ms: report.opencv_detect_ms,
        fit_ms,
        total_ms: report.render_ms + report.degrade_ms + report.detect_ms,
        render_cpu_ms: report.render_cpu_ms,
        total_cpu_ms: report.frame_cpu_ms,
        position_error_mean_mm: report.position_error_mm.mean,
    };
    println!(
        "camera frame ({} frames, 640x480, webcam realism): {:.1} ms = render + read-back {:.1}, \
         realism {:.1}, detection {:.1} (OpenCV's own {:.1}), fit {:.1}; CPU time {:.1} ms (render \
         {:.1}, on every thread); position error {:.2} mm mean",
        bench.frames,
        bench.total_ms,
        bench.render_ms,
        bench.degrade_ms,
        bench.detect_ms,
        bench.opencv_detect_ms,
        bench.fit_ms,
        bench.total_cpu_ms,
        bench.render_cpu_ms,
        bench.position_error_mean_mm
    );
    Ok(bench)
}

/// The reduced-order model driving the same disk (the issue asks >= 100x real time), on one core.
#[derive(Debug, Serialize)]
struct ReducedBench {
    simulated_s: f64,
    real_time_factor: f64,
    /// Its real-time factor over MuJoCo's finger scene's, measured in this run.
    vs_mujoco_finger: f64,
}

fn bench_reduced(args: &BenchArgs, mujoco_finger_real_time: f64) -> anyhow::Result<ReducedBench> {
    use vfm_twin::reduced::{ReducedModel, ReducedParams};
    let params =
        ReducedParams::from_model(&vfm_twin::ModelSource::Embedded, vfm_twin::ObjectKind::Disk)?;
    let mut model = ReducedModel::new(
        params,
        vfm_twin::default_grip_n(&vfm_twin::ModelSource::Embedded)?,
        0.0,
    );
    // 20x MuJoCo's duration: it is that much faster, and the disk is not held in a grasp here
    let simulated_s = 20.0 * args.duration_s;
    let steps = model.steps_for(simulated_s);
    let mut best = f64::INFINITY;
    for round in 0..args.repeats.max(1) {
        model.set_erm(200.0, if round % 2 == 0 { Spin::Ccw } else { Spin::Cw });
        let t = Instant::now();
        model.step_n(steps);
        best = best.min(t.elapsed().as_secs_f64());
    }
    let real_time_factor = simulated_s / best;
    Ok(ReducedBench {
        simulated_s,
        real_time_factor,
        vs_mujoco_finger: real_time_factor / mujoco_finger_real_time,
    })
}
