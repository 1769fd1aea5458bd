//! A virtual finger: the real `vfm-logic` firmware logic and simulated plant, served on a pty.
//!
//! The host-side end is an ordinary tty device (`/dev/pts/N`), so code written for the real
//! finger's `/dev/ttyACM0` runs unchanged against it.

use std::io::{self, Read, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

use serialport::{SerialPort, TTYPort};
/// The parameter and output types of a virtual finger, re-exported for convenience.
pub use vfm_logic::{ActuatorOutputs, FingerConfig, PlantConfig};
use vfm_logic::{Finger, FingerServer, SimPlant};
use vfm_proto::{Spin, MAX_ENCODED_FRAME_LEN};

use crate::error::LinkError;
use crate::link::{Link, LinkConfig};

/// What to simulate.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VirtualFingerConfig {
    /// Firmware logic parameters.
    pub finger: FingerConfig,
    /// Simulated hardware.
    pub plant: PlantConfig,
}

/// Ground truth of the simulated hardware, for tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantSnapshot {
    /// True shaft angle from the switch edge, deg.
    pub shaft_angle_deg: f32,
    /// ERM speed, Hz (negative in reverse).
    pub erm_hz: f32,
    /// What the firmware logic commanded last.
    pub outputs: ActuatorOutputs,
    /// The ERM frequency the firmware was asked for, Hz (negative in reverse).
    pub erm_commanded_hz: f32,
    /// The ERM's duty cycle (1: continuous).
    pub erm_duty_cycle: f32,
    /// The ERM's pulse period, ms.
    pub erm_pulse_period_ms: u16,
    /// Simulated milliseconds since spawn.
    pub sim_ms: u32,
}

impl Default for PlantSnapshot {
    /// A finger at rest as it powers up: ERM off and driven continuously (duty cycle 1).
    fn default() -> Self {
        Self {
            shaft_angle_deg: 0.0,
            erm_hz: 0.0,
            outputs: ActuatorOutputs::default(),
            erm_commanded_hz: 0.0,
            erm_duty_cycle: 1.0,
            erm_pulse_period_ms: 0,
            sim_ms: 0,
        }
    }
}

/// A running virtual finger; stops when dropped.
pub struct VirtualFinger {
    path: String,
    host_port: Option<TTYPort>,
    stop: Arc<AtomicBool>,
    snapshot: Arc<Mutex<PlantSnapshot>>,
    thread: Option<JoinHandle<()>>,
}

/// Start a virtual finger on a fresh pty pair; the firmware side runs on its own thread in
/// real time (1 ms control ticks).
pub fn spawn(config: VirtualFingerConfig) -> Result<VirtualFinger, LinkError> {
    let (mut device_end, host_end) = TTYPort::pair().map_err(|source| LinkError::Open {
        path: "<pty pair>".into(),
        source,
    })?;
    let path = host_end.name().ok_or_else(|| LinkError::Open {
        path: "<pty pair>".into(),
        source: serialport::Error::new(serialport::ErrorKind::Unknown, "pty has no name"),
    })?;
    let _ = device_end.set_timeout(Duration::from_millis(1));
    let stop = Arc::new(AtomicBool::new(false));
    let server = FingerServer::new(Finger::new(config.finger, 0));
    let plant = SimPlant::new(config.plant);
    // The state before the first tick, there before `spawn` returns: a reader that comes before the
    // thread's first tick sees the finger as it starts (ERM off, continuous drive), not a zeroed
    // snapshot (a duty cycle of 0, which a world following the plant refuses).
    let snapshot = Arc::new(Mutex::new(snapshot_of(&server, &plant, 0)));
    let thread = {
        let stop = Arc::clone(&stop);
        let snapshot = Arc::clone(&snapshot);
        thread::Builder::new()
            .name("vfm-virtual-finger".into())
            .spawn(move || serve(device_end, server, plant, &stop, &snapshot))
            .map_err(|source| LinkError::Io {
                path: path.clone(),
                source,
            })?
    };
    Ok(VirtualFinger {
        path,
        host_port: Some(host_end),
        stop,
        snapshot,
        thread: Some(thread),
    })
}

/// What the simulated hardware and the firmware show at `sim_ms`.
fn snapshot_of(server: &FingerServer, plant: &SimPlant, sim_ms: u32) -> PlantSnapshot {
    let t = server.finger().telemetry(sim_ms);
    let sign = if t.erm_spin == Spin::Forward {
        1.0
    } else {
        -1.0
    };
    PlantSnapshot {
        shaft_angle_deg: plant.shaft_angle_deg(),
        erm_hz: plant.erm_hz(),
        outputs: server.finger().outputs(),
        erm_commanded_hz: sign * f32::from(t.erm_frequency_hz),
        erm_duty_cycle: t.erm_duty_cycle,
        erm_pulse_period_ms: t.erm_pulse_period_ms,
        sim_ms,
    }
}

fn serve(
    mut port: TTYPort,
    mut server: FingerServer,
    mut plant: SimPlant,
    stop: &AtomicBool,
    snapshot: &Mutex<PlantSnapshot>,
) {
    let start = Instant::now();
    let mut sim_ms: u32 = 0;
    let mut input = [0u8; 64];
    let mut reply = [0u8; MAX_ENCODED_FRAME_LEN];
    while !stop.load(Ordering::Relaxed) {
        let now_ms = start.elapsed().as_millis() as u32;
        // Catch the simulation up with wall time in 1 ms ticks, as the firmware's SysTick would.
        while sim_ms < now_ms {
            sim_ms += 1;
            let outputs = server.step(sim_ms, plant.sensors());
            plant.step(1, &outputs);
        }
        if let Ok(mut s) = snapshot.lock() {
            *s = snapshot_of(&server, &plant, sim_ms);
        }
        match port.read(&mut input) {
            Ok(n) => {
                for &byte in &input[..n] {
                    if let Some(len) = server.on_byte(byte, sim_ms, &mut reply) {
                        // A host that vanished mid-reply is the watchdog's business, not ours.
                        let _ = port.write_all(&reply[..len]);
                    }
                }
            }
            Err(e) if e.kind() == io::ErrorKind::TimedOut => {}
            // No host end open (EIO on a pty master): wait for one.
            Err(_) => thread::sleep(Duration::from_millis(1)),
        }
    }
}

impl VirtualFinger {
    /// Path of the host-side tty, e.g. `/dev/pts/4`; open it with [`Link::open`].
    pub fn path(&self) -> &str {
        &self.path
    }

    /// Take the already open host-side port (for [`Link::from_port`]). Holding it keeps the
    /// pty alive between closes of links opened by path.
    pub fn take_port(&mut self) -> Option<TTYPort> {
        self.host_port.take()
    }

    /// A link over the held host-side port, or by path once it has been taken.
    pub fn connect(&mut self, config: LinkConfig) -> Result<Link, LinkError> {
        match self.take_port() {
            Some(port) => Ok(Link::from_port(Box::new(port), config)),
            None => Link::open(&self.path, config),
        }
    }

    /// The simulated hardware's true state.
    pub fn plant(&self) -> PlantSnapshot {
        self.snapshot.lock().map(|s| *s).unwrap_or_default()
    }

    /// Stop the simulation thread.
    pub fn shutdown(mut self) {
        self.stop_thread();
    }

    fn stop_thread(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

impl Drop for VirtualFinger {
    fn drop(&mut self) {
        self.stop_thread();
    }
}
