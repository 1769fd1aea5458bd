//! The reduced-order model of the mechanism (thesis §4.1.2 plus the pad's mass and suspension,
//! which the drift needs): the pad on its bending-plate spring along ξ and the sleeve's shear along
//! η (both turning with the shaft), the object in the plane, exact Coulomb stick-slip (one friction
//! impulse per step, stick or slip), gravity projected on the object plane, the object's yaw
//! (driven at the contact, off its COM: thesis eq. 4.7) with the pad's torsional friction in one
//! elliptic cone with the sliding friction (eq. 4.8, as MuJoCo's condim-4 contact), the shaft
//! turning as the twin's servo turns it, and the normal direction as the pad on its sleeve spring
//! and the object between the pad and the ball (the ball on its mount's servo), with unilateral
//! contacts as stiff as the twin's (a rigid preloaded normal misses the pad's lift-off, which
//! carries the drift). Its parameters are read from the compiled MuJoCo model, so the two backends
//! cannot drift apart; it runs hundreds of times faster than MuJoCo for fits and sweeps.

use mujoco_rs::prelude::*;
use serde::Serialize;

use super::names::*;
use super::objects::ObjectKind;
use super::scene::{load_scene, ModelSource, SceneKind};
use super::TwinError;
use vfm_core::{PlanarPose, Spin};

/// Physical parameters (SI units).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ReducedParams {
    /// Mass moving with the pad along ξ, η and ζ: pad, sleeve tip and ERM rotor (kg).
    pub pad_mass_kg: f64,
    /// Eccentric mass (kg) and its arm (m).
    pub erm_mass_kg: f64,
    pub erm_arm_m: f64,
    /// Bending-plate stiffness (N/m) and damping (N s/m) along ξ.
    pub plate_stiffness_n_m: f64,
    pub plate_damping_n_s_m: f64,
    /// The sleeve's shear stiffness (N/m) and damping (N s/m) along η, across the plate: with an
    /// object stuck to the pad it is a second lightly damped mode in the plane, the old drive's
    /// motion across a new θ ringing out on it (150 Hz random steps: −11 % per frame without it).
    pub shear_stiffness_n_m: f64,
    pub shear_damping_n_s_m: f64,
    /// ERM spin-up time constant (s).
    pub spin_up_s: f64,
    /// The steering motor as the twin has it: its position servo (gain N m/rad, damping N m s/rad,
    /// torque limit N m, on the motor angle = BEVEL_GEAR_RATIO x θ), the inertia it turns (kg m²)
    /// and the joints' own damping reflected to the motor (N m s/rad).
    pub steer_kp: f64,
    pub steer_kv: f64,
    pub steer_torque_limit_n_m: f64,
    pub steer_inertia_kg_m2: f64,
    pub steer_damping_n_m_s: f64,
    pub object_mass_kg: f64,
    /// The object's moment of inertia about its COM's normal axis (kg m²): driven at the contact,
    /// off its COM, it turns (thesis eq. 4.7).
    pub object_yaw_inertia_kg_m2: f64,
    /// Pad-object Coulomb friction coefficient.
    pub friction: f64,
    /// Torsional friction length (m): the pad's patch resists the object's spin with up to this
    /// times the normal force (thesis eq. 4.8), in one elliptic cone with the sliding friction, as
    /// MuJoCo's condim-4 contact has it.
    pub torsional_friction_m: f64,
    /// Sleeve normal stiffness (N/m) and damping (N s/m).
    pub sleeve_stiffness_n_m: f64,
    pub sleeve_damping_n_s_m: f64,
    /// Contact time constant (s), as the twin's solref.
    pub contact_time_s: f64,
    /// The passive finger's mount along the normal as the finger scene holds it (its opening
    /// slide's position servo): the moving mass (kg), the servo's stiffness (N/m) and its damping
    /// with the slide's (N s/m). The ball rides on it; held rigid, the light grips drift up to 50 %
    /// too fast (docs/reduced-model.md).
    pub ball_mount_mass_kg: f64,
    pub ball_mount_stiffness_n_m: f64,
    pub ball_mount_damping_n_s_m: f64,
}

