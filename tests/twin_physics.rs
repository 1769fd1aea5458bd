//! The stick-slip physics of the full rig (arm + gripper + VFM + disk), as the thesis describes it.

use vfm_core::Spin;
use vfm_twin::{PadContact, SceneKind, Twin, TwinConfig, TwinError};

use crate::util::{angle_diff_deg, drift, full_scene};

const RUN_S: f64 = 0.35;

#[test]
fn erm_drives_the_disk_along_theta_and_reversing_the_spin_reverses_it() {
    let forward = drift(full_scene(0.5, 0.0), 200.0, Spin::Ccw, 0.0, RUN_S);
    let reverse = drift(full_scene(0.5, 0.0), 200.0, Spin::Cw, 0.0, RUN_S);
    assert!(
        forward.mean_velocity_mm_s[0] > 5.0,
        "ccw drift {:?}",
        forward.mean_velocity_mm_s
    );
    assert!(
        reverse.mean_velocity_mm_s[0] < -5.0,
        "cw drift {:?}",
        reverse.mean_velocity_mm_s
    );
    assert!(forward.mean_velocity_mm_s[1].abs() < 0.1 * forward.speed_mm_s);
    // reversal is symmetric to within 10 %
    let ratio = -reverse.mean_velocity_mm_s[0] / forward.mean_velocity_mm_s[0];
    assert!(
        (0.9..1.1).contains(&ratio),
        "reverse/forward speed ratio {ratio}"
    );
}

#[test]
fn with_the_erm_off_the_disk_stays_put_level_and_at_30_degrees() {
    for inclination in [0.0, 30.0] {
        let still = drift(full_scene(0.5, inclination), 0.0, Spin::Ccw, 0.0, 0.5);
        let creep_um_s = still.speed_mm_s * 1e3;
        assert!(
            creep_um_s < 1.0,
            "creep {creep_um_s:.3} um/s at {inclination} deg"
        );
    }
}

#[test]
fn drift_speed_rises_with_frequency_in_the_thesis_range() {
    let speeds: Vec<f64> = [150.0, 200.0, 250.0]
        .iter()
        .map(|&f| drift(full_scene(0.5, 0.0), f, Spin::Ccw, 0.0, RUN_S).speed_mm_s)
        .collect();
    assert!(
        speeds[0] < speeds[1] && speeds[1] < speeds[2],
        "speeds vs frequency {speeds:?}"
    );
    assert!(
        speeds[0] > 1.0,
        "150 Hz already moves the disk at mm/s: {speeds:?}"
    );
    assert!(
        speeds[1] < 30.0,
        "200 Hz stays in the thesis' range (tens of mm/s at most): {speeds:?}"
    );
}

#[test]
fn drift_speed_falls_with_grip_force() {
    let speeds: Vec<f64> = [0.5, 1.0, 1.5]
        .iter()
        .map(|&g| drift(full_scene(g, 0.0), 200.0, Spin::Ccw, 0.0, RUN_S).speed_mm_s)
        .collect();
    assert!(
        speeds[0] > speeds[1] && speeds[1] > speeds[2],
        "speeds vs grip {speeds:?}"
    );
}

#[test]
fn steering_angle_sets_the_drift_direction_within_10_degrees() {
    for theta in [0.0, 90.0, 180.0, 270.0] {
        let run = drift(full_scene(0.5, 0.0), 200.0, Spin::Ccw, theta, RUN_S);
        let error = angle_diff_deg(run.drift_direction_deg, theta);
        assert!(
            error.abs() < 10.0,
            "θ = {theta}: drift towards {:.1}°",
            run.drift_direction_deg
        );
        assert!(run.speed_mm_s > 5.0);
    }
}

#[test]
fn the_disk_turns_only_when_the_pad_force_misses_its_centre_of_mass() {
    // Force through the COM (COM at O): no torque, no rotation.
    let centred = drift(full_scene(0.5, 0.0), 200.0, Spin::Ccw, 0.0, RUN_S);
    // COM 10 mm to the side of O: the pad's force along +x acts at O, lever arm (O - COM) = (0, ∓10
    // mm), torque (O - COM) x f = ±10 mm * f about z (eq. 4.7's lever arm): the disk turns one way
    // or the other. Which way: the pad's tip holds the spin while the surfaces stick, so the slip
    // phases, whose impulse points back (−x), turn it: clockwise with the COM at +y, as the reduced
    // model's exact Coulomb does.
    let turn_with_com_at = |y_mm: f64| {
        let mut config = full_scene(0.5, 0.0);
        config.object_start_m = [0.0, y_mm * 1e-3];
        drift(config, 200.0, Spin::Ccw, 0.0, RUN_S).rotation_deg
    };
    let (left, right) = (turn_with_com_at(10.0), turn_with_com_at(-10.0));
    assert!(
        centred.rotation_deg.abs() < 0.01,
        "centred rotation {:.4}°",
        centred.rotation_deg
    );
    assert!(
        left < -0.05 && left.abs() > 20.0 * centred.rotation_deg.abs(),
        "COM at +10 mm: {left:.4}°"
    );
    assert!(
        right > 0.05,
        "COM at -10 mm turns the other way: {right:.4}°"
    );
}

