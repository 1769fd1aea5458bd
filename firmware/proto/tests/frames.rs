//! Host tests of the protocol: round trips, corruption, truncation, resync and version mismatch.

use vfm_proto::*;

fn all_requests() -> Vec<Request> {
    vec![
        Request::Ping,
        Request::Home,
        Request::SetSteeringAngle { angle_deg: -123.5 },
        Request::SetErm {
            frequency_hz: 250,
            spin: Spin::Reverse,
        },
        Request::SetErm {
            frequency_hz: 0,
            spin: Spin::Forward,
        },
        Request::Stop,
        Request::ClearFault,
        Request::ReadTelemetry,
    ]
}

fn full_telemetry() -> Telemetry {
    Telemetry {
        uptime_ms: u32::MAX,
        homing: HomingState::Homed,
        faults: Faults {
            host_silence: true,
            homing_timeout: true,
        },
        steering_angle_deg: f32::MAX,
        steering_target_deg: Some(f32::MIN),
        steering_duty: -1.0,
        encoder_count: i32::MIN,
        optical_switch_blocked: true,
        erm_frequency_hz: u16::MAX,
        erm_spin: Spin::Reverse,
        erm_duty: 1.0,
    }
}

fn all_replies() -> Vec<Reply> {
    let mut replies = vec![
        Reply::Pong {
            protocol_version: PROTOCOL_VERSION,
            firmware_version: FirmwareVersion {
                major: 1,
                minor: 2,
                patch: 3,
            },
        },
        Reply::Ack,
        Reply::Telemetry(Telemetry::default()),
        Reply::Telemetry(full_telemetry()),
    ];
    for reason in [
        NakReason::OutOfRange,
        NakReason::NotHomed,
        NakReason::Faulted,
        NakReason::BadVersion,
        NakReason::BadCrc,
        NakReason::Malformed,
    ] {
        replies.push(Reply::Nak(reason));
    }
    replies
}

fn encode<M: serde::Serialize>(seq: u16, message: &M) -> Vec<u8> {
    let mut out = [0u8; MAX_ENCODED_FRAME_LEN];
    let len = encode_frame(seq, message, &mut out).expect("fits");
    out[..len].to_vec()
}

fn decode_all<M: serde::de::DeserializeOwned>(bytes: &[u8]) -> Vec<Result<Frame<M>, DecodeError>> {
    let mut decoder = FrameDecoder::<M>::new();
    bytes.iter().filter_map(|&b| decoder.push(b)).collect()
}

#[test]
fn every_request_round_trips() {
    for (i, request) in all_requests().into_iter().enumerate() {
        let seq = 0xFFF0 + i as u16;
        let decoded = decode_all::<Request>(&encode(seq, &request));
        assert_eq!(
            decoded,
            vec![Ok(Frame {
                seq,
                message: request
            })]
        );
    }
}

#[test]
fn every_reply_round_trips() {
    for (i, reply) in all_replies().into_iter().enumerate() {
        let seq = i as u16;
        let decoded = decode_all::<Reply>(&encode(seq, &reply));
        assert_eq!(
            decoded,
            vec![Ok(Frame {
                seq,
                message: reply
            })]
        );
    }
}

#[test]
fn largest_reply_fits_the_body_limit() {
    let bytes = encode(7, &Reply::Telemetry(full_telemetry()));
    assert!(bytes.len() <= MAX_ENCODED_FRAME_LEN);
}

#[test]
fn frame_starts_and_ends_with_a_delimiter_and_has_no_inner_zero() {
    let bytes = encode(
        0,
        &Request::SetErm {
            frequency_hz: 0,
            spin: Spin::Forward,
        },
    );
    assert_eq!(bytes[0], 0);
    assert_eq!(*bytes.last().unwrap(), 0);
    assert!(bytes[1..bytes.len() - 1].iter().all(|&b| b != 0));
}

#[test]
fn every_single_bit_flip_is_rejected() {
    let good = encode(0x1234, &Reply::Telemetry(full_telemetry()));
    for byte in 1..good.len() - 1 {
        for bit in 0..8 {
            let mut bad = good.clone();
            bad[byte] ^= 1 << bit;
            for result in decode_all::<Reply>(&bad) {
                assert!(
                    result.is_err(),
                    "flip of byte {byte} bit {bit} decoded as {result:?}"
                );
            }
        }
    }
}

