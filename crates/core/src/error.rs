//! What can go wrong on a rig, in terms every backend shares.

/// A rig's failure. Backends keep their own typed errors inside [`RigError::Backend`]; the one
/// outcome protocols look for (the object left the grasp) has its own variant, so nobody downcasts
/// for it.
#[derive(Debug, thiserror::Error)]
pub enum RigError {
    #[error("the object slid out of the grasp at t = {time_s:.3} s (centre at ({x_mm:.1}, {y_mm:.1}) mm from O: the pad is past its edge)")]
    ObjectLost { time_s: f64, x_mm: f64, y_mm: f64 },
    #[error("finger fault: {0}")]
    Fault(String),
    #[error("rig set-up: {0}")]
    Setup(String),
    #[error("interrupted (Ctrl-C)")]
    Interrupted,
    /// The user ended the run another way than Ctrl-C (closed the window watching it).
    #[error("stopped: {0}")]
    Stopped(String),
    #[error(transparent)]
    Backend(Box<dyn std::error::Error + Send + Sync>),
}

impl RigError {
    /// Wraps a backend's own error.
    pub fn backend(error: impl std::error::Error + Send + Sync + 'static) -> Self {
        RigError::Backend(Box::new(error))
    }

    /// The backend error of type `E` inside, if that is what this is.
    pub fn backend_error<E: std::error::Error + 'static>(&self) -> Option<&E> {
        match self {
            RigError::Backend(inner) => inner.downcast_ref::<E>(),
            _ => None,
        }
    }
}
