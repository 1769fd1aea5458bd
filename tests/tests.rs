//! The integration tests: one binary, one module per area.

mod util;

mod cli;
mod models;
mod recording;
mod twin_physics;
