//! Flags shared by every command that drives a rig, and building the rig they describe.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use clap::{Args, ValueEnum};

use vfm_core::Spin;
use vfm_core::{RunSettings, SafeRig};
use vfm_hw::{HardwareRig, SerialFinger, VirtualFingerRig};
use vfm_twin::reduced::{ReducedModel, ReducedParams};
use vfm_twin::{Grip, ObjectKind, SceneKind, Twin, TwinConfig};
use vfm_twin::{PoseMode, ReducedRig, TwinRig};
use vfm_vision::WebcamPoses;

use super::rig_file::RigFile;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RigKind {
    /// The MuJoCo twin.
    Twin,
    /// The real finger on a serial port (with the webcam for poses).
    Hardware,
    /// The real serial path against the firmware logic on a pty, the twin as the world.
    VirtualFinger,
}

/// Which physics the twin rig runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PhysicsModel {
    /// The MuJoCo twin (the reference).
    Mujoco,
    /// The reduced-order model: same protocols, >100x faster; exact Coulomb friction, the object's
    /// yaw included.
    Reduced,
}

/// The rig flags as typed; [`RigArgs`] is what they resolve to (read once, checked once).
#[derive(Debug, Clone, Args)]
pub struct RigFlags {
    /// Physics of the twin rig.
    #[arg(long, value_enum, default_value_t = PhysicsModel::Mujoco)]
    pub model: PhysicsModel,
    /// Which rig to drive: `twin`, `virtual-finger` (the serial path against the firmware logic on
    /// a pty, the twin as the world) or a rig file (`rig/rig.toml`: the real finger and webcam;
    /// `vfm rig init` writes one).
    #[arg(
        long,
        default_value = "twin",
        value_name = "twin|virtual-finger|FILE.toml"
    )]
    pub rig: String,
    /// Pose source of the twin: `camera` = rendered frames through the ArUco tracker (as on the
    /// rig), `truth` = MuJoCo's ground truth at the frame times (separates control from vision
    /// error).
    #[arg(long, value_enum, default_value_t = PoseMode::Camera)]
    pub pose: PoseMode,
    /// Realism of the twin's camera frames (`webcam`: noise, blur, exposure and JPEG like a
    /// webcam's) [default: webcam; clean for `vfm experiment frequency|inclination|objects`, whose
    /// velocity estimate the webcam frames' jitter would swamp, see docs/user-guide.md, "Camera in
    /// the loop"].
    #[arg(long, value_enum)]
    pub realism: Option<super::camera_check::Realism>,
    /// The grasped object [default: the rig file's, else disk].
    #[arg(long)]
    pub object: Option<String>,
    /// Twin scene.
    #[arg(long, value_enum, default_value_t = SceneKind::Full)]
    pub scene: SceneKind,
    /// Grip preload f_b (N) [default: the rig file's, else the parameter file's
    /// mechanism.grip_preload_n, 0.5 N shipped].
    #[arg(long)]
    pub grip_n: Option<f64>,
    /// Gripper inclination (deg): set through the arm on the twin; the rig file's on hardware
    /// [default: 0].
    #[arg(long, allow_negative_numbers = true)]
    pub inclination_deg: Option<f64>,
    /// ERM frequency while driving (Hz).
    #[arg(long, default_value_t = RigArgs::DEFAULT_FREQ_HZ)]
    pub freq_hz: f64,
    #[arg(long, value_enum, default_value_t = Spin::Ccw)]
    pub spin: Spin,
    /// Pulse the ERM: drive it for this fraction of every `--pulse-period-ms` and let it coast the
    /// rest (0 < d ≤ 1; 1 = continuous). The serial finger carries it (protocol v3) and the MuJoCo
    /// twin simulates it; the reduced model cannot.
    #[arg(long, default_value_t = 1.0)]
    pub duty_cycle: f64,
    /// The ERM's pulse period with `--duty-cycle` below 1 (ms, 10..1000).
    #[arg(long, default_value_t = 100.0)]
    pub pulse_period_ms: f64,
    /// Initial COM position in frame O (mm), twin only.
    #[arg(long, num_args = 2, value_names = ["X", "Y"], default_values_t = [0.0, 0.0], allow_negative_numbers = true)]
    pub start_mm: Vec<f64>,
    /// The controlled point, in the object's frame (mm): the thesis drives a marker, not the COM
    /// [default: the rig file's, else 0 0].
    #[arg(long, num_args = 2, value_names = ["X", "Y"], allow_negative_numbers = true)]
    pub point_mm: Option<Vec<f64>>,
    /// Camera frame rate (Hz): the control loop runs at it [default: the rig file's, else 30].
    #[arg(long)]
    pub frame_hz: Option<f64>,
    /// Give up after this long (s; wall time on hardware, simulated time on the twin).
    #[arg(long, default_value_t = 30.0)]
    pub timeout_s: f64,
    /// The ERM waits until the shaft is this close to the commanded θ (deg; 180 = never waits).
    #[arg(long, default_value_t = vfm_core::DEFAULT_ERM_STEER_TOLERANCE_DEG)]
    pub erm_steer_tolerance_deg: f64,
    /// Seed of the twin camera's sensor noise (repeated runs differ by it).
    #[arg(long, default_value_t = 1)]
    pub camera_seed: u64,
    /// With `--pose truth`: Gaussian noise on each frame's pose, σ per axis (mm) and on the yaw
    /// (deg), seeded by `--camera-seed`: a tracker's error without rendering (the thesis' ArUco:
    /// ~1.5 mm and 1°).
    #[arg(long, default_value_t = 0.0)]
    pub pose_noise_mm: f64,
    #[arg(long, default_value_t = 0.0)]
    pub pose_noise_deg: f64,
    /// The twin camera delivers each frame this many frames after it took it [default: 1 with
    /// webcam realism (a 30 Hz USB webcam's exposure, transfer and tracking take at least a
    /// frame), 0 with clean frames]. Each record's `pose_latency_ms` shows it.
    #[arg(long)]
    pub camera_latency_frames: Option<usize>,
    /// The full scene's arm: `fixed` = its bodies welded at the inclined pose, as the arm holds
    /// still while the finger works (a step takes 40 % less time); `servoed` = the Gen3's joints
    /// on their position servos (the disk drifts 0.7 % slower at 200 Hz, 3 % at 150 Hz; see
    /// docs/user-guide.md) [default: fixed; servoed with --view, which tilts the arm live].
    #[arg(long, value_enum)]
    pub arm: Option<vfm_twin::ArmMode>,
    /// The MuJoCo twin's pad contact: `mujoco` = MuJoCo's soft friction cone, as the MJCF ships
    /// it (what plain MuJoCo steps; the pad lifts off on part of its sliding steps, an artefact);
    /// `exact` = MuJoCo's contact for the normal force and the same friction applied exactly, one
    /// Coulomb impulse per step (the pad stays on, as thesis eq. 4.3 says; docs/reduced-model.md)
    /// [default: mujoco].
    #[arg(long, value_enum)]
    pub pad_contact: Option<vfm_twin::PadContact>,
    /// Twin parameter file to use instead of the embedded models/vfm/params.json (the calibrated
    /// set), e.g. `vfm calibrate`'s, or `uncalibrated` for the set before calibration.
    #[arg(long)]
    pub params: Option<std::path::PathBuf>,
}