impl ReducedParams {
    /// Reads the parameters of `object`'s scene from the MJCF (and params.json through it).
    pub fn from_model(source: &ModelSource, object: ObjectKind) -> Result<Self, TwinError> {
        let scene = load_scene(source, SceneKind::Finger, object)?;
        let m = &scene.model;
        let body = |name: &str| {
            m.name_to_id(MjtObjBase::mjOBJ_BODY, name)
                .ok_or_else(|| TwinError::MissingName {
                    kind: "body",
                    name: name.into(),
                })
        };
        let joint = |name: &str| {
            m.name_to_id(MjtObjBase::mjOBJ_JOINT, name)
                .ok_or_else(|| TwinError::MissingName {
                    kind: "joint",
                    name: name.into(),
                })
        };
        let rotor = body("vfm_erm_rotor")?;
        let xi = joint(PAD_JOINTS[0])?;
        let eta = joint(PAD_JOINTS[1])?;
        let sleeve = m
            .name_to_id(MjtObjBase::mjOBJ_ACTUATOR, SLEEVE_ACTUATOR)
            .ok_or_else(|| TwinError::MissingName {
                kind: "actuator",
                name: SLEEVE_ACTUATOR.into(),
            })?;
        let steer = m
            .name_to_id(MjtObjBase::mjOBJ_ACTUATOR, STEER_ACTUATOR)
            .ok_or_else(|| TwinError::MissingName {
                kind: "actuator",
                name: STEER_ACTUATOR.into(),
            })?;
        let (motor, shaft) = (joint(STEER_MOTOR_JOINT)?, joint(STEER_SHAFT_JOINT)?);
        let motor_body = m.jnt_bodyid()[motor] as usize;
        let mount = joint(PASSIVE_OPENING)?;
        let mount_servo = m
            .name_to_id(MjtObjBase::mjOBJ_ACTUATOR, PASSIVE_OPENING)
            .ok_or_else(|| TwinError::MissingName {
                kind: "actuator",
                name: PASSIVE_OPENING.into(),
            })?;
        let mount_mass = m.body_subtreemass()[m.jnt_bodyid()[mount] as usize]
            + m.dof_armature()[m.jnt_dofadr()[mount] as usize];
        let erm_act = m
            .name_to_id(MjtObjBase::mjOBJ_ACTUATOR, ERM_ACTUATOR)
            .ok_or_else(|| TwinError::MissingName {
                kind: "actuator",
                name: ERM_ACTUATOR.into(),
            })?;
        Ok(Self {
            pad_mass_kg: m.body_mass()[body("vfm_pad")?]
                + m.body_mass()[body("vfm_sleeve_tip")?]
                + m.body_mass()[rotor],
            erm_mass_kg: m.body_mass()[rotor],
            erm_arm_m: m.body_ipos()[rotor][0].hypot(m.body_ipos()[rotor][2]),
            plate_stiffness_n_m: m.jnt_stiffness()[xi],
            plate_damping_n_s_m: m.dof_damping()[m.jnt_dofadr()[xi] as usize],
            shear_stiffness_n_m: m.jnt_stiffness()[eta],
            shear_damping_n_s_m: m.dof_damping()[m.jnt_dofadr()[eta] as usize],
            spin_up_s: m.actuator_dynprm()[erm_act][0],
            steer_kp: m.actuator_gainprm()[steer][0],
            steer_kv: -m.actuator_biasprm()[steer][2],
            // no force range: the servo's torque is not limited
            steer_torque_limit_n_m: if m.actuator_forcerange()[steer][1]
                > m.actuator_forcerange()[steer][0]
            {
                m.actuator_forcerange()[steer][1]
            } else {
                f64::INFINITY
            },
            // the motor's rotor about its axis and the armature; the shaft's chain (a few grams at
            // the axis) reflects ~1e-8
            steer_inertia_kg_m2: m.dof_armature()[m.jnt_dofadr()[motor] as usize]
                + inertia_about_axis(m, motor_body, m.jnt_axis()[motor]),
            steer_damping_n_m_s: m.dof_damping()[m.jnt_dofadr()[motor] as usize]
                + m.dof_damping()[m.jnt_dofadr()[shaft] as usize]
                    / (BEVEL_GEAR_RATIO * BEVEL_GEAR_RATIO),
            object_mass_kg: m.body_mass()[body(OBJECT_BODY)?],
            object_yaw_inertia_kg_m2: inertia_about_axis(
                m,
                body(OBJECT_BODY)?,
                m.jnt_axis()[joint(OBJECT_JOINTS[3])?],
            ),
            friction: scene.object.contact.tangential,
            torsional_friction_m: scene.object.contact.torsional_m,
            sleeve_stiffness_n_m: m.actuator_gainprm()[sleeve][0],
            sleeve_damping_n_s_m: -m.actuator_biasprm()[sleeve][2],
            contact_time_s: 1e-4,
            ball_mount_mass_kg: mount_mass,
            ball_mount_stiffness_n_m: m.actuator_gainprm()[mount_servo][0],
            ball_mount_damping_n_s_m: -m.actuator_biasprm()[mount_servo][2]
                + m.dof_damping()[m.jnt_dofadr()[mount] as usize],
        })
    }
}

