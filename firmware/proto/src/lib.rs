//! Wire protocol between the VFM host and the finger firmware: messages, framing and a streaming decoder.
//!
//! `no_std` and allocation-free so that the same code runs on the STM32, in QEMU and on the host.
//!
//! A frame on the wire is
//! `0x00 | COBS(version u8 | epoch u16 LE | seq u16 LE | postcard body | CRC-32C LE) | 0x00`.
//! The version byte comes first in every version, so two sides of different versions refuse each
//! other clearly (a version-1 frame, with its CRC-16 and 3-byte header, is recognised as such).
//! The whole protocol is written down in `docs/protocol.md`.
#![cfg_attr(not(test), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod decoder;
mod frame;
mod messages;

pub use decoder::FrameDecoder;
pub use frame::{
    decode_frame, encode_frame, encode_frame_with_version, encode_v1_frame, DecodeError,
    EncodeError, Frame, CRC_LEN, FRAME_CRC, HEADER_LEN, MAX_BODY_LEN, MAX_ENCODED_FRAME_LEN,
    MAX_RAW_FRAME_LEN,
};
pub use messages::{
    Faults, FirmwareVersion, HomingState, NakReason, Reply, Request, Spin, Telemetry,
};

/// Version of this protocol. Bump it on any change to the message enums or their fields.
///
/// Version 1: header `version | seq`, CRC-16. Version 2: the connection epoch in the header,
/// CRC-32C, canonical bodies only; the finger answers a repeated `(epoch, seq)` with its cached reply
/// and refuses older ones (`NakReason::Stale`); `Home` answers `HomingStarted` with the homing's
/// generation, which telemetry reports. Version 3: `SetErmDutyCycle`, and telemetry's
/// `erm_duty_cycle` and `erm_pulse_period_ms`.
pub const PROTOCOL_VERSION: u8 = 3;
