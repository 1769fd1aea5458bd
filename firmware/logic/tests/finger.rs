//! Host tests of the finger logic against the simulated plant, stepped in simulated milliseconds.

use vfm_logic::*;
use vfm_proto::*;

/// A finger wired to a simulated plant, with a simulated clock.
struct Rig {
    finger: Finger,
    plant: SimPlant,
    now_ms: u32,
}

impl Rig {
    fn new(finger_config: FingerConfig, plant_config: PlantConfig) -> Self {
        // Start near the u32 wrap so every timeout is exercised across it.
        let now_ms = u32::MAX - 1500;
        Self {
            finger: Finger::new(finger_config, now_ms),
            plant: SimPlant::new(plant_config),
            now_ms,
        }
    }

    fn default() -> Self {
        Self::new(FingerConfig::default(), PlantConfig::default())
    }

    fn run_ms(&mut self, ms: u32) {
        for _ in 0..ms {
            self.now_ms = self.now_ms.wrapping_add(1);
            let outputs = self.finger.step(self.now_ms, self.plant.sensors());
            self.plant.step(1, &outputs);
        }
    }

    fn request(&mut self, request: Request) -> Reply {
        self.finger.handle_request(request, self.now_ms)
    }

    fn telemetry(&mut self) -> Telemetry {
        match self.request(Request::ReadTelemetry) {
            Reply::Telemetry(t) => t,
            other => panic!("expected telemetry, got {other:?}"),
        }
    }

    /// Run until homed (or give up after `limit_ms`), returning whether it homed.
    fn run_until_homed(&mut self, limit_ms: u32) -> bool {
        for _ in 0..limit_ms {
            self.run_ms(1);
            if self.finger.homing_state() == HomingState::Homed {
                return true;
            }
        }
        false
    }
}

#[test]
fn homes_at_power_up_on_the_switch_edge() {
    let mut rig = Rig::default();
    assert!(rig.run_until_homed(10_000));
    // The shaft rests on the reference it found, and the finger agrees with the plant.
    rig.run_ms(1000);
    let t = rig.telemetry();
    assert_eq!(t.homing, HomingState::Homed);
    assert!(!t.faults.any());
    assert!(
        rig.plant.shaft_angle_deg().abs() < 1.0,
        "plant at {}",
        rig.plant.shaft_angle_deg()
    );
    assert!((t.steering_angle_deg - rig.plant.shaft_angle_deg()).abs() < 0.5);
}

#[test]
fn homing_starting_on_the_switch_backs_off_first() {
    let plant = PlantConfig {
        initial_shaft_deg: -3.0,
        ..PlantConfig::default()
    };
    let mut rig = Rig::new(FingerConfig::default(), plant);
    rig.run_ms(1);
    assert_eq!(rig.finger.homing_state(), HomingState::BackingOff);
    assert!(rig.run_until_homed(10_000));
    rig.run_ms(1000);
    assert!(rig.plant.shaft_angle_deg().abs() < 1.0);
}

#[test]
fn homing_times_out_into_a_fault_when_the_switch_never_trips() {
    let plant = PlantConfig {
        switch_connected: false,
        ..PlantConfig::default()
    };
    let mut rig = Rig::new(FingerConfig::default(), plant);
    assert!(!rig.run_until_homed(FingerConfig::default().homing_timeout_ms + 100));
    let t = rig.telemetry();
    assert_eq!(t.homing, HomingState::NotHomed);
    assert!(t.faults.homing_timeout);
    assert_eq!(t.steering_duty, 0.0, "motor must stop after the timeout");
    assert_eq!(
        rig.request(Request::SetSteeringAngle { angle_deg: 10.0 }),
        Reply::Nak(NakReason::NotHomed)
    );
    // A new Home clears the fault and tries again.
    assert!(matches!(
        rig.request(Request::Home),
        Reply::HomingStarted { .. }
    ));
    assert!(!rig.telemetry().faults.homing_timeout);
}

