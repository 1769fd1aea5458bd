//! The real finger over serial (`firmware/proto` through `vfm-link`), the hardware rig (wall clock,
//! any pose source: the webcam pipeline), and the virtual-finger rig: the firmware's logic behind a
//! pty drives any simulated world's actuators (the twin's, in tests), so the serial path is
//! exercised end to end with no hardware.

use std::time::{Duration, Instant};

use vfm_link::virtual_finger::{self, VirtualFinger, VirtualFingerConfig};
use vfm_link::{HomingState, Link, LinkConfig, LinkError};

use vfm_core::{
    CameraShot, Clock, Finger, FingerTelemetry, LinkCounters, PlanarPose, PoseReading, PoseSource,
    Rig, RigError, SceneGeometry, Spin, WorldView,
};

/// The link's errors, kept typed inside the rig's error.
fn link_error(error: LinkError) -> RigError {
    RigError::backend(error)
}

fn counters(stats: vfm_link::LinkStats) -> LinkCounters {
    LinkCounters {
        round_trip_ms: stats.last_round_trip_ms,
        crc_errors: stats.crc_errors,
        retries: stats.retries,
        naks: stats.naks,
    }
}

fn proto_spin(spin: Spin) -> vfm_link::Spin {
    match spin {
        Spin::Ccw => vfm_link::Spin::Forward,
        Spin::Cw => vfm_link::Spin::Reverse,
    }
}

/// The finger behind the serial link.
pub struct SerialFinger {
    link: Link,
}

impl SerialFinger {
    /// Opens the port, checks the protocol version (ping) and homes the shaft on its optical
    /// switch.
    pub fn connect(port: &str, config: LinkConfig) -> Result<Self, RigError> {
        let link = Link::open(port, config).map_err(link_error)?;
        Self::start(link)
    }

    /// Pings, clears a host-silence fault left by an earlier host, homes and waits for the homing.
    pub fn start(mut link: Link) -> Result<Self, RigError> {
        link.ping().map_err(link_error)?;
        let mut telemetry = link.read_telemetry().map_err(link_error)?;
        // The watchdog stopped the ERM when the last host went quiet; the ERM is off, so a new
        // host may clear it (a homing timeout is cleared by the homing below).
        if telemetry.faults.host_silence {
            link.clear_fault().map_err(link_error)?;
            telemetry = link.read_telemetry().map_err(link_error)?;
        }
        if telemetry.homing != HomingState::Homed {
            link.home().map_err(link_error)?;
            link.wait_homed(Duration::from_secs(10))
                .map_err(link_error)?;
        }
        Ok(Self { link })
    }

    pub fn link_mut(&mut self) -> &mut Link {
        &mut self.link
    }
}

impl Finger for SerialFinger {
    fn steer(&mut self, theta_rad: f64) -> Result<(), RigError> {
        // The firmware accepts -180..180 deg: wrap into it.
        let deg = (theta_rad.to_degrees() + 180.0).rem_euclid(360.0) - 180.0;
        self.link
            .set_steering_angle_deg(deg as f32)
            .map_err(link_error)
    }

    fn set_erm(&mut self, freq_hz: f64, spin: Spin) -> Result<(), RigError> {
        let hz = freq_hz.round().clamp(0.0, f64::from(u16::MAX)) as u16;
        self.link.set_erm(hz, proto_spin(spin)).map_err(link_error)
    }

    /// The ERM off, the steering held: `Stop` would also drop the steering set point, and the run
    /// loop stops the ERM on every frame the shaft is still turning.
    fn stop_erm(&mut self) -> Result<(), RigError> {
        self.link
            .set_erm(0, vfm_link::Spin::Forward)
            .map_err(link_error)
    }

    fn set_erm_duty_cycle(&mut self, duty_cycle: f64, period_s: f64) -> Result<(), RigError> {
        let period_ms = (period_s * 1e3).round().clamp(1.0, f64::from(u16::MAX)) as u16;
        self.link
            .set_erm_duty_cycle(duty_cycle as f32, period_ms)
            .map_err(link_error)
    }

    fn telemetry(&mut self) -> Result<FingerTelemetry, RigError> {
        let t = self.link.read_telemetry().map_err(link_error)?;
        let sign = if t.erm_spin == vfm_link::Spin::Forward {
            1.0
        } else {
            -1.0
        };
        Ok(FingerTelemetry {
            steer_rad: f64::from(t.steering_angle_deg).to_radians(),
            erm_hz: sign * f64::from(t.erm_frequency_hz),
            homed: t.homing == HomingState::Homed,
            faulted: t.faults.any(),
        })
    }

