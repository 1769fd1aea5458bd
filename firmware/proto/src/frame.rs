//! One frame: header, postcard body, CRC-32, COBS, delimiters.

use crc::{Crc, CRC_16_IBM_3740, CRC_32_ISCSI};
use serde::{de::DeserializeOwned, Serialize};

use crate::PROTOCOL_VERSION;

/// Header bytes before the body: version (1), connection epoch (2, little endian) and sequence
/// number (2, little endian). From version 2 on, only the version byte's meaning is frozen: it
/// comes first, and the frame's layout is the version's.
pub const HEADER_LEN: usize = 5;
/// Trailing CRC bytes.
pub const CRC_LEN: usize = 4;
/// Largest postcard body any message of this version needs, with headroom for growth.
pub const MAX_BODY_LEN: usize = 64;
/// Largest frame before COBS: header + body + CRC.
pub const MAX_RAW_FRAME_LEN: usize = HEADER_LEN + MAX_BODY_LEN + CRC_LEN;
/// Largest frame on the wire, both `0x00` delimiters included.
pub const MAX_ENCODED_FRAME_LEN: usize = cobs::max_encoding_length(MAX_RAW_FRAME_LEN) + 2;

/// CRC-32C (Castagnoli, CRC-32/ISCSI: polynomial 0x1EDC6F41 reflected, init and xorout
/// 0xFFFFFFFF; check value of "123456789" 0xE3069283): Hamming distance 6 up to 5243 bits, so every
/// error of up to 5 bits in these short frames is caught, and a random corruption passes with
/// probability 2^-32 (~2.3e-10).
pub const FRAME_CRC: Crc<u32> = Crc::<u32>::new(&CRC_32_ISCSI);

/// Version 1's CRC-16 and 3-byte header, only to recognise a version-1 peer and refuse it clearly.
const V1_CRC: Crc<u16> = Crc::<u16>::new(&CRC_16_IBM_3740);
const V1_HEADER_LEN: usize = 3;

/// A decoded frame: its connection epoch, sequence number and message.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame<M> {
    /// The host's connection epoch, chosen at random when it connects; a reply echoes it. The
    /// finger orders sequence numbers only within one epoch, so a restarted host is not taken for
    /// a replay.
    pub epoch: u16,
    /// Sequence number; a retry repeats it, a reply echoes it.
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
    /// CRC mismatch. `epoch` and `seq` are read from the unchecked header: a best guess for a
    /// NAK.
    BadCrc {
        /// Epoch as found in the (corrupt) frame.
        epoch: u16,
        /// Sequence number as found in the (corrupt) frame.
        seq: u16,
    },
    /// A valid frame of another protocol version.
    VersionMismatch {
        /// The version the sender speaks.
        version: u8,
        /// Epoch of the frame (0 for version 1, which had none).
        epoch: u16,
        /// Sequence number of the frame.
        seq: u16,
    },
    /// A valid frame of our version whose body is not a message of the expected type, or not in
    /// postcard's one canonical encoding of it, or followed by trailing bytes.
    Malformed {
        /// Epoch of the frame.
        epoch: u16,
        /// Sequence number of the frame.
        seq: u16,
    },
}

/// Encode `message` with connection epoch `epoch` and sequence number `seq` in our
/// [`PROTOCOL_VERSION`] into `out`, delimiters included; returns the number of bytes written.
pub fn encode_frame<M: Serialize>(
    epoch: u16,
    seq: u16,
    message: &M,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    encode_frame_with_version(PROTOCOL_VERSION, epoch, seq, message, out)
}

/// Like [`encode_frame`] with an explicit protocol version (the layout stays ours); exists so
/// tests can play a peer of another version.
pub fn encode_frame_with_version<M: Serialize>(
    version: u8,
    epoch: u16,
    seq: u16,
    message: &M,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    let mut raw = [0u8; MAX_RAW_FRAME_LEN];
    raw[0] = version;
    raw[1..3].copy_from_slice(&epoch.to_le_bytes());
    raw[3..HEADER_LEN].copy_from_slice(&seq.to_le_bytes());
    let body_len = postcard::to_slice(message, &mut raw[HEADER_LEN..HEADER_LEN + MAX_BODY_LEN])
        .map_err(|_| EncodeError::BodyTooLong)?
        .len();
    let crc_at = HEADER_LEN + body_len;
    let crc = FRAME_CRC.checksum(&raw[..crc_at]);
    raw[crc_at..crc_at + CRC_LEN].copy_from_slice(&crc.to_le_bytes());
    cobs_frame(&raw[..crc_at + CRC_LEN], out)
}

