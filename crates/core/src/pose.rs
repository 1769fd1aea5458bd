//! Poses: the object's planar pose in frame O, and rigid 3-D poses for what a viewer draws.

use serde::{Deserialize, Serialize};

/// Planar pose of the object (or of a point on it) in frame O (m, rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlanarPose {
    pub x_m: f64,
    pub y_m: f64,
    pub yaw_rad: f64,
}

impl PlanarPose {
    /// Where a point fixed on the object (given in the object's frame, m) is, in frame O; the yaw
    /// is the object's.
    pub fn point(&self, local_m: [f64; 2]) -> PlanarPose {
        let (s, c) = self.yaw_rad.sin_cos();
        let [x, y] = local_m;
        PlanarPose {
            x_m: self.x_m + c * x - s * y,
            y_m: self.y_m + s * x + c * y,
            yaw_rad: self.yaw_rad,
        }
    }
}

/// An angle wrapped into (−π, π].
pub fn wrap_pi(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let w = a.rem_euclid(t);
    if w > std::f64::consts::PI {
        w - t
    } else {
        w
    }
}

/// A rigid pose: `rotation` maps the frame's coordinates to its parent's (its columns are the
/// frame's axes), `translation_m` is the frame's origin in the parent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose3 {
    pub translation_m: [f64; 3],
    /// Row-major 3×3 rotation (MuJoCo's `xmat` layout).
    pub rotation: [[f64; 3]; 3],
}

impl Pose3 {
    pub const IDENTITY: Pose3 = Pose3 {
        translation_m: [0.0; 3],
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    };

    /// From a position and a unit quaternion (w, x, y, z).
    pub fn from_quaternion(xpos: [f64; 3], wxyz: [f64; 4]) -> Self {
        let n = wxyz.iter().map(|v| v * v).sum::<f64>().sqrt();
        let [w, x, y, z] = wxyz.map(|v| v / n);
        Self {
            translation_m: xpos,
            rotation: [
                [
                    1.0 - 2.0 * (y * y + z * z),
                    2.0 * (x * y - w * z),
                    2.0 * (x * z + w * y),
                ],
                [
                    2.0 * (x * y + w * z),
                    1.0 - 2.0 * (x * x + z * z),
                    2.0 * (y * z - w * x),
                ],
                [
                    2.0 * (x * z - w * y),
                    2.0 * (y * z + w * x),
                    1.0 - 2.0 * (x * x + y * y),
                ],
            ],
        }
    }

    /// The rotation as a unit quaternion (w, x, y, z).
    pub fn quaternion_wxyz(&self) -> [f64; 4] {
        let r = self.rotation;
        let trace = r[0][0] + r[1][1] + r[2][2];
        // Shepperd's method: divide by the largest of the four candidates.
        let q = if trace > 0.0 {
            let s = (trace + 1.0).sqrt() * 2.0;
            [
                0.25 * s,
                (r[2][1] - r[1][2]) / s,
                (r[0][2] - r[2][0]) / s,
                (r[1][0] - r[0][1]) / s,
            ]
        } else if r[0][0] > r[1][1] && r[0][0] > r[2][2] {
            let s = (1.0 + r[0][0] - r[1][1] - r[2][2]).sqrt() * 2.0;
            [
                (r[2][1] - r[1][2]) / s,
                0.25 * s,
                (r[0][1] + r[1][0]) / s,
                (r[0][2] + r[2][0]) / s,
            ]
        } else if r[1][1] > r[2][2] {
            let s = (1.0 + r[1][1] - r[0][0] - r[2][2]).sqrt() * 2.0;
            [
                (r[0][2] - r[2][0]) / s,
                (r[0][1] + r[1][0]) / s,
                0.25 * s,
                (r[1][2] + r[2][1]) / s,
            ]
        } else {
            let s = (1.0 + r[2][2] - r[0][0] - r[1][1]).sqrt() * 2.0;
            [
                (r[1][0] - r[0][1]) / s,
                (r[0][2] + r[2][0]) / s,
                (r[1][2] + r[2][1]) / s,
                0.25 * s,
            ]
        };
        let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        q.map(|v| v / n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quaternion_survives_the_matrix_round_trip() {
        let q = [0.5f64.sqrt(), 0.0, 0.5f64.sqrt() * 0.6, 0.5f64.sqrt() * 0.8];
        let back = Pose3::from_quaternion([0.0; 3], q).quaternion_wxyz();
        for (a, b) in q.iter().zip(back) {
            assert!((a - b).abs() < 1e-12, "{q:?} came back as {back:?}");
        }
    }

    #[test]
    fn a_point_on_the_object_turns_with_it() {
        let p = PlanarPose {
            x_m: 1.0,
            y_m: 2.0,
            yaw_rad: std::f64::consts::FRAC_PI_2,
        }
        .point([0.1, 0.0]);
        assert!((p.x_m - 1.0).abs() < 1e-12 && (p.y_m - 2.1).abs() < 1e-12);
    }
}
