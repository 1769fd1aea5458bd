//! Firmware in the loop: the QEMU netduinoplus2 build, driven by vfm-link through QEMU's pty.
//!
//! Runs when `VFM_QEMU_ELF` names the built firmware (firmware/test.sh sets it); otherwise, or
//! without `qemu-system-arm`, it says SKIPPED loudly and passes. Guest time in QEMU does not
//! track wall time closely, so every wait here is "until the firmware reports it", bounded by
//! generous limits, and the silence check reads the guest's own clock from telemetry.

use std::env;
use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::thread;
use std::time::{Duration, Instant};

use vfm_link::{HomingState, Link, LinkConfig, Spin, PROTOCOL_VERSION};

mod common;

/// Kills QEMU however the test ends.
struct Qemu(Child);

impl Drop for Qemu {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn skip(why: &str) {
    eprintln!("\n**************************************************************");
    eprintln!("*** SKIPPED: {why}");
    eprintln!("*** the QEMU firmware-in-the-loop test did NOT run");
    eprintln!("**************************************************************\n");
}

/// Start QEMU and return it with the pty path it gave USART2 (the second `-serial`).
fn start_qemu(qemu: &str, elf: &str) -> (Qemu, String) {
    let mut child = Command::new(qemu)
        .args(["-M", "netduinoplus2", "-nographic", "-monitor", "none"])
        .args(["-serial", "null", "-serial", "pty", "-kernel", elf])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("qemu-system-arm starts");
    let (tx, rx) = mpsc::channel();
    // QEMU 7 prints "char device redirected to /dev/pts/N (label serial1)"; watch both streams.
    let stdout = child.stdout.take().unwrap();
    let stderr = child.stderr.take().unwrap();
    for stream in [
        Box::new(stdout) as Box<dyn std::io::Read + Send>,
        Box::new(stderr),
    ] {
        let tx = tx.clone();
        thread::spawn(move || {
            for line in BufReader::new(stream).lines().map_while(Result::ok) {
                eprintln!("qemu: {line}");
                if let Some(rest) = line.split("redirected to ").nth(1) {
                    let path = rest
                        .split_whitespace()
                        .next()
                        .unwrap_or_default()
                        .to_owned();
                    let _ = tx.send((path, line.contains("serial1")));
                }
            }
        });
    }
    let qemu = Qemu(child);
    let deadline = Instant::now() + Duration::from_secs(20);
    while let Ok((path, is_usart2)) =
        rx.recv_timeout(deadline.saturating_duration_since(Instant::now()))
    {
        if is_usart2 {
            return (qemu, path);
        }
    }
    panic!("QEMU did not report a pty for USART2 within 20 s");
}

/// QEMU and the firmware ELF, or `None` (with the loud skip message) where they are missing.
fn qemu_and_elf() -> Option<(String, String)> {
    let Ok(elf) = env::var("VFM_QEMU_ELF") else {
        skip("VFM_QEMU_ELF is not set (run firmware/test.sh, or point it at the built ELF)");
        return None;
    };
    let qemu = env::var("VFM_QEMU_BIN").unwrap_or_else(|_| "qemu-system-arm".into());
    if Command::new(&qemu)
        .arg("--version")
        .stdout(Stdio::null())
        .status()
        .is_err()
    {
        skip("qemu-system-arm not found (apt-get install qemu-system-arm)");
        return None;
    }
    assert!(
        std::path::Path::new(&elf).exists(),
        "VFM_QEMU_ELF={elf} does not exist"
    );
    Some((qemu, elf))
}

/// The firmware itself (its server, reply cache and logic, cross-compiled for the MCU) through
/// the damaging relay: 3000 operations, none wrong, none reported failed that ran.
#[test]
fn qemu_firmware_through_a_damaging_relay() {
    let Some((qemu, elf)) = qemu_and_elf() else {
        return;
    };
    let (_qemu, pty) = start_qemu(&qemu, &elf);
    let port = serialport::new(&pty, 115_200)
        .timeout(Duration::from_millis(2))
        .open_native()
        .expect("open QEMU's pty");
    // guest time runs unevenly in QEMU: a longer wait per attempt than on a pty
    let outcome = common::run_through_a_damaging_relay(port, Duration::from_millis(100), 3000);
    let summary = &outcome.summary;
    eprintln!("{summary}");
    assert!(
        outcome.up_damaged > 200 && outcome.down_damaged > 200,
        "too little damage: {summary}"
    );
    assert_eq!(outcome.wrong_states, 0, "wrong states: {summary}");
    assert_eq!(
        outcome.failed_but_executed, 0,
        "reported failed but executed: {summary}"
    );
}

#[test]
fn qemu_firmware_in_the_loop() {
    let Some((qemu, elf)) = qemu_and_elf() else {
        return;
    };
    let (_qemu, pty) = start_qemu(&qemu, &elf);
    let mut link = Link::open(&pty, LinkConfig::default()).expect("open QEMU's pty");

    // Ping: the guest may still be booting, so allow a few rounds of retries.
    let info = (0..20)
        .find_map(|_| link.ping().ok())
        .expect("the QEMU firmware answers ping");
    assert_eq!(info.protocol_version, PROTOCOL_VERSION);
    let started = Instant::now();
    let pings = 50;
    for _ in 0..pings {
        link.ping().unwrap();
    }
    let ping_us = started.elapsed().as_micros() / pings;

    link.home().unwrap();
    let homed = link
        .wait_homed(Duration::from_secs(60))
        .expect("homing finishes in QEMU");
    assert_eq!(homed.homing, HomingState::Homed);

    let target_deg = 45.0;
    link.set_steering_angle_deg(target_deg).unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    let steered = loop {
        let t = link.read_telemetry().unwrap();
        if (t.steering_angle_deg - target_deg).abs() < 1.0 && t.uptime_ms > 0 {
            break t;
        }
        assert!(
            Instant::now() < deadline,
            "steering never reached {target_deg}°: {t:?}"
        );
        thread::sleep(Duration::from_millis(50));
    };

    link.set_erm(200, Spin::Forward).unwrap();
    // The duty is applied on the next control tick, so poll for it.
    let deadline = Instant::now() + Duration::from_secs(10);
    let erm_on = loop {
        let t = link.read_telemetry().unwrap();
        if t.erm_duty > 0.0 {
            break t;
        }
        assert!(Instant::now() < deadline, "ERM never driven: {t:?}");
        thread::sleep(Duration::from_millis(5));
    };
    assert_eq!(
        (erm_on.erm_frequency_hz, erm_on.erm_spin),
        (200, Spin::Forward)
    );

    // Host silence. Each telemetry read feeds the watchdog, so stay silent for longer and longer
    // until the guest's own clock has seen more than 500 ms between two frames.
    let mut silence = Duration::from_millis(800);
    let mut last_frame_uptime_ms = erm_on.uptime_ms;
    let after_silence = loop {
        thread::sleep(silence);
        let t = link.read_telemetry().unwrap();
        let guest_silence_ms = t.uptime_ms.wrapping_sub(last_frame_uptime_ms);
        if t.erm_frequency_hz == 0 || guest_silence_ms > 2000 || silence > Duration::from_secs(20) {
            break t;
        }
        last_frame_uptime_ms = t.uptime_ms;
        silence *= 2;
    };
    assert_eq!(
        after_silence.erm_frequency_hz, 0,
        "ERM still on after host silence: {after_silence:?}"
    );
    assert_eq!(after_silence.erm_duty, 0.0);
    assert!(after_silence.faults.host_silence);

    eprintln!(
        "QEMU FIL RESULT: ping ok (protocol v{}, firmware {}.{}.{}), {} ping round trips averaged {} us; \
         homed at guest {} ms; steered to {:.2} deg (target {target_deg}); ERM 200 Hz duty {:.3}; \
         host silence -> ERM off, host_silence fault latched (guest uptime {} ms)",
        info.protocol_version,
        info.firmware_version.major,
        info.firmware_version.minor,
        info.firmware_version.patch,
        pings,
        ping_us,
        homed.uptime_ms,
        steered.steering_angle_deg,
        erm_on.erm_duty,
        after_silence.uptime_ms,
    );
}
