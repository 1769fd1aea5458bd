//! The pad–object contact's model. MuJoCo's soft elliptic cone (the MJCF as shipped) lifts the pad
//! off a sliding object that Coulomb's law keeps pressed (docs/reduced-model.md, "The contact
//! regime"): with friction the contact opens after half of its sliding steps and never after a
//! sticking one, and the same contact without friction never opens. [`PadContact::Exact`] keeps
//! MuJoCo's contact for the normal force only (condim 1) and applies the friction itself, as the
//! reduced model does: one Coulomb impulse per step, sticking when the impulse that stops the
//! relative motion lies inside the cone, else sliding on the cone's edge against the predicted
//! motion.

use mujoco_rs::mujoco_c::{mjData, mjModel, mj_jac, mj_jacBody, mj_solveM};
use mujoco_rs::prelude::*;
use nalgebra::{Matrix3, Vector3};

use super::names::{PAD_OBJECT_PAIR, SLEEVE_TIP_BODY, STEER_SHAFT_BODY};
use super::sim::find;
use super::TwinError;

/// How the pad's contact with the object is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum PadContact {
    /// MuJoCo's own contact, as the MJCF ships it (condim 4: sliding and torsional friction in one
    /// soft elliptic cone): what plain MuJoCo steps from the exported model. Its normal force
    /// drops to zero on part of the sliding steps, an artefact of the soft cone.
    #[default]
    Mujoco,
    /// MuJoCo's contact for the normal force only, and the same friction cone (μ, μ, μ_t) applied
    /// exactly, one Coulomb impulse per step: the pad stays on the object as thesis eq. 4.3 says.
    /// The twin's own: plain MuJoCo cannot step it from the MJCF.
    Exact,
}

impl PadContact {
    /// The name records carry, as `--pad-contact` takes it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Mujoco => "mujoco",
            Self::Exact => "exact",
        }
    }
}

/// The exact Coulomb friction of the pad–object contacts, applied between `mj_step1` and
/// `mj_step2` as generalised forces. Its buffers are kept: it runs at every physics step.
#[derive(Debug, Clone)]
pub struct ExactPadFriction {
    geom_pad: usize,
    geom_object: usize,
    body_object: usize,
    /// The sleeve tip carries the pad's share of the sliding friction; the body the sleeve is
    /// mounted on (the shaft's parent) carries the torsion, as the sleeve does not turn with θ.
    body_tip: usize,
    body_base: usize,
    /// Sliding and torsional coefficients (the pair's friction as loaded).
    mu: f64,
    mu_torsion_m: f64,
    /// The pad's normal force of the last step (N): this step's cone.
    normal_n: f64,
    /// The last step's acceleration without this friction, for the predicted velocity.
    free_accel: Vec<f64>,
    /// This step's generalised friction force.
    force: Vec<f64>,
    /// This step's pad contacts: index, point, frame.
    contacts: Vec<(usize, [f64; 3], [f64; 9])>,
    /// Scratch, 3 × nv each: the Jacobians at the contact, the contact's Jacobian and M⁻¹ Jᵀ;
    /// and nv: M⁻¹ times the friction force.
    jac_object_p: Vec<f64>,
    jac_object_r: Vec<f64>,
    jac_tip_p: Vec<f64>,
    jac_base_r: Vec<f64>,
    jacobian: Vec<f64>,
    inv_mass_jt: Vec<f64>,
    friction_accel: Vec<f64>,
}

impl ExactPadFriction {
    /// Takes the friction out of the model's pad–object pair (condim 1) and returns the friction
    /// that replaces it, with the pair's coefficients.
    pub fn install(
        data: &mut MjData<Box<MjModel>>,
        geom_pad: usize,
        geom_object: usize,
        body_object: usize,
    ) -> Result<Self, TwinError> {
        let model = data.model();
        let pair = find(
            model,
            MjtObjBase::mjOBJ_PAIR,
            "contact pair",
            PAD_OBJECT_PAIR,
        )?;
        let body_tip = find(model, MjtObjBase::mjOBJ_BODY, "body", SLEEVE_TIP_BODY)?;
        let shaft = find(model, MjtObjBase::mjOBJ_BODY, "body", STEER_SHAFT_BODY)?;
        let body_base = model.body_parentid()[shaft] as usize;
        let friction = model.pair_friction()[pair];
        let nv = model.ffi().nv as usize;
        // SAFETY: one entry of the pair table changes; nothing holds a reference into it.
        unsafe { data.model_mut().pair_dim_mut()[pair] = 1 };
        Ok(Self {
            geom_pad,
            geom_object,
            body_object,
            body_tip,
            body_base,
            mu: friction[0],
            mu_torsion_m: friction[2],
            normal_n: 0.0,
            free_accel: vec![0.0; nv],
            force: vec![0.0; nv],
            contacts: Vec::new(),
            jac_object_p: vec![0.0; 3 * nv],
            jac_object_r: vec![0.0; 3 * nv],
            jac_tip_p: vec![0.0; 3 * nv],
            jac_base_r: vec![0.0; 3 * nv],
            jacobian: vec![0.0; 3 * nv],
            inv_mass_jt: vec![0.0; 3 * nv],
            friction_accel: vec![0.0; nv],
        })
    }

