//! Host tests of the protocol: round trips, corruption, truncation, resync and version mismatch.

use vfm_proto::*;

/// The connection epoch the test frames carry.
const EPOCH: u16 = 0x5EED;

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
        Request::SetErmDutyCycle {
            duty_cycle: 0.4,
            period_ms: 100,
        },
    ]
}

fn full_telemetry() -> Telemetry {
    Telemetry {
        uptime_ms: u32::MAX,
        homing: HomingState::Homed,
        faults: Faults {
            host_silence: true,
            homing_timeout: true,
            steering_fault: true,
        },
        steering_angle_deg: f32::MAX,
        steering_target_deg: Some(f32::MIN),
        steering_duty: -1.0,
        encoder_count: i32::MIN,
        optical_switch_blocked: true,
        erm_frequency_hz: u16::MAX,
        erm_spin: Spin::Reverse,
        erm_duty: 1.0,
        homing_generation: u16::MAX,
        erm_duty_cycle: 0.25,
        erm_pulse_period_ms: u16::MAX,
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
        Reply::HomingStarted { generation: 7 },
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
        NakReason::Stale,
    ] {
        replies.push(Reply::Nak(reason));
    }
    replies
}

fn encode<M: serde::Serialize>(seq: u16, message: &M) -> Vec<u8> {
    let mut out = [0u8; MAX_ENCODED_FRAME_LEN];
    let len = encode_frame(EPOCH, seq, message, &mut out).expect("fits");
    out[..len].to_vec()
}

fn decode_all<M: serde::de::DeserializeOwned + serde::Serialize>(
    bytes: &[u8],
) -> Vec<Result<Frame<M>, DecodeError>> {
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
                epoch: EPOCH,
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
                epoch: EPOCH,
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
        vec![Err(DecodeError::BadCrc {
            epoch: EPOCH,
            seq: 0x0BAD
        })]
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
                epoch: EPOCH,
                seq: 1,
                message: Request::Ping
            },
            Frame {
                epoch: EPOCH,
                seq: 2,
                message: Request::Stop
            },
            Frame {
                epoch: EPOCH,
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
    let len = encode_frame_with_version(PROTOCOL_VERSION + 1, EPOCH, 9, &Request::Ping, &mut out)
        .unwrap();
    assert_eq!(
        decode_all::<Request>(&out[..len]),
        vec![Err(DecodeError::VersionMismatch {
            version: PROTOCOL_VERSION + 1,
            epoch: EPOCH,
            seq: 9
        })]
    );
}

#[test]
fn reply_bytes_are_not_a_request() {
    // A host that hears its own echo, or a wrong peer, must not act on it.
    let bytes = encode(5, &Reply::Telemetry(full_telemetry()));
    let results = decode_all::<Request>(&bytes);
    assert_eq!(
        results,
        vec![Err(DecodeError::Malformed {
            epoch: EPOCH,
            seq: 5
        })]
    );
}

