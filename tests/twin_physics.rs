//! The stick-slip physics of the full rig (arm + gripper + VFM + disk), as the thesis describes it.

use vfm_core::Spin;
use vfm_twin::{SceneKind, Twin, TwinConfig, TwinError};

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

#[test]
fn grip_force_set_directly_is_what_the_passive_finger_feels() {
    for newtons in [0.3, 1.0] {
        let twin = Twin::new(full_scene(newtons, 0.0)).expect("twin");
        assert!(
            (twin.static_grip_n() - newtons).abs() < 0.02,
            "asked {newtons} N, got {:.3}",
            twin.static_grip_n()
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
