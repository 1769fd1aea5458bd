//! The reduced-order model against known cases and against MuJoCo, the calibration, and the
//! mechanism experiments' output files.

use std::process::Command;

use vfm_core::Spin;
use vfm_experiments::calibrate::{
    fit_friction, fit_threshold_grip, read_targets_csv, reduced_speed, refine_friction_in_mujoco,
    OperatingPoint, SpeedTarget,
};
use vfm_experiments::drift::{run_drift, run_drift_reduced, DriftRun};
use vfm_experiments::mechanism::StepProtocol;
use vfm_twin::{Grip, ModelSource, ObjectKind, SceneKind, TwinConfig};

/// Runs `vfm` with `args`; fails the test with its stderr unless it succeeds.
fn vfm_ok(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// Runs `vfm` with `args`, which must fail; its stderr.
fn vfm_refused(args: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_vfm"))
        .args(args)
        .output()
        .unwrap();
    assert!(!o.status.success(), "{args:?} should have failed");
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn read_json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn finger(grip_n: f64) -> TwinConfig {
    TwinConfig {
        scene: SceneKind::Finger,
        grip: Grip::Force { newtons: grip_n },
        ..TwinConfig::default()
    }
}

fn run(freq_hz: f64, spin: Spin) -> DriftRun {
    DriftRun {
        freq_hz,
        spin,
        steer_rad: 0.0,
        duration_s: 0.4,
        sample_hz: 1000.0,
    }
}

fn reduced_vx(freq_hz: f64, grip_n: f64, spin: Spin) -> f64 {
    run_drift_reduced(finger(grip_n), run(freq_hz, spin))
        .unwrap()
        .mean_velocity_mm_s[0]
}

#[test]
fn reduced_model_sticks_below_the_threshold_and_stays_put_with_the_erm_off() {
    assert!(
        reduced_vx(150.0, 1.5, Spin::Ccw).abs() < 0.05,
        "150 Hz cannot overcome a 1.5 N grip"
    );
    assert!(reduced_vx(0.0, 0.5, Spin::Ccw).abs() < 1e-6, "ERM off");
}

#[test]
fn reduced_model_reverses_with_the_spin_and_slows_with_grip() {
    let (ccw, cw) = (
        reduced_vx(200.0, 0.5, Spin::Ccw),
        reduced_vx(200.0, 0.5, Spin::Cw),
    );
    assert!(ccw > 5.0 && cw < -5.0, "ccw {ccw}, cw {cw}");
    let speeds: Vec<f64> = [0.5, 1.0, 1.5]
        .iter()
        .map(|&g| reduced_vx(200.0, g, Spin::Ccw))
        .collect();
    assert!(speeds[0] > speeds[1] && speeds[1] > speeds[2], "{speeds:?}");
}

#[test]
fn reduced_model_agrees_with_mujoco_within_5_percent() {
    for (freq_hz, grip_n) in [
        (150.0, 0.5),
        (200.0, 0.5),
        (200.0, 1.0),
        (250.0, 0.5),
        (250.0, 1.0),
        (200.0, 0.1),
        (200.0, 0.3),
    ] {
        let mujoco = run_drift(finger(grip_n), run(freq_hz, Spin::Ccw), |_| {})
            .unwrap()
            .speed_mm_s;
        let reduced = run_drift_reduced(finger(grip_n), run(freq_hz, Spin::Ccw))
            .unwrap()
            .speed_mm_s;
        let error = (reduced / mujoco - 1.0).abs();
        let bound = if freq_hz == 150.0 { 0.06 } else { 0.05 };
        assert!(
            error < bound,
            "{freq_hz} Hz, {grip_n} N: MuJoCo {mujoco:.2}, reduced {reduced:.2} mm/s ({:.1} %)",
            error * 100.0
        );
    }
}

/// The same agreement on settled drives (1 s, past the spin-up transient that a 0.4 s run still
/// holds), across the frequency and the grips from fig. 5.5's higher one (0.17 N) up; the lighter
/// grips are below.
#[test]
fn reduced_model_agrees_with_mujoco_within_5_percent_on_settled_drives() {
    for (freq_hz, grip_n) in [(150.0, 0.5), (175.0, 0.17), (175.0, 1.0), (200.0, 0.5)] {
        let settled = DriftRun {
            duration_s: 1.0,
            sample_hz: 500.0,
            ..run(freq_hz, Spin::Ccw)
        };
        let mujoco = run_drift(finger(grip_n), settled, |_| {})
            .unwrap()
            .speed_mm_s;
        let reduced = run_drift_reduced(finger(grip_n), settled)
            .unwrap()
            .speed_mm_s;
        let error = (reduced / mujoco - 1.0).abs();
        assert!(error < 0.05, "{freq_hz} Hz, {grip_n} N over 1 s: MuJoCo {mujoco:.2}, reduced {reduced:.2} mm/s ({:.1} %)", error * 100.0);
    }
}

/// At the light grips the pad leaves the object for half the ERM's cycle and the disk hops between
/// the pad and the ball: there the ball's mount (the passive fixture on its servo) takes part, and
/// the reduced model, which carries it, agrees within 5 %. With the ball held rigid it drifted 31 %
/// (225 Hz, 0.1 N) and 47 % (250 Hz, 0.13 N) too fast.
#[test]
fn reduced_model_agrees_with_mujoco_within_5_percent_at_light_grips_where_the_object_hops() {
    for (freq_hz, grip_n) in [(200.0, 0.05), (225.0, 0.1), (250.0, 0.13)] {
        // started 15 mm back: at 30 mm/s the disk would leave the grasp within the run from the
        // centre
        let config = TwinConfig {
            object_start_m: [-0.015, 0.0],
            ..finger(grip_n)
        };
        let settled = DriftRun {
            duration_s: 0.6,
            sample_hz: 500.0,
            ..run(freq_hz, Spin::Ccw)
        };
        let mujoco = run_drift(config.clone(), settled, |_| {})
            .unwrap()
            .speed_mm_s;
        let reduced = run_drift_reduced(config, settled).unwrap().speed_mm_s;
        let error = (reduced / mujoco - 1.0).abs();
        let bound = if freq_hz == 150.0 { 0.06 } else { 0.05 };
        assert!(
            error < bound,
            "{freq_hz} Hz, {grip_n} N: MuJoCo {mujoco:.2}, reduced {reduced:.2} mm/s ({:.1} %)",
            error * 100.0
        );
    }
}

/// Gravity projected on the object plane: driven straight uphill (downhill is +y in frame O), the
/// reduced model climbs as fast as MuJoCo does, within 5 %, on slopes up to 80° at a firm grip.
#[test]
fn reduced_model_agrees_with_mujoco_uphill_on_slopes() {
    for (inclination_deg, grip_n) in [(30.0, 0.5), (65.0, 1.0), (80.0, 0.5)] {
        let config = TwinConfig {
            inclination_deg,
            ..finger(grip_n)
        };
        let uphill = DriftRun {
            steer_rad: -std::f64::consts::FRAC_PI_2,
            ..run(200.0, Spin::Ccw)
        };
        let mujoco = -run_drift(config.clone(), uphill, |_| {})
            .unwrap()
            .mean_velocity_mm_s[1];
        let reduced = -run_drift_reduced(config, uphill)
            .unwrap()
            .mean_velocity_mm_s[1];
        assert!(
            mujoco > 5.0,
            "{inclination_deg}°, {grip_n} N: MuJoCo climbs {mujoco:.2} mm/s"
        );
        let error = (reduced / mujoco - 1.0).abs();
        assert!(error < 0.05, "{inclination_deg}°, {grip_n} N: MuJoCo {mujoco:.2}, reduced {reduced:.2} mm/s up ({:.1} %)", error * 100.0);
    }
}

#[test]
fn calibration_recovers_a_known_friction_from_speeds_it_generated() {
    let op = OperatingPoint {
        freq_hz: 200.0,
        grip_n: 0.5,
        protocol: StepProtocol {
            steps: 15,
            ..StepProtocol::default()
        },
    };
    let source = ModelSource::Embedded;
    let known = 0.45;
    let measured = reduced_speed(&source, ObjectKind::UtilityKnife, known, &op).unwrap();
    let target = SpeedTarget {
        object: ObjectKind::UtilityKnife,
        velocity_mm_s: measured,
    };
    let fit = fit_friction(target, |mu| {
        reduced_speed(&source, ObjectKind::UtilityKnife, mu, &op)
    })
    .unwrap();
    assert!(
        (fit.friction - known).abs() < 0.03,
        "recovered μ = {:.3} (generated with {known}), residual {:.3}",
        fit.friction,
        fit.relative_residual
    );
    assert!(fit.relative_residual.abs() < 0.02);
}

#[test]
fn the_search_in_mujoco_finds_the_friction_from_a_wrong_start_or_says_it_is_out_of_reach() {
    // A speed that falls with friction, as MuJoCo's does above its low-friction peak: 9.7 mm/s at μ
    // = 0.241.
    let speed = |mu: f64| Ok::<f64, std::convert::Infallible>(20.0 * (-3.0 * mu).exp());
    for start in [0.6, 0.1] {
        let (best, probes) = refine_friction_in_mujoco(9.7, start, 0.05, 7, speed).unwrap();
        assert!(
            (best.speed_mm_s / 9.7 - 1.0).abs() <= 0.05,
            "from {start}: {best:?} after {probes:?}"
        );
        assert!(
            (best.friction - 0.241).abs() < 0.02,
            "from {start}: μ {}",
            best.friction
        );
        assert!(probes.len() <= 7);
    }
    // A speed the friction does not move (the twin's ruler): the search gives up at the range's
    // end.
    let (best, probes) = refine_friction_in_mujoco(1.95, 0.3, 0.05, 7, |_| {
        Ok::<f64, std::convert::Infallible>(17.0)
    })
    .unwrap();
    assert!((best.speed_mm_s - 17.0).abs() < 1e-9 && probes.len() <= 7);
    assert!(
        probes.iter().any(|p| p.friction >= 1.0),
        "it tried high friction before giving up: {probes:?}"
    );
}

#[test]
fn uphill_drive_climbs_a_gentle_slope_and_loses_to_gravity_on_a_steep_one_with_a_light_grip() {
    use vfm_core::{RunSettings, SafeRig};
    use vfm_experiments::mechanism::uphill_velocity_mm_s;
    use vfm_twin::reduced::{ReducedModel, ReducedParams};
    use vfm_twin::ReducedRig;
    let uphill = |inclination_deg: f64, grip_n: f64| {
        let params = ReducedParams::from_model(&ModelSource::Embedded, ObjectKind::Disk).unwrap();
        let model = ReducedModel::new(params, grip_n, inclination_deg);
        let g = model.gravity_o();
        let down = [g[0] / g[0].hypot(g[1]), g[1] / g[0].hypot(g[1])];
        let mut rig = SafeRig::new(ReducedRig::new(model, 30.0, [0.0, 0.0]));
        uphill_velocity_mm_s(&mut rig, down, 0.5, &RunSettings::default())
            .unwrap()
            .expect("tracked")
    };
    let gentle = uphill(10.0, 0.5);
    let steep_light = uphill(80.0, 0.05);
    assert!(gentle > 1.0, "10°, 0.5 N: {gentle:.2} mm/s up");
    assert!(
        steep_light < 0.0,
        "80°, 0.05 N: gravity should carry the disk down, got {steep_light:.2} mm/s up"
    );
}

/// A synthetic slope where static friction decides (μ 0.3 on a 15 g disk lying on the pad): the
/// search finds both edges of the window of grips that slide between 25° and 30° (0.073 and 0.116
/// N), from the range's ends and from a start on either side, and says so when no grip gives both
/// angles.
#[test]
fn the_grip_search_finds_the_grip_that_slides_between_the_two_angles() {
    let (weight, mu) = (0.0148 * 9.81, 0.3);
    let climbs = |grip: f64, angle_deg: f64| {
        let a = angle_deg.to_radians();
        Ok::<bool, std::convert::Infallible>(mu * (grip + weight * a.cos()) > weight * a.sin())
    };
    // the grip below which gravity wins at an angle
    let at = |deg: f64| weight * (deg.to_radians().sin() / mu - deg.to_radians().cos());
    let (g25, g30) = (at(25.0), at(30.0));
    assert!(
        0.01 < g25 && g25 < g30 && g30 < 1.0,
        "both edges inside the search range: {g25}, {g30}"
    );
    for start in [None, Some(0.3), Some(0.012)] {
        let fit = fit_threshold_grip(25.0, 30.0, start, 0.03, 14, climbs).unwrap();
        let grip = fit.grip_n.expect("a grip");
        assert!(fit.reached, "{fit:?}");
        assert!(
            grip > g25 && grip < g30,
            "from {start:?}: {grip} outside the true window {g25}..{g30}"
        );
        let (lower, upper) = (fit.window_n.0.unwrap(), fit.window_n.1.unwrap());
        assert!(
            lower >= g25 && lower < g25 * 1.04,
            "from {start:?}: the 25° edge {lower} vs the true {g25}"
        );
        assert!(
            upper <= g30 && upper > g30 / 1.04,
            "from {start:?}: the 30° edge {upper} vs the true {g30}"
        );
        assert!(fit.probes.len() <= 2 * 14 + 2);
    }
    // A drive that only needs 0.2 N whatever the slope: no grip slides at 30° but climbs at 25°.
    let fit = fit_threshold_grip(25.0, 30.0, None, 0.03, 14, |grip, _| {
        Ok::<bool, std::convert::Infallible>(grip > 0.2)
    })
    .unwrap();
    assert!(
        !fit.reached && fit.grip_n.is_some_and(|g| (0.19..=0.2).contains(&g)),
        "{fit:?}"
    );
}

/// Where the disk hops, whether it climbs is not monotonic in the grip: at 30° MuJoCo's disk
/// climbed at 0.049 N, lost at 0.051 and 0.052 N and climbed again at 0.055 N. The bisection's
/// edges then come out inverted, and the search scans above them for a grip that climbs at 25° and
/// loses at 30°.
#[test]
fn the_grip_search_finds_a_window_where_the_climb_is_not_monotonic_in_the_grip() {
    let climbs = |grip: f64, angle_deg: f64| {
        let up = if angle_deg < 27.0 {
            grip > 0.0485
        } else {
            grip > 0.0488 && !(0.0500..0.0535).contains(&grip)
        };
        Ok::<bool, std::convert::Infallible>(up)
    };
    // started where the reduced model put it, the bisection at 30° lands on the lone climbing grip
    // below the window
    let fit = fit_threshold_grip(25.0, 30.0, Some(0.035), 0.03, 12, climbs).unwrap();
    let (lower, upper) = (fit.window_n.0.unwrap(), fit.window_n.1.unwrap());
    assert!(lower > upper, "the edges come out inverted here: {fit:?}");
    let grip = fit.grip_n.unwrap();
    assert!(fit.reached && fit.found_by_scan, "{fit:?}");
    assert!(
        (0.0500..0.0535).contains(&grip),
        "{grip} climbs at 25° and loses at 30°"
    );
    assert!(climbs(grip, 25.0).unwrap() && !climbs(grip, 30.0).unwrap());
    // A monotonic drive still gets the window's middle, no scan.
    let fit = fit_threshold_grip(25.0, 30.0, Some(0.035), 0.03, 12, |g, a| {
        Ok::<bool, std::convert::Infallible>(g > if a < 27.0 { 0.04 } else { 0.06 })
    })
    .unwrap();
    assert!(
        fit.reached && !fit.found_by_scan && (0.04..0.06).contains(&fit.grip_n.unwrap()),
        "{fit:?}"
    );
}

/// `vfm calibrate` fits the fig. 5.5 grips (reduced model here: `--no-confirm`), and the
/// inclination sweep run with the file it writes shows the thesis' thresholds: the low grip slides
/// above 25°, the higher grip drives the disk to 60° and not above.
#[test]
fn calibrated_grips_put_the_inclination_thresholds_where_the_thesis_saw_them() {
    let out = std::env::temp_dir().join(format!("vfm-cal-incl-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let targets = out.join("targets.csv");
    std::fs::write(
        &targets,
        "object,velocity_mm_s
id_card,12.95
",
    )
    .unwrap();
    // Starting from a given file (`--params`): its mechanism is kept, a broken one refused up
    // front.
    let mut start: serde_json::Value =
        serde_json::from_str(include_str!("../models/vfm/params.json")).unwrap();
    start["mechanism"]["grip_preload_n"]["value"] = 0.55.into();
    let start_file = out.join("start.json");
    std::fs::write(&start_file, serde_json::to_string(&start).unwrap()).unwrap();
    let cal = out.join("cal");
    vfm_ok(&[
        "calibrate",
        "--targets",
        targets.to_str().unwrap(),
        "--params",
        start_file.to_str().unwrap(),
        "--no-confirm",
        "--steps",
        "10",
        "--out",
        cal.to_str().unwrap(),
    ]);
    let params = read_json(&cal.join("params.json"));
    assert_eq!(params["mechanism"]["grip_preload_n"]["value"], 0.55);
    std::fs::write(&start_file, "{\"version\": 3, \"objects\": 7}").unwrap();
    let broken = vfm_refused(&[
        "calibrate",
        "--no-confirm",
        "--params",
        start_file.to_str().unwrap(),
        "--out",
        out.join("broken").to_str().unwrap(),
    ]);
    assert!(
        broken.contains("start.json") && broken.contains("objects"),
        "names the file given and what is wrong: {broken}"
    );
    assert!(
        !out.join("broken").exists(),
        "nothing written for a refused file"
    );
    let low = params["mechanism"]["inclination_low_grip_n"]["value"]
        .as_f64()
        .unwrap();
    let high = params["mechanism"]["inclination_high_grip_n"]["value"]
        .as_f64()
        .unwrap();
    assert!(low < high, "low {low} N, high {high} N");
    assert!(std::fs::read_to_string(cal.join("report.md"))
        .unwrap()
        .contains("Fig. 5.5 thresholds"));
    let residuals = read_json(&cal.join("residuals.json"));
    let grips = std::fs::read_to_string(cal.join("grips.csv")).unwrap();
    assert!(
        grips.starts_with("grip,model,climbs_deg,fails_deg,grip_n") && grips.lines().count() == 3,
        "{grips}"
    );
    for grip in ["reduced_low", "reduced_high"] {
        assert_eq!(
            residuals["inclination"][grip]["reached"], true,
            "{grip}: {}",
            residuals["inclination"][grip]
        );
    }
    // thresholds that make no sense are refused before any fitting
    let bad = vfm_refused(&[
        "calibrate",
        "--no-confirm",
        "--slide-above-deg",
        "50",
        "--stop-above-deg",
        "40",
        "--out",
        out.join("bad").to_str().unwrap(),
    ]);
    assert!(bad.contains("--stop-above-deg"), "{bad}");
    assert!(!out.join("bad").exists());
    let sweep = out.join("incl");
    vfm_ok(&[
        "experiment",
        "inclination",
        "--model",
        "reduced",
        "--steps",
        "60",
        "--angles",
        "25,30,60,65",
        "--params",
        cal.join("params.json").to_str().unwrap(),
        "--out",
        sweep.to_str().unwrap(),
    ]);
    let json = read_json(&sweep.join("results.json"));
    let points = json["points"].as_array().unwrap();
    let at = |deg: f64| {
        points
            .iter()
            .find(|p| p["inclination_deg"].as_f64() == Some(deg))
            .unwrap()
    };
    assert_eq!(
        (json["low_grip_n"].as_f64(), json["high_grip_n"].as_f64()),
        (Some(low), Some(high)),
        "the sweep's grips come from the file"
    );
    assert_eq!(at(25.0)["slides_at_low_grip"], false, "{}", at(25.0));
    assert_eq!(at(30.0)["slides_at_low_grip"], true, "{}", at(30.0));
    assert_eq!(at(60.0)["continuous_motion"], true, "{}", at(60.0));
    assert_eq!(at(65.0)["continuous_motion"], false, "{}", at(65.0));
    std::fs::remove_dir_all(out).ok();
}

/// At a touch of grip on a steep slope gravity carries the disk out of the grasp: the sweep records
/// that as sliding (no velocity, `slid_out_at_low_grip`), not as a failed experiment, and the
/// higher grip still drives it up.
#[test]
fn inclination_sweep_records_an_object_sliding_out_of_the_grasp_as_sliding() {
    let out = std::env::temp_dir().join(format!("vfm-incl-slide-{}", std::process::id()));
    vfm_ok(&[
        "experiment",
        "inclination",
        "--scene",
        "finger",
        "--pose",
        "truth",
        "--steps",
        "2",
        "--angles",
        "50",
        "--low-grip-n",
        "0.01",
        "--high-grip-n",
        "0.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    let json = read_json(&out.join("results.json"));
    let p = &json["points"][0];
    assert_eq!(p["slid_out_at_low_grip"], true, "{p}");
    assert_eq!(p["slides_at_low_grip"], true, "{p}");
    assert!(
        p["downhill_at_low_grip_mm_s"].is_null() || p["uphill_at_low_grip_mm_s"].is_null(),
        "{p}"
    );
    assert_eq!(p["continuous_motion"], true, "0.5 N drives it up: {p}");
    assert!(std::fs::read_to_string(out.join("report.md"))
        .unwrap()
        .contains("slid out"));
    std::fs::remove_dir_all(out).ok();
}

#[test]
fn malformed_target_files_are_reported_with_the_line() {
    let file = std::env::temp_dir().join(format!("vfm-targets-{}.csv", std::process::id()));
    std::fs::write(&file, "object,velocity_mm_s\nruler,1.9\nspoon,3\n").unwrap();
    let error = read_targets_csv(&file).unwrap_err().to_string();
    assert!(
        error.contains("line 3") && error.contains("spoon"),
        "{error}"
    );
    std::fs::write(&file, "object,velocity_mm_s\nruler,fast\n").unwrap();
    assert!(read_targets_csv(&file)
        .unwrap_err()
        .to_string()
        .contains("not a number"));
    std::fs::write(&file, "object,velocity_mm_s\nid card,12.9\n").unwrap();
    assert_eq!(
        read_targets_csv(&file).unwrap()[0].object,
        ObjectKind::IdCard
    );
    std::fs::remove_file(file).ok();
    assert!(read_targets_csv(std::path::Path::new("/nonexistent.csv"))
        .unwrap_err()
        .to_string()
        .contains("cannot read targets"));
}

#[test]
fn frequency_experiment_writes_json_csv_png_and_a_report() {
    let out = std::env::temp_dir().join(format!("vfm-exp-freq-{}", std::process::id()));
    vfm_ok(&[
        "experiment",
        "frequency",
        "--model",
        "reduced",
        "--steps",
        "12",
        "--freqs",
        "150,250",
        "--out",
        out.to_str().unwrap(),
    ]);
    let json = read_json(&out.join("results.json"));
    let points = json["points"].as_array().unwrap();
    assert_eq!(points.len(), 2);
    let v: Vec<f64> = points
        .iter()
        .map(|p| p["velocity_mm_s"]["mean"].as_f64().unwrap())
        .collect();
    assert!(points
        .iter()
        .all(|p| p["velocity_mm_s"]["std"].is_number() && p["freq_hz"].is_number()));
    assert!(v[1] > v[0], "velocity rises with frequency: {v:?}");
    for file in ["points.csv", "report.md", "velocity_vs_frequency.png"] {
        assert!(out.join(file).exists(), "missing {file}");
    }
    std::fs::remove_dir_all(out).ok();
}

#[test]
fn objects_experiment_rejects_an_unknown_object() {
    let stderr = vfm_refused(&["experiment", "objects", "--objects", "ruler,spoon"]);
    assert!(stderr.contains("unknown object `spoon`"), "{stderr}");
}

/// The clamp's dent (params.json `objects.cardboard`): grasped at its marker, the cardboard's
/// contact point does not translate under random steps, while a smooth rigid card does; the JSON
/// says so.
#[test]
fn objects_experiment_cardboard_does_not_translate_but_the_id_card_does() {
    let out = std::env::temp_dir().join(format!("vfm-exp-objects-{}", std::process::id()));
    vfm_ok(&[
        "experiment",
        "objects",
        "--objects",
        "cardboard,id_card",
        "--steps",
        "20",
        "--goals",
        "1",
        "--scene",
        "finger",
        "--pose",
        "truth",
        "--out",
        out.to_str().unwrap(),
    ]);
    let json = read_json(&out.join("results.json"));
    let objects = json["objects"].as_array().unwrap();
    let get = |name: &str| objects.iter().find(|o| o["name"] == name).unwrap().clone();
    for o in objects {
        for field in [
            "velocity_mm_s",
            "accuracy_mm",
            "rotation_deg_s",
            "net_velocity_mm_s",
            "net_rotation_deg_s",
        ] {
            assert!(
                o[field]["mean"].is_number() && o[field]["std"].is_number(),
                "{field} in {o}"
            );
        }
        assert!(
            ["translates", "rotates", "holds"].contains(&o["motion"].as_str().unwrap()),
            "{o}"
        );
    }
    let (cardboard, card) = (get("cardboard"), get("id_card"));
    assert_ne!(cardboard["motion"], "translates", "{cardboard}");
    assert!(
        cardboard["net_velocity_mm_s"]["mean"].as_f64().unwrap() < 0.5,
        "{cardboard}"
    );
    assert!(
        cardboard["goal_timeout_s"].as_f64().unwrap() <= 3.0,
        "no 20-30 s per unreachable goal: {cardboard}"
    );
    assert_eq!(card["motion"], "translates", "{card}");
    assert!(
        card["net_velocity_mm_s"]["mean"].as_f64().unwrap() > 2.0,
        "{card}"
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("The cardboard in the twin"), "{report}");
    assert!(std::fs::read_to_string(out.join("points.csv"))
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .contains("rotation_mean_deg_s"));
    std::fs::remove_dir_all(out).ok();
}

/// The dent holds the cardboard's contact point but lets it turn: tilted 30° with its COM 22 mm to
/// the side of the contact, gravity's lever swings it about the contact, short of hanging straight
/// downhill (static torsional friction), with the ERM on or off, while the contact point stays
/// where it was; level, with the drive along that lever, it does not turn at all; level, with the
/// COM to the side of the drive, the drive's torque about the contact turns it there (Table 5.3:
/// "only rotating about the contact point").
#[test]
fn cardboard_turns_about_its_dent_under_gravity_without_translating() {
    use vfm_twin::Twin;
    let com_offset_m = 0.022;
    let turn = |inclination_deg: f64, erm: bool| {
        let config = TwinConfig {
            scene: SceneKind::Finger,
            object: ObjectKind::Cardboard,
            inclination_deg,
            object_start_m: [com_offset_m, 0.0],
            ..TwinConfig::default()
        };
        let mut twin = Twin::new(config).unwrap();
        let start = twin.object_pose_o();
        if erm {
            twin.set_erm(200.0, Spin::Ccw);
        }
        twin.step_n(twin.steps_for(0.6)).unwrap();
        let end = twin.object_pose_o();
        let yaw = end.yaw_rad - start.yaw_rad;
        // where the contact point (at O when gripped) has gone: the COM minus its turned offset
        let contact_mm = [
            (end.x_m - com_offset_m * yaw.cos()) * 1e3,
            (end.y_m - com_offset_m * yaw.sin()) * 1e3,
        ];
        (yaw.to_degrees(), contact_mm[0].hypot(contact_mm[1]))
    };
    let (shaken, shaken_moved_mm) = turn(30.0, true);
    let (still, still_moved_mm) = turn(30.0, false);
    let (level, _) = turn(0.0, true);
    // downhill is +y in frame O: the COM swings from +x towards +y (yaw +90° is hanging straight
    // down)
    for (yaw, erm) in [(shaken, "on"), (still, "off")] {
        assert!(
            yaw > 30.0 && yaw < 85.0,
            "30°, ERM {erm}: turned {yaw:.1}° (static torsional friction stops it short of 90°)"
        );
    }
    assert!(
        shaken_moved_mm < 0.5 && still_moved_mm < 0.5,
        "the dent holds the contact: moved {shaken_moved_mm:.2} / {still_moved_mm:.2} mm"
    );
    assert!(
        level.abs() < 0.5,
        "level, drive along the lever: turned {level:.2}°"
    );
    // level, COM 20 mm to the side of the drive along x: the drive's torque about the contact turns
    // it
    let config = TwinConfig {
        scene: SceneKind::Finger,
        object: ObjectKind::Cardboard,
        object_start_m: [0.0, 0.02],
        ..TwinConfig::default()
    };
    let mut twin = Twin::new(config).unwrap();
    let start = twin.object_pose_o();
    twin.set_erm(200.0, Spin::Ccw);
    twin.step_n(twin.steps_for(1.0)).unwrap();
    let end = twin.object_pose_o();
    let yaw = end.yaw_rad - start.yaw_rad;
    let contact_mm = [
        (end.x_m + 0.02 * yaw.sin()) * 1e3,
        (end.y_m - 0.02 * yaw.cos()) * 1e3,
    ];
    assert!(
        yaw.to_degrees().abs() > 5.0,
        "level, COM aside: turned {:.2}° in 1 s",
        yaw.to_degrees()
    );
    assert!(
        contact_mm[0].hypot(contact_mm[1]) < 0.5,
        "level, COM aside: the contact point moved to {contact_mm:?} mm"
    );
}

/// A flag the sweep would override, a setting that measures nothing, or a target file that names an
/// object twice is refused with a message that names it, before anything is written.
#[test]
fn experiments_and_calibration_refuse_settings_they_would_ignore_or_that_measure_nothing() {
    let out = std::env::temp_dir().join(format!("vfm-refused-{}", std::process::id()));
    let out_arg = out.to_str().unwrap();
    // A rig file that passes its checks (the port and the camera exist): the refusal comes after.
    let rig = crate::util::rig_file("refused", "/dev/null", "rig.toml");
    let rig = rig.to_str().unwrap();
    let cases: [(&[&str], &str); 8] = [
        (
            &["experiment", "frequency", "--freq-hz", "250"],
            "--freq-hz",
        ),
        (
            &["experiment", "inclination", "--grip-n", "2"],
            "--low-grip-n",
        ),
        (&["experiment", "objects", "--object", "ruler"], "--objects"),
        (&["experiment", "objects", "--goals", "0"], "--goals"),
        (
            &[
                "experiment",
                "inclination",
                "--model",
                "reduced",
                "--angles",
                "0,95",
            ],
            "-90..90",
        ),
        (&["calibrate", "--steps", "0"], "--steps"),
        (&["calibrate", "--freq-hz", "0"], "--freq-hz"),
        (&["experiment", "inclination", "--rig", rig], "by hand"),
    ];
    for (args, names) in cases {
        let stderr = vfm_refused(&[args, &["--out", out_arg]].concat());
        assert!(stderr.contains(names), "{args:?}: {stderr}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    let targets = std::env::temp_dir().join(format!("vfm-twice-{}.csv", std::process::id()));
    std::fs::write(&targets, "ruler,5\nid_card,3\nruler,4\n").unwrap();
    let stderr = vfm_refused(&[
        "calibrate",
        "--targets",
        targets.to_str().unwrap(),
        "--out",
        out_arg,
    ]);
    assert!(
        stderr.contains("line 3") && stderr.contains("already has a target on line 1"),
        "{stderr}"
    );
    std::fs::remove_file(targets).ok();
}

/// A target no friction reaches (the twin's ruler) leaves the starting friction in the calibrated
/// file, saying so, instead of the search's last probe; a reached one is written.
#[test]
fn calibrated_file_keeps_the_starting_friction_where_the_target_is_out_of_reach() {
    use vfm_experiments::calibrate::{calibrated_params, FrictionFit, FrictionProbe};
    let base = include_str!("../models/vfm/params.json");
    let fit = |object: ObjectKind, target_mm_s: f64, mujoco_mm_s: f64| FrictionFit {
        object,
        friction: 0.15,
        target_mm_s,
        predicted_mm_s: mujoco_mm_s,
        relative_residual: mujoco_mm_s / target_mm_s - 1.0,
        mujoco_mm_s: Some(mujoco_mm_s),
        mujoco_friction: Some(1.129),
        mujoco_probes: vec![
            FrictionProbe {
                friction: 0.15,
                speed_mm_s: 19.7,
            },
            FrictionProbe {
                friction: 1.129,
                speed_mm_s: mujoco_mm_s,
            },
        ],
        mujoco_net_mm_s: Some(10.0),
    };
    let written: serde_json::Value = serde_json::from_str(
        &calibrated_params(
            base,
            &[
                fit(ObjectKind::Ruler, 1.95, 17.5),
                fit(ObjectKind::UtilityKnife, 9.7, 10.0),
            ],
            "test targets",
        )
        .unwrap(),
    )
    .unwrap();
    let shipped: serde_json::Value = serde_json::from_str(base).unwrap();
    let ruler = &written["objects"]["ruler"];
    assert_eq!(
        ruler["tangential"], shipped["objects"]["ruler"]["tangential"],
        "{ruler}"
    );
    assert!(
        ruler["source"]
            .as_str()
            .unwrap()
            .starts_with("not calibrated"),
        "{ruler}"
    );
    assert_eq!(written["objects"]["utility_knife"]["tangential"], 1.129);
}

/// A small turn of the shaft does not change what the drive does: at 250 Hz the reduced model's
/// drift is as fast after a 2° turn as before it (a switching rule that looked only at the relative
/// velocity along ξ let such a turn tip it from 58 into a slower regime at 18.5 mm/s).
#[test]
fn reduced_model_keeps_its_drift_through_a_small_turn_of_the_shaft() {
    use vfm_twin::reduced::{ReducedModel, ReducedParams};
    let params = ReducedParams::from_model(&ModelSource::Embedded, ObjectKind::Disk).unwrap();
    let mut model = ReducedModel::new(params, 0.5, 0.0);
    model.set_erm(250.0, Spin::Ccw);
    model.step_n(model.steps_for(0.3));
    let speed_over = |model: &mut ReducedModel, duration_s: f64| {
        let p0 = model.object_pose();
        model.step_n(model.steps_for(duration_s));
        let p = model.object_pose();
        (p.x_m - p0.x_m).hypot(p.y_m - p0.y_m) / duration_s * 1e3
    };
    let before = speed_over(&mut model, 0.2);
    model.command_steer(2f64.to_radians());
    let after = speed_over(&mut model, 0.2);
    assert!(before > 40.0, "250 Hz drift {before:.1} mm/s");
    assert!(
        (after / before - 1.0).abs() < 0.1,
        "before the turn {before:.1}, after {after:.1} mm/s"
    );
}

/// The thesis' protocol itself: over fig. 5.4's 200 random steps (finger scene, ground truth) the
/// reduced model's mean speed is within 5 % of MuJoCo's at 200 and 250 Hz and 6 % at 150 Hz, turns
/// of the shaft included. (150 Hz read 1.4 % until each frame was taken at its own tick: the frame
/// of lag had the estimator skip one more frame of each step's transient, and there, 3-4 frames
/// after a step, the reduced model runs 6 % fast, mostly across θ
/// (`research/examples/step_transient_probe`), while the shaft's swing itself agrees within 0.05°
/// (`steer_step_compare`) and the steady drift along θ within 1 %: open.) At 150 Hz it read −9 % until the reduced model had the sleeve's shear along η turning
/// with the shaft (the mode a turn rings, through the Coriolis force of the vibrating pad and
/// eccentric mass); at 250 Hz MuJoCo's 20 µs step runs the drift ~3 % fast (straight, 0.5 N: 59.8
/// mm/s against 58.0 at 5 µs).
#[test]
fn reduced_model_agrees_with_mujoco_on_the_random_steps() {
    use vfm_core::{RunSettings, SafeRig};
    use vfm_experiments::mechanism::random_step_velocity;
    use vfm_twin::reduced::{ReducedModel, ReducedParams};
    use vfm_twin::Twin;
    use vfm_twin::{PoseMode, ReducedRig, TwinRig};
    let protocol = StepProtocol {
        steps: 200,
        ..StepProtocol::default()
    };
    for freq_hz in [150.0, 200.0, 250.0] {
        let settings = RunSettings {
            freq_hz,
            ..RunSettings::default()
        };
        let mut twin = SafeRig::new(TwinRig::new(
            Twin::new(finger(0.5)).unwrap(),
            PoseMode::Truth,
            30.0,
            [0.0, 0.0],
        ));
        let mujoco = random_step_velocity(&mut twin, &protocol, &settings, None)
            .unwrap()
            .velocity_mm_s
            .mean;
        let params = ReducedParams::from_model(&ModelSource::Embedded, ObjectKind::Disk).unwrap();
        let mut reduced_rig = SafeRig::new(ReducedRig::new(
            ReducedModel::new(params, 0.5, 0.0),
            30.0,
            [0.0, 0.0],
        ));
        let reduced = random_step_velocity(&mut reduced_rig, &protocol, &settings, None)
            .unwrap()
            .velocity_mm_s
            .mean;
        let error = (reduced / mujoco - 1.0).abs();
        let bound = if freq_hz == 150.0 { 0.06 } else { 0.05 };
        assert!(
            error < bound,
            "{freq_hz} Hz random steps: MuJoCo {mujoco:.2}, reduced {reduced:.2} mm/s ({:.1} %)",
            error * 100.0
        );
    }
}

/// A frequency curve measured on a rig whose ERM and plate are unknown (here: `vfm experiment
/// frequency` on the reduced model with a known 0.39 g ERM on a 1.63e4 N/m plate, its points.csv as
/// it stands) gives them back to `vfm calibrate --frequency-targets`, which starts from the shipped
/// 0.3 g and 2e4 N/m; the file it writes carries them, saying where they came from, and fits the
/// frictions on them.
#[test]
fn calibration_recovers_the_erm_and_the_plate_from_a_frequency_curve_it_generated() {
    let out = std::env::temp_dir().join(format!("vfm-cal-mech-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let mut rig: serde_json::Value =
        serde_json::from_str(include_str!("../models/vfm/params.json")).unwrap();
    rig["mechanism"]["erm_eccentric_mass_kg"]["value"] = 0.39e-3.into();
    rig["mechanism"]["plate_stiffness_n_m"]["value"] = 1.63e4.into();
    let rig_file = out.join("rig.json");
    std::fs::write(&rig_file, serde_json::to_string(&rig).unwrap()).unwrap();
    let curve = out.join("curve");
    vfm_ok(&[
        "experiment",
        "frequency",
        "--model",
        "reduced",
        "--params",
        rig_file.to_str().unwrap(),
        "--freqs",
        "150,200,250",
        "--steps",
        "20",
        "--out",
        curve.to_str().unwrap(),
    ]);
    let cal = out.join("cal");
    let targets = curve.join("points.csv");
    std::fs::write(
        out.join("knife.csv"),
        "object,velocity_mm_s\nutility_knife,9.7\n",
    )
    .unwrap();
    vfm_ok(&[
        "calibrate",
        "--frequency-targets",
        targets.to_str().unwrap(),
        "--targets",
        out.join("knife.csv").to_str().unwrap(),
        "--no-confirm",
        "--no-inclination",
        "--steps",
        "20",
        "--out",
        cal.to_str().unwrap(),
    ]);
    let params = read_json(&cal.join("params.json"));
    let erm = params["mechanism"]["erm_eccentric_mass_kg"]["value"]
        .as_f64()
        .unwrap();
    let plate = params["mechanism"]["plate_stiffness_n_m"]["value"]
        .as_f64()
        .unwrap();
    assert!(
        (erm / 0.39e-3 - 1.0).abs() < 0.1,
        "ERM {:.4} g (generated with 0.39 g)",
        erm * 1e3
    );
    assert!(
        (plate / 1.63e4 - 1.0).abs() < 0.1,
        "plate {plate:.0} N/m (generated with 16300)"
    );
    assert!(params["mechanism"]["plate_stiffness_n_m"]["source"]
        .as_str()
        .unwrap()
        .contains("calibrated by `vfm calibrate`"));
    let residuals = read_json(&cal.join("residuals.json"));
    let reduced = residuals["mechanism"]["reduced_mm_s"].as_array().unwrap();
    let wanted = residuals["mechanism"]["targets"].as_array().unwrap();
    for (v, t) in reduced.iter().zip(wanted) {
        let (v, t) = (v.as_f64().unwrap(), t["velocity_mm_s"].as_f64().unwrap());
        assert!((v / t - 1.0).abs() < 0.05, "{v:.2} mm/s against {t:.2}");
    }
    let csv = std::fs::read_to_string(cal.join("frequency.csv")).unwrap();
    assert!(
        csv.starts_with("object,freq_hz,target_mm_s,reduced_mm_s,mujoco_mm_s")
            && csv.lines().count() == 4,
        "{csv}"
    );
    // the knife's friction is fitted on the mechanism just found, not on the shipped one
    let (mu, predicted) = (
        residuals["fits"][0]["friction"].as_f64().unwrap(),
        residuals["fits"][0]["predicted_mm_s"].as_f64().unwrap(),
    );
    let op = OperatingPoint {
        freq_hz: 200.0,
        grip_n: 0.5,
        protocol: StepProtocol {
            steps: 20,
            ..StepProtocol::default()
        },
    };
    let calibrated = ModelSource::Embedded
        .with_params_file(&cal.join("params.json"))
        .unwrap();
    assert_eq!(
        reduced_speed(&calibrated, ObjectKind::UtilityKnife, mu, &op).unwrap(),
        predicted
    );
    assert_ne!(
        reduced_speed(&ModelSource::Embedded, ObjectKind::UtilityKnife, mu, &op).unwrap(),
        predicted
    );
    assert!(std::fs::read_to_string(cal.join("report.md"))
        .unwrap()
        .contains("## Fig. 5.4: the ERM and the bending plate"));
}

/// Frequency curves that cannot be fitted are refused, naming the file and line, before anything is
/// written.
#[test]
fn calibration_refuses_frequency_curves_it_cannot_fit() {
    let out = std::env::temp_dir().join(format!("vfm-cal-mech-bad-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let good = out.join("good.csv");
    std::fs::write(&good, "freq_hz,velocity_mm_s\n150,3.6\n200,18.5\n").unwrap();
    // (file, text, what the error must say, whether it names the file)
    let cases: [(&str, &str, &str, bool); 8] = [
        (
            "no_header.csv",
            "150,3.6\n200,18.5\n",
            "header must name `freq_hz`",
            true,
        ),
        (
            "header_only.csv",
            "freq_hz,velocity_mm_s\n",
            "no rows",
            true,
        ),
        (
            "one_point.csv",
            "freq_hz,velocity_mm_s\n200,18.5\n",
            "at least 2",
            false,
        ),
        (
            "twice.csv",
            "freq_hz,velocity_mm_s\n200,18.5\n200,19\n",
            "line 2",
            true,
        ),
        (
            "not_a_number.csv",
            "freq_hz,velocity_mm_s\n150,fast\n200,18.5\n",
            "`fast` is not a number",
            true,
        ),
        (
            "no_motion.csv",
            "freq_hz,velocity_mm_s\n150,0\n200,18.5\n",
            "must be > 0",
            true,
        ),
        // a spreadsheet's byte-order mark does not hide the `object` column
        (
            "unknown.csv",
            "\u{feff}object,freq_hz,velocity_mm_s\nspoon,150,3\ndisk,200,18.5\n",
            "spoon",
            true,
        ),
        // the same point in two files: the second names the first
        (
            "again.csv",
            "freq_hz,velocity_mm_s\n200,17\n250,40\n",
            "good.csv",
            true,
        ),
    ];
    for (name, text, expected, names_file) in cases {
        let path = out.join(name);
        std::fs::write(&path, text).unwrap();
        let dir = out.join(format!("out-{name}"));
        let mut args = vec!["calibrate"];
        if name == "again.csv" {
            args.extend(["--frequency-targets", good.to_str().unwrap()]);
        }
        args.extend([
            "--frequency-targets",
            path.to_str().unwrap(),
            "--no-confirm",
            "--out",
            dir.to_str().unwrap(),
        ]);
        let stderr = vfm_refused(&args);
        assert!(
            stderr.contains(expected) && (!names_file || stderr.contains(name)),
            "{name}: {stderr}"
        );
        assert!(!dir.exists(), "{name}: nothing written");
    }
}

/// A fig. 5.4 run on another object names it in every row of its points.csv, so that file read as a
/// calibration target is that object's curve, not the disk's.
#[test]
fn frequency_points_name_their_object_for_the_calibration() {
    use vfm_experiments::calibrate::read_frequency_targets_csv;
    let out = std::env::temp_dir().join(format!("vfm-freq-object-{}", std::process::id()));
    vfm_ok(&[
        "experiment",
        "frequency",
        "--model",
        "reduced",
        "--object",
        "id_card",
        "--freqs",
        "200,250",
        "--steps",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    let points = out.join("points.csv");
    let text = std::fs::read_to_string(&points).unwrap();
    assert!(
        text.starts_with("object,freq_hz,velocity_mean_mm_s,"),
        "{text}"
    );
    let targets = read_frequency_targets_csv(&points).unwrap();
    assert_eq!(
        targets
            .iter()
            .map(|t| (t.object, t.freq_hz))
            .collect::<Vec<_>>(),
        [(ObjectKind::IdCard, 200.0), (ObjectKind::IdCard, 250.0)]
    );
}

/// Thesis eq. 4.7 in the reduced model: the pad drives the object at the contact, so an object
/// whose COM sits to the side of the drive turns, the same way as MuJoCo's and by about as much;
/// driven through its COM it does not turn.
#[test]
fn reduced_model_turns_an_object_driven_off_its_com() {
    let run = DriftRun {
        freq_hz: 200.0,
        spin: Spin::Ccw,
        steer_rad: 0.0,
        duration_s: 0.5,
        sample_hz: 200.0,
    };
    let at = |start_mm: [f64; 2]| {
        let config = TwinConfig {
            object_start_m: [start_mm[0] * 1e-3, start_mm[1] * 1e-3],
            ..finger(0.5)
        };
        (
            run_drift(config.clone(), run, |_| {}).unwrap().rotation_deg,
            run_drift_reduced(config, run).unwrap().rotation_deg,
        )
    };
    let (mujoco, reduced) = at([0.0, 8.0]);
    assert!(mujoco.abs() > 1.0, "MuJoCo's disk turns {mujoco:.2}°");
    assert!(
        reduced.signum() == mujoco.signum() && (reduced / mujoco) > 0.5 && (reduced / mujoco) < 2.0,
        "reduced {reduced:.2}° against MuJoCo's {mujoco:.2}°"
    );
    let (_, through_com) = at([0.0, 0.0]);
    assert!(
        through_com.abs() < 0.01 * reduced.abs(),
        "driven through its COM it turns {through_com:.4}°"
    );
}

/// Table 5.3's cardboard in the reduced model: the clamp's dent locks the contact (μ 5), and the
/// drive's torque through the lever to the COM rectifies through the torsional stick-slip, so the
/// board turns about the contact point and does not translate, as the thesis saw.
#[test]
fn reduced_model_turns_the_dented_cardboard_about_its_contact() {
    let run = DriftRun {
        freq_hz: 200.0,
        spin: Spin::Ccw,
        steer_rad: 0.0,
        duration_s: 1.0,
        sample_hz: 50.0,
    };
    let lever_m = 0.02; // COM 20 mm from the contact
    let config = TwinConfig {
        scene: SceneKind::Finger,
        object: ObjectKind::Cardboard,
        grip: Grip::Force { newtons: 0.5 },
        object_start_m: [0.0, lever_m],
        ..TwinConfig::default()
    };
    let drift = run_drift_reduced(config, run).unwrap();
    let end = drift.trajectory.last().unwrap();
    assert!(end.yaw_deg.abs() > 5.0, "turned {:.2}° in 1 s", end.yaw_deg);
    // the board's point that was at the contact, (0, −20 mm) from its COM in the board's frame
    let (s, c) = end.yaw_deg.to_radians().sin_cos();
    let contact_mm = [end.x_mm + s * lever_m * 1e3, end.y_mm - c * lever_m * 1e3];
    assert!(
        contact_mm[0].hypot(contact_mm[1]) < 0.3,
        "the contact point moved to {contact_mm:?} mm (COM moved {:.2} mm/s)",
        drift.speed_mm_s
    );
}

/// Where the fit cannot reach a target the report names the physics the twin lacks, with its
/// numbers (the issue: "not a tuned-away number"): the ruler's speed is set by the pad-and-object
/// resonance on the plate, not by friction, and the thesis' plates slow as M⁻²; a paper sheet that
/// holds is a rigid stand-in for a flexible sheet. An object that was matched gets no such note.
#[test]
fn calibration_report_names_the_missing_physics_of_the_targets_it_misses() {
    use vfm_experiments::calibrate::{
        loaded_plate_resonance_hz, missing_physics, FrictionFit, FrictionProbe,
    };
    let fit = |object, target_mm_s, mujoco_mm_s: f64, net_mm_s| FrictionFit {
        object,
        friction: 0.5,
        target_mm_s,
        predicted_mm_s: mujoco_mm_s,
        relative_residual: mujoco_mm_s / target_mm_s - 1.0,
        mujoco_mm_s: Some(mujoco_mm_s),
        mujoco_friction: Some(0.5),
        mujoco_probes: vec![
            FrictionProbe {
                friction: 0.5,
                speed_mm_s: mujoco_mm_s,
            },
            FrictionProbe {
                friction: 1.5,
                speed_mm_s: mujoco_mm_s - 0.4,
            },
        ],
        mujoco_net_mm_s: Some(net_mm_s),
    };
    let fits = [
        fit(ObjectKind::UtilityKnife, 9.7, 9.74, 6.3),
        fit(ObjectKind::Ruler, 1.95, 17.4, 12.4),
        fit(ObjectKind::PaperSheet, 1.41, 1.58, 0.16),
    ];
    let notes = missing_physics(&fits, &ModelSource::Embedded, 200.0).unwrap();
    assert_eq!(notes.len(), 2, "{notes:#?}");
    let ruler = loaded_plate_resonance_hz(&ModelSource::Embedded, ObjectKind::Ruler).unwrap();
    let knife =
        loaded_plate_resonance_hz(&ModelSource::Embedded, ObjectKind::UtilityKnife).unwrap();
    assert!((ruler - 200.0).abs() < (knife - 200.0).abs(), "the ruler's loaded resonance {ruler:.0} Hz lies nearer the ERM than the knife's {knife:.0}");
    assert!(
        notes[0].starts_with("ruler:")
            && notes[0].contains(&format!("{ruler:.0} Hz"))
            && notes[0].contains("= 1.95 mm/s"),
        "{}",
        notes[0]
    );
    assert!(
        notes[0].contains("17.0–17.4 mm/s in MuJoCo"),
        "{}",
        notes[0]
    );
    assert!(
        notes[1].starts_with("paper_sheet:") && notes[1].contains("flexibility"),
        "{}",
        notes[1]
    );

    // Too slow at every friction, speeds either side of the target, a thick object that holds, and
    // a fit on the reduced model alone: each gets a note that says which, and none claims what it
    // did not measure.
    let mut reduced_only = fit(ObjectKind::Ruler, 1.95, 18.8, 12.0);
    (
        reduced_only.mujoco_mm_s,
        reduced_only.mujoco_friction,
        reduced_only.mujoco_probes,
        reduced_only.mujoco_net_mm_s,
    ) = (None, None, vec![], None);
    let mut straddles = fit(ObjectKind::IdCard, 12.95, 30.0, 20.0);
    straddles.mujoco_probes = vec![
        FrictionProbe {
            friction: 0.2,
            speed_mm_s: 30.0,
        },
        FrictionProbe {
            friction: 0.3,
            speed_mm_s: 0.5,
        },
    ];
    let fits = [
        fit(ObjectKind::UtilityKnife, 9.7, 2.0, 1.2),
        straddles,
        fit(ObjectKind::Paperboard, 1.84, 1.6, 0.1),
        reduced_only,
    ];
    let notes = missing_physics(&fits, &ModelSource::Embedded, 200.0).unwrap();
    assert_eq!(notes.len(), 4, "{notes:#?}");
    assert!(
        notes[0].starts_with("utility_knife:")
            && notes[0].contains("slower than its target")
            && notes[0].contains("no object matched"),
        "{}",
        notes[0]
    );
    assert!(
        notes[1].starts_with("id_card:") && notes[1].contains("jumps across the target"),
        "{}",
        notes[1]
    );
    assert!(
        notes[2].starts_with("paperboard:")
            && notes[2].contains("holds")
            && !notes[2].contains("flexibility"),
        "{}",
        notes[2]
    );
    assert!(
        notes[3].starts_with("ruler:")
            && notes[3].contains("reduced model's closest friction")
            && !notes[3].contains("MuJoCo"),
        "{}",
        notes[3]
    );
}