/// The state and inputs of the reduced model.
#[derive(Debug, Clone)]
pub struct ReducedModel {
    /// Fixed at construction (the step's constants are derived from them once); gravity and the
    /// timestep are read through [`Self::gravity_o`] and [`Self::timestep_s`].
    params: ReducedParams,
    /// Grip preload f_b (N) and gravity (m/s²) in frame O: in-plane x, y and along the normal z.
    grip_n: f64,
    gravity_o: [f64; 3],
    timestep_s: f64,
    k: StepConstants,
    time_s: f64,
    pad_xi_m: f64,
    pad_v_m_s: f64,
    /// The pad's shear along η (m) and its velocity.
    pad_eta_m: f64,
    pad_eta_v_m_s: f64,
    object_m: [f64; 2],
    object_v_m_s: [f64; 2],
    object_yaw_rad: f64,
    object_yaw_rate_rad_s: f64,
    /// The last slip's trust-region shift: the next slip's Newton search starts there.
    slip_shift: f64,
    erm_phase_rad: f64,
    erm_omega_rad_s: f64,
    /// θ's (sin, cos), and the θ they are of.
    steer_sin_cos: (f64, f64),
    steer_sin_cos_at: f64,
    erm_command_rad_s: f64,
    steer_rad: f64,
    steer_rate_rad_s: f64,
    steer_command_rad: f64,
    /// Normal direction (towards the ball): pad and object displacements from rest (m), velocities.
    pad_zeta_m: f64,
    pad_zeta_v: f64,
    object_zeta_m: f64,
    object_zeta_v: f64,
    /// The ball's mount, away from the object (m), and its velocity.
    mount_m: f64,
    mount_v: f64,
    pad_normal_n: f64,
}

impl ReducedModel {
    /// Object plane tilted by `inclination_deg` about O's x axis, as the arm tilts it.
    pub fn new(params: ReducedParams, grip_n: f64, inclination_deg: f64) -> Self {
        let a = inclination_deg.to_radians();
        let gravity_o = [0.0, 9.81 * a.sin(), -9.81 * a.cos()];
        Self {
            params,
            grip_n,
            gravity_o,
            k: StepConstants::new(&params, grip_n, gravity_o),
            timestep_s: 1e-5,
            time_s: 0.0,
            pad_xi_m: 0.0,
            pad_v_m_s: 0.0,
            pad_eta_m: 0.0,
            pad_eta_v_m_s: 0.0,
            object_m: [0.0, 0.0],
            object_v_m_s: [0.0, 0.0],
            object_yaw_rad: 0.0,
            object_yaw_rate_rad_s: 0.0,
            slip_shift: 0.0,
            erm_phase_rad: 0.0,
            erm_omega_rad_s: 0.0,
            steer_sin_cos: (0.0, 1.0),
            steer_sin_cos_at: 0.0,
            erm_command_rad_s: 0.0,
            steer_rad: 0.0,
            steer_rate_rad_s: 0.0,
            steer_command_rad: 0.0,
            pad_zeta_m: 0.0,
            pad_zeta_v: 0.0,
            object_zeta_m: 0.0,
            object_zeta_v: 0.0,
            mount_m: 0.0,
            mount_v: 0.0,
            pad_normal_n: 0.0,
        }
    }