#[test]
fn small_output_buffer_is_an_error_not_a_panic() {
    let mut out = [0u8; 4];
    assert_eq!(
        encode_frame(0, 0, &Request::Ping, &mut out),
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

/// A version-1 peer (3-byte header, CRC-16) is recognised and refused by its version.
#[test]
fn a_version_1_frame_is_refused_as_version_1() {
    let mut out = [0u8; MAX_ENCODED_FRAME_LEN];
    for request in all_requests() {
        let len = encode_v1_frame(77, &request, &mut out).unwrap();
        assert_eq!(
            decode_all::<Request>(&out[..len]),
            vec![Err(DecodeError::VersionMismatch {
                version: 1,
                epoch: 0,
                seq: 77
            })],
            "{request:?}"
        );
    }
}

/// Postcard reads an over-long varint (0x80 0x00 for 0) as the number: a body that is not the
/// message's one canonical encoding, or has trailing bytes, is refused even with a valid CRC.
#[test]
fn non_canonical_bodies_and_trailing_bytes_are_refused() {
    let frame_of = |body: &[u8]| {
        let mut raw = vec![PROTOCOL_VERSION];
        raw.extend(EPOCH.to_le_bytes());
        raw.extend(3u16.to_le_bytes());
        raw.extend(body);
        let crc = FRAME_CRC.checksum(&raw);
        raw.extend(crc.to_le_bytes());
        let mut bytes = vec![0];
        bytes.extend(cobs::encode_vec(&raw));
        bytes.push(0);
        bytes
    };
    // SetErm is variant 3: frequency 200 (varint 0xC8 0x01), spin Forward (0)
    let canonical = [3u8, 0xC8, 0x01, 0];
    assert_eq!(
        decode_all::<Request>(&frame_of(&canonical)),
        vec![Ok(Frame {
            epoch: EPOCH,
            seq: 3,
            message: Request::SetErm {
                frequency_hz: 200,
                spin: Spin::Forward
            }
        })]
    );
    let malformed = vec![Err(DecodeError::Malformed {
        epoch: EPOCH,
        seq: 3,
    })];
    // the same frequency as an over-long varint, and the frame with a byte after its body
    assert_eq!(
        decode_all::<Request>(&frame_of(&[3, 0xC8, 0x81, 0x00, 0])),
        malformed
    );
    assert_eq!(
        decode_all::<Request>(&frame_of(&[3, 0xC8, 0x01, 0, 0])),
        malformed
    );
    // a client that writes the frequency as two little-endian bytes (the header's convention)
    assert_eq!(
        decode_all::<Request>(&frame_of(&[3, 0xC8, 0x00, 0])),
        malformed
    );
}

#[test]
fn wire_example_in_the_docs_is_what_we_send() {
    // docs/protocol.md and firmware/README.md document this exact frame: the version-3 ping of
    // epoch 0x5EED, sequence number 1.
    let bytes = encode(1, &Request::Ping);
    assert_eq!(bytes, WIRE_EXAMPLE_PING, "{bytes:02X?}");
}

/// CRC-32C's check value, as the docs give it.
#[test]
fn the_frame_crc_is_crc_32c() {
    assert_eq!(FRAME_CRC.checksum(b"123456789"), 0xE306_9283);
}

const WIRE_EXAMPLE_PING: [u8; 13] = [
    0x00, 0x05, 0x03, 0xED, 0x5E, 0x01, 0x01, 0x05, 0x48, 0x6A, 0x7C, 0xE9, 0x00,
];

/// `proto/test-vectors.txt`: every request and reply kind as it goes on the wire (epoch 0x5EED),
/// the file docs/protocol.md points a client author to. A line is `name | hex bytes`.
/// `VFM_BLESS=1` rewrites it after a deliberate protocol change.
#[test]
fn the_test_vector_file_is_what_we_send() {
    let mut lines = vec![format!(
        "# VFM finger protocol v{PROTOCOL_VERSION} test vectors: name | frame on the wire (hex, \
         delimiters included). Epoch 0x5EED; the sequence number is the line's number. Checked by \
         firmware/proto/tests/frames.rs."
    )];
    let mut seq = 0u16;
    let mut add = |name: String, bytes: Vec<u8>| {
        let hex: Vec<String> = bytes.iter().map(|b| format!("{b:02X}")).collect();
        lines.push(format!("{name} | {}", hex.join(" ")));
    };
    for request in all_requests() {
        seq += 1;
        add(
            format!("request seq {seq}: {request:?}"),
            encode(seq, &request),
        );
    }
    for reply in all_replies() {
        seq += 1;
        add(format!("reply seq {seq}: {reply:?}"), encode(seq, &reply));
    }
    let text = lines.join("\n") + "\n";
    // The package's folder as cargo gives it to the running test (a test binary built from
    // another checkout sharing the target folder would otherwise read that checkout's file).
    let package = std::env::var("CARGO_MANIFEST_DIR").unwrap_or(env!("CARGO_MANIFEST_DIR").into());
    let path = std::path::Path::new(&package).join("test-vectors.txt");
    if std::env::var_os("VFM_BLESS").is_some() {
        std::fs::write(&path, &text).unwrap();
    }
    let shipped = std::fs::read_to_string(&path).unwrap_or_default();
    assert_eq!(
        shipped, text,
        "proto/test-vectors.txt differs from what we send (VFM_BLESS=1 after a deliberate change)"
    );
    // and every vector decodes back to its message
    for line in shipped.lines().skip(1) {
        let (name, hex) = line.split_once(" | ").unwrap();
        let bytes: Vec<u8> = hex
            .split(' ')
            .map(|h| u8::from_str_radix(h, 16).unwrap())
            .collect();
        let ok = if name.starts_with("request") {
            decode_all::<Request>(&bytes).iter().all(Result::is_ok)
        } else {
            decode_all::<Reply>(&bytes).iter().all(Result::is_ok)
        };
        assert!(ok, "{name} does not decode");
    }
}

/// The fuzzer, seeded: a million corruptions of valid frames (bit flips, 2-4 replaced bytes,
/// truncations, inserted garbage) and random byte runs never panic the decoder and never decode
/// to a frame other than the one sent. (CRC-32C lets a random corruption through with probability
/// 2^-32, so the expected count here is 2e-4; a longer run: `VFM_FUZZ_FRAMES=100000000`.)
#[test]
fn a_million_corrupted_frames_never_decode_to_another_frame() {
    let count: u64 = std::env::var("VFM_FUZZ_FRAMES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1_000_000);
    let mut state = 0x0123_4567_89AB_CDEFu64;
    let mut next = move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        state.wrapping_mul(0x2545_F491_4F6C_DD1D)
    };
    let mut requests = all_requests();
    requests.push(Request::SetSteeringAngle { angle_deg: 12.25 });
    let frames: Vec<(Frame<Request>, Vec<u8>)> = requests
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let seq = i as u16 * 977;
            (
                Frame {
                    epoch: EPOCH,
                    seq,
                    message: *r,
                },
                encode(seq, r),
            )
        })
        .collect();
    let (mut wrong, mut accepted_unchanged) = (0u64, 0u64);
    let mut decoder = FrameDecoder::<Request>::new();
    for _ in 0..count {
        let (sent, good) = &frames[(next() % frames.len() as u64) as usize];
        let mut bad = good.clone();
        let inner = 1..bad.len() - 1;
        let at = |r: u64| inner.start + (r % inner.len() as u64) as usize;
        match next() % 5 {
            0 => {
                let i = at(next());
                bad[i] ^= 1 << (next() % 8);
            }
            1 => {
                for _ in 0..2 + next() % 3 {
                    let i = at(next());
                    bad[i] = next() as u8;
                }
            }
            2 => {
                let keep = 1 + (next() % inner.len() as u64) as usize;
                bad.truncate(keep);
                bad.push(0);
            }
            3 => {
                let i = at(next());
                let garbage: Vec<u8> = (0..1 + next() % 6).map(|_| next() as u8).collect();
                bad.splice(i..i, garbage);
            }
            _ => {
                bad = (0..2 + next() % 80).map(|_| next() as u8).collect();
            }
        }
        decoder.reset();
        for result in bad.iter().filter_map(|&b| decoder.push(b)) {
            match result {
                // what was sent, where the damage missed it (a byte replaced by itself)
                Ok(frame) if frame == *sent => accepted_unchanged += 1,
                Ok(_) => wrong += 1,
                Err(_) => {}
            }
        }
    }
    assert_eq!(
        wrong, 0,
        "{wrong} of {count} corrupted frames decoded as another frame ({accepted_unchanged} \
         left intact)"
    );
}
