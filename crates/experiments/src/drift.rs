//! Open-loop drift runs (`vfm sim`): hold θ, spin the ERM, and measure how the object moves.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use vfm_core::Spin;
use vfm_twin::{Twin, TwinConfig, TwinError};

/// What to do during the run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DriftRun {
    pub freq_hz: f64,
    pub spin: Spin,
    pub steer_rad: f64,
    pub duration_s: f64,
    /// Trajectory sampling rate (Hz).
    pub sample_hz: f64,
}

impl DriftRun {
    /// The checks both backends make before running.
    pub fn validate(&self) -> Result<(), TwinError> {
        if !(self.freq_hz.is_finite() && self.freq_hz >= 0.0) {
            return Err(TwinError::InvalidSetting(format!(
                "ERM frequency {} Hz must be >= 0",
                self.freq_hz
            )));
        }
        if !(self.duration_s.is_finite() && self.duration_s > 0.0) {
            return Err(TwinError::InvalidSetting(format!(
                "duration {} s must be > 0",
                self.duration_s
            )));
        }
        if !(self.sample_hz.is_finite() && self.sample_hz > 0.0) {
            return Err(TwinError::InvalidSetting(format!(
                "sample rate {} Hz must be > 0",
                self.sample_hz
            )));
        }
        Ok(())
    }
}

/// One trajectory sample, in frame O.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct TrajectorySample {
    pub t_s: f64,
    pub x_mm: f64,
    pub y_mm: f64,
    pub yaw_deg: f64,
}

/// The run's summary (`vfm sim --json`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DriftSummary {
    pub object: String,
    pub scene: String,
    pub freq_hz: f64,
    pub spin: Spin,
    pub steer_deg: f64,
    /// Mean COM velocity [x, y] in frame O (mm/s), fitted after the ERM's spin-up.
    pub mean_velocity_mm_s: [f64; 2],
    pub speed_mm_s: f64,
    /// Direction of the mean velocity in frame O (deg, -180..180).
    pub drift_direction_deg: f64,
    /// Change of the object's yaw over the run (deg).
    pub rotation_deg: f64,
    /// Grip preload f_b: the sleeve's spring force at rest, after gripping, before the ERM starts
    /// (N).
    pub grip_n: f64,
    /// The sleeve's spring force averaged over the run (N): f_b as the vibration leaves it.
    pub mean_sleeve_force_n: f64,
    /// Inclination of the object plane as measured in the scene (deg).
    pub inclination_deg: f64,
    /// Mean of the pad's contact normal force over the run (N).
    pub mean_pad_normal_n: f64,
    /// The pad contact's model: `mujoco` (MuJoCo's soft cone, as the MJCF ships), `exact` (the
    /// twin's Coulomb friction on MuJoCo's normal contact) or `reduced`.
    #[serde(default)]
    pub pad_contact: String,
    /// Share of the run's physics steps on which the pad's normal force is zero: the pad off the
    /// object (thesis eq. 4.3 keeps it on).
    #[serde(default)]
    pub pad_open_fraction: f64,
    /// Window used for the velocity fit (s, from the ERM start).
    pub fit_window_s: [f64; 2],
    pub sim_time_s: f64,
    pub wall_time_s: f64,
    pub steps: usize,
    pub trajectory: Vec<TrajectorySample>,
}

/// Least-squares slope of `values` against `times`.
pub fn fitted_slope(times: &[f64], values: &[f64]) -> f64 {
    let n = times.len() as f64;
    if times.len() < 2 {
        return 0.0;
    }
    let mt = times.iter().sum::<f64>() / n;
    let mv = values.iter().sum::<f64>() / n;
    let (mut num, mut den) = (0.0, 0.0);
    for (t, v) in times.iter().zip(values) {
        num += (t - mt) * (v - mv);
        den += (t - mt) * (t - mt);
    }
    if den > 0.0 {
        num / den
    } else {
        0.0
    }
}

