//! VFM Twin: the MuJoCo digital twin and the rig software of the Vibratory Finger Manipulator.

pub mod log;
pub mod twin;