    /// Gravity in frame O (m/s²): in-plane x, y and along the normal z.
    pub fn gravity_o(&self) -> [f64; 3] {
        self.gravity_o
    }

    pub fn timestep_s(&self) -> f64 {
        self.timestep_s
    }

    /// Normal-direction step; returns the pad-object normal force (N).
    fn step_normal(&mut self, f_zeta: f64, dt: f64) -> f64 {
        let p = self.params;
        let StepConstants {
            w_obj,
            w_pad,
            k_p,
            c_p,
            k_w,
            c_w,
            rest_pad_pen,
            rest_ball_pen,
            ..
        } = self.k;
        let pad_pen = rest_pad_pen + self.pad_zeta_m - self.object_zeta_m;
        let ball_pen = rest_ball_pen + self.object_zeta_m - self.mount_m;
        let n_pad = if pad_pen > 0.0 {
            (k_p * pad_pen + c_p * (self.pad_zeta_v - self.object_zeta_v)).max(0.0)
        } else {
            0.0
        };
        let n_ball = if ball_pen > 0.0 {
            (k_w * ball_pen + c_w * (self.object_zeta_v - self.mount_v)).max(0.0)
        } else {
            0.0
        };
        let sleeve = self.grip_n + w_obj + w_pad
            - p.sleeve_stiffness_n_m * self.pad_zeta_m
            - p.sleeve_damping_n_s_m * self.pad_zeta_v;
        self.pad_zeta_v += (sleeve + f_zeta - n_pad - w_pad) / p.pad_mass_kg * dt;
        self.object_zeta_v += (n_pad - n_ball - w_obj) / p.object_mass_kg * dt;
        // the mount about its loaded rest: its servo already holds f_b there (the twin corrects the
        // preload until the ball carries f_b), so only the ball force's swing about f_b moves it
        self.mount_v += (n_ball
            - self.grip_n
            - p.ball_mount_stiffness_n_m * self.mount_m
            - p.ball_mount_damping_n_s_m * self.mount_v)
            * self.k.inv_mount
            * dt;
        self.mount_m += self.mount_v * dt;
        self.pad_zeta_m += self.pad_zeta_v * dt;
        self.object_zeta_m += self.object_zeta_v * dt;
        self.pad_normal_n = n_pad;
        n_pad
    }

    /// The pad-object normal force at the last step (N).
    pub fn pad_normal_n(&self) -> f64 {
        self.pad_normal_n
    }

    pub fn set_erm(&mut self, freq_hz: f64, spin: Spin) {
        self.erm_command_rad_s = spin.sign() * freq_hz * std::f64::consts::TAU;
    }

    pub fn command_steer(&mut self, theta_rad: f64) {
        self.steer_command_rad = theta_rad;
    }

    /// Starts the run at a steering angle and object position without transients.
    pub fn place(&mut self, object_m: [f64; 2], theta_rad: f64) {
        self.object_m = object_m;
        self.steer_rad = theta_rad;
        self.steer_command_rad = theta_rad;
    }

    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    pub fn steer_rad(&self) -> f64 {
        self.steer_rad
    }

    pub fn erm_speed_hz(&self) -> f64 {
        self.erm_omega_rad_s / std::f64::consts::TAU
    }

    pub fn object_pose(&self) -> PlanarPose {
        PlanarPose {
            x_m: self.object_m[0],
            y_m: self.object_m[1],
            yaw_rad: self.object_yaw_rad,
        }
    }

