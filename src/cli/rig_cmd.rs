//! `vfm rig init` (a rig file, the marker layout, a printable sheet and an intrinsics template) and
//! `vfm rig check` (a doctor: every part of the real rig, step by step, each with its fix).

use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::{Args, Subcommand};
use serde::Serialize;

use vfm_link::{HomingState, Link, LinkError};
use vfm_twin::camera::{marker_layout, TwinCamera};
use vfm_twin::{ObjectKind, Twin, TwinConfig};
use vfm_vision::{MarkerLayout, ObjectTracker, Observation, VideoSource};

use super::rig_file::{RigFile, RIG_FILE_TEMPLATE};

#[derive(Debug, Subcommand)]
pub enum RigCommand {
    /// Write a commented rig file, the marker layout (from the twin's model), a printable marker
    /// sheet at true scale and an intrinsics template into a folder.
    Init(InitArgs),
    /// Check the real rig (or the virtual finger) part by part: port, firmware, homing, steering,
    /// ERM, camera, intrinsics, markers. Exit code 1 at the first failure later steps depend on.
    Check(CheckArgs),
}

#[derive(Debug, Args)]
pub struct InitArgs {
    /// Folder to write into (created).
    #[arg(long, default_value = "rig")]
    pub out: PathBuf,
    /// The object the rig file names (the layout holds every object's board).
    #[arg(long, default_value = "disk")]
    pub object: String,
    /// The finger's serial port.
    #[arg(long, default_value = "/dev/ttyACM0")]
    pub port: String,
    /// The camera: a device index, a video file, an image sequence or a stream URL.
    #[arg(long, default_value = "0")]
    pub camera: String,
    /// Resolution of the printable sheet (dots per inch).
    #[arg(long, default_value_t = 300.0)]
    pub dpi: f64,
    /// Overwrite an existing rig file.
    #[arg(long)]
    pub force: bool,
}

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The rig file.
    #[arg(long)]
    pub rig: PathBuf,
    /// Check the finger only (no camera, intrinsics or markers).
    #[arg(long)]
    pub skip_camera: bool,
    /// Write every step's result here (JSON).
    #[arg(long)]
    pub json: Option<PathBuf>,
}

pub fn run(command: RigCommand) -> anyhow::Result<()> {
    match command {
        RigCommand::Init(args) => init(args),
        RigCommand::Check(args) => check(args),
    }
}

fn init(args: InitArgs) -> anyhow::Result<()> {
    let object: ObjectKind = args.object.parse()?;
    let rig_path = args.out.join("rig.toml");
    if rig_path.exists() && !args.force {
        anyhow::bail!(
            "{} exists: edit it, or pass --force to write a fresh one",
            rig_path.display()
        );
    }
    let layout = layout_of_all_objects()?;
    // The twin camera's intrinsics: right for the twin's frames (the virtual finger's stream, a
    // `camera-check --save-raw` video), a template for a real webcam.
    let twin = Twin::new(TwinConfig {
        object,
        ..TwinConfig::default()
    })?;
    let mut intrinsics = TwinCamera::new(&twin)?.intrinsics().clone();
    intrinsics.source = "the twin's overhead camera (an ideal pinhole): right for frames the twin \
                         renders; for a real webcam replace it with `vfm calibrate-camera`'s"
        .into();
    let mut sheets = Vec::new();
    for board in &layout.objects {
        let name = format!("markers-{}-{:.0}dpi.png", board.object, args.dpi);
        let png = vfm_vision::sheet::layout_sheet_png(&layout, &board.object, args.dpi)?;
        sheets.push((name, png));
    }
    let camera = match args.camera.parse::<i64>() {
        Ok(index) => index.to_string(),
        Err(_) => format!("{:?}", args.camera),
    };
    let rig_text = RIG_FILE_TEMPLATE
        .replace("{RIG}", &rig_path.display().to_string())
        .replace("{PORT}", &args.port)
        .replace("{CAMERA}", &camera)
        .replace("{OBJECT}", object.file_stem());
    let sheet_name = format!("markers-{}-{:.0}dpi.png", object.file_stem(), args.dpi);
    super::write_json_atomically(&args.out.join("markers.json"), &layout)?;
    intrinsics.save(&args.out.join("intrinsics.json"))?;
    for (name, png) in &sheets {
        super::write_atomically(&args.out.join(name), png)?;
    }
    super::write_atomically(
        &rig_path,
        rig_text
            .replace("markers-sheet.png", &sheet_name)
            .as_bytes(),
    )?;
    for name in ["rig.toml", "markers.json", "intrinsics.json"] {
        println!("{}", args.out.join(name).display());
    }
    println!(
        "{} (one marker sheet per object, {:.0} dpi)",
        args.out.join(&sheet_name).display(),
        args.dpi
    );
    println!(
        "next: set `port` and `camera` in {}, then `vfm rig check --rig {}`",
        rig_path.display(),
        rig_path.display()
    );
    Ok(())
}

