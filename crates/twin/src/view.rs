//! The twin live in MuJoCo's interactive viewer (`vfm view`, `vfm goto --view`): the scene as it
//! steps, paced to real time, with a panel and keys to steer θ, switch the ERM and its spin, change
//! the frequency and the grip, and tilt the arm.

use std::cell::RefCell;
use std::rc::Rc;
use std::time::Instant;

use mujoco_rs::viewer::{egui, MjViewer};
use vfm_core::Spin;

use super::sim::Twin;
use super::TwinError;

/// The twin's camera renders offscreen through EGL on this thread, the viewer's window through
/// GLX, and Mesa makes neither current while the other is (`BadAccess` both ways): the viewer
/// releases the camera's EGL context before its window draws, and its own GLX context after. Each
/// makes its own current again before it renders.
fn release_gl_contexts(api: GlApi) {
    type Ptr = *mut std::ffi::c_void;
    static EGL: std::sync::OnceLock<Option<libloading::Library>> = std::sync::OnceLock::new();
    static GLX: std::sync::OnceLock<Option<libloading::Library>> = std::sync::OnceLock::new();
    // SAFETY: libEGL and libGLX are the system's GL loaders (the camera and the window already
    // loaded them); their entry points are called with the signatures of the EGL 1.4 and GLX 1.3
    // specifications, and releasing the current context (null surfaces and context) is always
    // valid.
    unsafe {
        match api {
            GlApi::Egl => {
                let Some(lib) = EGL.get_or_init(|| libloading::Library::new("libEGL.so.1").ok())
                else {
                    return;
                };
                let (Ok(display), Ok(make_current)) = (
                    lib.get::<unsafe extern "C" fn() -> Ptr>(b"eglGetCurrentDisplay\0"),
                    lib.get::<unsafe extern "C" fn(Ptr, Ptr, Ptr, Ptr) -> u32>(b"eglMakeCurrent\0"),
                ) else {
                    return;
                };
                let display = display();
                if !display.is_null() {
                    let none = std::ptr::null_mut();
                    make_current(display, none, none, none);
                }
            }
            GlApi::Glx => {
                let Some(lib) = GLX.get_or_init(|| libloading::Library::new("libGLX.so.0").ok())
                else {
                    return;
                };
                let (Ok(display), Ok(make_current)) = (
                    lib.get::<unsafe extern "C" fn() -> Ptr>(b"glXGetCurrentDisplay\0"),
                    lib.get::<unsafe extern "C" fn(Ptr, std::ffi::c_ulong, Ptr) -> i32>(
                        b"glXMakeCurrent\0",
                    ),
                ) else {
                    return;
                };
                let display = display();
                if !display.is_null() {
                    make_current(display, 0, std::ptr::null_mut());
                }
            }
        }
    }
}

#[derive(Debug, Clone, Copy)]
enum GlApi {
    Egl,
    Glx,
}

/// The window's title (a screenshot tool finds the window by it).
pub const VIEWER_TITLE: &str = "VFM twin (MuJoCo viewer)";

/// What the panel and the keys set; the viewer loop applies it to the twin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controls {
    pub steer_deg: f64,
    pub erm_on: bool,
    pub freq_hz: f64,
    pub spin: Spin,
    pub grip_n: f64,
    pub inclination_deg: f64,
}

/// The keys, as the panel lists them.
pub const KEYS: &[(&str, &str)] = &[
    ("Left Right", "steer θ by 15°"),
    ("Space", "ERM on / off"),
    ("R", "reverse the ERM's spin"),
    ("Up Down", "ERM frequency ± 10 Hz"),
    ("PgUp PgDn", "grip ± 0.05 N"),
    ("Home End", "inclination ± 5°"),
];

impl Controls {
    /// Limits the settings to what the twin accepts (the firmware's ERM range, the grip's).
    fn clamped(mut self) -> Self {
        self.steer_deg = (self.steer_deg + 180.0).rem_euclid(360.0) - 180.0;
        self.freq_hz = self.freq_hz.clamp(0.0, 300.0);
        self.grip_n = self.grip_n.clamp(0.01, 5.0);
        self.inclination_deg = self.inclination_deg.clamp(-90.0, 90.0);
        self
    }