    fn link_counters(&self) -> Option<LinkCounters> {
        Some(counters(self.link.stats()))
    }
}

/// A finger error in words a user can act on: what happened, and what to do.
pub fn explain(error: &RigError, port: &str) -> String {
    let Some(link) = error.backend_error::<LinkError>() else {
        return error.to_string();
    };
    match link {
        LinkError::PortNotFound { .. } => format!(
            "serial port {port} does not exist: plug in the finger's Nucleo (`ls /dev/ttyACM*` lists \
             it), or start `vfm virtual-finger` and use the port it prints"
        ),
        LinkError::PortBusy { .. } => {
            let holders = port_holders(port);
            if holders.is_empty() {
                format!("serial port {port} is busy: another program has it open (close it and retry)")
            } else {
                format!(
                    "serial port {port} is busy: held by {} (close it and retry)",
                    holders.join(", ")
                )
            }
        }
        LinkError::PermissionDenied { .. } => format!(
            "no permission to open {port}: add yourself to the dialout group \
             (`sudo usermod -aG dialout $USER`, then log in again)"
        ),
        LinkError::Open { source, .. } if source.to_string().contains("Not a typewriter") => {
            format!(
                "{port} is not a serial port (it cannot take a baud rate): name the finger's tty, \
                 e.g. /dev/ttyACM0"
            )
        }
        LinkError::Timeout { .. } => format!(
            "{link}: nothing on {port} answers the finger's protocol (is it the Nucleo running the \
             VFM firmware? a wrong port, or a board still booting, stays silent)"
        ),
        LinkError::Refused {
            reason: vfm_link::NakReason::Faulted,
            request,
        } => format!(
            "the finger refused {request:?}: its host-silence watchdog stopped the ERM (no valid \
             frame for 500 ms while it ran: the host stalled or the cable dropped). The fault stays \
             latched until cleared; reconnecting clears it (re-run the command, or `vfm rig check`)"
        ),
        other => other.to_string(),
    }
}

/// The processes that hold `port` open, as `PID (name)`, where /proc tells.
pub fn port_holders(port: &str) -> Vec<String> {
    let Ok(target) = std::fs::canonicalize(port) else {
        return Vec::new();
    };
    let Ok(procs) = std::fs::read_dir("/proc") else {
        return Vec::new();
    };
    let mut holders = Vec::new();
    for entry in procs.flatten() {
        let name = entry.file_name();
        let Some(pid) = name
            .to_str()
            .filter(|n| n.bytes().all(|b| b.is_ascii_digit()))
        else {
            continue;
        };
        if pid == std::process::id().to_string() {
            continue;
        }
        let Ok(fds) = std::fs::read_dir(entry.path().join("fd")) else {
            continue;
        };
        if fds
            .flatten()
            .any(|fd| std::fs::read_link(fd.path()).is_ok_and(|l| l == target))
        {
            let comm = std::fs::read_to_string(entry.path().join("comm")).unwrap_or_default();
            holders.push(format!("PID {pid} ({})", comm.trim()));
        }
    }
    holders
}

/// The real rig: serial finger, a pose source (the webcam pipeline), wall-clock time.
pub struct HardwareRig<P: PoseSource> {
    finger: SerialFinger,
    poses: P,
    start: Instant,
}

impl<P: PoseSource> HardwareRig<P> {
    /// `clock_start` is the origin of the rig's clock, shared with the pose source's stamps.
    pub fn new(finger: SerialFinger, poses: P, clock_start: Instant) -> Self {
        Self {
            finger,
            poses,
            start: clock_start,
        }
    }
}

impl<P: PoseSource> Finger for HardwareRig<P> {
    fn steer(&mut self, theta_rad: f64) -> Result<(), RigError> {
        self.finger.steer(theta_rad)
    }
    fn set_erm(&mut self, freq_hz: f64, spin: Spin) -> Result<(), RigError> {
        self.finger.set_erm(freq_hz, spin)
    }
    fn stop_erm(&mut self) -> Result<(), RigError> {
        self.finger.stop_erm()
    }
    fn set_erm_duty_cycle(&mut self, duty_cycle: f64, period_s: f64) -> Result<(), RigError> {
        self.finger.set_erm_duty_cycle(duty_cycle, period_s)
    }
    fn telemetry(&mut self) -> Result<FingerTelemetry, RigError> {
        self.finger.telemetry()
    }
    fn link_counters(&self) -> Option<LinkCounters> {
        self.finger.link_counters()
    }
}

