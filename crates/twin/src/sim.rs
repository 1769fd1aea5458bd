//! The running twin: one MuJoCo model and data, the handles the code drives, the grip procedure,
//! and stepping with divergence checks.

use mujoco_rs::prelude::*;
use nalgebra::{Matrix3, Point3, Vector3};
use serde::{Deserialize, Serialize};
use vfm_core::{PlanarPose, Spin};

use super::arm;
use super::names::*;
use super::objects::ObjectKind;
use super::pad_contact::{ExactPadFriction, PadContact};
use super::scene::{load_scene, ModelSource, SceneKind};
use super::TwinError;

/// How the grip preload f_b is produced.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Grip {
    /// Set f_b (N) directly: the gripper stops just clear of the object and the sleeve is
    /// preloaded.
    Force { newtons: f64 },
    /// The 2F-85 position command (0 open .. 255 closed); the sleeve's compliance turns the closure
    /// into f_b. Full scene only.
    GripperCommand { command: u8 },
}

/// Everything that defines a twin run's set-up.
#[derive(Debug, Clone)]
pub struct TwinConfig {
    pub scene: SceneKind,
    pub object: ObjectKind,
    /// Tilt of the object plane from level (deg), set through the arm's joints (full scene) or by
    /// turning gravity (finger-only scene, which has no arm).
    pub inclination_deg: f64,
    pub grip: Grip,
    /// Initial COM position in frame O (m) and yaw (rad).
    pub object_start_m: [f64; 2],
    pub object_start_yaw_rad: f64,
    /// Initial steering angle θ (rad).
    pub steer_start_rad: f64,
    pub models: ModelSource,
    /// How the full scene's arm holds the inclination.
    pub arm: ArmMode,
    /// How the pad's contact with the object is modelled.
    pub pad_contact: PadContact,
}

/// The Gen3 in the full scene: on its joint servos, or compiled rigid at the inclined pose.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum ArmMode {
    /// Seven joints on their position servos (the arm can tilt the grasp while running,
    /// [`Twin::set_inclination_deg`]; posing it kinematically works at any inclination).
    #[default]
    Servoed,
    /// The arm's bodies welded at the inclined pose, the joints and servos compiled away and the
    /// jointless bodies fused into their parents: a run at one inclination, as every manipulation
    /// is (the arm holds still while the finger works), with 7 fewer degrees of freedom and 14
    /// fewer bodies to step (a step takes 40 % less time; the disk's drift
    /// moves +0.7 % at 200 Hz, +0.5 % at 250 Hz and +3.3 % at 150 Hz, where the servoed arm's
    /// joints take part in the slow stick-slip).
    Fixed,
}

impl TwinConfig {
    /// The settings every backend refuses (the MuJoCo twin and the reduced model alike).
    pub fn validate(&self) -> Result<(), TwinError> {
        if !self.inclination_deg.is_finite() || self.inclination_deg.abs() > 90.0 {
            return Err(TwinError::InvalidSetting(format!(
                "inclination {} deg is outside -90..90",
                self.inclination_deg
            )));
        }
        if let Grip::Force { newtons } = self.grip {
            if !(newtons.is_finite() && (0.0..=20.0).contains(&newtons)) {
                return Err(TwinError::InvalidSetting(format!(
                    "grip force {newtons} N is outside 0..20 N"
                )));
            }
        }
        if matches!(self.grip, Grip::GripperCommand { .. }) && self.scene == SceneKind::Finger {
            return Err(TwinError::InvalidSetting(
                "the finger-only scene has no gripper: set the grip force in newtons".into(),
            ));
        }
        if !(self.object_start_m.iter().all(|v| v.is_finite())
            && self.object_start_yaw_rad.is_finite()
            && self.steer_start_rad.is_finite())
        {
            return Err(TwinError::InvalidSetting(
                "the object's start pose and the steering angle must be finite".into(),
            ));
        }
        Ok(())
    }
}

impl Default for TwinConfig {
    fn default() -> Self {
        Self {
            scene: SceneKind::Full,
            object: ObjectKind::Disk,
            inclination_deg: 0.0,
            // f_b from the embedded parameter file: one source of truth for the default grip
            grip: Grip::Force {
                newtons: super::params::ParamsFile::embedded()
                    .mechanism
                    .grip_preload_n
                    .value,
            },
            object_start_m: [0.0, 0.0],
            object_start_yaw_rad: 0.0,
            steer_start_rad: 0.0,
            models: ModelSource::Embedded,
            arm: ArmMode::Servoed,
            pad_contact: PadContact::Mujoco,
        }
    }
}