/// A version-1 frame (3-byte header, CRC-16): what an old peer sends, for tests.
pub fn encode_v1_frame<M: Serialize>(
    seq: u16,
    message: &M,
    out: &mut [u8],
) -> Result<usize, EncodeError> {
    let mut raw = [0u8; MAX_RAW_FRAME_LEN];
    raw[0] = 1;
    raw[1..V1_HEADER_LEN].copy_from_slice(&seq.to_le_bytes());
    let body_len = postcard::to_slice(
        message,
        &mut raw[V1_HEADER_LEN..V1_HEADER_LEN + MAX_BODY_LEN],
    )
    .map_err(|_| EncodeError::BodyTooLong)?
    .len();
    let crc_at = V1_HEADER_LEN + body_len;
    let crc = V1_CRC.checksum(&raw[..crc_at]);
    raw[crc_at..crc_at + 2].copy_from_slice(&crc.to_le_bytes());
    cobs_frame(&raw[..crc_at + 2], out)
}

fn cobs_frame(raw: &[u8], out: &mut [u8]) -> Result<usize, EncodeError> {
    if out.len() < cobs::max_encoding_length(raw.len()) + 2 {
        return Err(EncodeError::BufferTooSmall);
    }
    // The leading delimiter ends any garbage the receiver holds, so a fresh frame always
    // starts on a clean decoder.
    out[0] = 0x00;
    let encoded_len =
        cobs::try_encode(raw, &mut out[1..]).map_err(|_| EncodeError::BufferTooSmall)?;
    out[1 + encoded_len] = 0x00;
    Ok(encoded_len + 2)
}

/// Decode the COBS bytes found between two delimiters (delimiters excluded). `encoded` is used
/// as scratch space and is clobbered.
pub fn decode_frame<M: DeserializeOwned + Serialize>(
    encoded: &mut [u8],
) -> Result<Frame<M>, DecodeError> {
    let raw_len = cobs::decode_in_place(encoded).map_err(|_| DecodeError::Cobs)?;
    let raw = &encoded[..raw_len];
    if raw_len < HEADER_LEN + CRC_LEN {
        // a version-1 ping is shorter than any frame of ours
        return Err(v1_peer(raw).unwrap_or(DecodeError::TooShort));
    }
    let (checked, crc_bytes) = raw.split_at(raw_len - CRC_LEN);
    let epoch = u16::from_le_bytes([raw[1], raw[2]]);
    let seq = u16::from_le_bytes([raw[3], raw[4]]);
    let crc = u32::from_le_bytes([crc_bytes[0], crc_bytes[1], crc_bytes[2], crc_bytes[3]]);
    if FRAME_CRC.checksum(checked) != crc {
        return Err(v1_peer(raw).unwrap_or(DecodeError::BadCrc { epoch, seq }));
    }
    // The version is checked after the CRC so that a corrupt byte is not reported as a peer of
    // another version, and before the body, whose layout only our version defines.
    let version = raw[0];
    if version != PROTOCOL_VERSION {
        return Err(DecodeError::VersionMismatch {
            version,
            epoch,
            seq,
        });
    }
    let body = &checked[HEADER_LEN..];
    let malformed = DecodeError::Malformed { epoch, seq };
    // Trailing bytes, or any encoding but postcard's own of the message (an over-long varint,
    // say), mean the body is not what the sender meant: refuse rather than guess.
    let Ok((message, [])) = postcard::take_from_bytes::<M>(body) else {
        return Err(malformed);
    };
    let mut canonical = [0u8; MAX_BODY_LEN];
    match postcard::to_slice(&message, &mut canonical) {
        Ok(again) if again == body => Ok(Frame {
            epoch,
            seq,
            message,
        }),
        _ => Err(malformed),
    }
}

/// A valid version-1 frame (CRC-16 over a 3-byte header) is a peer of version 1.
fn v1_peer(raw: &[u8]) -> Option<DecodeError> {
    if raw.len() < V1_HEADER_LEN + 2 || raw[0] != 1 {
        return None;
    }
    let (checked, crc) = raw.split_at(raw.len() - 2);
    (V1_CRC.checksum(checked) == u16::from_le_bytes([crc[0], crc[1]])).then(|| {
        DecodeError::VersionMismatch {
            version: 1,
            epoch: 0,
            seq: u16::from_le_bytes([raw[1], raw[2]]),
        }
    })
}
