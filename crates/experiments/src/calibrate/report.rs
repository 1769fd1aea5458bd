//! What `vfm calibrate` writes about its fits: the CSV tables and the report's sections (the
//! command writes the files; the words and numbers are made here).

use std::fmt::Write as _;

use serde::Serialize;

use super::*;

/// The fig. 5.5 grips: fitted on the reduced model, searched again in MuJoCo from there.
#[derive(Debug, Serialize)]
pub struct InclinationFit {
    pub thresholds: InclinationThresholds,
    pub object: &'static str,
    pub reduced_low: GripFit,
    pub reduced_high: GripFit,
    /// MuJoCo's searches (the values written), when confirmed.
    pub low: Option<GripFit>,
    pub high: Option<GripFit>,
    /// MuJoCo at twice the fitted high grip, above the stop threshold: true means the loss is the
    /// grip giving way to gravity (more grip climbs), not the ERM's drive as in the thesis.
    pub doubled_high_grip_climbs: Option<bool>,
}

impl InclinationFit {
    pub fn written(&self) -> (&GripFit, &GripFit) {
        (
            self.low.as_ref().unwrap_or(&self.reduced_low),
            self.high.as_ref().unwrap_or(&self.reduced_high),
        )
    }
}

/// `grips.csv`: the fig. 5.5 grips, one row per model and grip.
pub fn grips_csv(fit: &InclinationFit) -> String {
    let mut csv = String::from(
        "grip,model,climbs_deg,fails_deg,grip_n,window_low_n,window_high_n,reached,drives\n",
    );
    let cell = |v: Option<f64>| v.map(|g| format!("{g:.4}")).unwrap_or_default();
    for (name, reduced, mujoco) in [
        ("low", &fit.reduced_low, &fit.low),
        ("high", &fit.reduced_high, &fit.high),
    ] {
        for (model, f) in [("reduced", Some(reduced)), ("mujoco", mujoco.as_ref())] {
            if let Some(f) = f {
                let _ = writeln!(
                    csv,
                    "{name},{model},{},{},{},{},{},{},{}",
                    f.climbs_deg,
                    f.fails_deg,
                    cell(f.grip_n),
                    cell(f.window_n.0),
                    cell(f.window_n.1),
                    f.reached,
                    f.probes.len()
                );
            }
        }
    }
    csv
}

/// The report's fig. 5.5 section.
pub fn inclination_report(fit: &InclinationFit) -> String {
    let grip =
        |f: &GripFit| {
            let edge = |e: Option<f64>| e.map(|g| format!("{g:.3}")).unwrap_or_else(|| "?".into());
            match f.grip_n {
                Some(g) if f.found_by_scan => format!(
                "{g:.3} N (edges inverted, {}° from {} N, {}° to {} N: found by a scan above them)",
                f.climbs_deg, edge(f.window_n.0), f.fails_deg, edge(f.window_n.1)
            ),
                Some(g) => format!(
                    "{g:.3} N (window {}–{} N)",
                    edge(f.window_n.0),
                    edge(f.window_n.1)
                ),
                None => "none in range".into(),
            }
        };
    let mut table = String::new();
    for (name, reduced, mujoco) in [
        ("low grip", &fit.reduced_low, &fit.low),
        ("higher grip", &fit.reduced_high, &fit.high),
    ] {
        let written = mujoco.as_ref().unwrap_or(reduced);
        let _ = writeln!(
            table,
            "| {name} | climbs at {:.0}°, gravity wins at {:.0}° | {} | {} | {} |",
            written.climbs_deg,
            written.fails_deg,
            grip(reduced),
            mujoco
                .as_ref()
                .map(grip)
                .unwrap_or_else(|| "not searched".into()),
            if written.reached {
                "yes"
            } else {
                "no: no grip found with both (probes in residuals.json)"
            }
        );
    }
    let why = match fit.doubled_high_grip_climbs {
        Some(true) => format!(
            "At twice the fitted higher grip the disk climbs at {:.0}° too: in the twin the loss above {:.0}° is that grip giving way to gravity, \
             not the ERM's drive running out as in the thesis (with a weaker ERM, ~0.21 g instead of 0.3, the twin's drive does run out above 60°, \
             but only within about ±2.5 % of that mass and at the cost of Table 5.3's ID card: docs/experiments.md, \"What fig. 5.5 needs of the twin\").",
            fit.thresholds.stop_above_deg + fit.thresholds.margin_deg,
            fit.thresholds.stop_above_deg
        ),
        Some(false) => format!(
            "At twice the fitted higher grip the disk does not climb at {:.0}° either: the drive, not the grip, runs out (as in the thesis).",
            fit.thresholds.stop_above_deg + fit.thresholds.margin_deg
        ),
        None => String::new(),
    };
    format!(
        "\n## Fig. 5.5 thresholds: the two grips\n\nThe thesis does not state its grips (no force feedback). Each is searched by straight uphill drives of the {} \
         ({} s, continuous motion above 1 mm/s): on the reduced model, then in MuJoCo from there (the file gets MuJoCo's value). \
         The grip written is the geometric middle of the window between the grip that starts to climb at the lower angle and the most that still loses at the upper one; \
         where those edges come out inverted (the hopping disk's climb is not monotonic in the grip), the least of a few grips above them that does both. \
         Where the grip is a fraction of the object's weight the two models part: MuJoCo's pad contact opens while the surfaces slide \
         (its convex contact model), the reduced model's keeps exact Coulomb complementarity (docs/reduced-model.md).\n\n\
         | grip | target | reduced model | MuJoCo | both angles |\n|---|---|---|---|---|\n{table}\n{why}\n",
        fit.object, crate::mechanism::UPHILL_DRIVE_S
    )
}