#[test]
fn steering_is_refused_before_homing() {
    let config = FingerConfig {
        home_on_power_up: false,
        ..FingerConfig::default()
    };
    let mut rig = Rig::new(config, PlantConfig::default());
    rig.run_ms(10);
    assert_eq!(
        rig.request(Request::SetSteeringAngle { angle_deg: 10.0 }),
        Reply::Nak(NakReason::NotHomed)
    );
    assert!(matches!(
        rig.request(Request::Home),
        Reply::HomingStarted { .. }
    ));
    rig.run_ms(5);
    // Still homing: refused too.
    assert_eq!(
        rig.request(Request::SetSteeringAngle { angle_deg: 10.0 }),
        Reply::Nak(NakReason::NotHomed)
    );
    assert!(rig.run_until_homed(10_000));
    assert_eq!(
        rig.request(Request::SetSteeringAngle { angle_deg: 10.0 }),
        Reply::Ack
    );
}

/// A host that sends `Home` to a homed finger and polls for `Homed` must wait for the new homing:
/// the previous reference is gone the moment `Home` is acknowledged.
#[test]
fn rehoming_never_reports_the_previous_homing() {
    let mut rig = Rig::default();
    assert!(rig.run_until_homed(10_000));
    assert!(matches!(
        rig.request(Request::Home),
        Reply::HomingStarted { .. }
    ));
    assert_ne!(rig.telemetry().homing, HomingState::Homed);
    assert_eq!(
        rig.request(Request::SetSteeringAngle { angle_deg: 10.0 }),
        Reply::Nak(NakReason::NotHomed)
    );
    assert!(rig.run_until_homed(10_000));
    assert_eq!(
        rig.request(Request::SetSteeringAngle { angle_deg: 10.0 }),
        Reply::Ack
    );
}

#[test]
fn pi_step_response_settles_within_one_degree() {
    for target_deg in [90.0, -135.0, 2.0, 180.0] {
        let mut rig = Rig::default();
        assert!(rig.run_until_homed(10_000));
        assert_eq!(
            rig.request(Request::SetSteeringAngle {
                angle_deg: target_deg
            }),
            Reply::Ack
        );
        rig.run_ms(1500);
        // Settled means it stays within 1° from here on, by the true (plant) angle.
        for _ in 0..1000 {
            rig.run_ms(1);
            let error = rig.plant.shaft_angle_deg() - target_deg;
            assert!(error.abs() < 1.0, "target {target_deg}: error {error}");
        }
    }
}

#[test]
fn out_of_range_commands_are_refused_and_change_nothing() {
    let mut rig = Rig::default();
    assert!(rig.run_until_homed(10_000));
    for angle_deg in [180.5, -181.0, f32::NAN, f32::INFINITY] {
        assert_eq!(
            rig.request(Request::SetSteeringAngle { angle_deg }),
            Reply::Nak(NakReason::OutOfRange)
        );
    }
    for frequency_hz in [1, 49, 301, u16::MAX] {
        assert_eq!(
            rig.request(Request::SetErm {
                frequency_hz,
                spin: Spin::Forward
            }),
            Reply::Nak(NakReason::OutOfRange)
        );
    }
    let t = rig.telemetry();
    assert_eq!(t.erm_frequency_hz, 0);
    assert_eq!(t.steering_target_deg, Some(0.0));
}

#[test]
fn erm_frequency_and_spin_reach_the_bridge() {
    let mut rig = Rig::default();
    assert_eq!(
        rig.request(Request::SetErm {
            frequency_hz: 160,
            spin: Spin::Reverse
        }),
        Reply::Ack
    );
    rig.run_ms(300);
    let out = rig.finger.outputs();
    assert_eq!(
        out.erm,
        ErmDrive {
            duty: 0.5,
            direction: BridgeDirection::Reverse
        }
    );
    assert!(
        rig.plant.erm_hz() < -150.0,
        "plant ERM at {} Hz",
        rig.plant.erm_hz()
    );
    assert_eq!(
        rig.request(Request::SetErm {
            frequency_hz: 0,
            spin: Spin::Reverse
        }),
        Reply::Ack
    );
    rig.run_ms(1);
    assert!(!rig.finger.outputs().erm.is_on());
}

