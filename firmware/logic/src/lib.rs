//! Board-independent logic of the VFM finger: steering PI loop, homing, ERM drive, host watchdog.
//!
//! `no_std`, allocation-free and free of I/O: a board (the NUCLEO, the QEMU build, or the host's
//! virtual finger) feeds it decoded requests, the time in milliseconds and sensor readings, and
//! applies the actuator outputs it returns. [`SimPlant`] stands in for the motors and sensors.
#![cfg_attr(not(test), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod config;
mod encoder;
mod erm;
mod finger;
mod homing;
mod pi;
mod plant;
mod server;
mod time;
mod watchdog;

pub use config::FingerConfig;
pub use encoder::EncoderExtender;
pub use erm::{erm_drive, BridgeDirection, ErmDrive};
pub use finger::{ActuatorOutputs, Finger, SensorInputs};
pub use homing::{Homing, HomingCommand};
pub use pi::{PiConfig, PiController};
pub use plant::{PlantConfig, SimPlant};
pub use server::FingerServer;
pub use time::elapsed_ms;
pub use watchdog::HostWatchdog;

/// Version of this firmware logic, reported in [`vfm_proto::Reply::Pong`].
pub const FIRMWARE_VERSION: vfm_proto::FirmwareVersion = vfm_proto::FirmwareVersion {
    major: 0,
    minor: 1,
    patch: 0,
};