/// The rig a command drives, resolved from [`RigFlags`] once: the rig file read and checked, the
/// parameter file read, defaults filled in. Commands and experiments pass this, never argv.
#[derive(Debug, Clone)]
pub struct RigArgs {
    pub model: PhysicsModel,
    pub rig: RigKind,
    /// The real rig's file (with `rig == Hardware`).
    pub hardware: Option<Box<RigFile>>,
    pub pose: PoseMode,
    pub realism: Option<super::camera_check::Realism>,
    pub object: String,
    pub scene: SceneKind,
    pub grip_n: Option<f64>,
    pub inclination_deg: f64,
    pub freq_hz: f64,
    pub spin: Spin,
    /// The ERM's duty cycle and pulse period (`--duty-cycle`, `--pulse-period-ms`).
    pub duty_cycle: f64,
    pub pulse_period_ms: f64,
    pub start_mm: Vec<f64>,
    pub point_mm: Vec<f64>,
    pub frame_hz: f64,
    pub timeout_s: f64,
    pub erm_steer_tolerance_deg: f64,
    pub camera_seed: u64,
    pub camera_latency_frames: Option<usize>,
    /// Noise on ground-truth poses (`--pose-noise-mm`, `--pose-noise-deg`).
    pub pose_noise_mm: f64,
    pub pose_noise_deg: f64,
    /// How the full scene's arm holds the inclination (`--arm`; `None`: welded, unless a live
    /// viewer asks for the servos).
    pub arm: Option<vfm_twin::ArmMode>,
    /// The MuJoCo twin's pad contact (`--pad-contact`).
    pub pad_contact: vfm_twin::PadContact,
    /// Where `--params` was read from (for records); its text is in `models`.
    pub params: Option<std::path::PathBuf>,
    /// The model files and the parameter file in force.
    pub models: vfm_twin::ModelSource,
    /// Where a run of an experiment on these flags is recorded (one part of the command's Rerun
    /// flags: `RerunFlags::part`); `None`: not recorded.
    pub recording: Option<vfm_log::RerunFlags>,
}

