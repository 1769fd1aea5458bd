//! A camera served as MJPEG over HTTP (`multipart/x-mixed-replace`), the way IP cameras and
//! mjpg-streamer serve theirs: [`crate::VideoSource`] opens it through OpenCV's FFmpeg backend like
//! any other camera. `vfm virtual-finger` serves the twin's rendered frames with it.

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use opencv::core::Vector;
use opencv::imgcodecs;

use crate::{Frame, VisionError};

const BOUNDARY: &str = "vfmframe";
/// A viewer that cannot take a frame within this long is dropped, so it never stalls the source.
const WRITE_TIMEOUT: Duration = Duration::from_millis(500);

/// Serves the frames given to [`MjpegServer::publish`] to every connected client.
pub struct MjpegServer {
    addr: SocketAddr,
    clients: Arc<Mutex<Vec<TcpStream>>>,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl MjpegServer {
    /// Listens on `addr` (e.g. `127.0.0.1:8554`; port 0 picks a free one).
    pub fn bind(addr: &str) -> Result<Self, VisionError> {
        let listener = TcpListener::bind(addr).map_err(|e| VisionError::VideoOpen {
            source_name: format!("http://{addr}"),
            reason: format!("cannot listen: {e}"),
        })?;
        let addr = listener.local_addr().map_err(|e| VisionError::VideoOpen {
            source_name: format!("http://{addr}"),
            reason: e.to_string(),
        })?;
        listener
            .set_nonblocking(true)
            .map_err(|e| VisionError::VideoOpen {
                source_name: format!("http://{addr}"),
                reason: e.to_string(),
            })?;
        let clients = Arc::new(Mutex::new(Vec::new()));
        let stop = Arc::new(AtomicBool::new(false));
        let thread = {
            let (clients, stop) = (Arc::clone(&clients), Arc::clone(&stop));
            std::thread::spawn(move || accept(listener, &clients, &stop))
        };
        Ok(Self {
            addr,
            clients,
            stop,
            thread: Some(thread),
        })
    }

    /// The stream's URL, for a rig file's `camera`.
    pub fn url(&self) -> String {
        format!("http://{}/camera.mjpg", self.addr)
    }

    pub fn clients(&self) -> usize {
        self.clients.lock().map_or(0, |c| c.len())
    }

    /// Sends `frame` (JPEG at `quality`, 0-100) to every client; clients that went away are
    /// dropped.
    pub fn publish(&self, frame: &Frame, quality: i32) -> Result<(), VisionError> {
        let mut clients = self.clients.lock().expect("clients lock");
        if clients.is_empty() {
            return Ok(());
        }
        let mut jpeg = Vector::<u8>::new();
        let params = Vector::<i32>::from_slice(&[imgcodecs::IMWRITE_JPEG_QUALITY, quality]);
        imgcodecs::imencode(".jpg", &frame.to_bgr()?, &mut jpeg, &params)?;
        let head = format!(
            "--{BOUNDARY}\r\nContent-Type: image/jpeg\r\nContent-Length: {}\r\n\r\n",
            jpeg.len()
        );
        clients.retain_mut(|client| {
            client.write_all(head.as_bytes()).is_ok()
                && client.write_all(jpeg.as_slice()).is_ok()
                && client.write_all(b"\r\n").is_ok()
        });
        Ok(())
    }
}

impl Drop for MjpegServer {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

fn accept(listener: TcpListener, clients: &Mutex<Vec<TcpStream>>, stop: &AtomicBool) {
    while !stop.load(Ordering::Relaxed) {
        match listener.accept() {
            Ok((mut stream, _)) => {
                let _ = stream.set_nonblocking(false);
                let _ = stream.set_read_timeout(Some(Duration::from_millis(500)));
                let _ = stream.set_write_timeout(Some(WRITE_TIMEOUT));
                // Any GET is the stream; the request itself needs no parsing.
                let mut request = [0u8; 2048];
                let _ = stream.read(&mut request);
                let header = format!(
                    "HTTP/1.0 200 OK\r\nContent-Type: multipart/x-mixed-replace; boundary={BOUNDARY}\r\n\
                     Cache-Control: no-cache\r\nConnection: close\r\n\r\n"
                );
                if stream.write_all(header.as_bytes()).is_ok() {
                    if let Ok(mut c) = clients.lock() {
                        c.push(stream);
                    }
                }
            }
            Err(_) => std::thread::sleep(Duration::from_millis(20)),
        }
    }
}