impl<P: PoseSource> PoseSource for HardwareRig<P> {
    fn latest_pose(&mut self) -> Result<PoseReading, RigError> {
        self.poses.latest_pose()
    }
    fn frame_hz(&self) -> f64 {
        self.poses.frame_hz()
    }
    fn sync_frames(&mut self) -> Result<(), RigError> {
        self.poses.sync_frames()
    }
    fn latest_markers(&self) -> Option<vfm_core::FrameMarkers> {
        self.poses.latest_markers()
    }
    fn camera_shot(&self) -> Option<CameraShot<'_>> {
        self.poses.camera_shot()
    }
}

impl<P: PoseSource> Clock for HardwareRig<P> {
    fn now_s(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }
    fn wait_until(&mut self, t_s: f64) -> Result<(), RigError> {
        let now = self.now_s();
        if t_s > now {
            std::thread::sleep(Duration::from_secs_f64(t_s - now));
        }
        Ok(())
    }
}

impl<P: PoseSource> Rig for HardwareRig<P> {
    fn name(&self) -> &'static str {
        "hardware"
    }
}

/// Drives a simulated world's actuators as the virtual finger's plant has them: its true shaft angle
/// and its ERM speed (negative: reverse).
pub fn follow_plant(
    world: &mut impl Finger,
    plant: &virtual_finger::PlantSnapshot,
) -> Result<(), RigError> {
    world.steer(f64::from(plant.shaft_angle_deg).to_radians())?;
    // A pulsing ERM is sampled here once a frame, at some phase of its pulses: the world runs the
    // firmware's pulses in its own time at the frequency the firmware commands.
    let duty_cycle = f64::from(plant.erm_duty_cycle);
    let hz = if duty_cycle < 1.0 {
        world.set_erm_duty_cycle(duty_cycle, f64::from(plant.erm_pulse_period_ms) * 1e-3)?;
        f64::from(plant.erm_commanded_hz)
    } else {
        world.set_erm_duty_cycle(1.0, 0.1)?;
        f64::from(plant.erm_hz)
    };
    world.set_erm(hz.abs(), if hz >= 0.0 { Spin::Ccw } else { Spin::Cw })
}

/// Opens `port` for this program alone: a user-ready error when it is missing, not a serial port or
/// busy. Nothing is sent. As root the port's exclusive lock does not stop a second opener, and two
/// programs reading one port each get half of the replies, so the OS is asked who else holds it.
pub fn open_unshared(port: &str) -> Result<Link, String> {
    let link =
        Link::open(port, LinkConfig::default()).map_err(|e| explain(&link_error(e), port))?;
    let holders = port_holders(port);
    if holders.is_empty() {
        Ok(link)
    } else {
        Err(format!(
            "serial port {port} is busy: held by {} (close it and retry)",
            holders.join(", ")
        ))
    }
}

/// The hardware rig's serial path against the virtual finger (firmware logic on a pty), with a
/// simulated world as the physical one: the finger's simulated shaft angle and ERM drive are the
/// world's commands, so the world moves only as the firmware drives it.
pub struct VirtualFingerRig<W: Rig> {
    finger: SerialFinger,
    /// Wall time of the last frame sent: a slow (loaded) simulation must still feed the firmware's
    /// 500 ms host-silence watchdog, as a host streaming telemetry does.
    last_sent: Instant,
    device: Option<VirtualFinger>,
    world: W,
    wall_start: Instant,
    sim_start_s: f64,
}

impl<W: Rig> VirtualFingerRig<W> {
    /// Spawns the virtual finger, connects through the real link (ping, home) and pairs it with
    /// `world`.
    pub fn spawn(world: W, link_config: LinkConfig) -> Result<Self, RigError> {
        let mut device =
            virtual_finger::spawn(VirtualFingerConfig::default()).map_err(link_error)?;
        let link = device.connect(link_config).map_err(link_error)?;
        let finger = SerialFinger::start(link)?;
        let sim_start_s = world.now_s();
        Ok(Self {
            finger,
            last_sent: Instant::now(),
            device: Some(device),
            world,
            wall_start: Instant::now(),
            sim_start_s,
        })
    }