impl Default for RigArgs {
    /// The twin with the embedded model, every flag at its default.
    fn default() -> Self {
        Self {
            model: PhysicsModel::Mujoco,
            rig: RigKind::Twin,
            hardware: None,
            pose: PoseMode::Camera,
            realism: None,
            object: Self::DEFAULT_OBJECT.into(),
            scene: SceneKind::Full,
            grip_n: None,
            inclination_deg: 0.0,
            freq_hz: Self::DEFAULT_FREQ_HZ,
            spin: Spin::Ccw,
            duty_cycle: 1.0,
            pulse_period_ms: 100.0,
            start_mm: vec![0.0, 0.0],
            point_mm: vec![0.0, 0.0],
            frame_hz: 30.0,
            timeout_s: 30.0,
            erm_steer_tolerance_deg: vfm_core::DEFAULT_ERM_STEER_TOLERANCE_DEG,
            camera_seed: 1,
            camera_latency_frames: None,
            pose_noise_mm: 0.0,
            pose_noise_deg: 0.0,
            arm: None,
            pad_contact: vfm_twin::PadContact::Mujoco,
            params: None,
            models: vfm_twin::ModelSource::Embedded,
            recording: None,
        }
    }
}

impl RigFlags {
    /// Reads the rig file and the parameter file, and fills in the defaults.
    pub fn resolve(&self) -> anyhow::Result<RigArgs> {
        let (rig, hardware) = match self.rig.as_str() {
            "twin" => (RigKind::Twin, None),
            "virtual-finger" => (RigKind::VirtualFinger, None),
            "hardware" => anyhow::bail!(
                "--rig hardware is now a rig file: `--rig rig/rig.toml` names the port, camera, \
                 intrinsics and markers (`vfm rig init --out rig/` writes one)"
            ),
            path => {
                let path = std::path::Path::new(path);
                if !path.exists() && path.extension().is_none_or(|e| e != "toml") {
                    anyhow::bail!(
                        "unknown rig `{}`: use twin, virtual-finger or a rig file (FILE.toml, \
                         `vfm rig init` writes one)",
                        self.rig
                    );
                }
                (RigKind::Hardware, Some(Box::new(RigFile::load(path)?)))
            }
        };
        check_erm_hz("--freq-hz", self.freq_hz, false)?;
        let file = hardware.as_deref();
        let models = model_source(None, self.params.as_deref())?;
        let point_mm = match (&self.point_mm, file) {
            (Some(p), _) => p.clone(),
            (None, Some(f)) => f.point_mm.to_vec(),
            (None, None) => vec![0.0, 0.0],
        };
        Ok(RigArgs {
            model: self.model,
            rig,
            pose: self.pose,
            realism: self.realism,
            object: self
                .object
                .clone()
                .or_else(|| file.map(|f| f.object.clone()))
                .unwrap_or_else(|| RigArgs::DEFAULT_OBJECT.into()),
            scene: self.scene,
            grip_n: self.grip_n.or(file.map(|f| f.grip_n)),
            inclination_deg: self
                .inclination_deg
                .or(file.map(|f| f.inclination_deg))
                .unwrap_or(0.0),
            freq_hz: self.freq_hz,
            spin: self.spin,
            duty_cycle: self.duty_cycle,
            pulse_period_ms: self.pulse_period_ms,
            start_mm: self.start_mm.clone(),
            point_mm,
            frame_hz: self.frame_hz.or(file.map(|f| f.frame_hz)).unwrap_or(30.0),
            timeout_s: self.timeout_s,
            erm_steer_tolerance_deg: self.erm_steer_tolerance_deg,
            camera_seed: self.camera_seed,
            camera_latency_frames: self.camera_latency_frames,
            pose_noise_mm: self.pose_noise_mm,
            pose_noise_deg: self.pose_noise_deg,
            arm: self.arm,
            pad_contact: self.pad_contact.unwrap_or_default(),
            params: self.params.clone(),
            models,
            hardware,
            recording: None,
        })
    }
}

/// The model files and parameter file the flags name: `--models DIR` (else the embedded copy) with
/// `--params` (a file, or `uncalibrated`), which is read and checked before anything runs.
pub fn model_source(
    models_dir: Option<&std::path::Path>,
    params: Option<&std::path::Path>,
) -> anyhow::Result<vfm_twin::ModelSource> {
    let models = models_dir
        .map(|dir| vfm_twin::ModelSource::Dir(dir.to_path_buf()))
        .unwrap_or_default();
    let Some(path) = params else {
        return Ok(models);
    };
    let models = models.with_params_arg(path)?;
    vfm_twin::ParamsFile::load(&models)?;
    Ok(models)
}

