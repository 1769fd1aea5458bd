//! The host driver against a virtual finger on a pty, and against scripted fake firmwares.

use std::io::{Read, Write};
use std::thread;
use std::time::{Duration, Instant};

use serialport::{SerialPort, TTYPort};
use vfm_link::virtual_finger::{self, VirtualFingerConfig};
use vfm_link::*;
use vfm_logic::{FingerConfig, PlantConfig};
use vfm_proto::{encode_frame, encode_frame_with_version, FrameDecoder, MAX_ENCODED_FRAME_LEN};

fn eventually(limit: Duration, mut check: impl FnMut() -> bool) -> bool {
    let deadline = Instant::now() + limit;
    while Instant::now() < deadline {
        if check() {
            return true;
        }
        thread::sleep(Duration::from_millis(10));
    }
    false
}

/// The plant reads as a powered-up finger from the moment `spawn` returns, before the firmware's
/// first tick: ERM off and driven continuously. A zeroed snapshot (duty cycle 0) once made
/// `vfm virtual-finger` exit at start-up, when its world read the plant first and refused the
/// duty cycle.
#[test]
fn the_plant_reads_as_a_powered_up_finger_from_the_start() {
    assert_eq!(virtual_finger::PlantSnapshot::default().erm_duty_cycle, 1.0);
    for _ in 0..20 {
        let finger = virtual_finger::spawn(VirtualFingerConfig::default()).unwrap();
        let plant = finger.plant();
        assert_eq!(plant.erm_duty_cycle, 1.0, "{plant:?}");
        assert_eq!(plant.erm_hz, 0.0, "{plant:?}");
    }
}

#[test]
fn ping_home_steer_erm_then_silence_stops_the_erm() {
    let finger = virtual_finger::spawn(VirtualFingerConfig::default()).unwrap();
    let mut link = Link::open(finger.path(), LinkConfig::default()).unwrap();

    let info = link.ping().unwrap();
    assert_eq!(info.protocol_version, PROTOCOL_VERSION);
    link.home().unwrap();
    link.wait_homed(Duration::from_secs(10)).unwrap();

    link.set_steering_angle_deg(60.0).unwrap();
    assert!(
        eventually(Duration::from_secs(5), || {
            link.read_telemetry().unwrap();
            (finger.plant().shaft_angle_deg - 60.0).abs() < 1.0
        }),
        "shaft at {}",
        finger.plant().shaft_angle_deg
    );

    link.set_erm(200, Spin::Reverse).unwrap();
    let t = link.read_telemetry().unwrap();
    assert_eq!((t.erm_frequency_hz, t.erm_spin), (200, Spin::Reverse));
    assert!(
        finger.plant().outputs.erm.is_on()
            || eventually(Duration::from_secs(1), || finger
                .plant()
                .outputs
                .erm
                .is_on())
    );

    // The host goes quiet: the finger must stop the ERM on its own.
    assert!(
        eventually(Duration::from_secs(5), || !finger
            .plant()
            .outputs
            .erm
            .is_on()),
        "ERM still driven after host silence"
    );
    let t = link.read_telemetry().unwrap();
    assert!(t.faults.host_silence);
    assert_eq!(t.erm_frequency_hz, 0);
    match link.set_erm(200, Spin::Forward) {
        Err(LinkError::Refused {
            reason: NakReason::Faulted,
            ..
        }) => {}
        other => panic!("expected a Faulted refusal, got {other:?}"),
    }
    link.clear_fault().unwrap();
    link.set_erm(200, Spin::Forward).unwrap();
    link.stop().unwrap();
}

#[test]
fn refusals_are_typed() {
    let config = VirtualFingerConfig {
        finger: FingerConfig {
            home_on_power_up: false,
            ..FingerConfig::default()
        },
        plant: PlantConfig::default(),
    };
    let mut finger = virtual_finger::spawn(config).unwrap();
    let mut link = finger.connect(LinkConfig::default()).unwrap();
    match link.set_steering_angle_deg(10.0) {
        Err(LinkError::Refused {
            reason: NakReason::NotHomed,
            ..
        }) => {}
        other => panic!("expected NotHomed, got {other:?}"),
    }
    match link.set_erm(1000, Spin::Forward) {
        Err(LinkError::Refused {
            reason: NakReason::OutOfRange,
            ..
        }) => {}
        other => panic!("expected OutOfRange, got {other:?}"),
    }
}

