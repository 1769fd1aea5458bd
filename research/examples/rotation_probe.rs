//! Where does the object turn in the full scene? Frame O's own yaw against the object's, during a
//! radial drive. `cargo run --release -p vfm-research --example rotation_probe`
use vfm_core::Spin;
use vfm_twin::{ObjectKind, SceneKind, Twin, TwinConfig};

fn yaw_of(m: &nalgebra::Matrix3<f64>) -> f64 {
    m[(1, 0)].atan2(m[(0, 0)]).to_degrees()
}

fn main() -> anyhow::Result<()> {
    for (alpha_deg, erm) in [(45.0f64, true), (45.0, false), (0.0, true)] {
        let a = alpha_deg.to_radians();
        let r = 0.010;
        let mut t = Twin::new(TwinConfig {
            scene: SceneKind::Full,
            object: ObjectKind::Disk,
            object_start_m: [r * a.cos(), r * a.sin()],
            steer_start_rad: a + std::f64::consts::PI,
            ..Default::default()
        })?;
        t.command_steer(a + std::f64::consts::PI);
        let (_, r0) = t.frame_o_world();
        let o_yaw0 = yaw_of(&r0);
        let body = t
            .model()
            .name_to_id(mujoco_rs::prelude::MjtObjBase::mjOBJ_BODY, "object")
            .unwrap();
        let xm = t.data().xmat()[body];
        let obj_world0 = yaw_of(&nalgebra::Matrix3::from_row_slice(&xm));
        let y0 = t.object_pose_o().yaw_rad.to_degrees();
        if erm {
            t.set_erm(200.0, Spin::Ccw);
        }
        for k in 0..4 {
            t.step_n(t.steps_for(0.1))?;
            let (_, r1) = t.frame_o_world();
            let xm = t.data().xmat()[body];
            let obj_world = yaw_of(&nalgebra::Matrix3::from_row_slice(&xm));
            println!("alpha {alpha_deg} erm {erm} t={:.1}: yaw in O {:+.4}, frame O world-yaw {:+.4}, object world-yaw {:+.4}", 0.1 * (k + 1) as f64,
                t.object_pose_o().yaw_rad.to_degrees() - y0, yaw_of(&r1) - o_yaw0, obj_world - obj_world0);
        }
    }
    Ok(())
}