/// Indices into MuJoCo's arrays, resolved once so the stepping loop does no name look-ups.
#[derive(Debug, Clone)]
struct Handles {
    object_qpos: [usize; 4],
    object_dof: [usize; 4],
    arm_qpos: Option<[usize; 7]>,
    arm_ctrl: Option<[usize; 7]>,
    gripper_qpos: Option<[usize; 6]>,
    gripper_ctrl: Option<usize>,
    passive_qpos: Option<usize>,
    passive_ctrl: Option<usize>,
    steer_motor_qpos: usize,
    steer_shaft_qpos: usize,
    sleeve_twist_qpos: usize,
    steer_ctrl: usize,
    erm_dof: usize,
    erm_ctrl: usize,
    sleeve_ctrl: usize,
    sleeve_stiffness_n_m: f64,
    site_o: usize,
    site_marker: usize,
    body_object: usize,
    geom_pad: usize,
    geom_ball: usize,
    geom_object: usize,
}

pub(crate) fn find(
    model: &MjModel,
    kind: MjtObjBase,
    kind_name: &'static str,
    name: &str,
) -> Result<usize, TwinError> {
    model
        .name_to_id(kind, name)
        .ok_or_else(|| TwinError::MissingName {
            kind: kind_name,
            name: name.to_string(),
        })
}

fn joint_qpos(model: &MjModel, name: &str) -> Result<usize, TwinError> {
    Ok(model.jnt_qposadr()[find(model, MjtObjBase::mjOBJ_JOINT, "joint", name)?] as usize)
}

fn joint_dof(model: &MjModel, name: &str) -> Result<usize, TwinError> {
    Ok(model.jnt_dofadr()[find(model, MjtObjBase::mjOBJ_JOINT, "joint", name)?] as usize)
}

fn actuator(model: &MjModel, name: &str) -> Result<usize, TwinError> {
    find(model, MjtObjBase::mjOBJ_ACTUATOR, "actuator", name)
}

impl Handles {
    fn resolve(model: &MjModel, scene: SceneKind) -> Result<Self, TwinError> {
        let map4 = |names: [&str; 4],
                    f: &dyn Fn(&MjModel, &str) -> Result<usize, TwinError>|
         -> Result<[usize; 4], TwinError> {
            Ok([
                f(model, names[0])?,
                f(model, names[1])?,
                f(model, names[2])?,
                f(model, names[3])?,
            ])
        };
        let (arm_qpos, arm_ctrl, gripper_qpos, gripper_ctrl, passive_qpos, passive_ctrl) =
            match scene {
                SceneKind::Full => {
                    // (a fixed arm has its joints and servos compiled away)
                    let servoed = model
                        .name_to_id(MjtObjBase::mjOBJ_JOINT, ARM_JOINTS[0])
                        .is_some();
                    let mut q = [0; 7];
                    let mut c = [0; 7];
                    if servoed {
                        for (i, name) in ARM_JOINTS.iter().enumerate() {
                            q[i] = joint_qpos(model, name)?;
                            c[i] = actuator(model, name)?;
                        }
                    }
                    let mut g = [0; 6];
                    for (i, name) in GRIPPER_JOINTS.iter().enumerate() {
                        g[i] = joint_qpos(model, name)?;
                    }
                    (
                        servoed.then_some(q),
                        servoed.then_some(c),
                        Some(g),
                        Some(actuator(model, GRIPPER_ACTUATOR)?),
                        None,
                        None,
                    )
                }
                SceneKind::Finger => (
                    None,
                    None,
                    None,
                    None,
                    Some(joint_qpos(model, PASSIVE_OPENING)?),
                    Some(actuator(model, PASSIVE_OPENING)?),
                ),
            };
        let sleeve_ctrl = actuator(model, SLEEVE_ACTUATOR)?;
        Ok(Self {
            object_qpos: map4(OBJECT_JOINTS, &joint_qpos)?,
            object_dof: map4(OBJECT_JOINTS, &joint_dof)?,
            arm_qpos,
            arm_ctrl,
            gripper_qpos,
            gripper_ctrl,
            passive_qpos,
            passive_ctrl,
            steer_motor_qpos: joint_qpos(model, STEER_MOTOR_JOINT)?,
            steer_shaft_qpos: joint_qpos(model, STEER_SHAFT_JOINT)?,
            sleeve_twist_qpos: joint_qpos(model, SLEEVE_TWIST_JOINT)?,
            steer_ctrl: actuator(model, STEER_ACTUATOR)?,
            erm_dof: joint_dof(model, ERM_JOINT)?,
            erm_ctrl: actuator(model, ERM_ACTUATOR)?,
            sleeve_ctrl,
            sleeve_stiffness_n_m: model.actuator_gainprm()[sleeve_ctrl][0],
            site_o: find(model, MjtObjBase::mjOBJ_SITE, "site", FRAME_O_SITE)?,
            site_marker: find(model, MjtObjBase::mjOBJ_SITE, "site", OBJECT_MARKER_SITE)?,
            body_object: find(model, MjtObjBase::mjOBJ_BODY, "body", OBJECT_BODY)?,
            geom_pad: find(model, MjtObjBase::mjOBJ_GEOM, "geom", PAD_GEOM)?,
            geom_ball: find(model, MjtObjBase::mjOBJ_GEOM, "geom", BALL_GEOM)?,
            geom_object: find(model, MjtObjBase::mjOBJ_GEOM, "geom", OBJECT_COLLISION_GEOM)?,
        })
    }
}