/// The twin's marker layout with every object's board (one reference, the same for all).
pub fn layout_of_all_objects() -> anyhow::Result<MarkerLayout> {
    let mut layout: Option<MarkerLayout> = None;
    for object in ObjectKind::ALL {
        let twin = Twin::new(TwinConfig {
            object,
            ..TwinConfig::default()
        })?;
        let one = marker_layout(&twin)?;
        match &mut layout {
            None => layout = Some(one),
            Some(all) => all.objects.extend(one.objects),
        }
    }
    Ok(layout.expect("at least one object"))
}

/// One step of the doctor.
#[derive(Debug, Clone, Serialize)]
struct Step {
    name: String,
    passed: bool,
    detail: String,
    /// What to do when it failed.
    fix: Option<String>,
}

struct Doctor {
    steps: Vec<Step>,
}

impl Doctor {
    fn report(&mut self, name: &str, result: Result<String, (String, String)>) -> bool {
        let step = match result {
            Ok(detail) => Step {
                name: name.into(),
                passed: true,
                detail,
                fix: None,
            },
            Err((detail, fix)) => Step {
                name: name.into(),
                passed: false,
                detail,
                fix: Some(fix),
            },
        };
        println!(
            "{:>2}. [{}] {:<22} {}",
            self.steps.len() + 1,
            if step.passed { "pass" } else { "FAIL" },
            step.name,
            step.detail
        );
        if let Some(fix) = &step.fix {
            println!("              fix: {fix}");
        }
        let passed = step.passed;
        self.steps.push(step);
        passed
    }
}

fn check(args: CheckArgs) -> anyhow::Result<()> {
    let mut doctor = Doctor { steps: Vec::new() };
    let outcome = run_checks(&args, &mut doctor);
    if let Some(path) = &args.json {
        super::write_json_atomically(path, &doctor.steps)?;
    }
    let failed = doctor.steps.iter().filter(|s| !s.passed).count();
    match outcome {
        Err(stopped_at) => anyhow::bail!(
            "rig check stopped at step {stopped_at}: the steps after it need it (fix it and re-run)"
        ),
        Ok(()) if failed > 0 => anyhow::bail!("rig check: {failed} step(s) failed"),
        Ok(()) => {
            println!("rig check: all {} steps passed", doctor.steps.len());
            Ok(())
        }
    }
}

/// Runs the steps in order; `Err(step number)` where a failure stops the rest.
fn run_checks(args: &CheckArgs, doctor: &mut Doctor) -> Result<(), usize> {
    let stop = |doctor: &Doctor| Err(doctor.steps.len());
    let file = match RigFile::load_with(&args.rig, true, !args.skip_camera) {
        Ok(file) => {
            doctor.report(
                "rig file",
                Ok(format!(
                    "{} (markers {}): object {}, grip {} N, inclination {}°",
                    file.path.display(),
                    file.markers_path.display(),
                    file.object,
                    file.grip_n,
                    file.inclination_deg
                )),
            );
            file
        }
        Err(e) => {
            doctor.report(
                "rig file",
                Err((e.to_string(), "fix the fields listed above".into())),
            );
            return stop(doctor);
        }
    };
    let Some(mut link) = check_port(doctor, &file.port) else {
        return stop(doctor);
    };
    if !check_firmware(doctor, &mut link) || !check_homing(doctor, &mut link) {
        let _ = link.stop();
        return stop(doctor);
    }
    check_steering(doctor, &mut link);
    check_erm(doctor, &mut link);
    let _ = link.stop();
    let _ = link.set_steering_angle_deg(0.0);
    drop(link);
    if args.skip_camera {
        return Ok(());
    }
    let Some(mut source) = check_camera(doctor, &file) else {
        return stop(doctor);
    };
    if !check_intrinsics(doctor, &file) {
        return stop(doctor);
    }
    check_markers(doctor, &file, &mut source);
    Ok(())
}

