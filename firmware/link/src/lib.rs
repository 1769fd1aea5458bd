//! Host driver for the VFM finger: framing, sequence numbers, timeouts, retries and reconnects
//! over a serial port, plus a virtual finger that serves the real firmware logic on a pty.
//!
//! ```no_run
//! use vfm_link::{Link, LinkConfig, virtual_finger};
//! let finger = virtual_finger::spawn(Default::default())?;
//! let mut link = Link::open(finger.path(), LinkConfig::default())?;
//! link.ping()?;
//! link.home()?;
//! link.wait_homed(std::time::Duration::from_secs(5))?;
//! link.set_steering_angle_deg(45.0)?;
//! link.set_erm(200, vfm_link::Spin::Forward)?;
//! # Ok::<(), vfm_link::LinkError>(())
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod error;
mod link;
pub mod virtual_finger;

pub use error::LinkError;
pub use link::{FirmwareInfo, Link, LinkConfig, LinkStats};
pub use vfm_proto::{
    Faults, FirmwareVersion, HomingState, NakReason, Reply, Request, Spin, Telemetry,
    PROTOCOL_VERSION,
};
/// The crates this driver speaks, re-exported so users need only one dependency.
pub use {vfm_logic, vfm_proto};
