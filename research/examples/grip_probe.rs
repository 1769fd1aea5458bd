//! How much of the asked grip f_b reaches the object: the ball's normal force, averaged over 0.1 s
//! after 0.2 s at rest with the ERM off, per scene, grip and inclination.
use vfm_twin::{Grip, SceneKind, Twin, TwinConfig};

fn main() -> anyhow::Result<()> {
    for scene in [SceneKind::Full, SceneKind::Finger] {
        for incl in [0.0, 20.0, 40.0, 70.0] {
            for grip in [0.03, 0.05, 0.1, 0.5, 2.0] {
                let mut twin = Twin::new(TwinConfig {
                    scene,
                    inclination_deg: incl,
                    grip: Grip::Force { newtons: grip },
                    ..TwinConfig::default()
                })?;
                let at_grip = twin.static_grip_n();
                let p0 = twin.object_pose_o();
                let steps = twin.steps_for(0.2);
                if let Err(e) = twin.step_n(steps) {
                    println!("{scene:?} {incl:>4} deg grip {grip:>5}: static {at_grip:.4} ({:+.1} %), then {e}", (at_grip / grip - 1.0) * 100.0);
                    continue;
                }
                let (mut sum, mut n) = (0.0, 0);
                let window = twin.steps_for(0.1);
                if let Err(e) = twin.step_n_observed(window, |t| {
                    sum += t.ball_normal_force_n();
                    n += 1;
                }) {
                    println!(
                        "{scene:?} {incl:>4} deg grip {grip:>5}: static {at_grip:.4}, then {e}"
                    );
                    continue;
                }
                let p1 = twin.object_pose_o();
                let ball = sum / n as f64;
                println!(
                    "{scene:?} {incl:>4} deg grip {grip:>5}: static {at_grip:.4} ({:+.1} %) rest {ball:.4} ({:+.1} %) creep {:.3} mm",
                    (at_grip / grip - 1.0) * 100.0,
                    (ball / grip - 1.0) * 100.0,
                    ((p1.x_m - p0.x_m).hypot(p1.y_m - p0.y_m)) * 1e3
                );
            }
        }
    }
    Ok(())
}
