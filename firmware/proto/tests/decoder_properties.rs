//! Property tests of the streaming decoder: arbitrary bytes never panic and never yield a wrong frame.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use vfm_proto::*;

fn request_strategy() -> impl Strategy<Value = Request> {
    prop_oneof![
        Just(Request::Ping),
        Just(Request::Home),
        any::<f32>().prop_map(|angle_deg| Request::SetSteeringAngle { angle_deg }),
        (any::<u16>(), any::<bool>()).prop_map(|(frequency_hz, reverse)| Request::SetErm {
            frequency_hz,
            spin: if reverse {
                Spin::Reverse
            } else {
                Spin::Forward
            },
        }),
        Just(Request::Stop),
        Just(Request::ClearFault),
        Just(Request::ReadTelemetry),
    ]
}

/// Compare requests bitwise so a NaN angle equals itself.
fn same(a: &Frame<Request>, b: &Frame<Request>) -> bool {
    a.seq == b.seq
        && match (a.message, b.message) {
            (
                Request::SetSteeringAngle { angle_deg: x },
                Request::SetSteeringAngle { angle_deg: y },
            ) => x.to_bits() == y.to_bits(),
            (x, y) => x == y,
        }
}

fn config() -> Config {
    // A fixed seed keeps CI deterministic: a random garbage run passes the version byte and the
    // CRC with odds of about 2^-24, which is rare but not impossible across many random runs.
    Config {
        cases: 512,
        rng_seed: RngSeed::Fixed(0x5646_4D31),
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..600)) {
        let mut requests = FrameDecoder::<Request>::new();
        let mut replies = FrameDecoder::<Reply>::new();
        for &b in &bytes {
            let _ = requests.push(b);
            let _ = replies.push(b);
        }
    }

    #[test]
    fn frames_survive_interleaved_garbage_and_nothing_else_decodes(
        parts in proptest::collection::vec(
            (proptest::collection::vec(any::<u8>(), 0..90), request_strategy(), any::<u16>()),
            1..12,
        )
    ) {
        let mut stream = Vec::new();
        let mut sent = Vec::new();
        for (garbage, request, seq) in &parts {
            stream.extend_from_slice(garbage);
            let mut out = [0u8; MAX_ENCODED_FRAME_LEN];
            let len = encode_frame(0x5EED, *seq, request, &mut out).unwrap();
            stream.extend_from_slice(&out[..len]);
            sent.push(Frame { epoch: 0x5EED, seq: *seq, message: *request });
        }
        let mut decoder = FrameDecoder::<Request>::new();
        let received: Vec<Frame<Request>> =
            stream.iter().filter_map(|&b| decoder.push(b)).filter_map(Result::ok).collect();
        prop_assert_eq!(received.len(), sent.len());
        for (r, s) in received.iter().zip(&sent) {
            prop_assert!(same(r, s), "received {:?}, sent {:?}", r, s);
        }
    }

    #[test]
    fn corrupted_frames_never_decode_to_a_different_frame(
        request in request_strategy(),
        seq in any::<u16>(),
        flips in proptest::collection::vec((any::<prop::sample::Index>(), 1u8..=255), 1..3),
    ) {
        let mut out = [0u8; MAX_ENCODED_FRAME_LEN];
        let len = encode_frame(0x5EED, seq, &request, &mut out).unwrap();
        let mut bytes = out[..len].to_vec();
        for (index, mask) in &flips {
            let i = 1 + index.index(len - 2);
            bytes[i] ^= mask;
        }
        let original = Frame { epoch: 0x5EED, seq, message: request };
        let mut decoder = FrameDecoder::<Request>::new();
        for frame in bytes.iter().filter_map(|&b| decoder.push(b)).filter_map(Result::ok) {
            // Flips that cancel out (or land on equal bytes) may leave the frame intact.
            prop_assert!(same(&frame, &original), "corruption decoded as {:?}", frame);
        }
    }
}