/// `frequency.csv`: the fig. 5.4 targets against the fitted mechanism's speeds.
pub fn frequency_csv(fit: &MechanismFit) -> String {
    // mujoco_mm_s empty: not confirmed (`--no-confirm`), or the object left the grasp (the last
    // column)
    let mut csv =
        String::from("object,freq_hz,target_mm_s,reduced_mm_s,mujoco_mm_s,mujoco_left_grasp\n");
    for (i, t) in fit.targets.iter().enumerate() {
        let (mujoco, left) = match fit.mujoco_mm_s.as_ref().map(|v| v[i]) {
            Some(Some(v)) => (format!("{v:.3}"), "false"),
            Some(None) => (String::new(), "true"),
            None => (String::new(), ""),
        };
        let _ = writeln!(
            csv,
            "{},{},{:.3},{:.3},{mujoco},{left}",
            t.object, t.freq_hz, t.velocity_mm_s, fit.reduced_mm_s[i]
        );
    }
    csv
}

/// The report's fig. 5.4 section.
pub fn mechanism_report(fit: Option<&MechanismFit>) -> String {
    let Some(fit) = fit else {
        return "Not fitted: the ERM's eccentric mass and the bending plate's stiffness keep the file's values (the thesis gives fig. 5.4 only as a figure; \
                `--frequency-targets` fits them to a measured curve, e.g. the points.csv of `vfm experiment frequency --rig rig/rig.toml`).\n\n"
            .to_string();
    };
    let mut table = String::new();
    for (i, t) in fit.targets.iter().enumerate() {
        let rel = |v: f64| format!("{v:.2} ({:+.0} %)", (v / t.velocity_mm_s - 1.0) * 100.0);
        let mujoco = match fit.mujoco_mm_s.as_ref().map(|v| v[i]) {
            Some(Some(v)) => rel(v),
            Some(None) => "left the grasp".into(),
            None => "—".into(),
        };
        let _ = writeln!(
            table,
            "| {} | {} | {:.2} | {} | {mujoco} |",
            t.object,
            t.freq_hz,
            t.velocity_mm_s,
            rel(fit.reduced_mm_s[i])
        );
    }
    let g = |kg: f64| kg * 1e3;
    let mut edge = String::new();
    if fit.at_search_edge {
        edge += "\n\n**At the edge of the search**: the best values lie two octaves from the start or at the range's end (ERM 0.05–3 g, plate 1e3–2e5 N/m); \
                 the curve may want values beyond (start from a file nearer them with `--params`), or physics the twin lacks.";
    }
    if fit.budget_exhausted {
        edge += "\n\n**Not converged**: a pattern search stopped on its evaluation budget before its finest step.";
    }
    let against = match fit.mujoco_against_reduced() {
        Some(d) => format!(
            "MuJoCo runs the full scene (the arm and the gripper around the finger): here it reads {:+.0} % against the reduced model on average (docs/reduced-model.md); \
             \"left the grasp\": the random walk could not keep an object that fast in the grasp.",
            d * 100.0
        ),
        None => String::new(),
    };
    let spread = if fit.equally_good_erm_kg.0 == fit.equally_good_erm_kg.1
        && fit.equally_good_plate_n_m.0 == fit.equally_good_plate_n_m.1
    {
        "No other value probed comes within twice the best misfit (plus a 1 % RMS floor)"
            .to_string()
    } else {
        format!(
            "Equally good within the data (misfit within twice the best plus a 1 % RMS floor): ERM {:.4}–{:.4} g, plate {:.0}–{:.0} N/m (the ERM's force and the plate trade along a ridge; \
             curves of two objects of different mass narrow it)",
            g(fit.equally_good_erm_kg.0),
            g(fit.equally_good_erm_kg.1),
            fit.equally_good_plate_n_m.0,
            fit.equally_good_plate_n_m.1
        )
    };
    format!(
        "## Fig. 5.4: the ERM and the bending plate\n\nFitted first (every friction and grip below is fitted with them) on the reduced model, {} evaluations: \
         ERM eccentric mass {:.4} g (was {:.4} g), plate stiffness {:.0} N/m (was {:.0} N/m); RMS speed residual {:.1} % (reduced model){}. {spread}. \
         {against}{edge}\n\n\
         | object | ERM (Hz) | target (mm/s) | reduced model (mm/s) | MuJoCo twin (mm/s) |\n|---|---|---|---|---|\n{table}\n",
        fit.evaluations,
        g(fit.fitted.erm_eccentric_mass_kg),
        g(fit.start.erm_eccentric_mass_kg),
        fit.fitted.plate_stiffness_n_m,
        fit.start.plate_stiffness_n_m,
        fit.rms_relative_residual() * 100.0,
        match (&fit.mujoco_mm_s, fit.mujoco_rms_relative_residual()) {
            (Some(_), Some((r, n))) => format!(", {:.1} % in MuJoCo over the {n} of {} points whose object stayed in the grasp", r * 100.0, fit.targets.len()),
            (Some(_), None) => ", none in MuJoCo: every object left the grasp".to_string(),
            (None, _) => String::new(),
        },
    )
}