    /// One step of semi-implicit Euler with the friction's impulse chosen exactly at the step.
    pub fn step(&mut self) {
        let p = self.params;
        let dt = self.timestep_s;
        // ERM: first-order spin-up; its reaction on the pad (the eccentric mass at arm l, angle φ
        // about η).
        let alpha = (self.erm_command_rad_s - self.erm_omega_rad_s) / p.spin_up_s;
        self.erm_omega_rad_s += alpha * dt;
        // (one wrap instead of libm's fmod on the hot path: a step turns the rotor far less than a
        // turn, and the subtraction is exact there, so the phase is the same to the bit)
        self.erm_phase_rad += self.erm_omega_rad_s * dt;
        if self.erm_phase_rad >= std::f64::consts::TAU {
            self.erm_phase_rad -= std::f64::consts::TAU;
        } else if self.erm_phase_rad <= -std::f64::consts::TAU {
            self.erm_phase_rad += std::f64::consts::TAU;
        }
        let (s, c) = self.erm_phase_rad.sin_cos();
        let w2 = self.erm_omega_rad_s * self.erm_omega_rad_s;
        let erm_moment = self.k.erm_moment;
        let f_xi = erm_moment * (w2 * c + alpha * s);
        let f_zeta = -erm_moment * (w2 * s - alpha * c);
        // the steering motor's servo on the motor angle, its torque limited, the joints' damping
        // outside it
        let (motor_err, motor_rate) = (
            BEVEL_GEAR_RATIO * (self.steer_command_rad - self.steer_rad),
            BEVEL_GEAR_RATIO * self.steer_rate_rad_s,
        );
        let servo = (p.steer_kp * motor_err - p.steer_kv * motor_rate)
            .clamp(-p.steer_torque_limit_n_m, p.steer_torque_limit_n_m);
        let motor_accel = (servo - p.steer_damping_n_m_s * motor_rate) / p.steer_inertia_kg_m2;
        let steer_accel = motor_accel / BEVEL_GEAR_RATIO;
        self.steer_rate_rad_s += steer_accel * dt;
        self.steer_rad += self.steer_rate_rad_s * dt;
        // (the shaft is still most of the time: its direction is recomputed only when it turned)
        if self.steer_rad.to_bits() != self.steer_sin_cos_at.to_bits() {
            self.steer_sin_cos_at = self.steer_rad;
            self.steer_sin_cos = self.steer_rad.sin_cos();
        }
        let xi_hat = [self.steer_sin_cos.1, self.steer_sin_cos.0];
        let eta_hat = [-xi_hat[1], xi_hat[0]];
        let g_plane = [self.gravity_o[0], self.gravity_o[1]];
        let g_xi = g_plane[0] * xi_hat[0] + g_plane[1] * xi_hat[1];
        let g_eta = g_plane[0] * eta_hat[0] + g_plane[1] * eta_hat[1];
        let normal_n = self.step_normal(f_zeta, dt);
        let spring_n =
            -p.plate_stiffness_n_m * self.pad_xi_m - p.plate_damping_n_s_m * self.pad_v_m_s;
        let pad_drive_n = spring_n + f_xi + p.pad_mass_kg * g_xi;
        let shear_n = -p.shear_stiffness_n_m * self.pad_eta_m
            - p.shear_damping_n_s_m * self.pad_eta_v_m_s
            + p.pad_mass_kg * g_eta;
        // ξ and η turn with the shaft: while it turns (rate Ω), the pad's coordinates feel the
        // rotating frame's Coriolis, Euler and centrifugal terms; the Coriolis ones carry the ξ
        // vibration of the pad and of the eccentric mass whirling on it (its offset l(cos φ, −sin
        // φ) in ξ, ζ) into the η mode, which rings after every turn (MuJoCo, whose slides sit on
        // the shaft, has them) (zero while the shaft is still, most of the time: skipped then)
        let (omega_s, (xi, eta)) = (self.steer_rate_rad_s, (self.pad_xi_m, self.pad_eta_m));
        let (pad_drive_n, shear_n) = if omega_s == 0.0 && steer_accel == 0.0 {
            (pad_drive_n, shear_n)
        } else {
            let (xi_v, eta_v) = (self.pad_v_m_s, self.pad_eta_v_m_s);
            let (erm_xi, erm_xi_v) = (erm_moment * c, -erm_moment * self.erm_omega_rad_s * s);
            let frame_xi = 2.0 * omega_s * p.pad_mass_kg * eta_v
                + steer_accel * p.pad_mass_kg * eta
                + omega_s * omega_s * (p.pad_mass_kg * xi + erm_xi);
            let frame_eta = -2.0 * omega_s * (p.pad_mass_kg * xi_v + erm_xi_v)
                - steer_accel * (p.pad_mass_kg * xi + erm_xi)
                + omega_s * omega_s * p.pad_mass_kg * eta;
            (pad_drive_n + frame_xi, shear_n + frame_eta)
        };

        // Exact Coulomb friction as an impulse per step (Moreau's time-stepping): predict the
        // velocities without friction, then the impulse that would make the pad and the object's
        // point under it move together, spin included; inside the friction cone they stick, else
        // they slip with the impulse on the cone against the relative velocity it leaves (maximal
        // dissipation). The pad moves along ξ on the plate and along η on the sleeve's shear, and
        // does not spin (the sleeve tip is held against the steering); the object is driven at the
        // contact, off its COM, so the impulse also turns it.
        let pad_v = self.pad_v_m_s + pad_drive_n * self.k.inv_pad * dt;
        let pad_eta_v = self.pad_eta_v_m_s + shear_n * self.k.inv_pad * dt;
        // the pad's velocity in frame O: its slides' plus the shaft's turn carrying it
        let (world_xi_v, world_eta_v) = (pad_v - omega_s * eta, pad_eta_v + omega_s * xi);
        let pad_v_o = [
            world_xi_v * xi_hat[0] + world_eta_v * eta_hat[0],
            world_xi_v * xi_hat[1] + world_eta_v * eta_hat[1],
        ];
        let object_v = [
            self.object_v_m_s[0] + g_plane[0] * dt,
            self.object_v_m_s[1] + g_plane[1] * dt,
        ];
        let omega = self.object_yaw_rate_rad_s;
        // the contact (the pad's tip, on the shaft's axis but for the pad's deflection) from the
        // object's COM
        let pad_o = [
            self.pad_xi_m * xi_hat[0] + self.pad_eta_m * eta_hat[0],
            self.pad_xi_m * xi_hat[1] + self.pad_eta_m * eta_hat[1],
        ];
        let lever = [pad_o[0] - self.object_m[0], pad_o[1] - self.object_m[1]];
        let contact = Contact::new(&self.k, lever);
        let rel = [
            pad_v_o[0] - (object_v[0] - omega * lever[1]),
            pad_v_o[1] - (object_v[1] + omega * lever[0]),
            -omega,
        ];
        let impulse = contact.friction_impulse(rel, normal_n * dt, &mut self.slip_shift);
        self.pad_v_m_s = pad_v - (impulse[0] * xi_hat[0] + impulse[1] * xi_hat[1]) * self.k.inv_pad;
        self.pad_eta_v_m_s =
            pad_eta_v - (impulse[0] * eta_hat[0] + impulse[1] * eta_hat[1]) * self.k.inv_pad;
        self.pad_xi_m += self.pad_v_m_s * dt;
        self.pad_eta_m += self.pad_eta_v_m_s * dt;
        self.object_v_m_s = [
            object_v[0] + impulse[0] / p.object_mass_kg,
            object_v[1] + impulse[1] / p.object_mass_kg,
        ];
        self.object_yaw_rate_rad_s = omega
            + (lever[0] * impulse[1] - lever[1] * impulse[0] + impulse[2])
                / p.object_yaw_inertia_kg_m2;
        self.integrate_object(dt);
        self.time_s += dt;
    }