/// `--grip-n` if given, else the parameter file's default grip (N).
pub fn grip_or_default_n(
    grip_n: Option<f64>,
    models: &vfm_twin::ModelSource,
) -> anyhow::Result<f64> {
    Ok(match grip_n {
        Some(newtons) => newtons,
        None => vfm_twin::default_grip_n(models)?,
    })
}

/// The ERM frequencies the finger accepts (Hz): 0 (off) or the firmware's range, which it enforces
/// (`FingerConfig`'s `erm_min_hz`..`erm_max_hz`; below it the motor stalls).
pub fn erm_range_hz() -> (f64, f64) {
    let config = vfm_link::virtual_finger::FingerConfig::default();
    (f64::from(config.erm_min_hz), f64::from(config.erm_max_hz))
}

/// Refuses an ERM frequency the finger would refuse (`off_ok`: 0 switches it off).
pub fn check_erm_hz(flag: &str, hz: f64, off_ok: bool) -> anyhow::Result<()> {
    let (min, max) = erm_range_hz();
    if (off_ok && hz == 0.0) || (min..=max).contains(&hz) {
        return Ok(());
    }
    let off = if off_ok { "0 (off) or " } else { "" };
    anyhow::bail!(
        "{flag} must be {off}{min}..{max} Hz, the finger's ERM range (got {hz}){}",
        if hz < 0.0 {
            "; reverse the drive with --spin cw"
        } else {
            ""
        }
    )
}

/// Refuses a steering angle the finger would refuse (`FingerConfig`'s steering range, from the
/// homing reference).
pub fn check_steer_deg(flag: &str, deg: f64) -> anyhow::Result<()> {
    let config = vfm_link::virtual_finger::FingerConfig::default();
    let (min, max) = (
        f64::from(config.steering_min_deg),
        f64::from(config.steering_max_deg),
    );
    anyhow::ensure!(
        deg.is_finite() && (min..=max).contains(&deg),
        "{flag} must be {min}..{max}°, the finger's steering range (got {deg})"
    );
    Ok(())
}

/// A flag the chosen rig would ignore is an error, not a silent no-op: on the real rig the twin's
/// flags, on the reduced model the camera's.
fn refuse_flags_without_effect(args: &RigArgs, given: &dyn Fn(&str) -> bool) -> anyhow::Result<()> {
    let refuse = |flags: &[(&str, &str)], why: &str| -> anyhow::Result<()> {
        let set: Vec<&str> = flags
            .iter()
            .filter(|(id, _)| given(id))
            .map(|(_, flag)| *flag)
            .collect();
        anyhow::ensure!(set.is_empty(), "{} {why}", set.join(", "));
        Ok(())
    };
    match args.rig {
        RigKind::Hardware => refuse(
            &[
                ("model", "--model"),
                ("pose", "--pose"),
                ("realism", "--realism"),
                ("scene", "--scene"),
                ("start_mm", "--start-mm"),
                ("camera_seed", "--camera-seed"),
                ("camera_latency_frames", "--camera-latency-frames"),
                ("pose_noise_mm", "--pose-noise-mm"),
                ("pose_noise_deg", "--pose-noise-deg"),
                ("arm", "--arm"),
                ("pad_contact", "--pad-contact"),
                ("params", "--params"),
            ],
            "set the twin, which the real rig does not run: drop them with a rig file",
        ),
        RigKind::Twin if args.model == PhysicsModel::Reduced => refuse(
            &[
                ("realism", "--realism"),
                ("camera_seed", "--camera-seed"),
                ("camera_latency_frames", "--camera-latency-frames"),
                ("pose_noise_mm", "--pose-noise-mm"),
                ("pose_noise_deg", "--pose-noise-deg"),
                ("arm", "--arm"),
                ("pad_contact", "--pad-contact"),
                ("scene", "--scene"),
            ],
            "set the MuJoCo twin's camera and scene, which the reduced model does not have",
        ),
        _ => Ok(()),
    }
}

/// The flags are parsed into [`RigFlags`] and resolved at once: a bad rig or parameter file is a
/// usage error, reported before the command starts.
impl clap::FromArgMatches for RigArgs {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let flags = RigFlags::from_arg_matches(matches)?;
        let usage = |e: anyhow::Error| {
            clap::Error::raw(clap::error::ErrorKind::ValueValidation, format!("{e:#}\n"))
        };
        let args = flags.resolve().map_err(usage)?;
        let given =
            |id: &str| matches.value_source(id) == Some(clap::parser::ValueSource::CommandLine);
        refuse_flags_without_effect(&args, &given).map_err(usage)?;
        Ok(args)
    }
    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(matches)?;
        Ok(())
    }
}

impl clap::Args for RigArgs {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        RigFlags::augment_args(cmd)
    }
    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        RigFlags::augment_args_for_update(cmd)
    }
}

