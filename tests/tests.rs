//! The integration tests: one binary, one module per area.

mod util;

mod camera_window;
mod cli;
mod control;
mod mechanism;
mod models;
mod native_model;
mod recording;
mod rig;
mod twin_physics;
mod vision;
