//! Bytes in, reply frames out: the decoder and the finger glued together for a serial line, with
//! the reply cache that makes every request safe to retry.

use vfm_proto::{
    encode_frame, DecodeError, FrameDecoder, NakReason, Reply, Request, MAX_ENCODED_FRAME_LEN,
};

use crate::finger::{ActuatorOutputs, Finger, SensorInputs};

/// The last request executed: its `(epoch, seq)` and the reply it got.
#[derive(Debug, Clone, Copy)]
struct Executed {
    epoch: u16,
    seq: u16,
    reply: Reply,
}

/// A [`Finger`] behind a frame decoder: what every board runs on its serial port.
///
/// Within one connection epoch, a request whose sequence number repeats the last executed one is
/// a retry: it is answered with the cached reply and not executed again (the host lost the reply,
/// not the request). An older sequence number is a replay or a frame overtaken on the way: it is
/// refused with [`NakReason::Stale`]. A new epoch (a host that connected again) starts afresh.
pub struct FingerServer {
    finger: Finger,
    decoder: FrameDecoder<Request>,
    last: Option<Executed>,
}

impl FingerServer {
    /// Serve `finger`.
    pub fn new(finger: Finger) -> Self {
        Self {
            finger,
            decoder: FrameDecoder::new(),
            last: None,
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
        let (epoch, seq, answer) = match self.decoder.push(byte)? {
            Ok(frame) => (
                frame.epoch,
                frame.seq,
                self.execute_once(frame.epoch, frame.seq, frame.message, now_ms),
            ),
            // Answered so the host learns at once why, instead of waiting for a timeout. The
            // version NAK goes out in our version: the header tells the host what we speak.
            Err(DecodeError::VersionMismatch { epoch, seq, .. }) => {
                (epoch, seq, Reply::Nak(NakReason::BadVersion))
            }
            Err(DecodeError::BadCrc { epoch, seq }) => (epoch, seq, Reply::Nak(NakReason::BadCrc)),
            Err(DecodeError::Malformed { epoch, seq }) => {
                (epoch, seq, Reply::Nak(NakReason::Malformed))
            }
            // No header to answer to: line noise, resync leftovers. Stay quiet.
            Err(DecodeError::Cobs | DecodeError::TooShort | DecodeError::TooLong) => return None,
        };
        // The buffer is sized for the largest frame, so encoding cannot fail.
        encode_frame(epoch, seq, &answer, reply).ok()
    }

    fn execute_once(&mut self, epoch: u16, seq: u16, request: Request, now_ms: u32) -> Reply {
        if let Some(last) = self.last.filter(|l| l.epoch == epoch) {
            self.finger.note_host(now_ms);
            // sequence numbers wrap: "older" is up to half the range behind
            let behind = last.seq.wrapping_sub(seq);
            if behind == 0 {
                return last.reply;
            }
            if behind < 0x8000 {
                return Reply::Nak(NakReason::Stale);
            }
        }
        let reply = self.finger.handle_request(request, now_ms);
        self.last = Some(Executed { epoch, seq, reply });
        reply
    }

    /// One control tick; see [`Finger::step`].
    pub fn step(&mut self, now_ms: u32, sensors: SensorInputs) -> ActuatorOutputs {
        self.finger.step(now_ms, sensors)
    }
}
