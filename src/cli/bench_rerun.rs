//! `vfm bench --rerun`: what Rerun logging costs a twin run. Full-scene drift runs alternate
//! without and with logging (30 Hz 640x480 synthetic images, 1 kHz scalars, the twin's default
//! rates otherwise, to a temporary `.rrd`); the ratio of the fastest of each is reported, measured
//! in one run.

use std::time::Instant;

use anyhow::Context;
use serde::Serialize;

use vfm_core::Spin;
use vfm_experiments::drift::{run_drift_observed, DriftObserver, DriftRun, DriftSummary};
use vfm_experiments::{TwinLogRates, TwinLogger};
use vfm_log::{CameraView, Clock, Decimator, Layout, MarkerDetection, Pose3, Recorder, RerunFlags};
use vfm_twin::{Twin, TwinConfig};

use super::bench::BenchArgs;

const IMAGE_HZ: f64 = 30.0;
const SCALAR_HZ: f64 = 1000.0;
const WIDTH: u32 = 640;
const HEIGHT: u32 = 480;

#[derive(Debug, Serialize)]
struct RerunBench {
    sim_time_s: f64,
    /// Wall time of the drift phase (after gripping, to the flushed end), fastest of the repeats
    /// (s).
    plain_wall_s: f64,
    logged_wall_s: f64,
    /// Logged over plain, minus one (0.05 = 5 % slower).
    overhead: f64,
    /// The same without the images: the cost of the twin's own streams (bodies, poses, control, 1
    /// kHz scalars).
    logged_no_images_wall_s: f64,
    overhead_no_images: f64,
    /// CPU time of the whole process (all threads, Rerun's included) over the same phase, fastest
    /// repeat (s).
    plain_cpu_s: f64,
    logged_cpu_s: f64,
    cpu_overhead: f64,
    /// CPU time of the simulating thread alone (s): the cost on the twin loop's critical path; the
    /// rest of `logged_cpu_s` ran on Rerun's own threads (batcher, encoder, file writer).
    plain_thread_cpu_s: f64,
    logged_thread_cpu_s: f64,
    thread_cpu_overhead: f64,
    rrd_bytes: u64,
    images: usize,
}

/// Times the drift phase and, when logging, adds the synthetic camera stream.
struct Bench<'a> {
    logger: Option<TwinLogger<'a>>,
    with_images: bool,
    camera: Decimator,
    image: Vec<u8>,
    images: usize,
    frame: i64,
    started: Option<(Instant, f64, f64)>,
    elapsed_s: f64,
    cpu_s: f64,
    thread_cpu_s: f64,
}

/// CPU time (user + system, all threads) of this process so far (s), from `/proc/self/stat`; 0
/// where unavailable.
fn process_cpu_s() -> f64 {
    cpu_s_from("/proc/self/stat")
}

/// CPU time of the calling thread so far (s).
fn thread_cpu_s() -> f64 {
    cpu_s_from("/proc/thread-self/stat")
}

fn cpu_s_from(path: &str) -> f64 {
    let Ok(stat) = std::fs::read_to_string(path) else {
        return 0.0;
    };
    // The command name may hold spaces: split after its closing parenthesis.
    let Some(rest) = stat.rsplit_once(')').map(|(_, r)| r) else {
        return 0.0;
    };
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| {
        fields
            .get(i)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    // utime and stime are fields 14 and 15 of the line: 12 and 13 after the name (index 11 and 12
    // here).
    (ticks(11) + ticks(12)) / CLOCK_TICKS_PER_S
}

/// Linux's USER_HZ, 100 on every mainstream architecture.
const CLOCK_TICKS_PER_S: f64 = 100.0;

impl DriftObserver for Bench<'_> {
    fn on_start(&mut self, twin: &Twin, run: &DriftRun) {
        self.started = Some((Instant::now(), process_cpu_s(), thread_cpu_s()));
        if let Some(logger) = &mut self.logger {
            logger.on_start(twin, run);
        }
    }
    fn wants_every_step(&self) -> bool {
        self.logger.as_ref().is_some_and(|l| l.wants_every_step())
    }
    fn on_step(&mut self, twin: &Twin) {
        if let Some(logger) = &mut self.logger {
            logger.on_step(twin);
        }
    }
    fn on_sample(&mut self, twin: &Twin) {
        let Some(logger) = &mut self.logger else {
            return;
        };
        logger.on_sample(twin);
        let t = twin.sim_time_s();
        if self.with_images && self.camera.due(t) {
            // A moving pattern, so no two frames are equal (nothing gets cheaper by repetition).
            let shift = self.frame as usize * 7;
            for (i, px) in self.image.chunks_exact_mut(3).enumerate() {
                let (x, y) = (i % WIDTH as usize, i / WIDTH as usize);
                px[0] = ((x + shift) & 0xff) as u8;
                px[1] = ((y + shift) & 0xff) as u8;
                px[2] = ((x ^ y) & 0xff) as u8;
            }
            let detections = [MarkerDetection {
                id: 7,
                corners_px: [
                    [300.0, 200.0],
                    [340.0, 200.0],
                    [340.0, 240.0],
                    [300.0, 240.0],
                ],
            }];
            let recorder = logger.recorder();
            recorder.set_time(t, self.frame);
            recorder.log_camera(&CameraView {
                width: WIDTH,
                height: HEIGHT,
                rgb8: Some(&self.image),
                fx: 600.0,
                fy: 600.0,
                cx: 320.0,
                cy: 240.0,
                detections: &detections,
                pose_world: Some(Pose3::IDENTITY),
            });
            self.frame += 1;
            self.images += 1;
        }
    }
    fn on_end(&mut self, twin: &Twin, summary: &DriftSummary) {
        if let Some(logger) = &mut self.logger {
            logger.on_end(twin, summary); // flushes
        }
        if let Some((wall, cpu, thread)) = self.started {
            self.elapsed_s = wall.elapsed().as_secs_f64();
            self.cpu_s = process_cpu_s() - cpu;
            self.thread_cpu_s = thread_cpu_s() - thread;
        }
    }
}