/// Gap (m) the gripper or the passive fixture leaves between the object and the two contacts before
/// the grip preload is applied.
const GRIP_CLEARANCE_M: f64 = 0.3e-3;
/// Settling time after closing, with the object held in place as a person would while the gripper
/// closes.
const GRIP_SETTLE_S: f64 = 0.06;
const GRIPPER_CLOSE_SETTLE_S: f64 = 0.15;
/// The grip is corrected until the ball's force is within this fraction of the grip asked for
/// (or after `GRIP_MAX_CORRECTIONS` corrections), measured over `GRIP_MEASURE_S`.
const GRIP_TOLERANCE: f64 = 0.005;
const GRIP_MAX_CORRECTIONS: usize = 12;
const GRIP_MEASURE_S: f64 = 0.002;
/// Divergence checks run every this many steps (1 ms at dt = 2e-5 s).
pub const CHECK_EVERY_STEPS: usize = 50;

/// The MuJoCo twin of the rig.
pub struct Twin {
    data: MjData<Box<MjModel>>,
    handles: Handles,
    config: TwinConfig,
    timestep_s: f64,
    static_grip_n: f64,
    /// The grip (N) a live change asked for ([`Twin::set_grip_n`]): from then on the sleeve's
    /// preload follows the ball's force to it, as a force-controlled gripper would.
    grip_servo_n: Option<f64>,
    /// The ERM's commanded speed (rad/s, signed) and its pulsing, if any
    /// ([`Twin::set_erm_duty_cycle`]): while pulsing, the speed command is switched on and off
    /// at every step.
    erm_command_rad_s: f64,
    erm_pulse: Option<ErmPulse>,
    /// The pad's friction when the twin applies it exactly ([`PadContact::Exact`]).
    pad_friction: Option<ExactPadFriction>,
}

/// The ERM driven for `duty_cycle` of every `period_s`, counted from `start_s` (simulated time).
#[derive(Debug, Clone, Copy, PartialEq)]
struct ErmPulse {
    duty_cycle: f64,
    period_s: f64,
    start_s: f64,
}

impl ErmPulse {
    fn on_at(&self, time_s: f64) -> bool {
        ((time_s - self.start_s) / self.period_s).rem_euclid(1.0) < self.duty_cycle
    }
}

impl Twin {
    /// Builds the scene, poses the arm, places the object and grips it. The object is held in place
    /// while the grip settles, then released with the ERM off.
    pub fn new(config: TwinConfig) -> Result<Self, TwinError> {
        config.validate()?;
        let loaded = match (config.scene, config.arm) {
            (SceneKind::Full, ArmMode::Fixed) => {
                let mut parsed =
                    super::scene::parse_scene(&config.models, config.scene, config.object, None)?;
                parsed.fix_arm_at(&arm::inclined_pose_rad(config.inclination_deg))?;
                parsed.compile()?
            }
            _ => load_scene(&config.models, config.scene, config.object)?,
        };
        let handles = Handles::resolve(&loaded.model, config.scene)?;
        let mut data = MjData::new(loaded.model);
        let pad_friction = match config.pad_contact {
            PadContact::Mujoco => None,
            PadContact::Exact => Some(ExactPadFriction::install(
                &mut data,
                handles.geom_pad,
                handles.geom_object,
                handles.body_object,
            )?),
        };
        let timestep_s = data.model_opt().timestep;
        let finger_scene = config.scene == SceneKind::Finger;
        let mut twin = Self {
            data,
            handles,
            config,
            timestep_s,
            static_grip_n: 0.0,
            grip_servo_n: None,
            erm_command_rad_s: 0.0,
            erm_pulse: None,
            pad_friction,
        };
        if finger_scene {
            twin.tilt_gravity();
        }
        twin.pose_arm();
        twin.set_steer_instantly(twin.config.steer_start_rad);
        twin.grip()?;
        Ok(twin)
    }

