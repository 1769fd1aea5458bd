//! The thesis' protocols (§5.3) on top of the rig traits and the controllers, with no second code
//! path: closed-loop goals and paths, the mechanism experiments (frequency, objects, inclination),
//! the open-loop drift runs behind `vfm sim`, the camera check on rendered frames, calibration of
//! the twin against the thesis' numbers, and the statistics and plots they report.

pub mod calibrate;
pub mod camera_check;
pub mod cpu_time;
pub mod drift;
mod drift_log;
pub mod full_state;
pub mod goals;
pub mod mechanism;
pub mod paths;
pub mod plot;
pub mod stats;
pub mod sweeps;
pub mod thesis;
pub mod velocity;

pub use drift_log::{TwinLogRates, TwinLogger};
pub use stats::MeanStd;
