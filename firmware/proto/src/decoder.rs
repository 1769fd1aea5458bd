//! Byte-at-a-time frame decoder that resynchronises on the next `0x00` after garbage.

use core::marker::PhantomData;

use serde::{de::DeserializeOwned, Serialize};

use crate::frame::{decode_frame, DecodeError, Frame, MAX_ENCODED_FRAME_LEN};

/// Accumulates bytes until a `0x00` delimiter, then decodes them as one frame of `M`.
///
/// Empty frames (two delimiters in a row, as every frame starts with one) are skipped silently.
/// An over-long run of bytes is dropped up to the next delimiter and reported once as
/// [`DecodeError::TooLong`], so a stream of garbage can never wedge the decoder.
pub struct FrameDecoder<M> {
    buffer: [u8; MAX_ENCODED_FRAME_LEN],
    len: usize,
    overflowed: bool,
    _message: PhantomData<fn() -> M>,
}

impl<M: DeserializeOwned + Serialize> Default for FrameDecoder<M> {
    fn default() -> Self {
        Self::new()
    }
}

impl<M: DeserializeOwned + Serialize> FrameDecoder<M> {
    /// An empty decoder.
    pub const fn new() -> Self {
        Self {
            buffer: [0; MAX_ENCODED_FRAME_LEN],
            len: 0,
            overflowed: false,
            _message: PhantomData,
        }
    }

    /// Drop any partial frame, e.g. after reopening a port.
    pub fn reset(&mut self) {
        self.len = 0;
        self.overflowed = false;
    }

    /// Feed one byte. Returns `Some` when a delimiter closes a non-empty frame.
    pub fn push(&mut self, byte: u8) -> Option<Result<Frame<M>, DecodeError>> {
        if byte != 0x00 {
            if self.len < self.buffer.len() {
                self.buffer[self.len] = byte;
                self.len += 1;
            } else {
                self.overflowed = true;
            }
            return None;
        }
        let len = core::mem::replace(&mut self.len, 0);
        if core::mem::replace(&mut self.overflowed, false) {
            return Some(Err(DecodeError::TooLong));
        }
        if len == 0 {
            return None;
        }
        Some(decode_frame(&mut self.buffer[..len]))
    }
}