    fn pose_arm(&mut self) {
        let (Some(qpos), Some(ctrl)) = (self.handles.arm_qpos, self.handles.arm_ctrl) else {
            return;
        };
        let q = arm::inclined_pose_rad(self.config.inclination_deg);
        for i in 0..7 {
            self.data.qpos_mut()[qpos[i]] = q[i];
            self.data.ctrl_mut()[ctrl[i]] = q[i];
        }
    }

    /// Sets the steering shaft (and motor, through the gear) to θ without dynamics: a run's start.
    pub fn set_steer_instantly(&mut self, theta_rad: f64) {
        let h = &self.handles;
        self.data.qpos_mut()[h.steer_shaft_qpos] = theta_rad;
        self.data.qpos_mut()[h.sleeve_twist_qpos] = -theta_rad;
        self.data.qpos_mut()[h.steer_motor_qpos] = theta_rad * BEVEL_GEAR_RATIO;
        self.data.ctrl_mut()[h.steer_ctrl] = theta_rad * BEVEL_GEAR_RATIO;
    }

    /// Sets the closing joints: the gripper's driver angle (rad) or the passive fixture's opening
    /// (m).
    fn set_closure(&mut self, closure: f64) {
        if let Some(g) = self.handles.gripper_qpos {
            // A parallelogram: every driver, follower and spring link turns by the same angle.
            for adr in g {
                self.data.qpos_mut()[adr] = closure;
            }
            let command = (closure / 0.8 * 255.0).clamp(0.0, 255.0);
            self.data.ctrl_mut()[self.handles.gripper_ctrl.unwrap()] = command;
        }
        if let (Some(q), Some(c)) = (self.handles.passive_qpos, self.handles.passive_ctrl) {
            self.data.qpos_mut()[q] = closure;
            self.data.ctrl_mut()[c] = closure;
        }
    }

    /// Distances (m) from the pad and from the ball to the object (negative = penetration).
    fn contact_gaps_m(&mut self) -> (f64, f64) {
        let h = self.handles.clone();
        let pad = self
            .data
            .geom_distance(h.geom_pad, h.geom_object, 0.05, None);
        let ball = self
            .data
            .geom_distance(h.geom_ball, h.geom_object, 0.05, None);
        (pad, ball)
    }

    /// Places the object in the plane and centres it between the pad and the ball.
    fn place_object(&mut self) {
        let h = self.handles.clone();
        let c = &self.config;
        self.data.qpos_mut()[h.object_qpos[0]] = c.object_start_m[0];
        self.data.qpos_mut()[h.object_qpos[1]] = c.object_start_m[1];
        self.data.qpos_mut()[h.object_qpos[3]] = c.object_start_yaw_rad;
        for _ in 0..3 {
            self.data.forward();
            let (pad, ball) = self.contact_gaps_m();
            // object z points from the pad towards the ball
            self.data.qpos_mut()[h.object_qpos[2]] += (ball - pad) / 2.0;
        }
        self.data.forward();
    }

    /// Opens the closure until the object has `GRIP_CLEARANCE_M` in all (bisection on the
    /// kinematics).
    fn close_to_clearance(&mut self) -> f64 {
        let (mut open, mut closed) = match self.config.scene {
            SceneKind::Full => (0.0, 0.8),    // driver angle: 0 open, 0.8 closed
            SceneKind::Finger => (0.02, 0.0), // fixture opening (m)
        };
        for _ in 0..40 {
            let mid = 0.5 * (open + closed);
            self.set_closure(mid);
            self.place_object();
            let (pad, ball) = self.contact_gaps_m();
            if pad + ball > GRIP_CLEARANCE_M {
                open = mid;
            } else {
                closed = mid;
            }
        }
        self.set_closure(open);
        self.place_object();
        open
    }

