//! A relay between the host driver and a finger (the virtual one, or QEMU's firmware) that damages
//! one frame in seven in both directions (bit flips, replaced bytes, truncation, garbage, drops)
//! and replays old host frames, and the operations run through it.
#![allow(dead_code)] // each test binary uses its part

use std::io::{Read, Write};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::thread;
use std::time::Duration;

use serialport::TTYPort;
use vfm_link::*;

/// A small deterministic generator (xorshift64*), so a failure replays.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

/// What the relay did, per direction.
#[derive(Default)]
struct Damage {
    frames: AtomicU64,
    damaged: AtomicU64,
    replayed: AtomicU64,
}

/// Copies frames from `from` to `to`, damaging one in seven; with `replay`, also re-sends an old
/// frame now and then (a replay, or a frame held back and overtaken).
fn relay(
    mut from: TTYPort,
    mut to: TTYPort,
    seed: u64,
    replay: bool,
    stop: Arc<AtomicBool>,
    damage: Arc<Damage>,
) -> thread::JoinHandle<()> {
    thread::spawn(move || {
        let mut rng = Rng(seed);
        let mut frame: Vec<u8> = Vec::new();
        let mut history: Vec<Vec<u8>> = Vec::new();
        let mut buf = [0u8; 256];
        while !stop.load(Ordering::Relaxed) {
            let n = match from.read(&mut buf) {
                Ok(n) => n,
                Err(_) => continue,
            };
            for &byte in &buf[..n] {
                frame.push(byte);
                if byte != 0 || frame.len() < 2 {
                    if byte == 0 {
                        frame.clear();
                        frame.push(0);
                    }
                    continue;
                }
                // a whole frame: 0x00 ... 0x00
                let mut out = std::mem::take(&mut frame);
                damage.frames.fetch_add(1, Ordering::Relaxed);
                if rng.below(7) == 0 {
                    damage.damaged.fetch_add(1, Ordering::Relaxed);
                    let inner = 1..out.len() - 1;
                    match rng.below(5) {
                        0 => {
                            let at = inner.start + rng.below(inner.len() as u64) as usize;
                            out[at] ^= 1 << rng.below(8);
                        }
                        1 => {
                            for _ in 0..2 + rng.below(3) {
                                let at = inner.start + rng.below(inner.len() as u64) as usize;
                                out[at] = rng.next() as u8;
                            }
                        }
                        2 => {
                            let keep = 1 + rng.below(inner.len() as u64) as usize;
                            out.truncate(keep);
                            out.push(0);
                        }
                        3 => {
                            let at = 1 + rng.below(inner.len() as u64) as usize;
                            let garbage: Vec<u8> =
                                (0..1 + rng.below(6)).map(|_| rng.next() as u8).collect();
                            out.splice(at..at, garbage);
                        }
                        _ => out.clear(),
                    }
                }
                if replay && !history.is_empty() && rng.below(40) == 0 {
                    let old = history[rng.below(history.len() as u64) as usize].clone();
                    damage.replayed.fetch_add(1, Ordering::Relaxed);
                    let _ = to.write_all(&old);
                }
                if replay {
                    history.push(out.clone());
                    if history.len() > 32 {
                        history.remove(0);
                    }
                }
                let _ = to.write_all(&out);
            }
        }
    })
}

/// The finger's state as the host set it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Expected {
    erm_hz: u16,
    spin: Spin,
    steering_target_deg: Option<f32>,
}

fn actual(t: &Telemetry) -> Expected {
    Expected {
        erm_hz: t.erm_frequency_hz,
        spin: t.erm_spin,
        steering_target_deg: t.steering_target_deg,
    }
}

/// What a run through the relay found.
pub struct Outcome {
    pub summary: String,
    pub up_damaged: u64,
    pub down_damaged: u64,
    pub wrong_states: u64,
    pub failed_but_executed: u64,
}