    fn integrate_object(&mut self, dt: f64) {
        self.object_m[0] += self.object_v_m_s[0] * dt;
        self.object_m[1] += self.object_v_m_s[1] * dt;
        self.object_yaw_rad += self.object_yaw_rate_rad_s * dt;
    }

    pub fn step_n(&mut self, n: usize) {
        for _ in 0..n {
            self.step();
        }
    }

    pub fn steps_for(&self, duration_s: f64) -> usize {
        (duration_s / self.timestep_s).round().max(0.0) as usize
    }
}

/// What every step needs of the parameters, derived once at construction: the divisions off the hot
/// path (each the same expression it replaces, so the model steps the same to the bit).
#[derive(Debug, Clone, Copy)]
struct StepConstants {
    inv_m: f64,
    inv_i: f64,
    inv_pad: f64,
    inv_mount: f64,
    /// The eccentric mass times its arm (kg m): its force, and its share of the rotating frame's
    /// terms.
    erm_moment: f64,
    mu: f64,
    mu_t: f64,
    /// Weights along the normal (N); the contacts' stiffness (N/m) and damping (N s/m) as the
    /// twin's solref (pad-object on their pair's mass, ball-object on the object's: on the
    /// object-and-mount pair's, as MuJoCo scales its reference, the hopping light grips agree
    /// worse, 250 Hz / 0.1 N +41 % against +9 %, a spring and damper being only MuJoCo's reference,
    /// not its constraint); their rest penetrations (m).
    w_obj: f64,
    w_pad: f64,
    k_p: f64,
    c_p: f64,
    k_w: f64,
    c_w: f64,
    rest_pad_pen: f64,
    rest_ball_pen: f64,
}