    /// The grip procedure: close to clearance, then preload the sleeve (force mode) or close the
    /// gripper to its command (gripper mode), holding the object still while it settles.
    fn grip(&mut self) -> Result<(), TwinError> {
        self.close_to_clearance();
        let h = self.handles.clone();
        let held: Vec<f64> = [0, 1, 3]
            .iter()
            .map(|&i| self.data.qpos()[h.object_qpos[i]])
            .collect();
        match self.config.grip {
            Grip::Force { newtons } => {
                let (pad, ball) = self.contact_gaps_m();
                let k = h.sleeve_stiffness_n_m;
                self.data.ctrl_mut()[h.sleeve_ctrl] = pad + ball + newtons / k;
                // The sleeve's spring also carries the pad's and the object's weight along the
                // closing axis, and the fingers and the gripper's servo yield under the load:
                // correct the preload on the ball's measured force until f_b is what was asked for.
                // While the ball is not reached (a grip below the object's weight), close its gap.
                for _ in 0..GRIP_MAX_CORRECTIONS {
                    self.settle_holding(GRIP_SETTLE_S / 4.0, &held)?;
                    let delivered = self.mean_ball_force_holding(&held)?;
                    let error = newtons - delivered;
                    if error.abs() <= GRIP_TOLERANCE * newtons {
                        break;
                    }
                    let gap = if delivered > 0.0 {
                        0.0
                    } else {
                        self.contact_gaps_m().1.max(0.0)
                    };
                    self.data.ctrl_mut()[h.sleeve_ctrl] += gap + error / k;
                }
                self.settle_holding(GRIP_SETTLE_S / 4.0, &held)?;
            }
            Grip::GripperCommand { command } => {
                self.data.ctrl_mut()[h.gripper_ctrl.unwrap()] = f64::from(command);
                self.settle_holding(GRIPPER_CLOSE_SETTLE_S, &held)?;
            }
        }
        self.static_grip_n = self.mean_ball_force_holding(&held)?;
        self.check_health()
    }

    /// The ball's normal force (N) averaged over `GRIP_MEASURE_S`, the object held: the grip
    /// delivered (one step's force is not enough, the contact settles in small oscillations).
    fn mean_ball_force_holding(&mut self, held: &[f64]) -> Result<f64, TwinError> {
        let (mut sum, mut samples) = (0.0, 0usize);
        self.settle_holding_observed(GRIP_MEASURE_S, held, |twin| {
            sum += twin.ball_normal_force_n();
            samples += 1;
        })?;
        Ok(sum / samples.max(1) as f64)
    }

    /// Steps with the object's in-plane pose held, as a hand holds it while the grip closes.
    fn settle_holding(&mut self, duration_s: f64, held: &[f64]) -> Result<(), TwinError> {
        self.settle_holding_observed(duration_s, held, |_| {})
    }

    /// [`Self::settle_holding`], calling `after_each(self)` after every step.
    fn settle_holding_observed(
        &mut self,
        duration_s: f64,
        held: &[f64],
        mut after_each: impl FnMut(&Self),
    ) -> Result<(), TwinError> {
        let h = self.handles.clone();
        for step in 0..self.steps_for(duration_s).max(1) {
            self.physics_step();
            for (k, &i) in [0usize, 1, 3].iter().enumerate() {
                self.data.qpos_mut()[h.object_qpos[i]] = held[k];
                self.data.qvel_mut()[h.object_dof[i]] = 0.0;
            }
            after_each(self);
            if step % CHECK_EVERY_STEPS == 0 {
                self.check_health()?;
            }
        }
        Ok(())
    }

    /// The grip preload f_b (N) measured at rest, after gripping and before any vibration: the
    /// passive finger's squeeze on the object (the pad carries f_b plus the object's weight, eq.
    /// 4.3).
    pub fn static_grip_n(&self) -> f64 {
        self.static_grip_n
    }

    /// Fails on NaN/Inf state or on any MuJoCo warning (MuJoCo resets a diverged simulation
    /// silently).
    pub fn check_health(&self) -> Result<(), TwinError> {
        let time_s = self.data.time();
        if let Some(i) = self
            .data
            .qpos()
            .iter()
            .chain(self.data.qvel())
            .position(|v| !v.is_finite())
        {
            return Err(TwinError::Diverged {
                time_s,
                reason: format!("state entry {i} is not finite"),
            });
        }
        for (kind, stat) in self.data.warning().iter().enumerate() {
            if stat.number > 0 {
                return Err(TwinError::Diverged {
                    time_s,
                    reason: format!(
                        "MuJoCo warning {} ({} times)",
                        warning_name(kind),
                        stat.number
                    ),
                });
            }
        }
        // Past its edge the pad no longer holds the object: on the rig it would fall out of the
        // grasp.
        let p = self.object_pose_o();
        let (sin, cos) = p.yaw_rad.sin_cos();
        // O in the object's frame: R(yaw)^T (O - centre)
        let (u, v) = (-(cos * p.x_m + sin * p.y_m), sin * p.x_m - cos * p.y_m);
        let half = self.data.model().geom_size()[self.handles.geom_object];
        if u.abs() > half[0] || v.abs() > half[1] {
            return Err(TwinError::ObjectLost {
                time_s,
                x_mm: p.x_m * 1e3,
                y_mm: p.y_m * 1e3,
            });
        }
        Ok(())
    }