impl RigArgs {
    pub const DEFAULT_FREQ_HZ: f64 = 200.0;
    pub const DEFAULT_OBJECT: &'static str = "disk";

    /// The reduced-order model is what runs (`--model reduced` on the twin rig).
    pub fn runs_reduced(&self) -> bool {
        self.rig == RigKind::Twin && self.model == PhysicsModel::Reduced
    }

    /// The frames' realism: as given, else webcam-like.
    pub fn realism_or_default(&self) -> super::camera_check::Realism {
        self.realism.unwrap_or(super::camera_check::Realism::Webcam)
    }

    /// These flags with clean camera frames unless a realism was given: for velocity estimates,
    /// which difference positions frame to frame (the webcam preset's ~0.3 mm jitter reads ~28
    /// mm/s).
    pub fn clean_frames_unless_given(&self) -> Self {
        Self {
            realism: Some(self.realism.unwrap_or(super::camera_check::Realism::Clean)),
            ..self.clone()
        }
    }

    /// What a stored result was measured with: the rig, its physics, how poses were read, the
    /// parameter file.
    pub fn setup(&self) -> RunSetup {
        let lower = |v: &dyn std::fmt::Debug| format!("{v:?}").to_lowercase();
        let reduced = self.runs_reduced();
        let camera = self.rig == RigKind::Hardware || (!reduced && self.pose == PoseMode::Camera);
        RunSetup {
            rig: match &self.hardware {
                Some(file) => format!("hardware ({})", file.path.display()),
                None => lower(&self.rig),
            },
            // the virtual finger's world is always the MuJoCo twin (--model applies to the twin rig
            // only)
            model: match self.rig {
                RigKind::Hardware => "real rig".into(),
                RigKind::VirtualFinger => lower(&PhysicsModel::Mujoco),
                RigKind::Twin => lower(&self.model),
            },
            scene: (self.rig != RigKind::Hardware && !reduced).then(|| lower(&self.scene)),
            poses: if camera {
                "camera".into()
            } else {
                "ground truth".into()
            },
            realism: (camera && self.rig != RigKind::Hardware)
                .then(|| lower(&self.realism_or_default())),
            frame_hz: self.frame_hz,
            freq_hz: Some(self.freq_hz),
            spin: lower(&self.spin),
            params: self.params.as_ref().map_or_else(
                || "embedded models/vfm/params.json".into(),
                |p| p.display().to_string(),
            ),
            pad_contact: self.mujoco_pad_contact(),
        }
    }
}

pub use vfm_experiments::sweeps::RunSetup;

impl RigArgs {
    /// The defaults of the flags, for one object: what experiments start from.
    pub fn for_object(
        object: ObjectKind,
        model: PhysicsModel,
        freq_hz: f64,
        grip_n: f64,
        params: Option<std::path::PathBuf>,
    ) -> anyhow::Result<Self> {
        let models = model_source(None, params.as_deref())?;
        Ok(Self {
            object: object.to_string(),
            model,
            freq_hz,
            grip_n: Some(grip_n),
            params,
            models,
            pose: PoseMode::Truth,
            ..Self::default()
        })
    }

    /// These flags with a parameter file's text in place of the one in force (a calibration's
    /// trial).
    pub fn with_params_json(&self, params_json: String) -> Self {
        Self {
            models: vfm_twin::ModelSource::WithParams {
                base: Box::new(vfm_twin::ModelSource::Embedded),
                params_json,
                path: self.params.clone(),
            },
            ..self.clone()
        }
    }

    /// How the full scene holds its arm: as `--arm` says, else welded at its pose.
    pub fn arm_mode(&self) -> vfm_twin::ArmMode {
        self.arm.unwrap_or(vfm_twin::ArmMode::Fixed)
    }

    /// The pad contact's name for records, where these flags run the MuJoCo twin.
    pub fn mujoco_pad_contact(&self) -> Option<String> {
        (self.rig == RigKind::Twin && self.model == PhysicsModel::Mujoco)
            .then(|| self.pad_contact.name().to_string())
    }

    /// Whether these flags run the MuJoCo twin's full scene (the one with an arm).
    pub fn mujoco_full_scene(&self) -> bool {
        self.rig == RigKind::Twin
            && self.model == PhysicsModel::Mujoco
            && self.scene == vfm_twin::SceneKind::Full
    }

    pub fn twin_config(&self) -> anyhow::Result<TwinConfig> {
        let object: ObjectKind = self.object.parse()?;
        let models = self.model_source()?; // reads a --params file once
        let newtons = self.grip_from(&models)?;
        Ok(TwinConfig {
            scene: self.scene,
            object,
            inclination_deg: self.inclination_deg,
            grip: Grip::Force { newtons },
            object_start_m: [self.start_mm[0] * 1e-3, self.start_mm[1] * 1e-3],
            models,
            arm: self.arm_mode(),
            pad_contact: self.pad_contact,
            ..TwinConfig::default()
        })
    }