impl StepConstants {
    fn new(p: &ReducedParams, grip_n: f64, gravity_o: [f64; 3]) -> Self {
        let tau = p.contact_time_s;
        let contact = |mass_kg: f64| (mass_kg / (tau * tau), 2.0 * mass_kg / tau);
        let m_pair = p.pad_mass_kg * p.object_mass_kg / (p.pad_mass_kg + p.object_mass_kg);
        let ((k_p, c_p), (k_w, c_w)) = (contact(m_pair), contact(p.object_mass_kg));
        let w_obj = -p.object_mass_kg * gravity_o[2];
        Self {
            inv_m: 1.0 / p.object_mass_kg,
            inv_i: 1.0 / p.object_yaw_inertia_kg_m2,
            inv_pad: 1.0 / p.pad_mass_kg,
            inv_mount: 1.0 / p.ball_mount_mass_kg,
            erm_moment: p.erm_mass_kg * p.erm_arm_m,
            mu: p.friction,
            mu_t: p.torsional_friction_m.max(1e-9),
            w_obj,
            w_pad: -p.pad_mass_kg * gravity_o[2],
            k_p,
            c_p,
            k_w,
            c_w,
            // Rest: the pad-object contact carries f_b + the object's weight, the ball f_b.
            rest_pad_pen: (grip_n + w_obj) / k_p,
            rest_ball_pen: grip_n / k_w,
        }
    }
}

/// The pad-object contact of one step, in contact space (frame O's x, y and the spin about z): the
/// relative velocity (pad minus the object's point under it; spin: the pad's, zero, minus the
/// object's) changes by −W·λ for an impulse λ on the object. Solved scaled by the elliptic cone's
/// coefficients (μ, μ, μ_t, as MuJoCo's condim-4 contact): with λ = diag(μ)·x the cone is the ball
/// |x| ≤ f_N·dt and the operator H = diag(μ)·W·diag(μ) symmetric.
struct Contact {
    /// H's upper triangle: (0,0), (0,1), (0,2), (1,1), (1,2), (2,2).
    h: [f64; 6],
    mu: [f64; 3],
}

/// (H + s·I)⁻¹ for the symmetric H given by its upper triangle, as its upper triangle (the adjugate
/// over the determinant: this runs on every physics step, so by hand); None if singular.
fn inverse_shifted(h: &[f64; 6], s: f64) -> Option<[f64; 6]> {
    let (a, b, c, d, e, f) = (h[0] + s, h[1], h[2], h[3] + s, h[4], h[5] + s);
    let (c00, c01, c02) = (d * f - e * e, c * e - b * f, b * e - c * d);
    let det = a * c00 + b * c01 + c * c02;
    if det.abs() <= f64::MIN_POSITIVE {
        return None;
    }
    let inv = 1.0 / det;
    Some([
        c00 * inv,
        c01 * inv,
        c02 * inv,
        (a * f - c * c) * inv,
        (b * c - a * e) * inv,
        (a * d - b * b) * inv,
    ])
}

/// The symmetric matrix given by its upper triangle, times `v`.
fn symmetric_times(k: &[f64; 6], v: [f64; 3]) -> [f64; 3] {
    [
        k[0] * v[0] + k[1] * v[1] + k[2] * v[2],
        k[1] * v[0] + k[3] * v[1] + k[4] * v[2],
        k[2] * v[0] + k[4] * v[1] + k[5] * v[2],
    ]
}