fn check_port(doctor: &mut Doctor, port: &str) -> Option<Link> {
    match vfm_hw::open_unshared(port) {
        Ok(link) => {
            doctor.report("port found and free", Ok(format!("{port} opened")));
            Some(link)
        }
        Err(explained) => {
            doctor.report(
                "port found and free",
                Err((
                    explained,
                    "plug in the Nucleo, close other programs on the port, or start \
                     `vfm virtual-finger`"
                        .into(),
                )),
            );
            None
        }
    }
}

fn check_firmware(doctor: &mut Doctor, link: &mut Link) -> bool {
    let t0 = Instant::now();
    let ping = link.ping();
    let ok = match &ping {
        Ok(info) => doctor.report(
            "ping",
            Ok(format!(
                "answered in {:.1} ms",
                t0.elapsed().as_secs_f64() * 1e3
            )),
        ) && doctor.report(
            "protocol and firmware",
            Ok(format!(
                "protocol v{} (host v{}), firmware {}.{}.{}",
                info.protocol_version,
                vfm_link::PROTOCOL_VERSION,
                info.firmware_version.major,
                info.firmware_version.minor,
                info.firmware_version.patch
            )),
        ),
        Err(e @ LinkError::VersionMismatch { .. }) => {
            doctor.report("ping", Ok("the finger answers".into()));
            doctor.report(
                "protocol and firmware",
                Err((e.to_string(), "flash the firmware built from this checkout (docs/firmware.md)".into())),
            )
        }
        Err(e) => doctor.report(
            "ping",
            Err((
                e.to_string(),
                "is the Nucleo running the VFM firmware at 115200 baud? press its reset button and retry".into(),
            )),
        ),
    };
    if ok {
        // A host-silence fault left by an earlier host: clear it (the ERM is off), as connecting
        // does.
        if let Ok(t) = link.read_telemetry() {
            if t.faults.host_silence {
                let _ = link.clear_fault();
            }
        }
    }
    ok
}

fn check_homing(doctor: &mut Doctor, link: &mut Link) -> bool {
    let t0 = Instant::now();
    let result = link
        .home()
        .and_then(|_generation| link.wait_homed(Duration::from_secs(10)));
    match result {
        Ok(t) if t.homing == HomingState::Homed => doctor.report(
            "homing",
            Ok(format!(
                "homed on the optical switch in {:.2} s",
                t0.elapsed().as_secs_f64()
            )),
        ),
        Ok(t) => doctor.report(
            "homing",
            Err((format!("state {:?}", t.homing), "check the optical switch's cable and flag".into())),
        ),
        Err(e) => doctor.report(
            "homing",
            Err((
                e.to_string(),
                "the shaft did not reach the optical switch: check the switch, its flag and the steering motor's power".into(),
            )),
        ),
    }
}

/// Steering: each angle within this of its command after the settle time (deg).
const STEER_TOLERANCE_DEG: f64 = 2.0;
const STEER_ANGLES_DEG: [f32; 4] = [-120.0, -30.0, 60.0, 150.0];