    pub fn model_source(&self) -> anyhow::Result<vfm_twin::ModelSource> {
        Ok(self.models.clone())
    }

    /// f_b (N): `--grip-n`, else the parameter file's (`--params` or the embedded one).
    pub fn grip_preload_n(&self) -> anyhow::Result<f64> {
        self.grip_from(&self.model_source()?)
    }

    /// f_b (N) with the parameter file already in hand.
    fn grip_from(&self, models: &vfm_twin::ModelSource) -> anyhow::Result<f64> {
        match self.grip_n {
            Some(newtons) => Ok(newtons),
            None => Ok(vfm_twin::default_grip_n(models)?),
        }
    }

    /// These flags recorded as part `label` of `flags` (a sweep's point): see `RerunFlags::part`.
    pub fn recorded(&self, flags: &vfm_log::RerunFlags, label: &str) -> anyhow::Result<Self> {
        Ok(Self {
            recording: flags.part(label)?,
            ..self.clone()
        })
    }

    /// The recorder of a run on these flags: disabled unless [`Self::recorded`] asked for one.
    pub fn recorder(&self) -> anyhow::Result<vfm_log::Recorder> {
        let Some(flags) = &self.recording else {
            return Ok(vfm_log::Recorder::disabled());
        };
        let clock = if self.rig == RigKind::Hardware {
            vfm_log::Clock::Wall
        } else {
            vfm_log::Clock::Sim
        };
        let layout =
            vfm_log::Layout::run_loop(self.rig != RigKind::Hardware, self.rig != RigKind::Twin);
        Ok(vfm_log::Recorder::from_flags(flags, clock, layout)?)
    }

    /// A run's error in words a user can act on (the finger's link errors explained, with the
    /// port).
    pub fn explain(&self, error: vfm_core::RigError) -> anyhow::Error {
        match &self.hardware {
            Some(file) if error.backend_error::<vfm_link::LinkError>().is_some() => {
                anyhow::anyhow!("{}", vfm_hw::explain(&error, &file.port))
            }
            _ => error.into(),
        }
    }

    pub fn point_local_m(&self) -> [f64; 2] {
        [self.point_mm[0] * 1e-3, self.point_mm[1] * 1e-3]
    }

    pub fn settings(&self, interrupt: Option<Arc<AtomicBool>>) -> anyhow::Result<RunSettings> {
        if self.freq_hz.is_nan() || self.freq_hz <= 0.0 {
            anyhow::bail!(
                "--freq-hz must be > 0 to drive the object (got {})",
                self.freq_hz
            );
        }
        if self.frame_hz.is_nan() || self.frame_hz <= 0.0 {
            anyhow::bail!("--frame-hz must be > 0");
        }
        if self.erm_steer_tolerance_deg.is_nan() || self.erm_steer_tolerance_deg <= 0.0 {
            anyhow::bail!(
                "--erm-steer-tolerance-deg must be > 0 (got {})",
                self.erm_steer_tolerance_deg
            );
        }
        let erm_steer_tolerance_deg =
            (self.erm_steer_tolerance_deg < 180.0).then_some(self.erm_steer_tolerance_deg);
        let pulse_period_s = self.pulse_period_ms * 1e-3;
        vfm_core::check_erm_duty_cycle(self.duty_cycle, pulse_period_s).map_err(|e| {
            anyhow::anyhow!(
                "--duty-cycle {} / --pulse-period-ms {}: {e}",
                self.duty_cycle,
                self.pulse_period_ms
            )
        })?;
        if self.duty_cycle < 1.0 && self.model == PhysicsModel::Reduced {
            anyhow::bail!("--duty-cycle below 1 needs the MuJoCo twin or the serial finger: the reduced model's ERM cannot pulse");
        }
        Ok(RunSettings {
            freq_hz: self.freq_hz,
            spin: self.spin,
            erm_duty_cycle: self.duty_cycle,
            erm_pulse_period_s: pulse_period_s,
            timeout_s: self.timeout_s,
            interrupt,
            erm_steer_tolerance_deg,
            ..RunSettings::default()
        })
    }