impl Contact {
    fn new(k: &StepConstants, lever: [f64; 2]) -> Self {
        let (inv_m, inv_i, inv_pad) = (k.inv_m, k.inv_i, k.inv_pad);
        let (dx, dy) = (lever[0], lever[1]);
        let (mu, mu_t) = (k.mu, k.mu_t);
        // W (the pad's inverse mass in the plane, along ξ and η alike, plus the object's at the
        // contact, through the lever), scaled
        let h = [
            (inv_m + dy * dy * inv_i + inv_pad) * mu * mu,
            -dx * dy * inv_i * mu * mu,
            -dy * inv_i * mu * mu_t,
            (inv_m + dx * dx * inv_i + inv_pad) * mu * mu,
            dx * inv_i * mu * mu_t,
            inv_i * mu_t * mu_t,
        ];
        Self {
            h,
            mu: [mu, mu, mu_t],
        }
    }

    /// The friction impulse on the object for relative velocity `rel` and normal impulse `normal`
    /// (f_N·dt): the sticking impulse W⁻¹·rel where it lies inside the cone, else the impulse on
    /// the cone against the relative velocity it leaves (maximal dissipation): x = (H + s·I)⁻¹·g
    /// with g = diag(μ)·rel and s > 0 such that |x| = f_N·dt, the trust-region equation. Newton's
    /// method on 1/(f_N·dt) − 1/|x(s)|, convex and nearly linear in s (Moré and Sorensen): from
    /// either side its first step lands at or past the root, and it converges from there in one to
    /// three more. `last_shift` carries s from slip to slip.
    fn friction_impulse(&self, rel: [f64; 3], normal: f64, last_shift: &mut f64) -> [f64; 3] {
        if normal <= 0.0 {
            return [0.0; 3];
        }
        let g = [
            rel[0] * self.mu[0],
            rel[1] * self.mu[1],
            rel[2] * self.mu[2],
        ];
        let norm_of = |x: &[f64; 3]| (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
        let Some(k) = inverse_shifted(&self.h, 0.0) else {
            return [0.0; 3];
        };
        let mut x = symmetric_times(&k, g);
        if norm_of(&x) <= normal {
            return [x[0] * self.mu[0], x[1] * self.mu[1], x[2] * self.mu[2]]; // sticks
        }
        // Slips: Newton from the last slip's shift where that is a closer start (slips run for many
        // steps in a row with nearly the same answer), else from s = 0.
        let mut s = 0.0;
        let mut k = k;
        if *last_shift > 0.0 {
            if let Some(warm) = inverse_shifted(&self.h, *last_shift) {
                s = *last_shift;
                k = warm;
                x = symmetric_times(&k, g);
            }
        }
        for _ in 0..30 {
            let norm = norm_of(&x);
            if (norm - normal).abs() <= 1e-9 * normal {
                break; // on the cone
            }
            let w = symmetric_times(&k, x);
            s = (s
                + (norm * norm / (x[0] * w[0] + x[1] * w[1] + x[2] * w[2])) * (norm - normal)
                    / normal)
                .max(0.0);
            let Some(next) = inverse_shifted(&self.h, s) else {
                break;
            };
            k = next;
            x = symmetric_times(&k, g);
        }
        *last_shift = s;
        [x[0] * self.mu[0], x[1] * self.mu[1], x[2] * self.mu[2]]
    }
}

/// A body's moment of inertia (kg m²) about an axis through its COM given in the body's frame.
fn inertia_about_axis(m: &MjModel, body: usize, axis: [f64; 3]) -> f64 {
    let q = m.body_iquat()[body];
    let principal = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        q[0], q[1], q[2], q[3],
    ));
    let a = principal.inverse() * nalgebra::Vector3::new(axis[0], axis[1], axis[2]).normalize();
    let i = m.body_inertia()[body];
    i[0] * a[0] * a[0] + i[1] * a[1] * a[1] + i[2] * a[2] * a[2]
}