fn check_steering(doctor: &mut Doctor, link: &mut Link) -> bool {
    let mut errors = Vec::new();
    for target in STEER_ANGLES_DEG {
        if let Err(e) = link.set_steering_angle_deg(target) {
            return doctor.report(
                "steering",
                Err((
                    format!("to {target}°: {e}"),
                    "re-run; if it persists, home again (power-cycle the finger)".into(),
                )),
            );
        }
        // Settled: within tolerance, or 2 s passed.
        let t0 = Instant::now();
        let mut error = f64::NAN;
        while t0.elapsed() < Duration::from_secs(2) {
            match link.read_telemetry() {
                Ok(t) => {
                    error = f64::from(t.steering_angle_deg - target);
                    if error.abs() < 0.5 * STEER_TOLERANCE_DEG {
                        break;
                    }
                }
                Err(e) => {
                    return doctor.report(
                        "steering",
                        Err((format!("telemetry: {e}"), "check the USB cable".into())),
                    )
                }
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        errors.push((target, error));
    }
    let detail = errors
        .iter()
        .map(|(t, e)| format!("{t:.0}°: {e:+.2}°"))
        .collect::<Vec<_>>()
        .join(", ");
    if errors.iter().all(|(_, e)| e.abs() <= STEER_TOLERANCE_DEG) {
        doctor.report("steering", Ok(format!("error per angle {detail}")))
    } else {
        doctor.report(
            "steering",
            Err((
                format!("error per angle {detail} (more than {STEER_TOLERANCE_DEG}°)"),
                "check the steering motor's coupling and the PI gains (docs/firmware.md)".into(),
            )),
        )
    }
}

fn check_erm(doctor: &mut Doctor, link: &mut Link) -> bool {
    let mut seen = Vec::new();
    for spin in [vfm_link::Spin::Forward, vfm_link::Spin::Reverse] {
        let pulse = link
            .set_erm(200, spin)
            .and_then(|()| {
                std::thread::sleep(Duration::from_millis(150));
                link.read_telemetry()
            })
            .and_then(|t| link.stop().map(|()| t));
        match pulse {
            Ok(t) => seen.push((spin, t.erm_frequency_hz, t.erm_spin, t.erm_duty)),
            Err(e) => {
                let _ = link.stop();
                return doctor.report(
                    "ERM pulse each way",
                    Err((e.to_string(), "check the ERM's driver and power".into())),
                );
            }
        }
    }
    let detail = seen
        .iter()
        .map(|(spin, hz, got, duty)| format!("{spin:?}: {hz} Hz {got:?}, duty {duty:.2}"))
        .collect::<Vec<_>>()
        .join("; ");
    let ok = seen
        .iter()
        .all(|(spin, hz, got, duty)| *hz == 200 && got == spin && *duty > 0.0);
    if ok {
        doctor.report(
            "ERM pulse each way",
            Ok(format!("150 ms at 200 Hz: {detail}")),
        )
    } else {
        doctor.report(
            "ERM pulse each way",
            Err((
                detail,
                "the telemetry does not echo the command: check the firmware build".into(),
            )),
        )
    }
}

fn check_camera(doctor: &mut Doctor, file: &RigFile) -> Option<VideoSource> {
    let (w, h) = file.camera_size_px;
    let opened = VideoSource::open(file.camera.clone(), Some((w, h)), Some(file.frame_hz));
    let mut source = match opened {
        Ok(s) => s,
        Err(e) => {
            doctor.report(
                "camera opens",
                Err((
                    e.to_string(),
                    "check `camera` in the rig file (`ls /dev/video*` lists webcams)".into(),
                )),
            );
            return None;
        }
    };
    let mut stamps = Vec::new();
    let mut size = None;
    let t0 = Instant::now();
    while stamps.len() < 10 && t0.elapsed() < Duration::from_secs(5) {
        match source.next_frame() {
            Ok(Some((frame, stamp))) => {
                size = Some((frame.width, frame.height));
                stamps.push(stamp);
            }
            Ok(None) => break,
            Err(e) => {
                doctor.report(
                    "camera opens",
                    Err((e.to_string(), "check the camera's cable or the file".into())),
                );
                return None;
            }
        }
    }
    let Some((fw, fh)) = size else {
        doctor.report(
            "camera opens",
            Err((
                "opened, but gave no frame within 5 s".into(),
                "check the camera (another program may hold it)".into(),
            )),
        );
        return None;
    };
    let rate = (stamps.len() > 2)
        .then(|| (stamps.len() - 1) as f64 / (stamps[stamps.len() - 1] - stamps[0]))
        .filter(|r| r.is_finite() && *r > 0.0);
    let rate_text = rate.map_or("rate not measurable (an image sequence)".into(), |r| {
        format!("{r:.1} fps (asked {:.0})", file.frame_hz)
    });
    if (fw, fh) != (w, h) {
        doctor.report(
            "camera opens",
            Err((
                format!("gives {fw}x{fh} px, asked {w}x{h}; {rate_text}"),
                "set camera_width_px / camera_height_px to a size the camera supports".into(),
            )),
        );
        return None;
    }
    let slow = rate.is_some_and(|r| r < 0.8 * file.frame_hz);
    let detail = format!("{fw}x{fh} px, {rate_text}");
    // Re-open so the marker step starts from the first frame of a file.
    let source = VideoSource::open(file.camera.clone(), Some((w, h)), Some(file.frame_hz)).ok()?;
    // A slow camera fails the step, but the marker steps can still run on its frames.
    if slow {
        doctor.report(
            "camera opens",
            Err((detail, "lower frame_hz to what the camera delivers (`vfm virtual-finger` prints its rate), or light the scene better (auto-exposure slows webcams)".into())),
        );
    } else {
        doctor.report("camera opens", Ok(detail));
    }
    Some(source)
}

fn check_intrinsics(doctor: &mut Doctor, file: &RigFile) -> bool {
    let i = &file.intrinsics;
    doctor.report(
        "intrinsics",
        Ok(format!(
            "{}: {}x{} px, fx {:.1} fy {:.1} px{}",
            file.intrinsics_path.display(),
            i.width,
            i.height,
            i.fx,
            i.fy,
            i.rms_reprojection_px
                .map(|r| format!(", calibration RMS {r:.2} px"))
                .unwrap_or_default()
        )),
    )
}

fn check_markers(doctor: &mut Doctor, file: &RigFile, source: &mut VideoSource) -> bool {
    let tracker = ObjectTracker::new(
        file.intrinsics.clone(),
        &file.layout,
        &file.object,
        Default::default(),
    );
    let mut tracker = match tracker {
        Ok(t) => t,
        Err(e) => {
            return doctor.report(
                "markers",
                Err((e.to_string(), "check the markers file".into())),
            )
        }
    };
    let detector = match vfm_vision::MarkerDetector::new(Default::default()) {
        Ok(d) => d,
        Err(e) => {
            return doctor.report(
                "markers",
                Err((e.to_string(), "an OpenCV problem: check its install".into())),
            )
        }
    };
    let board_ids: Vec<i32> = file
        .layout
        .object(&file.object)
        .map(|b| b.markers.iter().map(|m| m.id).collect())
        .unwrap_or_default();
    let (mut frames, mut reference_seen, mut tracked) = (0, 0, 0);
    let mut seen_ids = std::collections::BTreeSet::new();
    let (mut residuals, mut reprojections, mut tilts) = (Vec::new(), Vec::new(), Vec::new());
    let mut last_reason = None;
    while frames < 30 {
        let Ok(Some((frame, stamp))) = source.next_frame() else {
            break;
        };
        frames += 1;
        if let Ok(Some(view)) =
            vfm_vision::checks::reference_view(&detector, &frame, &file.intrinsics, &file.layout)
        {
            reference_seen += 1;
            reprojections.push(view.reprojection_px);
        }
        match tracker.observe(&frame, stamp) {
            Ok(Observation::Tracked(t)) => {
                tracked += 1;
                residuals.push(t.residual_mm);
            }
            Ok(Observation::NotTracked { reason, .. }) => last_reason = Some(reason),
            Err(e) => {
                last_reason = Some(vfm_core::NotTracked::CameraFailed {
                    detail: e.to_string(),
                })
            }
        }
        for d in tracker.last_detections() {
            if board_ids.contains(&d.id) {
                seen_ids.insert(d.id);
            }
        }
        if let Some(board) = file.layout.object(&file.object) {
            if let Ok(Some(n)) = vfm_vision::checks::board_plane_normal(
                tracker.last_detections(),
                board,
                &file.intrinsics,
            ) {
                tilts.push(n);
            }
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let reference = if reference_seen > 0 {
        doctor.report(
            "reference marker",
            Ok(format!(
                "id {} in {reference_seen}/{frames} frames, reprojection {:.2} px",
                file.layout.reference.id,
                mean(&reprojections)
            )),
        )
    } else {
        doctor.report(
            "reference marker",
            Err((
                format!("id {} not seen in {frames} frames", file.layout.reference.id),
                "the passive finger's flag must face the camera, in focus and lit (print it from the markers sheet)".into(),
            )),
        )
    };
    let object = if tracked > 0 {
        doctor.report(
            "object markers",
            Ok(format!(
                "{} tracked in {tracked}/{frames} frames, ids {:?} seen, plane residual {:.3} mm",
                file.object,
                seen_ids,
                mean(&residuals)
            )),
        )
    } else {
        doctor.report(
            "object markers",
            Err((
                format!(
                    "{} not tracked in {frames} frames (ids seen {:?}; last reason {:?})",
                    file.object, seen_ids, last_reason
                ),
                format!("stick the object's markers (ids {board_ids:?}) as markers.json places them, facing the camera"),
            )),
        )
    };
    let inclination = if tilts.is_empty() {
        true
    } else {
        let measured = vfm_vision::checks::tilt_deg(&tilts);
        let detail = format!(
            "the camera sees the object plane at {measured:.1}° ± {:.1}° (mean normal of {} frames), the rig file says {}°",
            super::rig_args::INCLINATION_RESOLUTION_DEG,
            tilts.len(),
            file.inclination_deg
        );
        if !super::rig_args::inclination_disagrees(measured, file.inclination_deg) {
            doctor.report("inclination", Ok(detail))
        } else {
            doctor.report(
                "inclination",
                Err((
                    detail,
                    "set inclination_deg to what the arm holds (or level the arm)".into(),
                )),
            )
        }
    };
    reference && object && inclination
}