    /// One physics step with the friction applied.
    pub fn step(&mut self, data: &mut MjData<Box<MjModel>>) {
        data.step1();
        self.force.fill(0.0);
        self.contacts.clear();
        for (i, c) in data.contact().iter().enumerate() {
            if self.is_pad_contact(c.geom) {
                self.contacts.push((i, c.pos, c.frame));
            }
        }
        if self.normal_n > 0.0 && !self.contacts.is_empty() {
            let share_n = self.normal_n / self.contacts.len() as f64;
            for k in 0..self.contacts.len() {
                let (_, pos, frame) = self.contacts[k];
                self.add_contact_friction(data, &pos, &frame, share_n);
            }
        }
        data.qfrc_applied_mut().copy_from_slice(&self.force);
        data.step2();
        self.normal_n = self
            .contacts
            .iter()
            .map(|(i, _, _)| data.contact_force(*i)[0].max(0.0))
            .sum();
        self.free_accel.copy_from_slice(data.qacc());
        if self.force.iter().any(|&f| f != 0.0) {
            solve_mass(data, &mut self.friction_accel, &self.force, 1);
            for (free, friction) in self.free_accel.iter_mut().zip(&self.friction_accel) {
                *free -= friction;
            }
        }
    }

    fn is_pad_contact(&self, geom: [i32; 2]) -> bool {
        let pair = (geom[0] as usize, geom[1] as usize);
        pair == (self.geom_pad, self.geom_object) || pair == (self.geom_object, self.geom_pad)
    }

    /// The Coulomb force of one contact for this step, from its effective mass and the motion it
    /// would have without friction.
    fn add_contact_friction(
        &mut self,
        data: &mut MjData<Box<MjModel>>,
        pos: &[f64; 3],
        frame: &[f64; 9],
        normal_n: f64,
    ) {
        let nv = self.force.len();
        let model: *const mjModel = data.model().ffi();
        // SAFETY: MuJoCo writes 3 × nv Jacobians into buffers of that size, from the kinematics
        // `mj_step1` computed; the bodies exist (resolved at install).
        unsafe {
            let d: *const mjData = data.ffi();
            mj_jac(
                model,
                d,
                self.jac_object_p.as_mut_ptr(),
                self.jac_object_r.as_mut_ptr(),
                pos,
                self.body_object as i32,
            );
            mj_jac(
                model,
                d,
                self.jac_tip_p.as_mut_ptr(),
                std::ptr::null_mut(),
                pos,
                self.body_tip as i32,
            );
            mj_jacBody(
                model,
                d,
                std::ptr::null_mut(),
                self.jac_base_r.as_mut_ptr(),
                self.body_base as i32,
            );
        }
        // rows: the object's slip along the two tangents and its spin about the normal, relative
        // to the pad (no spin row for a contact without torsional friction)
        let axes = [&frame[3..6], &frame[6..9], &frame[0..3]];
        let rows = if self.mu_torsion_m > 0.0 { 3 } else { 2 };
        self.jacobian.fill(0.0);
        for (row, axis) in axes.iter().enumerate().take(rows) {
            let (a, b) = if row < 2 {
                (&self.jac_object_p, &self.jac_tip_p)
            } else {
                (&self.jac_object_r, &self.jac_base_r)
            };
            for k in 0..nv {
                self.jacobian[row * nv + k] = (0..3)
                    .map(|r| axis[r] * (a[r * nv + k] - b[r * nv + k]))
                    .sum();
            }
        }
        solve_mass(data, &mut self.inv_mass_jt, &self.jacobian, 3);
        let dt = data.model().opt().timestep;
        let qvel = data.qvel();
        let mut effective_inv_mass = Matrix3::zeros();
        let mut predicted = Vector3::zeros();
        for a in 0..3 {
            let row = &self.jacobian[a * nv..(a + 1) * nv];
            for b in 0..3 {
                effective_inv_mass[(a, b)] = row
                    .iter()
                    .zip(&self.inv_mass_jt[b * nv..(b + 1) * nv])
                    .map(|(j, x)| j * x)
                    .sum();
            }
            predicted[a] = (0..nv)
                .map(|k| row[k] * (qvel[k] + dt * self.free_accel[k]))
                .sum();
        }
        if rows == 2 {
            // the spin row is zero: keep the system regular, its impulse stays zero
            effective_inv_mass[(2, 2)] = 1.0;
        }
        let Some(stopping) = effective_inv_mass.lu().solve(&(-predicted / dt)) else {
            return;
        };
        let cone = Vector3::new(self.mu, self.mu, self.mu_torsion_m) * normal_n;
        let in_cone_units = stopping.zip_map(&cone, |f, c| if c > 0.0 { f / c } else { 0.0 });
        let inside = in_cone_units.norm_squared() <= 1.0;
        let friction = if inside {
            stopping
        } else {
            // sliding: the cone's edge, the direction that dissipates most against the motion
            let scaled = cone.component_mul(&predicted);
            if scaled.norm() == 0.0 {
                return;
            }
            -cone.component_mul(&scaled) / scaled.norm()
        };
        for k in 0..nv {
            self.force[k] += (0..3)
                .map(|a| self.jacobian[a * nv + k] * friction[a])
                .sum::<f64>();
        }
    }
}

/// x = M⁻¹ y for `n` vectors of length nv (rows), with the factorisation of the present step.
fn solve_mass(data: &mut MjData<Box<MjModel>>, x: &mut [f64], y: &[f64], n: usize) {
    let model: *const mjModel = data.model().ffi();
    // SAFETY: MuJoCo reads the model and the data's factorised mass matrix and uses the data's
    // arena for scratch; x and y are n·nv long and do not alias the data.
    unsafe {
        let data: *mut mjData = data.ffi_mut();
        mj_solveM(model, data, x.as_mut_ptr(), y.as_ptr(), n as i32);
    }
}