#[test]
fn arm_inclines_the_object_plane_as_commanded() {
    // The full scene tilts through the arm; the finger scene, with no arm, tilts gravity: both
    // measure the plane against gravity's vertical.
    let finger_scene = |grip_n: f64, inclination_deg: f64| TwinConfig {
        scene: SceneKind::Finger,
        ..full_scene(grip_n, inclination_deg)
    };
    for (scene, inclination) in [
        (full_scene as fn(f64, f64) -> TwinConfig, 0.0),
        (full_scene, 30.0),
        (full_scene, 60.0),
        (finger_scene, 30.0),
    ] {
        let twin = Twin::new(scene(0.5, inclination)).expect("twin");
        let measured = twin.measured_inclination_deg();
        assert!(
            (measured - inclination).abs() < 0.5,
            "commanded {inclination}°, measured {measured:.3}°"
        );
        // gravity really acts through the tilted scene: its in-plane part is g sin(A)
        let g = twin.gravity_in_plane_o();
        let in_plane = g[0].hypot(g[1]);
        assert!(
            (in_plane - 9.81 * inclination.to_radians().sin()).abs() < 0.1,
            "in-plane gravity {in_plane:.3}"
        );
    }
}

#[test]
fn closing_the_gripper_further_squeezes_the_disk_harder() {
    use vfm_twin::Grip;
    let grip_at = |command: u8| {
        let mut config = full_scene(0.0, 0.0);
        config.grip = Grip::GripperCommand { command };
        Twin::new(config).expect("twin").static_grip_n()
    };
    let forces: Vec<f64> = [190u8, 201, 203, 205].iter().map(|&c| grip_at(c)).collect();
    assert!(
        forces[0] < 0.01,
        "open gripper does not squeeze: {forces:?}"
    );
    assert!(
        forces[1] < forces[2] && forces[2] < forces[3],
        "grip vs command {forces:?}"
    );
    assert!(
        forces[3] > 0.5 && forces[3] < 5.0,
        "a few counts past contact give about a newton: {forces:?}"
    );
}

/// The grip asked for is the grip the passive finger feels, within 2 %, from grips far below the
/// disk's weight (0.146 N, which the pad's spring carries too) to 2 N, level to 70°, in both
/// scenes; measured after the object is released, at rest.
#[test]
fn grip_force_set_directly_is_what_the_passive_finger_feels() {
    let mut misses = Vec::new();
    for scene in [SceneKind::Full, SceneKind::Finger] {
        for inclination_deg in [0.0, 35.0, 70.0] {
            for newtons in [0.03, 0.1, 0.5, 2.0] {
                let mut twin = Twin::new(TwinConfig {
                    scene,
                    ..full_scene(newtons, inclination_deg)
                })
                .expect("twin");
                let delivered = twin.static_grip_n();
                // at rest after release (unless gravity pulls a light grip's object down the
                // slope: 0.03 N cannot hold the disk at 70°)
                let start = twin.object_pose_o();
                let (mut sum, mut n) = (0.0, 0);
                let window = twin.steps_for(0.01);
                if twin
                    .step_n_observed(window, |t| {
                        sum += t.ball_normal_force_n();
                        n += 1;
                    })
                    .is_ok()
                {
                    let end = twin.object_pose_o();
                    let slid_mm = (end.x_m - start.x_m).hypot(end.y_m - start.y_m) * 1e3;
                    let at_rest = if slid_mm < 0.01 {
                        sum / n as f64
                    } else {
                        newtons
                    };
                    if (at_rest / newtons - 1.0).abs() > 0.02 {
                        misses.push(format!(
                            "{scene:?} {inclination_deg}° {newtons} N: {at_rest:.4} N at rest"
                        ));
                    }
                }
                if (delivered / newtons - 1.0).abs() > 0.02 {
                    misses.push(format!(
                        "{scene:?} {inclination_deg}° {newtons} N: {delivered:.4} N gripped"
                    ));
                }
            }
        }
    }
    assert!(misses.is_empty(), "grip off by more than 2 %: {misses:#?}");
}