    /// One MuJoCo step, with the pad's exact friction where the config asks for it.
    fn physics_step(&mut self) {
        match &mut self.pad_friction {
            Some(friction) => friction.step(&mut self.data),
            None => self.data.step(),
        }
    }

    /// Advances the simulation by `steps` steps, checking health every `CHECK_EVERY_STEPS`.
    pub fn step_n(&mut self, steps: usize) -> Result<(), TwinError> {
        let mut left = steps;
        while left > 0 {
            let chunk = left.min(CHECK_EVERY_STEPS);
            for _ in 0..chunk {
                if self.erm_pulse.is_some() {
                    self.gate_erm();
                }
                self.physics_step();
            }
            left -= chunk;
            self.servo_grip();
            self.check_health()?;
        }
        Ok(())
    }

    /// Like [`Self::step_n`], calling `after_each(self)` after every step: read-only observers
    /// (filters, logging) that need physics-rate samples. The same steps and checks as `step_n`, so
    /// results are identical.
    pub fn step_n_observed(
        &mut self,
        steps: usize,
        mut after_each: impl FnMut(&Self),
    ) -> Result<(), TwinError> {
        let mut left = steps;
        while left > 0 {
            let chunk = left.min(CHECK_EVERY_STEPS);
            for _ in 0..chunk {
                if self.erm_pulse.is_some() {
                    self.gate_erm();
                }
                self.physics_step();
                after_each(self);
            }
            left -= chunk;
            self.servo_grip();
            self.check_health()?;
        }
        Ok(())
    }

    /// Steps needed for `duration_s` of simulated time.
    pub fn steps_for(&self, duration_s: f64) -> usize {
        (duration_s / self.timestep_s).round().max(0.0) as usize
    }

    pub fn timestep_s(&self) -> f64 {
        self.timestep_s
    }

    pub fn sim_time_s(&self) -> f64 {
        self.data.time()
    }

    pub fn config(&self) -> &TwinConfig {
        &self.config
    }

    pub fn model(&self) -> &MjModel {
        self.data.model()
    }

    pub fn data(&self) -> &MjData<Box<MjModel>> {
        &self.data
    }

    /// Direct access to MuJoCo's data, bypassing the twin's checks (benchmark baselines,
    /// renderers).
    pub fn data_mut(&mut self) -> &mut MjData<Box<MjModel>> {
        &mut self.data
    }

    /// Spins the ERM at `freq_hz` in the given direction (0 stops it); the rotor follows with its
    /// spin-up lag.
    pub fn set_erm(&mut self, freq_hz: f64, spin: Spin) {
        self.erm_command_rad_s = spin.sign() * freq_hz * std::f64::consts::TAU;
        self.gate_erm();
    }

    /// Pulses the ERM: while it runs, its speed is commanded for `duty_cycle` of every `period_s`
    /// and zero for the rest (the rotor spins down and up with its lag, as a real ERM's does); 1
    /// runs it continuously. The same setting again keeps the pulses' phase.
    pub fn set_erm_duty_cycle(&mut self, duty_cycle: f64, period_s: f64) -> Result<(), TwinError> {
        if !(duty_cycle > 0.0 && duty_cycle <= 1.0 && period_s > 0.0 && period_s.is_finite()) {
            return Err(TwinError::InvalidSetting(format!(
                "ERM duty cycle {duty_cycle} over {period_s} s: the duty cycle must be in (0, 1] and the period positive"
            )));
        }
        let same = self
            .erm_pulse
            .is_some_and(|p| p.duty_cycle == duty_cycle && p.period_s == period_s);
        if duty_cycle >= 1.0 {
            self.erm_pulse = None;
        } else if !same {
            self.erm_pulse = Some(ErmPulse {
                duty_cycle,
                period_s,
                start_s: self.data.time(),
            });
        }
        self.gate_erm();
        Ok(())
    }

    /// The ERM's speed command for the present step: the commanded speed, or zero in a pulse's
    /// coasting part.
    fn gate_erm(&mut self) {
        let on = self.erm_pulse.is_none_or(|p| p.on_at(self.data.time()));
        self.data.ctrl_mut()[self.handles.erm_ctrl] = if on { self.erm_command_rad_s } else { 0.0 };
    }

