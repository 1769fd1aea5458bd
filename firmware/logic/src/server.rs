//! Bytes in, reply frames out: the decoder and the finger glued together for a serial line.

use vfm_proto::{
    encode_frame, DecodeError, FrameDecoder, NakReason, Reply, Request, MAX_ENCODED_FRAME_LEN,
};

use crate::finger::{ActuatorOutputs, Finger, SensorInputs};

/// A [`Finger`] behind a frame decoder: what every board runs on its serial port.
pub struct FingerServer {
    finger: Finger,
    decoder: FrameDecoder<Request>,
}

impl FingerServer {
    /// Serve `finger`.
    pub fn new(finger: Finger) -> Self {
        Self {
            finger,
            decoder: FrameDecoder::new(),
        }
    }

    /// The finger being served.
    pub fn finger(&self) -> &Finger {
        &self.finger
    }

    /// The finger being served, mutably (e.g. to inject a request without framing).
    pub fn finger_mut(&mut self) -> &mut Finger {
        &mut self.finger
    }

    /// Feed one received byte at `now_ms`. When it completes a frame that deserves an answer,
    /// the encoded reply is written to `reply` and its length returned.
    pub fn on_byte(
        &mut self,
        byte: u8,
        now_ms: u32,
        reply: &mut [u8; MAX_ENCODED_FRAME_LEN],
    ) -> Option<usize> {
        let (seq, answer) = match self.decoder.push(byte)? {
            Ok(frame) => (frame.seq, self.finger.handle_request(frame.message, now_ms)),
            // Answered so the host learns at once why, instead of waiting for a timeout. The
            // version NAK goes out in our version: the header tells the host what we speak.
            Err(DecodeError::VersionMismatch { seq, .. }) => {
                (seq, Reply::Nak(NakReason::BadVersion))
            }
            Err(DecodeError::BadCrc { seq }) => (seq, Reply::Nak(NakReason::BadCrc)),
            Err(DecodeError::Malformed { seq }) => (seq, Reply::Nak(NakReason::Malformed)),
            // No header to answer to: line noise, resync leftovers. Stay quiet.
            Err(DecodeError::Cobs | DecodeError::TooShort | DecodeError::TooLong) => return None,
        };
        // The buffer is sized for the largest frame, so encoding cannot fail.
        encode_frame(seq, &answer, reply).ok()
    }

    /// One control tick; see [`Finger::step`].
    pub fn step(&mut self, now_ms: u32, sensors: SensorInputs) -> ActuatorOutputs {
        self.finger.step(now_ms, sensors)
    }
}
