//! One frame: header, postcard body, CRC-16, COBS, delimiters.

use crc::{Crc, CRC_16_IBM_3740};
use serde::{de::DeserializeOwned, Serialize};

use crate::PROTOCOL_VERSION;

/// Header bytes before the body: version (1) and sequence number (2, little endian).
pub const HEADER_LEN: usize = 3;
/// Trailing CRC bytes.
pub const CRC_LEN: usize = 2;
/// Largest postcard body any message of this version needs, with headroom for growth.
pub const MAX_BODY_LEN: usize = 64;
/// Largest frame before COBS: header + body + CRC.
pub const MAX_RAW_FRAME_LEN: usize = HEADER_LEN + MAX_BODY_LEN + CRC_LEN;
/// Largest frame on the wire, both `0x00` delimiters included.
pub const MAX_ENCODED_FRAME_LEN: usize = cobs::max_encoding_length(MAX_RAW_FRAME_LEN) + 2;

/// CRC-16/IBM-3740 (CCITT polynomial 0x1021, init 0xFFFF): detects every error of up to 3 bits
/// and every burst up to 16 bits in frames this short. Frozen across protocol versions.
const FRAME_CRC: Crc<u16> = Crc::<u16>::new(&CRC_16_IBM_3740);

/// A decoded frame: its sequence number and message.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame<M> {
    /// Sequence number; a reply echoes the one of its request.
    pub seq: u16,
    /// The request or reply.
    pub message: M,
}

/// Why a frame could not be built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EncodeError {
    /// The output buffer is smaller than the encoded frame (use [`MAX_ENCODED_FRAME_LEN`]).
    BufferTooSmall,
    /// The message does not fit in [`MAX_BODY_LEN`].
    BodyTooLong,
}

/// Why bytes between two delimiters are not a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DecodeError {
    /// Not valid COBS.
    Cobs,
    /// Shorter than a header plus CRC.
    TooShort,
    /// Longer than [`MAX_ENCODED_FRAME_LEN`]; bytes were dropped up to the next delimiter.
    TooLong,
    /// CRC mismatch. `seq` is read from the unchecked header: a best guess for a NAK.
    BadCrc {
        /// Sequence number as found in the (corrupt) frame.
        seq: u16,
    },
    /// A valid frame of another protocol version.
    VersionMismatch {
        /// The version the sender speaks.
        version: u8,
        /// Sequence number of the frame.
        seq: u16,
    },
    /// A valid frame of our version whose body is not a message of the expected type.
    Malformed {
        /// Sequence number of the frame.
        seq: u16,
    },
}

/// Encode `message` with sequence number `seq` in our [`PROTOCOL_VERSION`] into `out`,
/// delimiters included; returns the number of bytes written.
pub fn encode_frame<M: Serialize>(
    seq: u16,
    message: &M,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    encode_frame_with_version(PROTOCOL_VERSION, seq, message, out)
}

/// Like [`encode_frame`] with an explicit protocol version; exists so tests can play a peer of
/// another version.
pub fn encode_frame_with_version<M: Serialize>(
    version: u8,
    seq: u16,
    message: &M,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    let mut raw = [0u8; MAX_RAW_FRAME_LEN];
    raw[0] = version;
    raw[1..HEADER_LEN].copy_from_slice(&seq.to_le_bytes());
    let body_len = postcard::to_slice(message, &mut raw[HEADER_LEN..HEADER_LEN + MAX_BODY_LEN])
        .map_err(|_| EncodeError::BodyTooLong)?
        .len();
    let crc_at = HEADER_LEN + body_len;
    let crc = FRAME_CRC.checksum(&raw[..crc_at]);
    raw[crc_at..crc_at + CRC_LEN].copy_from_slice(&crc.to_le_bytes());
    let raw_len = crc_at + CRC_LEN;

    if out.len() < cobs::max_encoding_length(raw_len) + 2 {
        return Err(EncodeError::BufferTooSmall);
    }
    // The leading delimiter ends any garbage the receiver holds, so a fresh frame always
    // starts on a clean decoder.
    out[0] = 0x00;
    let encoded_len = cobs::try_encode(&raw[..raw_len], &mut out[1..])
        .map_err(|_| EncodeError::BufferTooSmall)?;
    out[1 + encoded_len] = 0x00;
    Ok(encoded_len + 2)
}

/// Decode the COBS bytes found between two delimiters (delimiters excluded). `encoded` is used
/// as scratch space and is clobbered.
pub fn decode_frame<M: DeserializeOwned>(encoded: &mut [u8]) -> Result<Frame<M>, DecodeError> {
    let raw_len = cobs::decode_in_place(encoded).map_err(|_| DecodeError::Cobs)?;
    if raw_len < HEADER_LEN + CRC_LEN {
        return Err(DecodeError::TooShort);
    }
    let raw = &encoded[..raw_len];
    let (checked, crc_bytes) = raw.split_at(raw_len - CRC_LEN);
    let seq = u16::from_le_bytes([raw[1], raw[2]]);
    if FRAME_CRC.checksum(checked) != u16::from_le_bytes([crc_bytes[0], crc_bytes[1]]) {
        return Err(DecodeError::BadCrc { seq });
    }
    // The version is checked after the CRC so that a corrupt byte is not reported as a peer of
    // another version, and before the body, whose layout only our version defines.
    let version = raw[0];
    if version != PROTOCOL_VERSION {
        return Err(DecodeError::VersionMismatch { version, seq });
    }
    match postcard::take_from_bytes::<M>(&checked[HEADER_LEN..]) {
        // Trailing bytes mean the body is not what the sender meant: refuse rather than guess.
        Ok((message, [])) => Ok(Frame { seq, message }),
        _ => Err(DecodeError::Malformed { seq }),
    }
}