#[test]
fn corrupt_crc_is_reported_with_its_sequence_number() {
    // Build the raw frame by hand so only the CRC is wrong, then COBS it like the encoder does.
    let good = encode(0x0BAD, &Request::Ping);
    let mut raw = good[1..good.len() - 1].to_vec();
    let raw_len = cobs::decode_in_place(&mut raw).unwrap();
    raw.truncate(raw_len);
    raw[raw_len - 1] ^= 0xFF;
    let mut bytes = vec![0];
    bytes.extend(cobs::encode_vec(&raw));
    bytes.push(0);
    assert_eq!(
        decode_all::<Request>(&bytes),
        vec![Err(DecodeError::BadCrc { seq: 0x0BAD })]
    );
}

#[test]
fn truncated_frames_are_rejected() {
    let good = encode(3, &Request::SetSteeringAngle { angle_deg: 45.0 });
    for cut in 2..good.len() - 1 {
        let mut truncated = good[..cut].to_vec();
        truncated.push(0);
        let results = decode_all::<Request>(&truncated);
        assert_eq!(results.len(), 1, "cut at {cut}");
        assert!(
            results[0].is_err(),
            "cut at {cut} decoded as {:?}",
            results[0]
        );
    }
}

#[test]
fn decoder_resynchronises_after_garbage() {
    let mut stream = b"\x13\x37garbage\xFF\xFE".to_vec();
    stream.extend(encode(1, &Request::Ping));
    stream.extend([0xAA; 300]); // longer than any frame: must overflow, then recover
    stream.extend(encode(2, &Request::Stop));
    stream.extend([0x42, 0x43]); // a frame cut short by its own delimiter-less tail...
    stream.extend(encode(3, &Request::Home)); // ...is ended by the next frame's leading 0x00
    let frames: Vec<_> = decode_all::<Request>(&stream)
        .into_iter()
        .filter_map(Result::ok)
        .collect();
    assert_eq!(
        frames,
        vec![
            Frame {
                seq: 1,
                message: Request::Ping
            },
            Frame {
                seq: 2,
                message: Request::Stop
            },
            Frame {
                seq: 3,
                message: Request::Home
            },
        ]
    );
    let errors: Vec<_> = decode_all::<Request>(&stream)
        .into_iter()
        .filter_map(Result::err)
        .collect();
    assert!(errors.contains(&DecodeError::TooLong));
}

#[test]
fn frame_of_another_version_is_refused_with_its_version() {
    let mut out = [0u8; MAX_ENCODED_FRAME_LEN];
    let len = encode_frame_with_version(PROTOCOL_VERSION + 1, 9, &Request::Ping, &mut out).unwrap();
    assert_eq!(
        decode_all::<Request>(&out[..len]),
        vec![Err(DecodeError::VersionMismatch {
            version: PROTOCOL_VERSION + 1,
            seq: 9
        })]
    );
}

#[test]
fn reply_bytes_are_not_a_request() {
    // A host that hears its own echo, or a wrong peer, must not act on it.
    let bytes = encode(5, &Reply::Telemetry(full_telemetry()));
    let results = decode_all::<Request>(&bytes);
    assert_eq!(results, vec![Err(DecodeError::Malformed { seq: 5 })]);
}

#[test]
fn small_output_buffer_is_an_error_not_a_panic() {
    let mut out = [0u8; 4];
    assert_eq!(
        encode_frame(0, &Request::Ping, &mut out),
        Err(EncodeError::BufferTooSmall)
    );
}

#[test]
fn only_home_is_not_idempotent() {
    for request in all_requests() {
        assert_eq!(
            request.is_idempotent(),
            request != Request::Home,
            "{request:?}"
        );
    }
}

#[test]
fn wire_example_in_the_readme_is_what_we_send() {
    // firmware/README.md documents this exact frame; the header and CRC must never drift.
    assert_eq!(
        encode(1, &Request::Ping),
        [0x00, 0x03, 0x01, 0x01, 0x01, 0x03, 0x44, 0xC5, 0x00]
    );
}