    pub fn world(&self) -> &W {
        &self.world
    }

    /// Pulls the virtual USB cable: the finger's side goes away.
    pub fn unplug(&mut self) {
        if let Some(device) = self.device.take() {
            device.shutdown();
        }
    }

    /// The physical state follows the firmware's plant; with the finger gone (unplugged, powered
    /// off) nothing drives the ERM.
    fn sync_actuators(&mut self) -> Result<(), RigError> {
        match &self.device {
            Some(device) => follow_plant(&mut self.world, &device.plant()),
            None => self.world.set_erm(0.0, Spin::Ccw),
        }
    }

    fn lost_link(&mut self, error: RigError) -> RigError {
        if matches!(
            error.backend_error::<LinkError>(),
            Some(LinkError::Disconnected { .. })
        ) {
            self.unplug();
            let _ = self.sync_actuators();
        }
        error
    }
}

impl<W: Rig> Finger for VirtualFingerRig<W> {
    fn steer(&mut self, theta_rad: f64) -> Result<(), RigError> {
        self.last_sent = Instant::now();
        self.finger.steer(theta_rad).map_err(|e| self.lost_link(e))
    }
    fn set_erm(&mut self, freq_hz: f64, spin: Spin) -> Result<(), RigError> {
        self.last_sent = Instant::now();
        self.finger
            .set_erm(freq_hz, spin)
            .map_err(|e| self.lost_link(e))
    }
    fn stop_erm(&mut self) -> Result<(), RigError> {
        self.last_sent = Instant::now();
        self.finger.stop_erm().map_err(|e| self.lost_link(e))
    }
    fn set_erm_duty_cycle(&mut self, duty_cycle: f64, period_s: f64) -> Result<(), RigError> {
        self.last_sent = Instant::now();
        self.finger
            .set_erm_duty_cycle(duty_cycle, period_s)
            .map_err(|e| self.lost_link(e))
    }
    fn telemetry(&mut self) -> Result<FingerTelemetry, RigError> {
        self.last_sent = Instant::now();
        self.finger.telemetry().map_err(|e| self.lost_link(e))
    }
    fn link_counters(&self) -> Option<LinkCounters> {
        self.finger.link_counters()
    }
}

impl<W: Rig> PoseSource for VirtualFingerRig<W> {
    fn latest_pose(&mut self) -> Result<PoseReading, RigError> {
        self.world.latest_pose()
    }
    fn frame_hz(&self) -> f64 {
        self.world.frame_hz()
    }
    fn sync_frames(&mut self) -> Result<(), RigError> {
        self.world.sync_frames()
    }
    fn latest_markers(&self) -> Option<vfm_core::FrameMarkers> {
        self.world.latest_markers()
    }
    fn camera_shot(&self) -> Option<CameraShot<'_>> {
        self.world.camera_shot()
    }
}

impl<W: Rig> Clock for VirtualFingerRig<W> {
    fn now_s(&self) -> f64 {
        self.world.now_s()
    }

    /// Steps the world in 1 ms slices, each following the finger's plant, and keeps simulated time
    /// from running ahead of the finger's real-time clock.
    fn wait_until(&mut self, t_s: f64) -> Result<(), RigError> {
        loop {
            let before_s = self.world.now_s();
            if before_s >= t_s {
                break;
            }
            if self.device.is_some() && self.last_sent.elapsed() > Duration::from_millis(150) {
                self.telemetry()?;
            }
            self.sync_actuators()?;
            self.world.wait_until((before_s + 1e-3).min(t_s))?;
            // The world steps whole physics steps and stops within half a step of the target: a
            // slice that leaves the time unchanged means the target is reached.
            if self.world.now_s() <= before_s {
                break;
            }
            let ahead =
                (self.world.now_s() - self.sim_start_s) - self.wall_start.elapsed().as_secs_f64();
            if ahead > 0.0 {
                std::thread::sleep(Duration::from_secs_f64(ahead));
            }
        }
        Ok(())
    }
}

impl<W: Rig> Rig for VirtualFingerRig<W> {
    fn name(&self) -> &'static str {
        "virtual-finger"
    }
    fn true_pose(&self) -> Option<PlanarPose> {
        self.world.true_pose()
    }
    fn scene(&self) -> Option<SceneGeometry> {
        self.world.scene()
    }
    fn world(&self) -> Option<WorldView> {
        self.world.world()
    }
}