#[test]
fn host_silence_stops_the_erm_and_latches_a_fault() {
    let mut rig = Rig::default();
    assert_eq!(
        rig.request(Request::SetErm {
            frequency_hz: 250,
            spin: Spin::Forward
        }),
        Reply::Ack
    );
    // Regular traffic keeps it running well past the timeout.
    for _ in 0..10 {
        rig.run_ms(400);
        rig.request(Request::Ping);
    }
    assert!(rig.finger.outputs().erm.is_on());
    rig.run_ms(600);
    assert!(
        !rig.finger.outputs().erm.is_on(),
        "ERM still on after 600 ms of silence"
    );
    let t = rig.telemetry();
    assert!(t.faults.host_silence);
    assert_eq!(t.erm_frequency_hz, 0);
    // Latched: no restart until the host clears it.
    assert_eq!(
        rig.request(Request::SetErm {
            frequency_hz: 250,
            spin: Spin::Forward
        }),
        Reply::Nak(NakReason::Faulted)
    );
    assert_eq!(rig.request(Request::ClearFault), Reply::Ack);
    assert_eq!(
        rig.request(Request::SetErm {
            frequency_hz: 250,
            spin: Spin::Forward
        }),
        Reply::Ack
    );
}

#[test]
fn silence_with_the_erm_off_is_not_a_fault() {
    let mut rig = Rig::default();
    rig.run_ms(2000);
    assert!(!rig.telemetry().faults.host_silence);
}

#[test]
fn stop_turns_everything_off() {
    let mut rig = Rig::default();
    assert!(rig.run_until_homed(10_000));
    rig.request(Request::SetSteeringAngle { angle_deg: 45.0 });
    rig.request(Request::SetErm {
        frequency_hz: 200,
        spin: Spin::Forward,
    });
    rig.run_ms(50);
    assert_eq!(rig.request(Request::Stop), Reply::Ack);
    rig.run_ms(1);
    assert_eq!(
        rig.finger.outputs(),
        ActuatorOutputs {
            steering_duty: 0.0,
            erm: ErmDrive::OFF
        }
    );
    assert_eq!(
        rig.telemetry().homing,
        HomingState::Homed,
        "a finished homing survives Stop"
    );
}

#[test]
fn encoder_count_is_extended_across_the_counter_wrap() {
    // The plant's raw counter starts at 65 500 and homing turns the shaft negative by 40°,
    // i.e. ~267 counts: the 16-bit counter wraps, the extended count must not jump.
    let mut rig = Rig::default();
    assert!(rig.run_until_homed(10_000));
    let t = rig.telemetry();
    assert!(
        t.encoder_count < -200 && t.encoder_count > -400,
        "count {}",
        t.encoder_count
    );
    // A full turn positive and back, crossing the wrap again.
    rig.request(Request::SetSteeringAngle { angle_deg: 179.0 });
    rig.run_ms(2000);
    rig.request(Request::SetSteeringAngle { angle_deg: -179.0 });
    rig.run_ms(3000);
    assert!((rig.plant.shaft_angle_deg() + 179.0).abs() < 1.0);
}

#[test]
fn ping_reports_the_protocol_version() {
    let mut rig = Rig::default();
    assert_eq!(
        rig.request(Request::Ping),
        Reply::Pong {
            protocol_version: PROTOCOL_VERSION,
            firmware_version: FIRMWARE_VERSION
        }
    );
}

fn decode_reply(bytes: &[u8]) -> Result<Frame<Reply>, DecodeError> {
    let mut decoder = FrameDecoder::<Reply>::new();
    let mut frames: Vec<_> = bytes.iter().filter_map(|&b| decoder.push(b)).collect();
    assert_eq!(frames.len(), 1);
    frames.remove(0)
}

fn serve(server: &mut FingerServer, bytes: &[u8]) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    let mut reply = [0u8; MAX_ENCODED_FRAME_LEN];
    for &b in bytes {
        if let Some(len) = server.on_byte(b, 0, &mut reply) {
            out.push(reply[..len].to_vec());
        }
    }
    out
}