/// Mean velocity (mm/s, frame O) fitted after the ERM's spin-up: the rotor needs ~3 spin-up time
/// constants (40 ms) to reach speed. Returns the fit's start (s) and [vx, vy].
fn fitted_velocity(trajectory: &[TrajectorySample], duration_s: f64) -> (f64, [f64; 2]) {
    let fit_from_s = (0.12f64).min(duration_s / 3.0);
    let window: Vec<&TrajectorySample> =
        trajectory.iter().filter(|s| s.t_s >= fit_from_s).collect();
    let times: Vec<f64> = window.iter().map(|s| s.t_s).collect();
    let vx = fitted_slope(&times, &window.iter().map(|s| s.x_mm).collect::<Vec<_>>());
    let vy = fitted_slope(&times, &window.iter().map(|s| s.y_mm).collect::<Vec<_>>());
    (fit_from_s, [vx, vy])
}

/// Watches a drift run without changing it (logging, live plots). Every method has a do-nothing
/// default.
pub trait DriftObserver {
    /// After the twin is built and gripped, just before the ERM is started.
    fn on_start(&mut self, _twin: &Twin, _run: &DriftRun) {}
    /// True to be called after every physics step (it costs a call per step; keep [`Self::on_step`]
    /// cheap).
    fn wants_every_step(&self) -> bool {
        false
    }
    /// After every physics step, when [`Self::wants_every_step`].
    fn on_step(&mut self, _twin: &Twin) {}
    /// After every trajectory sample (`sample_hz`), including the first one at the start.
    fn on_sample(&mut self, _twin: &Twin) {}
    /// After [`Self::on_sample`], with the twin to render from (rendering syncs the renderer's
    /// scene from the state; the state itself is left as it is).
    fn on_sample_render(&mut self, _twin: &mut Twin) {}
    /// After the run, with its summary.
    fn on_end(&mut self, _twin: &Twin, _summary: &DriftSummary) {}
}

/// The observer that watches nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl DriftObserver for NoObserver {}

/// Builds the twin, runs the ERM at a fixed θ and reports the drift.
pub fn run_drift(
    config: TwinConfig,
    run: DriftRun,
    on_progress: impl FnMut(f64),
) -> Result<DriftSummary, TwinError> {
    run_drift_observed(config, run, on_progress, &mut NoObserver)
}

/// [`run_drift`] with an observer that sees the twin at every sample (and every step if it asks
/// to).
pub fn run_drift_observed(
    mut config: TwinConfig,
    run: DriftRun,
    mut on_progress: impl FnMut(f64),
    observer: &mut dyn DriftObserver,
) -> Result<DriftSummary, TwinError> {
    run.validate()?;
    let started = Instant::now();
    config.steer_start_rad = run.steer_rad;
    let mut twin = Twin::new(config)?;
    let t0 = twin.sim_time_s();
    let start = twin.object_pose_o();
    observer.on_start(&twin, &run);
    twin.set_erm(run.freq_hz, run.spin);

    let steps_per_sample = twin.steps_for(1.0 / run.sample_hz).max(1);
    let samples = (run.duration_s * run.sample_hz).round() as usize;
    let mut trajectory = Vec::with_capacity(samples + 1);
    let mut record = |twin: &Twin| {
        let p = twin.object_pose_o();
        trajectory.push(TrajectorySample {
            t_s: twin.sim_time_s() - t0,
            x_mm: p.x_m * 1e3,
            y_mm: p.y_m * 1e3,
            yaw_deg: (p.yaw_rad - start.yaw_rad).to_degrees(),
        });
    };
    record(&twin);
    observer.on_sample(&twin);
    observer.on_sample_render(&mut twin);
    let every_step = observer.wants_every_step();
    let (mut grip_sum, mut normal_sum) = (0.0, 0.0);
    let mut open_steps = 0usize;
    for i in 0..samples {
        twin.step_n_observed(steps_per_sample, |twin| {
            if twin.pad_normal_force_n() <= 0.0 {
                open_steps += 1;
            }
            if every_step {
                observer.on_step(twin);
            }
        })?;
        grip_sum += twin.sleeve_force_n();
        normal_sum += twin.pad_normal_force_n();
        record(&twin);
        observer.on_sample(&twin);
        observer.on_sample_render(&mut twin);
        on_progress((i + 1) as f64 / samples as f64);
    }
    let (fit_from_s, [vx, vy]) = fitted_velocity(&trajectory, run.duration_s);
    let end = twin.object_pose_o();
    let n = samples.max(1) as f64;
    let summary = DriftSummary {
        object: twin.config().object.to_string(),
        scene: format!("{:?}", twin.config().scene).to_lowercase(),
        freq_hz: run.freq_hz,
        spin: run.spin,
        steer_deg: run.steer_rad.to_degrees(),
        mean_velocity_mm_s: [vx, vy],
        speed_mm_s: vx.hypot(vy),
        drift_direction_deg: vy.atan2(vx).to_degrees(),
        rotation_deg: (end.yaw_rad - start.yaw_rad).to_degrees(),
        grip_n: twin.static_grip_n(),
        mean_sleeve_force_n: grip_sum / n,
        inclination_deg: twin.measured_inclination_deg(),
        mean_pad_normal_n: normal_sum / n,
        pad_contact: twin.config().pad_contact.name().into(),
        pad_open_fraction: open_steps as f64 / (samples * steps_per_sample).max(1) as f64,
        fit_window_s: [fit_from_s, run.duration_s],
        sim_time_s: twin.sim_time_s() - t0,
        wall_time_s: started.elapsed().as_secs_f64(),
        steps: samples * steps_per_sample,
        trajectory,
    };
    observer.on_end(&twin, &summary);
    Ok(summary)
}

