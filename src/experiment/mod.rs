//! The thesis' protocols (§5.3) on top of the rig and the controllers: no second code path.

pub mod goals;
pub mod paths;
pub mod stats;

pub use stats::MeanStd;