#[test]
fn server_answers_frames_and_refuses_another_version() {
    let mut server = FingerServer::new(Finger::new(FingerConfig::default(), 0));
    let mut frame = [0u8; MAX_ENCODED_FRAME_LEN];
    let len = encode_frame(9, 41, &Request::Ping, &mut frame).unwrap();
    let mut stream = b"noise".to_vec();
    stream.extend_from_slice(&frame[..len]);
    let len =
        encode_frame_with_version(PROTOCOL_VERSION + 1, 9, 42, &Request::Ping, &mut frame).unwrap();
    stream.extend_from_slice(&frame[..len]);

    let replies = serve(&mut server, &stream);
    assert_eq!(replies.len(), 2, "noise must not be answered");
    assert!(matches!(
        decode_reply(&replies[0]),
        Ok(Frame {
            epoch: 9,
            seq: 41,
            message: Reply::Pong { .. }
        })
    ));
    assert_eq!(
        decode_reply(&replies[1]),
        Ok(Frame {
            epoch: 9,
            seq: 42,
            message: Reply::Nak(NakReason::BadVersion)
        })
    );
    // Its header carries our version, so the other side can name the mismatch.
    let mut raw = replies[1][1..replies[1].len() - 1].to_vec();
    cobs::decode_in_place(&mut raw).unwrap();
    assert_eq!(raw[0], PROTOCOL_VERSION);
}

#[test]
fn server_naks_a_corrupt_frame() {
    let mut server = FingerServer::new(Finger::new(FingerConfig::default(), 0));
    let mut frame = [0u8; MAX_ENCODED_FRAME_LEN];
    let len = encode_frame(
        9,
        7,
        &Request::SetSteeringAngle { angle_deg: 1.0 },
        &mut frame,
    )
    .unwrap();
    frame[len - 2] ^= 0x01; // last CRC byte
    let replies = serve(&mut server, &frame[..len]);
    assert_eq!(replies.len(), 1);
    assert_eq!(
        decode_reply(&replies[0]).unwrap().message,
        Reply::Nak(NakReason::BadCrc)
    );
}

/// A retry (the same epoch and sequence number) is answered from the cache and not executed again;
/// an older sequence number is refused as stale; a new epoch (a host that connected again) starts
/// afresh.
#[test]
fn server_answers_retries_from_its_cache_and_refuses_stale_frames() {
    let mut server = FingerServer::new(Finger::new(FingerConfig::default(), 0));
    let send = |server: &mut FingerServer, epoch: u16, seq: u16, request: Request| {
        let mut frame = [0u8; MAX_ENCODED_FRAME_LEN];
        let len = encode_frame(epoch, seq, &request, &mut frame).unwrap();
        let replies = serve(server, &frame[..len]);
        assert_eq!(replies.len(), 1);
        let reply = decode_reply(&replies[0]).unwrap();
        assert_eq!((reply.epoch, reply.seq), (epoch, seq));
        reply.message
    };
    let first = send(&mut server, 5, 10, Request::Home);
    assert_eq!(first, Reply::HomingStarted { generation: 2 });
    // the reply was lost: the host repeats the frame, and homing is not restarted
    assert_eq!(send(&mut server, 5, 10, Request::Home), first);
    let Reply::Telemetry(t) = send(&mut server, 5, 11, Request::ReadTelemetry) else {
        panic!("no telemetry");
    };
    assert_eq!(t.homing_generation, 2, "the retry started no second homing");
    // replayed or overtaken: older than the last executed
    assert_eq!(
        send(&mut server, 5, 10, Request::Home),
        Reply::Nak(NakReason::Stale)
    );
    assert_eq!(
        send(&mut server, 5, 3, Request::Stop),
        Reply::Nak(NakReason::Stale)
    );
    // sequence numbers wrap within an epoch
    assert_eq!(
        send(&mut server, 5, 11u16.wrapping_add(0x7fff), Request::Stop),
        Reply::Ack
    );
    // a host that connected again, whatever its sequence numbers
    assert_eq!(
        send(&mut server, 6, 0, Request::Home),
        Reply::HomingStarted { generation: 3 }
    );
}

impl Rig {
    /// Like `run_ms`, with the sensors as a broken part reports them.
    fn run_ms_with(&mut self, ms: u32, mut sensors: impl FnMut(SensorInputs) -> SensorInputs) {
        for _ in 0..ms {
            self.now_ms = self.now_ms.wrapping_add(1);
            let outputs = self.finger.step(self.now_ms, sensors(self.plant.sensors()));
            self.plant.step(1, &outputs);
        }
    }