    /// The twin rig these flags describe.
    pub fn twin_rig(&self) -> anyhow::Result<TwinRig> {
        anyhow::ensure!(
            !(self.pose == PoseMode::Truth && self.camera_latency_frames.is_some()),
            "--camera-latency-frames sets the twin camera's delay, which --pose truth does not use"
        );
        let noisy = self.pose_noise_mm != 0.0 || self.pose_noise_deg != 0.0;
        anyhow::ensure!(
            !(noisy && self.pose == PoseMode::Camera),
            "--pose-noise-mm/--pose-noise-deg add noise to --pose truth: the camera's poses carry their tracker's own error"
        );
        let twin = Twin::new(self.twin_config()?)?;
        let (degradation, latency_frames) = match self.realism_or_default() {
            super::camera_check::Realism::Clean => (vfm_vision::Degradation::CLEAN, 0),
            super::camera_check::Realism::Webcam => (vfm_vision::Degradation::WEBCAM, 1),
        };
        let rig = TwinRig::with_camera(
            twin,
            self.pose,
            self.frame_hz,
            self.point_local_m(),
            degradation,
            self.camera_seed,
        )?
        .with_camera_latency_frames(self.camera_latency_frames.unwrap_or(latency_frames))
        .with_camera_thread()?;
        if noisy {
            return Ok(rig.with_truth_noise(
                self.pose_noise_mm,
                self.pose_noise_deg,
                self.camera_seed,
            )?);
        }
        Ok(rig)
    }

    pub fn reduced_rig(&self) -> anyhow::Result<ReducedRig> {
        let config = self.twin_config()?;
        config.validate()?;
        let params = ReducedParams::from_model(&config.models, config.object)?;
        let Grip::Force { newtons } = config.grip else {
            unreachable!("twin_config grips by force")
        };
        let mut model = ReducedModel::new(params, newtons, self.inclination_deg);
        model.place(config.object_start_m, 0.0);
        Ok(ReducedRig::new(model, self.frame_hz, self.point_local_m()))
    }
}

/// A rig behind the safety wrapper, whichever backend was chosen.
#[allow(clippy::large_enum_variant)] // built once per run; boxing would only add indirection
pub enum AnyRig {
    Hardware(SafeRig<HardwareRig<WebcamPoses>>),
    Twin(SafeRig<TwinRig>),
    Reduced(SafeRig<ReducedRig>),
    VirtualFinger(SafeRig<VirtualFingerRig<TwinRig>>),
}

impl AnyRig {
    /// Opens MuJoCo's viewer on the run (`--view`): the MuJoCo twin only, the one rig with a scene
    /// in this process to show.
    pub fn attach_view(&mut self) -> anyhow::Result<()> {
        match self {
            AnyRig::Twin(rig) => Ok(rig.inner_mut().attach_view()?),
            _ => anyhow::bail!(
                "--view shows the MuJoCo twin: drop --rig and --model reduced (the virtual finger's \
                 world runs in its own thread, the reduced model and the real rig have no MuJoCo \
                 scene)"
            ),
        }
    }

    pub fn build(args: &RigArgs) -> anyhow::Result<Self> {
        match args.rig {
            RigKind::Twin if args.model == PhysicsModel::Reduced => {
                Ok(AnyRig::Reduced(SafeRig::new(args.reduced_rig()?)))
            }
            RigKind::Twin => Ok(AnyRig::Twin(SafeRig::new(args.twin_rig()?))),
            RigKind::VirtualFinger => {
                let world = args.twin_rig()?;
                Ok(AnyRig::VirtualFinger(SafeRig::new(
                    VirtualFingerRig::spawn(world, Default::default())?,
                )))
            }
            RigKind::Hardware => {
                let file = args
                    .hardware
                    .as_deref()
                    .ok_or_else(|| anyhow::anyhow!("the hardware rig needs a rig file"))?;
                // Everything on the host side first: a bad object fails before the port opens.
                let mut tracker = vfm_vision::ObjectTracker::new(
                    file.intrinsics.clone(),
                    &file.layout,
                    &args.object,
                    Default::default(),
                )?;
                let finger = connect_finger(&file.port)?;
                let mut source = open_camera(file, args.frame_hz)?;
                warn_on_inclination(&mut source, &mut tracker, args.inclination_deg)?;
                let start = std::time::Instant::now();
                let poses =
                    WebcamPoses::new(source, tracker, start, args.frame_hz, args.point_local_m());
                Ok(AnyRig::Hardware(SafeRig::new(HardwareRig::new(
                    finger, poses, start,
                ))))
            }
        }
    }

    pub fn as_rig(&mut self) -> &mut dyn vfm_core::Rig {
        match self {
            AnyRig::Hardware(rig) => rig,
            AnyRig::Twin(rig) => rig,
            AnyRig::Reduced(rig) => rig,
            AnyRig::VirtualFinger(rig) => rig,
        }
    }