/// Homes the finger behind `finger_port` through a damaging relay, then runs `operations` random
/// operations, each checked against the finger's telemetry.
pub fn run_through_a_damaging_relay(
    finger_port: TTYPort,
    reply_timeout: Duration,
    operations: usize,
) -> Outcome {
    let (relay_end, host_end) = TTYPort::pair().unwrap();
    let clone = |port: &TTYPort| {
        let mut port = port.try_clone_native().unwrap();
        serialport::SerialPort::set_timeout(&mut port, Duration::from_millis(2)).unwrap();
        port
    };
    let stop = Arc::new(AtomicBool::new(false));
    let (up, down) = (Arc::new(Damage::default()), Arc::new(Damage::default()));
    let relays = [
        relay(
            clone(&relay_end),
            clone(&finger_port),
            0x9E37_79B9_7F4A_7C15,
            true,
            stop.clone(),
            up.clone(),
        ),
        relay(
            clone(&finger_port),
            clone(&relay_end),
            0xD1B5_4A32_D192_ED03,
            false,
            stop.clone(),
            down.clone(),
        ),
    ];
    let mut link = Link::from_port(
        Box::new(host_end),
        LinkConfig {
            reply_timeout,
            attempts: 8,
            ..LinkConfig::default()
        },
    );
    // a telemetry read that the test itself insists on (its own retries on top of the driver's)
    let read = |link: &mut Link| -> Telemetry {
        for _ in 0..20 {
            if let Ok(t) = link.read_telemetry() {
                return t;
            }
        }
        panic!("the relay let no telemetry through");
    };
    link.home().unwrap();
    link.wait_homed(Duration::from_secs(20)).unwrap();

    let mut rng = Rng(7);
    let mut expected = actual(&read(&mut link));
    let (mut wrong_states, mut failed_but_executed, mut reported_failed) = (0u64, 0u64, 0u64);
    let mut errors = Vec::new();
    let mut faults_cleared = 0;
    for _ in 0..operations {
        let before = expected;
        let (result, after) = match rng.below(4) {
            0 => {
                let hz = [0u16, 100, 200, 250][rng.below(4) as usize];
                let spin = if rng.below(2) == 0 {
                    Spin::Forward
                } else {
                    Spin::Reverse
                };
                (
                    link.set_erm(hz, spin),
                    Expected {
                        erm_hz: hz,
                        spin,
                        ..before
                    },
                )
            }
            1 => {
                let deg = rng.below(301) as f32 - 150.0;
                (
                    link.set_steering_angle_deg(deg),
                    Expected {
                        steering_target_deg: Some(deg),
                        ..before
                    },
                )
            }
            2 => (
                link.stop(),
                Expected {
                    erm_hz: 0,
                    steering_target_deg: None,
                    ..before
                },
            ),
            _ => (link.read_telemetry().map(|_| ()), before),
        };
        let telemetry = read(&mut link);
        if telemetry.faults.any() {
            // The finger's own safety (host silence through a long run of damaged frames) stopped
            // the ERM: not a protocol fault. Clear it and go on from the state it left.
            faults_cleared += 1;
            while link.clear_fault().is_err() {}
            expected = actual(&read(&mut link));
            continue;
        }
        let now = actual(&telemetry);
        match result {
            Ok(()) => {
                expected = after;
                if now != expected {
                    wrong_states += 1;
                    expected = now;
                }
            }
            Err(e) => {
                reported_failed += 1;
                if now != before {
                    failed_but_executed += 1;
                    expected = now;
                }
                if errors.len() < 5 {
                    errors.push(e.to_string());
                }
            }
        }
    }
    stop.store(true, Ordering::Relaxed);
    drop(link);
    for r in relays {
        r.join().unwrap();
    }
    let (up_damaged, up_frames) = (
        up.damaged.load(Ordering::Relaxed),
        up.frames.load(Ordering::Relaxed),
    );
    let down_damaged = down.damaged.load(Ordering::Relaxed);
    let summary = format!(
        "{operations} operations; host→finger {up_frames} frames, {up_damaged} damaged, {} \
         replayed; finger→host {} frames, {down_damaged} damaged; {reported_failed} reported \
         failed ({errors:?}); {faults_cleared} safety stops cleared",
        up.replayed.load(Ordering::Relaxed),
        down.frames.load(Ordering::Relaxed),
    );
    Outcome {
        summary,
        up_damaged,
        down_damaged,
        wrong_states,
        failed_but_executed,
    }
}
