//! CPU time of this process: what a frame or a run costs the machine, where wall time undercounts
//! work spread over threads (llvmpipe rasterises on as many threads as there are cores).

/// CPU seconds this process has used so far, on all its threads.
pub fn process_cpu_s() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes only the timespec it is given; this clock exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}