    fn apply_keys(&mut self, ctx: &egui::Context) {
        ctx.input(|input| {
            let pressed = |key| input.key_pressed(key);
            if pressed(egui::Key::ArrowLeft) {
                self.steer_deg -= 15.0;
            }
            if pressed(egui::Key::ArrowRight) {
                self.steer_deg += 15.0;
            }
            if pressed(egui::Key::Space) {
                self.erm_on = !self.erm_on;
            }
            if pressed(egui::Key::R) {
                self.spin = match self.spin {
                    Spin::Ccw => Spin::Cw,
                    Spin::Cw => Spin::Ccw,
                };
            }
            if pressed(egui::Key::ArrowUp) {
                self.freq_hz += 10.0;
            }
            if pressed(egui::Key::ArrowDown) {
                self.freq_hz -= 10.0;
            }
            if pressed(egui::Key::PageUp) {
                self.grip_n += 0.05;
            }
            if pressed(egui::Key::PageDown) {
                self.grip_n -= 0.05;
            }
            if pressed(egui::Key::Home) {
                self.inclination_deg += 5.0;
            }
            if pressed(egui::Key::End) {
                self.inclination_deg -= 5.0;
            }
        });
        *self = self.clamped();
    }
}

/// What the panel shows of the twin at the last frame.
#[derive(Debug, Clone, Copy, Default)]
struct Readout {
    sim_time_s: f64,
    x_mm: f64,
    y_mm: f64,
    yaw_deg: f64,
    steer_deg: f64,
    erm_hz: f64,
    grip_n: f64,
    inclination_deg: f64,
}

/// MuJoCo's viewer on a twin.
pub struct LiveView {
    viewer: MjViewer,
    controls: Option<Rc<RefCell<Controls>>>,
    applied: Option<Controls>,
    readout: Rc<RefCell<Readout>>,
    /// Wall clock and sim time at the first frame: the pacing's origin.
    origin: Option<(Instant, f64)>,
}

impl LiveView {
    /// Opens the viewer on `twin`'s model. With `controls`, the panel and the keys drive the twin
    /// (`vfm view`); without, it only watches (a controller drives, `--view`).
    pub fn open(twin: &Twin, controls: Option<Controls>) -> Result<Self, TwinError> {
        release_gl_contexts(GlApi::Egl);
        let mut viewer = MjViewer::builder()
            .window_name(VIEWER_TITLE)
            .max_user_geoms(0)
            .build_passive(twin.model())
            .map_err(|e| {
                TwinError::InvalidSetting(format!(
                    "cannot open MuJoCo's viewer ({e:?}): it needs a display (DISPLAY or \
                     WAYLAND_DISPLAY; headless, run it under xvfb-run)"
                ))
            })?;
        release_gl_contexts(GlApi::Glx);
        let readout = Rc::new(RefCell::new(Readout::default()));
        let controls = controls.map(|c| Rc::new(RefCell::new(c.clamped())));
        {
            let readout = readout.clone();
            let controls = controls.clone();
            viewer.add_ui_callback(move |ctx, _| {
                if let Some(controls) = &controls {
                    controls.borrow_mut().apply_keys(ctx);
                }
                egui::Panel::right("vfm_panel").show(ctx, |ui| {
                    ui.heading("VFM twin");
                    let r = *readout.borrow();
                    ui.label(format!("t = {:.2} s", r.sim_time_s));
                    ui.label(format!(
                        "object ({:.2}, {:.2}) mm, {:.1}°",
                        r.x_mm, r.y_mm, r.yaw_deg
                    ));
                    ui.label(format!("θ = {:.1}°", r.steer_deg));
                    ui.label(format!("ERM {:.0} Hz", r.erm_hz));
                    ui.label(format!("grip {:.3} N", r.grip_n));
                    ui.label(format!("inclination {:.1}°", r.inclination_deg));
                    let Some(controls) = &controls else {
                        ui.separator();
                        ui.label("driven by the controller");
                        return;
                    };
                    ui.separator();
                    let mut c = *controls.borrow();
                    ui.add(egui::Slider::new(&mut c.steer_deg, -180.0..=180.0).text("θ (deg)"));
                    ui.checkbox(&mut c.erm_on, "ERM on");
                    ui.add(egui::Slider::new(&mut c.freq_hz, 0.0..=300.0).text("ERM (Hz)"));
                    let mut ccw = c.spin == Spin::Ccw;
                    ui.checkbox(&mut ccw, "spin ccw (drives along +θ)");
                    c.spin = if ccw { Spin::Ccw } else { Spin::Cw };
                    ui.add(egui::Slider::new(&mut c.grip_n, 0.01..=5.0).text("grip (N)"));
                    ui.add(
                        egui::Slider::new(&mut c.inclination_deg, -90.0..=90.0)
                            .text("inclination (deg)"),
                    );
                    *controls.borrow_mut() = c.clamped();
                    ui.separator();
                    for (key, what) in KEYS {
                        ui.label(format!("{key}: {what}"));
                    }
                });
            });
        }
        Ok(Self {
            viewer,
            controls,
            applied: None,
            readout,
            origin: None,
        })
    }