/// With the grip delivered, a light grip that holds the disk in the finger scene holds it in the
/// full scene too (the full scene's grip fell 36 % short at 0.05 N and the disk crept at 40°).
#[test]
fn a_light_grip_holds_the_disk_at_40_degrees_in_both_scenes_with_the_erm_off() {
    for scene in [SceneKind::Full, SceneKind::Finger] {
        let mut twin = Twin::new(TwinConfig {
            scene,
            ..full_scene(0.05, 40.0)
        })
        .expect("twin");
        let start = twin.object_pose_o();
        let steps = twin.steps_for(0.3);
        twin.step_n(steps).expect("holds");
        let end = twin.object_pose_o();
        let moved_mm = (end.x_m - start.x_m).hypot(end.y_m - start.y_m) * 1e3;
        assert!(
            moved_mm < 0.01,
            "{scene:?}: crept {moved_mm:.4} mm in 0.3 s"
        );
    }
}

#[test]
fn a_diverging_simulation_stops_with_a_clear_error() {
    let mut twin = Twin::new(full_scene(0.5, 0.0)).expect("twin");
    twin.data_mut().qvel_mut()[0] = f64::NAN;
    match twin.step_n(100) {
        Err(TwinError::Diverged { reason, .. }) => assert!(
            reason.contains("not finite") || reason.contains("warning"),
            "{reason}"
        ),
        other => panic!("expected a divergence error, got {other:?}"),
    }
}

/// The finger drives the disk as fast on the arm as on a fixed mount: the Gen3 and the 2F-85 around
/// it are not springs that soak up the ERM's vibration (the 2F-85's linkage equalities once were:
/// the full scene drifted 5-6 % slower, models/CHANGELOG.md 2026-12-17).
#[test]
fn the_arm_and_gripper_do_not_soak_up_the_drive() {
    use vfm_twin::{Grip, SceneKind, TwinConfig};
    for freq_hz in [175.0, 200.0] {
        let on_arm = drift(full_scene(0.5, 0.0), freq_hz, Spin::Ccw, 0.0, 0.6).speed_mm_s;
        let fixed = TwinConfig {
            scene: SceneKind::Finger,
            grip: Grip::Force { newtons: 0.5 },
            ..TwinConfig::default()
        };
        let fixed = drift(fixed, freq_hz, Spin::Ccw, 0.0, 0.6).speed_mm_s;
        assert!(
            (on_arm / fixed - 1.0).abs() < 0.03,
            "{freq_hz} Hz: on the arm {on_arm:.2}, fixed mount {fixed:.2} mm/s"
        );
    }
}

/// The viewer's live settings act on the running twin: a new grip reaches the passive finger, a
/// new inclination is where the arm's servos take the object plane.
#[test]
fn grip_and_inclination_change_while_the_twin_runs() {
    let mut twin = Twin::new(full_scene(0.5, 0.0)).expect("twin");
    twin.set_grip_n(1.0).unwrap();
    twin.set_inclination_deg(20.0).unwrap();
    let settle = twin.steps_for(0.6);
    twin.step_n(settle).unwrap();
    let (mut sum, mut n) = (0.0, 0);
    let window = twin.steps_for(0.02);
    twin.step_n_observed(window, |t| {
        sum += t.ball_normal_force_n();
        n += 1;
    })
    .unwrap();
    let grip = sum / n as f64;
    assert!(
        (grip - 1.0).abs() < 0.05,
        "grip {grip:.3} N after asking 1 N"
    );
    let inclination = twin.measured_inclination_deg();
    assert!(
        (inclination - 20.0).abs() < 0.5,
        "inclination {inclination:.2}° after asking 20°"
    );
    assert!(twin.set_inclination_deg(120.0).is_err());
}

