//! Wire protocol between the VFM host and the finger firmware: messages, framing and a streaming decoder.
//!
//! `no_std` and allocation-free so that the same code runs on the STM32, in QEMU and on the host.
//!
//! A frame on the wire is `0x00 | COBS(version u8 | seq u16 LE | postcard body | CRC-16 LE) | 0x00`.
//! The header layout and the CRC are frozen across protocol versions, so two sides of different
//! versions can always read each other's version byte and refuse each other clearly.
#![cfg_attr(not(test), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod decoder;
mod frame;
mod messages;

pub use decoder::FrameDecoder;
pub use frame::{
    decode_frame, encode_frame, encode_frame_with_version, DecodeError, EncodeError, Frame,
    CRC_LEN, HEADER_LEN, MAX_BODY_LEN, MAX_ENCODED_FRAME_LEN, MAX_RAW_FRAME_LEN,
};
pub use messages::{
    Faults, FirmwareVersion, HomingState, NakReason, Reply, Request, Spin, Telemetry,
};

/// Version of this protocol. Bump it on any change to the message enums or their fields.
///
/// Version 1: the message set of this file. The header (`version`, `seq`) and the CRC never change.
pub const PROTOCOL_VERSION: u8 = 1;