#[test]
fn homing_timeout_is_reported() {
    let config = VirtualFingerConfig {
        finger: FingerConfig {
            homing_timeout_ms: 300,
            ..FingerConfig::default()
        },
        plant: PlantConfig {
            switch_connected: false,
            ..PlantConfig::default()
        },
    };
    let mut finger = virtual_finger::spawn(config).unwrap();
    let mut link = finger.connect(LinkConfig::default()).unwrap();
    link.home().unwrap();
    match link.wait_homed(Duration::from_secs(10)) {
        Err(LinkError::HomingFailed { faulted: true, .. }) => {}
        other => panic!("expected a homing failure, got {other:?}"),
    }
}

#[test]
fn missing_port_is_named() {
    match Link::open("/dev/vfm-no-such-port", LinkConfig::default()) {
        Err(e @ LinkError::PortNotFound { .. }) => {
            assert!(e.to_string().contains("/dev/vfm-no-such-port"))
        }
        other => panic!("expected PortNotFound, got {other:?}"),
    }
}

#[test]
fn busy_port_is_named() {
    let finger = virtual_finger::spawn(VirtualFingerConfig::default()).unwrap();
    let _first = Link::open(finger.path(), LinkConfig::default()).unwrap();
    match Link::open(finger.path(), LinkConfig::default()) {
        Err(LinkError::PortBusy { path }) => assert_eq!(path, finger.path()),
        other => panic!("expected PortBusy, got {other:?}"),
    }
}

/// A scripted firmware on the device end of a pty: `answer` maps (seq, request, call number)
/// to the bytes to send back.
fn fake_firmware(
    mut answer: impl FnMut(Id, Request, usize) -> Vec<u8> + Send + 'static,
) -> (TTYPort, thread::JoinHandle<usize>) {
    let (mut device, host) = TTYPort::pair().unwrap();
    device.set_timeout(Duration::from_millis(5)).unwrap();
    let handle = thread::spawn(move || {
        let mut decoder = FrameDecoder::<Request>::new();
        let mut calls = 0;
        let mut buf = [0u8; 64];
        let idle_until = |t: Instant| Instant::now() < t + Duration::from_secs(2);
        let mut last = Instant::now();
        while idle_until(last) {
            let n = match device.read(&mut buf) {
                Ok(n) => n,
                Err(_) => continue,
            };
            last = Instant::now();
            for &b in &buf[..n] {
                if let Some(Ok(frame)) = decoder.push(b) {
                    let bytes = answer((frame.epoch, frame.seq), frame.message, calls);
                    calls += 1;
                    let _ = device.write_all(&bytes);
                }
            }
        }
        calls
    });
    (host, handle)
}

/// A request's (epoch, seq), which its reply echoes.
type Id = (u16, u16);

fn frame((epoch, seq): Id, reply: &Reply) -> Vec<u8> {
    let mut out = [0u8; MAX_ENCODED_FRAME_LEN];
    let len = encode_frame(epoch, seq, reply, &mut out).unwrap();
    out[..len].to_vec()
}

fn fast() -> LinkConfig {
    LinkConfig {
        reply_timeout: Duration::from_millis(100),
        ..LinkConfig::default()
    }
}

#[test]
fn firmware_of_another_version_is_refused_clearly() {
    let (host, _fw) = fake_firmware(|(epoch, seq), _, _| {
        let mut out = [0u8; MAX_ENCODED_FRAME_LEN];
        let len =
            encode_frame_with_version(PROTOCOL_VERSION + 1, epoch, seq, &Reply::Ack, &mut out)
                .unwrap();
        out[..len].to_vec()
    });
    let mut link = Link::from_port(Box::new(host), fast());
    match link.ping() {
        Err(e @ LinkError::VersionMismatch { .. }) => {
            assert!(
                matches!(e, LinkError::VersionMismatch { host: PROTOCOL_VERSION, firmware } if firmware == PROTOCOL_VERSION + 1)
            );
            assert!(e.to_string().contains("version mismatch"));
        }
        other => panic!("expected VersionMismatch, got {other:?}"),
    }
}

