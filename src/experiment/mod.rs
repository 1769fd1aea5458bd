//! The thesis' protocols (§5.3) on top of the rig and the controllers: no second code path.

pub mod calibrate;
pub mod goals;
pub mod mechanism;
pub mod paths;
pub mod plot;
pub mod stats;
pub mod velocity;

pub use stats::MeanStd;
