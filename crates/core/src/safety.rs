//! The safety wrapper, generic over any rig: the ERM runs only while the object is tracked with a
//! fresh pose and the finger reports no fault, and it is stopped at the end (also when dropped).

use crate::{
    CameraShot, Clock, Finger, FingerTelemetry, LinkCounters, PlanarPose, PoseReading, PoseSource,
    Rig, RigError, SceneGeometry, Spin, WorldView,
};

/// Something the wrapper did, for logs and reports.
#[derive(Debug, Clone, PartialEq)]
pub struct SafetyEvent {
    pub time_s: f64,
    pub text: String,
}

/// Wraps a rig with the safety rules.
pub struct SafeRig<R: Rig> {
    inner: R,
    /// A pose older than this (s) is stale: ~2 camera frames.
    max_pose_age_s: f64,
    pose_ok: bool,
    erm_running: bool,
    events: Vec<SafetyEvent>,
}

impl<R: Rig> SafeRig<R> {
    pub fn new(inner: R) -> Self {
        let max_pose_age_s = 2.5 / inner.frame_hz();
        Self {
            inner,
            max_pose_age_s,
            pose_ok: false,
            erm_running: false,
            events: Vec::new(),
        }
    }

    pub fn inner(&self) -> &R {
        &self.inner
    }

    pub fn inner_mut(&mut self) -> &mut R {
        &mut self.inner
    }

    pub fn events(&self) -> &[SafetyEvent] {
        &self.events
    }

    pub fn erm_running(&self) -> bool {
        self.erm_running
    }

    fn emergency_stop(&mut self, why: &str) -> Result<(), RigError> {
        if self.erm_running {
            let time_s = self.inner.now_s();
            self.events.push(SafetyEvent {
                time_s,
                text: format!("ERM stopped by the safety wrapper: {why}"),
            });
        }
        self.erm_running = false;
        self.inner.stop_erm()
    }
}

impl<R: Rig> Finger for SafeRig<R> {
    fn steer(&mut self, theta_rad: f64) -> Result<(), RigError> {
        self.inner.steer(theta_rad)
    }

    fn set_erm(&mut self, freq_hz: f64, spin: Spin) -> Result<(), RigError> {
        if !self.pose_ok {
            return self.emergency_stop("no fresh pose");
        }
        if freq_hz <= 0.0 {
            return self.stop_erm();
        }
        match self.inner.set_erm(freq_hz, spin) {
            Ok(()) => {
                self.erm_running = true;
                Ok(())
            }
            Err(error) => {
                // The command may have half-reached the finger: make sure it is off.
                let _ = self.emergency_stop(&format!("command failed: {error}"));
                Err(error)
            }
        }
    }

    fn stop_erm(&mut self) -> Result<(), RigError> {
        self.erm_running = false;
        self.inner.stop_erm()
    }

    /// Pulsing never starts the ERM: no pose is needed to change it.
    fn set_erm_duty_cycle(&mut self, duty_cycle: f64, period_s: f64) -> Result<(), RigError> {
        crate::check_erm_duty_cycle(duty_cycle, period_s)?;
        self.inner.set_erm_duty_cycle(duty_cycle, period_s)
    }

    fn telemetry(&mut self) -> Result<FingerTelemetry, RigError> {
        let telemetry = self.inner.telemetry()?;
        if telemetry.faulted {
            self.emergency_stop("finger reports a fault")?;
        }
        Ok(telemetry)
    }

    fn link_counters(&self) -> Option<LinkCounters> {
        self.inner.link_counters()
    }
}

impl<R: Rig> PoseSource for SafeRig<R> {
    fn latest_pose(&mut self) -> Result<PoseReading, RigError> {
        let reading = match self.inner.latest_pose() {
            Ok(reading) => reading,
            Err(error) => {
                self.pose_ok = false;
                let _ = self.emergency_stop(&format!("pose source failed: {error}"));
                return Err(error);
            }
        };
        let age_s = self.inner.now_s() - reading.stamp_s();
        self.pose_ok = match &reading {
            PoseReading::Tracked { .. } if age_s <= self.max_pose_age_s => true,
            PoseReading::Tracked { .. } => {
                self.emergency_stop(&format!("pose is stale ({:.0} ms old)", age_s * 1e3))?;
                false
            }
            PoseReading::NotTracked { reason, .. } => {
                let why = format!("tracking lost: {reason}");
                self.emergency_stop(&why)?;
                false
            }
        };
        Ok(reading)
    }

    fn frame_hz(&self) -> f64 {
        self.inner.frame_hz()
    }
    fn sync_frames(&mut self) -> Result<(), RigError> {
        self.inner.sync_frames()
    }
    fn latest_markers(&self) -> Option<crate::FrameMarkers> {
        self.inner.latest_markers()
    }

    fn camera_shot(&self) -> Option<CameraShot<'_>> {
        self.inner.camera_shot()
    }
}

impl<R: Rig> Clock for SafeRig<R> {
    fn now_s(&self) -> f64 {
        self.inner.now_s()
    }

    fn wait_until(&mut self, t_s: f64) -> Result<(), RigError> {
        let result = self.inner.wait_until(t_s);
        if result.is_err() {
            let _ = self.emergency_stop("rig failed while waiting");
        }
        result
    }
}

impl<R: Rig> Rig for SafeRig<R> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }

    fn true_pose(&self) -> Option<PlanarPose> {
        self.inner.true_pose()
    }

    fn scene(&self) -> Option<SceneGeometry> {
        self.inner.scene()
    }

    fn world(&self) -> Option<WorldView> {
        self.inner.world()
    }
}

impl<R: Rig> Drop for SafeRig<R> {
    fn drop(&mut self) {
        // Every exit path, panics and early returns included, leaves the ERM off.
        let _ = self.inner.stop_erm();
    }
}