    /// Changes the grip preload f_b while running (N): the sleeve's rest offset moves by the change
    /// over its stiffness, then follows the ball's force to the grip asked for (the gripper's
    /// links yield under the added load). Force grips only.
    pub fn set_grip_n(&mut self, newtons: f64) -> Result<(), TwinError> {
        let Grip::Force { newtons: now } = self.config.grip else {
            return Err(TwinError::InvalidSetting(
                "the grip is the gripper's command: change the command, not the force".into(),
            ));
        };
        let config = TwinConfig {
            grip: Grip::Force { newtons },
            ..self.config.clone()
        };
        config.validate()?;
        let h = &self.handles;
        self.data.ctrl_mut()[h.sleeve_ctrl] += (newtons - now) / h.sleeve_stiffness_n_m;
        self.config = config;
        self.grip_servo_n = Some(newtons);
        Ok(())
    }

    /// After a live grip change, once per health check (1 ms): the preload moves 2 % of the way
    /// to the asked grip (a 50 ms time constant). The ball's force is read at 1 ms steps, which
    /// sample the 200-250 Hz vibration at evenly spread phases, so their mean is the grip.
    fn servo_grip(&mut self) {
        let Some(target) = self.grip_servo_n else {
            return;
        };
        let error = target - self.ball_normal_force_n();
        let h = &self.handles;
        self.data.ctrl_mut()[h.sleeve_ctrl] += 0.02 * error / h.sleeve_stiffness_n_m;
    }

    /// Tilts the object plane while running (deg): the arm's servos move to the inclined pose (the
    /// full scene), or gravity turns (the finger scene).
    pub fn set_inclination_deg(&mut self, inclination_deg: f64) -> Result<(), TwinError> {
        let config = TwinConfig {
            inclination_deg,
            ..self.config.clone()
        };
        config.validate()?;
        if self.config.scene == SceneKind::Full && self.handles.arm_ctrl.is_none() {
            return Err(TwinError::InvalidSetting(format!(
                "the arm is compiled rigid at {}° (ArmMode::Fixed): a twin that tilts while \
                 running needs ArmMode::Servoed",
                self.config.inclination_deg
            )));
        }
        self.config = config;
        match self.handles.arm_ctrl {
            Some(ctrl) => {
                let q = arm::inclined_pose_rad(inclination_deg);
                for i in 0..7 {
                    self.data.ctrl_mut()[ctrl[i]] = q[i];
                }
            }
            None => self.tilt_gravity(),
        }
        Ok(())
    }

    /// The finger scene has no arm to tilt: gravity turns about frame O's x axis, as the arm would
    /// tilt the fingers.
    fn tilt_gravity(&mut self) {
        let a = self.config.inclination_deg.to_radians();
        self.data.model_opt_mut().gravity = [0.0, 9.81 * a.sin(), -9.81 * a.cos()];
    }

    /// Commands the steering angle θ (rad); the motor's servo turns the shaft through the bevel
    /// gear.
    pub fn command_steer(&mut self, theta_rad: f64) {
        self.data.ctrl_mut()[self.handles.steer_ctrl] = theta_rad * BEVEL_GEAR_RATIO;
    }

    /// The shaft's steering angle θ (rad).
    pub fn steer_rad(&self) -> f64 {
        self.data.qpos()[self.handles.steer_shaft_qpos]
    }

    /// The ERM's rotor speed (Hz, signed: + = ccw).
    pub fn erm_speed_hz(&self) -> f64 {
        self.data.qvel()[self.handles.erm_dof] / std::f64::consts::TAU
    }

    /// The sleeve's spring force (N): the grip preload f_b (instantaneous; it carries the vibration
    /// too).
    pub fn sleeve_force_n(&self) -> f64 {
        self.data.actuator_force()[self.handles.sleeve_ctrl]
    }

    /// Sum of the normal forces (N) of the pad-object contacts at this instant (it chatters during
    /// slip: average or low-pass it before use).
    pub fn pad_normal_force_n(&self) -> f64 {
        self.normal_force_between(self.handles.geom_pad)
    }

    /// Sum of the normal forces (N) of the ball-object contacts at this instant.
    pub fn ball_normal_force_n(&self) -> f64 {
        self.normal_force_between(self.handles.geom_ball)
    }

    fn normal_force_between(&self, geom: usize) -> f64 {
        let object = self.handles.geom_object;
        let mut total = 0.0;
        for (i, c) in self.data.contact().iter().enumerate() {
            let pair = (c.geom[0] as usize, c.geom[1] as usize);
            if pair == (geom, object) || pair == (object, geom) {
                total += self.data.contact_force(i)[0];
            }
        }
        total
    }

