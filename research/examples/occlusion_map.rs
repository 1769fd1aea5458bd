//! Ground-truth occlusion map of the object's top face seen from the overhead camera (design aid
//! for the marker boards): `cargo run --release -p vfm-research --example occlusion_map --
//! [inclination_deg]`.
use nalgebra::{Matrix3, Vector3};
use vfm_twin::camera::{pose_kinematically, TwinCamera};
use vfm_twin::{ObjectKind, Twin, TwinConfig};

fn main() -> anyhow::Result<()> {
    let inc: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().unwrap())
        .unwrap_or(0.0);
    let mut twin = Twin::new(TwinConfig {
        object: ObjectKind::Disk,
        ..Default::default()
    })?;
    let camera = TwinCamera::new(&twin)?;
    pose_kinematically(&mut twin, inc, 0.0, 0.0, 0.0)?;
    let body = twin
        .model()
        .name_to_id(mujoco_rs::prelude::MjtObjBase::mjOBJ_BODY, "object")
        .unwrap();
    let xb = twin.data().xpos()[body];
    let pb = Vector3::new(xb[0], xb[1], xb[2]);
    let rb = Matrix3::from_row_slice(&twin.data().xmat()[body]);
    let (cam, _) = camera.pose_world(&twin);
    let groups: [u8; 6] = [1, 1, 1, 0, 0, 0];
    // rows y from +80 to -80 mm, cols x from -80 to +80 mm (1 mm); # hidden, . visible
    let mut y = 80.0;
    while y >= -80.0 {
        let mut line = String::new();
        let mut x = -80.0;
        while x <= 80.0 {
            let p = pb + rb * Vector3::new(x * 1e-3, y * 1e-3, 0.00102);
            let dir = p - cam;
            let (hit, d) = twin.data_mut().ray(
                &[cam.x, cam.y, cam.z],
                &[dir.x, dir.y, dir.z],
                Some(&groups),
                true,
                None,
                None,
            );
            let c = match hit {
                Some(h) if twin.model().geom_bodyid()[h] as usize == body => '.',
                Some(_) if d < 0.995 => '#',
                _ => '.',
            };
            line.push(c);
            x += 1.0;
        }
        println!("{line}");
        y -= 1.0;
    }
    Ok(())
}