#[test]
fn lost_replies_are_retried_and_stale_ones_ignored() {
    let (host, fw) = fake_firmware(|id, _, call| match call {
        0 => Vec::new(), // first attempt lost
        // Second attempt: a late answer to an earlier request, one from another epoch... then the
        // real one.
        _ => {
            let mut bytes = frame((id.0, id.1.wrapping_sub(1)), &Reply::Ack);
            bytes.extend(frame((id.0.wrapping_add(1), id.1), &Reply::Ack));
            bytes.extend(frame(
                id,
                &Reply::Telemetry(Telemetry {
                    uptime_ms: 77,
                    ..Telemetry::default()
                }),
            ));
            bytes
        }
    });
    let mut link = Link::from_port(Box::new(host), fast());
    let t = link.read_telemetry().unwrap();
    assert_eq!(t.uptime_ms, 77);
    drop(link);
    assert_eq!(fw.join().unwrap(), 2);
}

#[test]
fn a_crc_nak_is_retried() {
    let (host, fw) = fake_firmware(|id, _, call| {
        frame(
            id,
            &if call == 0 {
                Reply::Nak(NakReason::BadCrc)
            } else {
                Reply::Ack
            },
        )
    });
    let mut link = Link::from_port(Box::new(host), fast());
    link.stop().unwrap();
    drop(link);
    assert_eq!(fw.join().unwrap(), 2);
}

/// Silence times out after every attempt; every attempt of one request, `Home` included, carries
/// the same (epoch, seq), so the finger can answer a repeat from its cache instead of executing it
/// again.
#[test]
fn silence_times_out_and_retries_repeat_the_sequence_number() {
    let seen = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let (host, fw) = fake_firmware({
        let seen = seen.clone();
        move |id, request, _| {
            seen.lock().unwrap().push((id, request));
            Vec::new()
        }
    });
    let mut link = Link::from_port(Box::new(host), fast());
    match link.ping() {
        Err(LinkError::Timeout { attempts: 5, .. }) => {}
        other => panic!("expected 5 attempts then Timeout, got {other:?}"),
    }
    match link.home() {
        Err(LinkError::Timeout { attempts: 5, .. }) => {}
        other => panic!("expected 5 Home attempts, got {other:?}"),
    }
    drop(link);
    assert_eq!(fw.join().unwrap(), 10);
    let seen = seen.lock().unwrap();
    let ids: Vec<Id> = seen.iter().map(|(id, _)| *id).collect();
    assert!(ids[..5].iter().all(|id| *id == ids[0]), "{ids:?}");
    assert!(ids[5..].iter().all(|id| *id == ids[5]), "{ids:?}");
    assert_eq!(ids[5].1, ids[0].1.wrapping_add(1), "{ids:?}");
    assert!(seen[5..].iter().all(|(_, r)| *r == Request::Home));
}

#[test]
fn a_lost_unnamed_port_is_a_disconnect() {
    let (mut device, host) = TTYPort::pair().unwrap();
    let _ = device.set_timeout(Duration::from_millis(5));
    let mut link = Link::from_port(Box::new(host), fast());
    drop(device); // the far end goes away: reads fail with EIO
    match link.ping() {
        Err(LinkError::Disconnected { .. }) => {}
        other => panic!("expected Disconnected, got {other:?}"),
    }
}

#[test]
fn the_virtual_finger_survives_the_host_closing_and_reopening_its_port() {
    let mut finger = virtual_finger::spawn(VirtualFingerConfig::default()).unwrap();
    drop(finger.take_port()); // nobody holds the host end now
    for _ in 0..3 {
        let mut link = Link::open(finger.path(), LinkConfig::default()).unwrap();
        link.ping().unwrap();
    }
}
