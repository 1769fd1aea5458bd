//! VFM Twin: the MuJoCo digital twin and the rig software of the Vibratory Finger Manipulator.

pub mod control;
pub mod experiment;
pub mod rig;
pub mod log;
pub mod twin;
pub mod vision;