fn one_run(
    duration_s: f64,
    save: Option<&std::path::Path>,
    with_images: bool,
) -> anyhow::Result<RunTimes> {
    // 150 Hz (~4 mm/s) from 10 mm behind O keeps the disk in the grasp for runs of several seconds;
    // what logging costs does not depend on the speed.
    let run = DriftRun {
        freq_hz: 150.0,
        spin: Spin::Ccw,
        steer_rad: 0.0,
        duration_s,
        sample_hz: SCALAR_HZ,
    };
    let mut recorder = match save {
        Some(path) => Recorder::from_flags(
            &RerunFlags::parse_from(["--save".as_ref(), path.as_os_str()])?,
            Clock::Sim,
            Layout::run_loop(true, false),
        )?,
        None => Recorder::disabled(),
    };
    let rates = TwinLogRates {
        signals_hz: SCALAR_HZ,
        ..TwinLogRates::default()
    };
    let logger = if save.is_some() {
        Some(TwinLogger::new(&mut recorder, rates)?)
    } else {
        None
    };
    let mut bench = Bench {
        logger,
        with_images,
        camera: Decimator::new(IMAGE_HZ),
        image: vec![0; (WIDTH * HEIGHT * 3) as usize],
        images: 0,
        frame: 0,
        started: None,
        elapsed_s: 0.0,
        cpu_s: 0.0,
        thread_cpu_s: 0.0,
    };
    let config = TwinConfig {
        object_start_m: [-0.010, 0.0],
        ..TwinConfig::default()
    };
    run_drift_observed(config, run, |_| {}, &mut bench)?;
    Ok(RunTimes {
        wall_s: bench.elapsed_s,
        cpu_s: bench.cpu_s,
        thread_cpu_s: bench.thread_cpu_s,
        images: bench.images,
    })
}

struct RunTimes {
    wall_s: f64,
    cpu_s: f64,
    thread_cpu_s: f64,
    images: usize,
}

pub fn run(args: &BenchArgs) -> anyhow::Result<()> {
    let dir = std::env::temp_dir().join(format!("vfm-bench-rerun-{}", std::process::id()));
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let rrd = dir.join("bench.rrd");
    let (mut plain, mut logged, mut no_images, mut images, mut rrd_bytes) =
        (f64::INFINITY, f64::INFINITY, f64::INFINITY, 0, 0);
    let (mut plain_cpu, mut logged_cpu, mut plain_thread, mut logged_thread) =
        (f64::INFINITY, f64::INFINITY, f64::INFINITY, f64::INFINITY);
    // Interleaved, fastest of each: the least disturbed by whatever else runs on the machine.
    for _ in 0..args.repeats.max(1) {
        let run = one_run(args.duration_s, None, false)?;
        (plain, plain_cpu, plain_thread) = (
            plain.min(run.wall_s),
            plain_cpu.min(run.cpu_s),
            plain_thread.min(run.thread_cpu_s),
        );
        no_images = no_images.min(one_run(args.duration_s, Some(&rrd), false)?.wall_s);
        let run = one_run(args.duration_s, Some(&rrd), true)?;
        (logged, logged_cpu, logged_thread) = (
            logged.min(run.wall_s),
            logged_cpu.min(run.cpu_s),
            logged_thread.min(run.thread_cpu_s),
        );
        images = run.images;
        rrd_bytes = std::fs::metadata(&rrd).map(|m| m.len()).unwrap_or(0);
    }
    std::fs::remove_dir_all(&dir).ok();
    let result = RerunBench {
        sim_time_s: args.duration_s,
        plain_wall_s: plain,
        logged_wall_s: logged,
        overhead: logged / plain - 1.0,
        logged_no_images_wall_s: no_images,
        overhead_no_images: no_images / plain - 1.0,
        plain_cpu_s: plain_cpu,
        logged_cpu_s: logged_cpu,
        cpu_overhead: logged_cpu / plain_cpu - 1.0,
        plain_thread_cpu_s: plain_thread,
        logged_thread_cpu_s: logged_thread,
        thread_cpu_overhead: logged_thread / plain_thread - 1.0,
        rrd_bytes,
        images,
    };
    println!(
        "full scene, {:.2} s simulated: {:.3} s wall without logging, {:.3} s with ({} images 640x480 at 30 Hz, scalars at 1 kHz, \
         bodies at 30 Hz, poses at 100 Hz; {:.1} MB .rrd): overhead {:+.1} % ({:+.1} % without the images); CPU time {:.2} s vs {:.2} s: {:+.1} % (simulating thread {:.2} s vs {:.2} s: {:+.1} %)",
        result.sim_time_s,
        result.plain_wall_s,
        result.logged_wall_s,
        result.images,
        result.rrd_bytes as f64 / 1e6,
        result.overhead * 100.0,
        result.overhead_no_images * 100.0,
        result.logged_cpu_s,
        result.plain_cpu_s,
        result.cpu_overhead * 100.0,
        result.logged_thread_cpu_s,
        result.plain_thread_cpu_s,
        result.thread_cpu_overhead * 100.0
    );
    if let Some(path) = &args.json {
        super::write_json_atomically(path, &result)?;
    }
    Ok(())
}