/// A run at one inclination can weld the arm at its pose (`ArmMode::Fixed`: seven joints and
/// servos fewer to step): the object plane sits where the servoed arm holds it, the disk drifts as
/// it does on the servoed arm within 2 % at 200 and 250 Hz and 4 % at 150 Hz (measured +3.3 %:
/// the servoed arm's joints take part in the slow stick-slip; welding only joints 1-4 gives the
/// same +3 %, halving or doubling the servo gains moves it < 0.1 %), and a live tilt is refused,
/// not ignored.
#[test]
fn an_arm_welded_at_its_pose_holds_the_plane_and_drives_the_disk_as_the_servoed_one() {
    use vfm_twin::ArmMode;
    for inclination in [0.0, 35.0] {
        let servoed = Twin::new(full_scene(0.5, inclination)).unwrap();
        let mut fixed = Twin::new(TwinConfig {
            arm: ArmMode::Fixed,
            ..full_scene(0.5, inclination)
        })
        .unwrap();
        let (a, b) = (
            servoed.measured_inclination_deg(),
            fixed.measured_inclination_deg(),
        );
        assert!(
            (a - b).abs() < 0.05,
            "{inclination}°: servoed {a:.3}°, fixed {b:.3}°"
        );
        assert!(fixed.model().ffi().nv + 7 == servoed.model().ffi().nv);
        // the welded arm's jointless bodies are fused into their parents, every part still drawn
        assert!(fixed.model().ffi().nbody + 7 <= servoed.model().ffi().nbody);
        assert_eq!(fixed.model().ffi().ngeom, servoed.model().ffi().ngeom);
        // ... and the links' geoms, now on the world, are named after them (the Rerun view)
        assert!(fixed
            .model()
            .name_to_id(
                mujoco_rs::prelude::MjtObjBase::mjOBJ_GEOM,
                "shoulder_link_geom0"
            )
            .is_some());
        assert!(fixed.set_inclination_deg(10.0).is_err());
    }
    // (250 Hz drives the disk out of the grasp within 1 s)
    for (freq_hz, run_s) in [(150.0, 1.0), (200.0, 1.0), (250.0, 0.4)] {
        let servoed = drift(full_scene(0.5, 0.0), freq_hz, Spin::Ccw, 0.0, run_s).speed_mm_s;
        let config = TwinConfig {
            arm: ArmMode::Fixed,
            ..full_scene(0.5, 0.0)
        };
        let fixed = drift(config, freq_hz, Spin::Ccw, 0.0, run_s).speed_mm_s;
        eprintln!("{freq_hz} Hz: servoed {servoed:.3}, fixed {fixed:.3} mm/s");
        let bound = if freq_hz == 150.0 { 0.04 } else { 0.02 };
        assert!(
            (fixed / servoed - 1.0).abs() < bound,
            "{freq_hz} Hz: servoed {servoed:.3}, fixed {fixed:.3} mm/s"
        );
    }
}

#[test]
fn the_exact_pad_contact_keeps_the_pad_on_the_disk_and_drives_it_as_mujocos_contact() {
    // MuJoCo's soft cone lifts the pad off on part of the sliding steps (an artefact: without
    // friction it never opens); the exact Coulomb friction on MuJoCo's normal contact keeps it on,
    // as thesis eq. 4.3 says, and drives the disk as fast.
    for (freq_hz, grip_n) in [(150.0, 0.5), (200.0, 0.5), (200.0, 1.0), (225.0, 0.5)] {
        let exact = drift(
            TwinConfig {
                pad_contact: PadContact::Exact,
                ..full_scene(grip_n, 0.0)
            },
            freq_hz,
            Spin::Ccw,
            0.0,
            RUN_S,
        );
        let soft = drift(full_scene(grip_n, 0.0), freq_hz, Spin::Ccw, 0.0, RUN_S);
        assert_eq!(exact.pad_contact, "exact");
        assert_eq!(
            exact.pad_open_fraction, 0.0,
            "{freq_hz} Hz, {grip_n} N: the exact contact opened"
        );
        if (freq_hz, grip_n) == (200.0, 0.5) {
            assert!(
                soft.pad_open_fraction > 0.1,
                "MuJoCo's cone at 200 Hz, 0.5 N: open on {:.1} % of steps",
                soft.pad_open_fraction * 100.0
            );
        }
        let ratio = exact.speed_mm_s / soft.speed_mm_s;
        assert!(
            (0.95..1.05).contains(&ratio),
            "{freq_hz} Hz, {grip_n} N: exact {:.2} mm/s against MuJoCo's cone {:.2} mm/s",
            exact.speed_mm_s,
            soft.speed_mm_s
        );
        assert!(
            angle_diff_deg(exact.drift_direction_deg, 0.0).abs() < 5.0,
            "the exact contact drives along θ: {:.1}°",
            exact.drift_direction_deg
        );
        assert!((exact.mean_pad_normal_n - soft.mean_pad_normal_n).abs() < 0.03);
    }
}