    /// Whether the window is still open.
    pub fn running(&self) -> bool {
        self.viewer.running()
    }

    /// The panel's settings, if it drives the twin.
    pub fn controls(&self) -> Option<Controls> {
        self.controls.as_ref().map(|c| *c.borrow())
    }

    /// Applies the panel's settings that changed to the twin (all of them the first time).
    pub fn apply_controls(&mut self, twin: &mut Twin) -> Result<(), TwinError> {
        let Some(now) = self.controls() else {
            return Ok(());
        };
        let before = self.applied;
        let changed = |f: fn(&Controls) -> f64| before.is_none_or(|b| f(&b) != f(&now));
        if changed(|c| c.steer_deg) {
            twin.command_steer(now.steer_deg.to_radians());
        }
        if before.is_none_or(|b| b.erm_on != now.erm_on || b.spin != now.spin)
            || changed(|c| c.freq_hz)
        {
            twin.set_erm(if now.erm_on { now.freq_hz } else { 0.0 }, now.spin);
        }
        if before.is_some() && changed(|c| c.grip_n) {
            twin.set_grip_n(now.grip_n)?;
        }
        if before.is_some() && changed(|c| c.inclination_deg) {
            twin.set_inclination_deg(now.inclination_deg)?;
        }
        self.applied = Some(now);
        Ok(())
    }

    /// Shows the twin's state, first waiting so the simulation runs no faster than real time.
    /// `grip_n`: the ball's force averaged since the last frame (one step's chatters).
    pub fn show(&mut self, twin: &mut Twin, grip_n: Option<f64>) -> Result<(), TwinError> {
        let (wall, sim) = *self
            .origin
            .get_or_insert((Instant::now(), twin.sim_time_s()));
        let ahead_s = (twin.sim_time_s() - sim) - wall.elapsed().as_secs_f64();
        if ahead_s > 0.0 {
            std::thread::sleep(std::time::Duration::from_secs_f64(ahead_s));
        }
        let pose = twin.object_pose_o();
        *self.readout.borrow_mut() = Readout {
            sim_time_s: twin.sim_time_s(),
            x_mm: pose.x_m * 1e3,
            y_mm: pose.y_m * 1e3,
            yaw_deg: pose.yaw_rad.to_degrees(),
            steer_deg: twin.steer_rad().to_degrees(),
            erm_hz: twin.erm_speed_hz(),
            grip_n: grip_n.unwrap_or(twin.static_grip_n()),
            inclination_deg: twin.measured_inclination_deg(),
        };
        self.viewer.sync_data(twin.data_mut());
        release_gl_contexts(GlApi::Egl);
        let rendered = self
            .viewer
            .render()
            .map_err(|e| TwinError::InvalidSetting(format!("MuJoCo's viewer failed: {e:?}")));
        release_gl_contexts(GlApi::Glx);
        rendered
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn press(controls: &mut Controls, keys: &[egui::Key]) {
        let ctx = egui::Context::default();
        let events = keys
            .iter()
            .map(|&key| egui::Event::Key {
                key,
                physical_key: None,
                pressed: true,
                repeat: false,
                modifiers: egui::Modifiers::NONE,
            })
            .collect();
        let input = egui::RawInput {
            events,
            ..Default::default()
        };
        let _ = ctx.run_ui(input, |ui| controls.apply_keys(ui.ctx()));
    }

    #[test]
    fn the_keys_steer_switch_the_erm_and_change_grip_and_tilt() {
        let mut c = Controls {
            steer_deg: 0.0,
            erm_on: true,
            freq_hz: 200.0,
            spin: Spin::Ccw,
            grip_n: 0.5,
            inclination_deg: 0.0,
        };
        use egui::Key::*;
        press(&mut c, &[ArrowRight, Space, R, ArrowUp, PageUp, Home]);
        assert_eq!(
            c,
            Controls {
                steer_deg: 15.0,
                erm_on: false,
                freq_hz: 210.0,
                spin: Spin::Cw,
                grip_n: 0.55,
                inclination_deg: 5.0,
            }
        );
        // limits: θ wraps, the frequency stops at the ERM's range
        c.steer_deg = 175.0;
        c.freq_hz = 295.0;
        press(&mut c, &[ArrowRight, ArrowUp]);
        assert_eq!((c.steer_deg, c.freq_hz), (-170.0, 300.0));
    }
}