    fn signed_erm_duty(&self) -> f32 {
        let erm = self.finger.outputs().erm;
        match erm.direction {
            BridgeDirection::Forward => erm.duty,
            BridgeDirection::Reverse => -erm.duty,
            BridgeDirection::Coast => 0.0,
        }
    }
}

/// A switch that always reads blocked (broken, or its flag stuck in the beam) backs off for
/// ever: homing gives up after its 540° of travel, long before its 6 s timeout.
#[test]
fn a_switch_stuck_blocked_stops_homing_by_its_travel() {
    let mut rig = Rig::default();
    let start_deg = rig.plant.shaft_angle_deg();
    let mut ms = 0;
    while !rig.finger.faults().homing_timeout && ms < 6000 {
        rig.run_ms_with(1, |s| SensorInputs {
            optical_switch_blocked: true,
            ..s
        });
        ms += 1;
    }
    let travelled = (rig.plant.shaft_angle_deg() - start_deg).abs();
    assert!(
        rig.finger.faults().homing_timeout,
        "homing still running after {ms} ms"
    );
    assert!(ms < 5000, "gave up only after {ms} ms");
    assert!(travelled <= 560.0, "the shaft turned {travelled:.0}°");
    assert_eq!(rig.finger.outputs().steering_duty, 0.0);
}

/// A dead encoder (the count never changes) and a reversed one (it runs the wrong way) leave the
/// PI saturated: the finger latches a steering fault and unpowers the motor within half a second.
#[test]
fn a_dead_or_reversed_encoder_latches_a_steering_fault_and_unpowers_the_motor() {
    for reversed in [false, true] {
        let mut rig = Rig::default();
        assert!(rig.run_until_homed(15_000));
        rig.run_ms(200);
        let frozen = rig.plant.sensors().encoder_raw;
        let broken = |s: SensorInputs| SensorInputs {
            encoder_raw: if reversed {
                frozen.wrapping_sub(s.encoder_raw.wrapping_sub(frozen))
            } else {
                frozen
            },
            ..s
        };
        assert_eq!(
            rig.request(Request::SetSteeringAngle { angle_deg: 90.0 }),
            Reply::Ack
        );
        let mut ms = 0;
        while !rig.finger.faults().steering_fault && ms < 2000 {
            rig.run_ms_with(1, broken);
            ms += 1;
        }
        assert!(
            rig.finger.faults().steering_fault,
            "reversed {reversed}: no fault"
        );
        assert!(ms <= 500, "reversed {reversed}: fault after {ms} ms");
        rig.run_ms_with(10, broken);
        assert_eq!(rig.finger.outputs().steering_duty, 0.0);
        assert_eq!(rig.telemetry().steering_target_deg, None);
    }
}

/// While any fault is latched the ERM stays off: a running ERM stops, and turning it on is refused
/// until the host clears the fault.
#[test]
fn the_erm_stays_off_while_any_fault_is_latched() {
    let mut rig = Rig::new(
        FingerConfig::default(),
        PlantConfig {
            switch_connected: false,
            ..PlantConfig::default()
        },
    );
    let on = Request::SetErm {
        frequency_hz: 200,
        spin: Spin::Forward,
    };
    assert_eq!(rig.request(on), Reply::Ack);
    rig.run_ms(100);
    assert!(rig.finger.outputs().erm.is_on());
    // the unplugged switch: homing times out into a fault
    for _ in 0..8000 {
        rig.request(Request::ReadTelemetry); // the host is there: no silence fault
        rig.run_ms(1);
    }
    assert!(rig.finger.faults().homing_timeout);
    assert!(
        !rig.finger.outputs().erm.is_on(),
        "the ERM ran with a fault latched"
    );
    assert_eq!(rig.request(on), Reply::Nak(NakReason::Faulted));
    assert_eq!(rig.request(Request::ClearFault), Reply::Ack);
    assert_eq!(rig.request(on), Reply::Ack);
}