    fn frame(&self, site: usize) -> (Vector3<f64>, Matrix3<f64>) {
        let p = self.data.site_xpos()[site];
        let m = self.data.site_xmat()[site];
        (Vector3::new(p[0], p[1], p[2]), Matrix3::from_row_slice(&m))
    }

    /// Frame O in world coordinates: origin and rotation (columns = O's axes).
    pub fn frame_o_world(&self) -> (Vector3<f64>, Matrix3<f64>) {
        self.frame(self.handles.site_o)
    }

    /// The object's COM pose in frame O (thesis' (x, y, φ)).
    pub fn object_pose_o(&self) -> PlanarPose {
        let b = self.handles.body_object;
        let p = self.data.xpos()[b];
        let m = self.data.xmat()[b];
        self.planar_in_o(Vector3::new(p[0], p[1], p[2]), Matrix3::from_row_slice(&m))
    }

    /// Pose in frame O of a point fixed on the object, given in the object's frame (m).
    pub fn object_point_o(&self, local_m: [f64; 2]) -> PlanarPose {
        let b = self.handles.body_object;
        let p = self.data.xpos()[b];
        let r = Matrix3::from_row_slice(&self.data.xmat()[b]);
        let world = Vector3::new(p[0], p[1], p[2]) + r * Vector3::new(local_m[0], local_m[1], 0.0);
        self.planar_in_o(world, r)
    }

    /// Frame O in world, as the rig's value types carry poses.
    pub fn frame_o_pose(&self) -> vfm_core::Pose3 {
        let (origin, rotation) = self.frame_o_world();
        pose3(&origin, &rotation)
    }

    /// Pose of the marker site in frame O.
    pub fn marker_pose_o(&self) -> PlanarPose {
        let (p, r) = self.frame(self.handles.site_marker);
        self.planar_in_o(p, r)
    }

    fn planar_in_o(&self, p_world: Vector3<f64>, r_world: Matrix3<f64>) -> PlanarPose {
        let (o, ro) = self.frame_o_world();
        let p = ro.transpose() * (p_world - o);
        let r = ro.transpose() * r_world;
        PlanarPose {
            x_m: p.x,
            y_m: p.y,
            yaw_rad: r[(1, 0)].atan2(r[(0, 0)]),
        }
    }

    /// Measured inclination (deg) of the object plane: frame O's z against the vertical, which is
    /// gravity's direction (the finger scene tilts gravity, not the fingers).
    pub fn measured_inclination_deg(&self) -> f64 {
        let (_, r) = self.frame_o_world();
        let g = self.data.model_opt().gravity;
        let up = Vector3::new(-g[0], -g[1], -g[2]);
        if up.norm() == 0.0 {
            return arm::plane_inclination_deg(&r.column(2).into_owned());
        }
        let cos = r
            .column(2)
            .normalize()
            .dot(&up.normalize())
            .clamp(-1.0, 1.0);
        cos.acos().to_degrees()
    }

    /// Gravity projected on the object plane, in frame O (m/s²).
    pub fn gravity_in_plane_o(&self) -> [f64; 2] {
        let g = self.data.model_opt().gravity;
        let (_, r) = self.frame_o_world();
        let g_o = r.transpose() * Vector3::new(g[0], g[1], g[2]);
        [g_o.x, g_o.y]
    }

    /// World position of a point given in frame O (m), e.g. for cameras and logging.
    pub fn o_to_world(&self, p_o: Point3<f64>) -> Point3<f64> {
        let (o, r) = self.frame_o_world();
        Point3::from(o + r * p_o.coords)
    }
}

/// An origin and a rotation (columns = the frame's axes) as the rig's value type.
pub fn pose3(origin: &Vector3<f64>, rotation: &Matrix3<f64>) -> vfm_core::Pose3 {
    let r = rotation;
    vfm_core::Pose3 {
        translation_m: [origin.x, origin.y, origin.z],
        rotation: [
            [r[(0, 0)], r[(0, 1)], r[(0, 2)]],
            [r[(1, 0)], r[(1, 1)], r[(1, 2)]],
            [r[(2, 0)], r[(2, 1)], r[(2, 2)]],
        ],
    }
}

fn warning_name(kind: usize) -> &'static str {
    const NAMES: [&str; 8] = [
        "INERTIA",
        "CONTACTFULL",
        "CNSTRFULL",
        "VGEOMFULL",
        "BADQPOS",
        "BADQVEL",
        "BADQACC",
        "BADCTRL",
    ];
    NAMES.get(kind).copied().unwrap_or("OTHER")
}