/// The same run on the reduced-order model (`--model reduced`): same fit, same summary fields.
pub fn run_drift_reduced(config: TwinConfig, run: DriftRun) -> Result<DriftSummary, TwinError> {
    use vfm_twin::reduced::{ReducedModel, ReducedParams};
    use vfm_twin::Grip;
    run.validate()?;
    config.validate()?;
    let Grip::Force { newtons } = config.grip else {
        return Err(TwinError::InvalidSetting(
            "the reduced model takes the grip force in newtons".into(),
        ));
    };
    let started = Instant::now();
    let params = ReducedParams::from_model(&config.models, config.object)?;
    let mut model = ReducedModel::new(params, newtons, config.inclination_deg);
    model.place(config.object_start_m, run.steer_rad);
    model.set_erm(run.freq_hz, run.spin);
    let steps_per_sample = model.steps_for(1.0 / run.sample_hz).max(1);
    let samples = (run.duration_s * run.sample_hz).round() as usize;
    let mut trajectory = Vec::with_capacity(samples + 1);
    let record = |m: &ReducedModel, out: &mut Vec<TrajectorySample>| {
        let p = m.object_pose();
        out.push(TrajectorySample {
            t_s: m.time_s(),
            x_mm: p.x_m * 1e3,
            y_mm: p.y_m * 1e3,
            yaw_deg: p.yaw_rad.to_degrees(),
        });
    };
    record(&model, &mut trajectory);
    let mut open_steps = 0usize;
    for _ in 0..samples {
        for _ in 0..steps_per_sample {
            model.step();
            if model.pad_normal_n() <= 0.0 {
                open_steps += 1;
            }
        }
        record(&model, &mut trajectory);
    }
    let (fit_from_s, [vx, vy]) = fitted_velocity(&trajectory, run.duration_s);
    Ok(DriftSummary {
        object: config.object.to_string(),
        scene: "reduced".into(),
        freq_hz: run.freq_hz,
        spin: run.spin,
        steer_deg: run.steer_rad.to_degrees(),
        mean_velocity_mm_s: [vx, vy],
        speed_mm_s: vx.hypot(vy),
        drift_direction_deg: vy.atan2(vx).to_degrees(),
        rotation_deg: model.object_pose().yaw_rad.to_degrees(),
        grip_n: newtons,
        mean_sleeve_force_n: newtons,
        inclination_deg: config.inclination_deg,
        mean_pad_normal_n: f64::NAN,
        pad_contact: "reduced".into(),
        pad_open_fraction: open_steps as f64 / (samples * steps_per_sample).max(1) as f64,
        fit_window_s: [fit_from_s, run.duration_s],
        sim_time_s: model.time_s(),
        wall_time_s: started.elapsed().as_secs_f64(),
        steps: samples * steps_per_sample,
        trajectory,
    })
}