/// Reversing a running ERM ramps its drive through zero (no reversal of the bridge at speed), at
/// most `erm_slew_per_s` per second.
#[test]
fn reversing_the_erm_ramps_through_zero() {
    let mut rig = Rig::default();
    let config = *rig.finger.config();
    rig.request(Request::SetErm {
        frequency_hz: 250,
        spin: Spin::Forward,
    });
    rig.run_ms(300);
    let full = rig.signed_erm_duty();
    assert!(full > 0.7, "forward duty {full}");
    rig.request(Request::SetErm {
        frequency_hz: 250,
        spin: Spin::Reverse,
    });
    let mut previous = full;
    let mut passed_zero = false;
    for _ in 0..300 {
        rig.request(Request::ReadTelemetry);
        rig.run_ms(1);
        let now = rig.signed_erm_duty();
        assert!(
            (now - previous).abs() <= config.erm_slew_per_s * 1e-3 + 1e-6,
            "the duty jumped {previous} -> {now}"
        );
        passed_zero |= now.abs() < 0.011;
        previous = now;
    }
    assert!(passed_zero);
    assert!((previous + full).abs() < 1e-3, "ended at {previous}");
}

/// The board feeds its hardware watchdog only after a control tick: a loop that spins with its
/// tick source stopped gets no feed.
#[test]
fn the_hardware_watchdog_is_fed_only_after_control_ticks() {
    let mut rig = Rig::default();
    assert!(!rig.finger.control_ticked_since_last_check(), "no tick yet");
    rig.run_ms(1);
    assert!(rig.finger.control_ticked_since_last_check());
    assert!(
        !rig.finger.control_ticked_since_last_check(),
        "the same tick twice"
    );
    rig.run_ms(1);
    assert!(rig.finger.control_ticked_since_last_check());
}

/// `SetErmDutyCycle`: the running ERM is driven for the duty cycle of each period and coasts for
/// the rest, at the frequency's PWM duty; out-of-range settings are refused and change nothing;
/// `Stop` returns it to continuous.
#[test]
fn the_erm_pulses_at_its_duty_cycle_and_stop_makes_it_continuous_again() {
    let mut rig = Rig::default();
    for (duty_cycle, period_ms) in [
        (0.0, 100),
        (1.5, 100),
        (f32::NAN, 100),
        (0.5, 5),
        (0.5, 2000),
    ] {
        assert_eq!(
            rig.request(Request::SetErmDutyCycle {
                duty_cycle,
                period_ms
            }),
            Reply::Nak(NakReason::OutOfRange),
            "{duty_cycle} {period_ms}"
        );
    }
    assert_eq!(rig.telemetry().erm_duty_cycle, 1.0);
    assert_eq!(
        rig.request(Request::SetErm {
            frequency_hz: 160,
            spin: Spin::Forward
        }),
        Reply::Ack
    );
    rig.run_ms(300);
    assert_eq!(
        rig.request(Request::SetErmDutyCycle {
            duty_cycle: 0.3,
            period_ms: 100
        }),
        Reply::Ack
    );
    let mut on_ms = 0;
    for ms in 0..1000 {
        if ms % 200 == 0 {
            rig.request(Request::Ping); // the host keeps talking
        }
        rig.run_ms(1);
        let erm = rig.finger.outputs().erm;
        if erm.is_on() {
            assert_eq!(erm.duty, 0.5, "the frequency's PWM duty while on");
            on_ms += 1;
        }
    }
    assert!((295..=305).contains(&on_ms), "{on_ms} ms of 1000 on");
    let t = rig.telemetry();
    assert_eq!((t.erm_duty_cycle, t.erm_pulse_period_ms), (0.3, 100));
    assert_eq!(
        t.erm_frequency_hz, 160,
        "pulsing keeps the frequency commanded"
    );
    assert_eq!(rig.request(Request::Stop), Reply::Ack);
    assert_eq!(rig.telemetry().erm_duty_cycle, 1.0);
    rig.request(Request::SetErm {
        frequency_hz: 160,
        spin: Spin::Forward,
    });
    rig.run_ms(200);
    let on = (0..100)
        .filter(|_| {
            rig.run_ms(1);
            rig.finger.outputs().erm.is_on()
        })
        .count();
    assert_eq!(on, 100, "continuous after a stop");
}