    /// Direction of gravity's pull in the object plane (frame O), where the rig knows it.
    pub fn downhill_dir(&self) -> Option<[f64; 2]> {
        let g = match self {
            AnyRig::Hardware(_) => return None,
            AnyRig::Twin(rig) => rig.inner().twin().gravity_in_plane_o(),
            AnyRig::Reduced(rig) => {
                let g = rig.inner().model().gravity_o();
                [g[0], g[1]]
            }
            AnyRig::VirtualFinger(rig) => rig.inner().world().twin().gravity_in_plane_o(),
        };
        let n = g[0].hypot(g[1]);
        // below ~3° of tilt there is no meaningful downhill
        (n > 0.5).then(|| [g[0] / n, g[1] / n])
    }

    pub fn safety_events(&self) -> Vec<String> {
        let events = match self {
            AnyRig::Hardware(rig) => rig.events(),
            AnyRig::Twin(rig) => rig.events(),
            AnyRig::Reduced(rig) => rig.events(),
            AnyRig::VirtualFinger(rig) => rig.events(),
        };
        events
            .iter()
            .map(|e| format!("{:.3} s: {}", e.time_s, e.text))
            .collect()
    }
}

/// Opens the finger's port, pings and homes it; errors say what to do.
pub fn connect_finger(port: &str) -> anyhow::Result<SerialFinger> {
    let link = vfm_hw::open_unshared(port).map_err(anyhow::Error::msg)?;
    SerialFinger::start(link).map_err(|e| anyhow::anyhow!("{}", vfm_hw::explain(&e, port)))
}

/// The rig file's camera, at its size and rate.
pub fn open_camera(file: &RigFile, frame_hz: f64) -> anyhow::Result<vfm_vision::VideoSource> {
    Ok(vfm_vision::VideoSource::open(
        file.camera.clone(),
        Some(file.camera_size_px),
        Some(frame_hz),
    )?)
}

/// The object plane's tilt as the camera sees it in the first frame, against the rig file's: a run
/// with the wrong inclination stated would be recorded under the wrong condition.
fn warn_on_inclination(
    source: &mut vfm_vision::VideoSource,
    tracker: &mut vfm_vision::ObjectTracker,
    stated_deg: f64,
) -> anyhow::Result<()> {
    // A few frames: one frame's plane normal scatters by ~1° on a webcam.
    let mut normals = Vec::new();
    let mut last_reason = None;
    for _ in 0..INCLINATION_FRAMES {
        let Some((frame, stamp)) = source.next_frame()? else {
            break;
        };
        if let vfm_vision::Observation::NotTracked { reason, .. } =
            tracker.observe(&frame, stamp)?
        {
            last_reason = Some(reason);
        }
        if let Some(n) = vfm_vision::checks::board_plane_normal(
            tracker.last_detections(),
            tracker.board(),
            tracker.intrinsics(),
        )? {
            normals.push(n);
        }
    }
    if normals.is_empty() {
        eprintln!(
            "warning: the first {INCLINATION_FRAMES} frames are not tracked ({}): the inclination \
             cannot be checked",
            last_reason.map_or("no frame".to_string(), |r| r.to_string())
        );
        return Ok(());
    }
    let measured = vfm_vision::checks::tilt_deg(&normals);
    if inclination_disagrees(measured, stated_deg) {
        eprintln!(
            "warning: the camera sees the object plane tilted {measured:.1}° but the rig file says \
             inclination_deg = {stated_deg}: set it to what the arm holds"
        );
    }
    Ok(())
}

/// Frames the inclination check at a run's start reads.
const INCLINATION_FRAMES: usize = 15;

/// A stated and a measured inclination further apart than this get a warning (deg)...
pub const INCLINATION_WARN_DEG: f64 = 2.0;
/// ...beyond what the camera resolves near level (deg): perspective is weak for a 7 cm board seen
/// from 0.5 m, and a pose fit to every board corner of a level twin (true tilt 0.04°) read 0.5–2.0°
/// over 30 frames (clean and webcam frames alike).
pub const INCLINATION_RESOLUTION_DEG: f64 = 1.5;

/// The camera's `measured_deg` and the stated inclination differ by more than the camera resolves
/// plus [`INCLINATION_WARN_DEG`]: the run start's warning and the rig check's step.
pub fn inclination_disagrees(measured_deg: f64, stated_deg: f64) -> bool {
    (measured_deg - stated_deg.abs()).abs() > INCLINATION_WARN_DEG + INCLINATION_RESOLUTION_DEG
}

/// Ctrl-C stops the run through the loop (which stops the ERM) instead of killing the process.
pub fn interrupt_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let handler_flag = flag.clone();
    // A second handler cannot be installed (tests run several commands in one process): ignore
    // that.
    let _ =
        ctrlc::set_handler(move || handler_flag.store(true, std::sync::atomic::Ordering::SeqCst));
    flag
}
