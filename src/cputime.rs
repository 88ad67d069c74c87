//! CPU time of the calling thread and of the whole process [s], for benchmarks and
//! `mooring simulate --timing` (Linux `clock_gettime`; `None` on other systems). On a shared
//! machine CPU time is far less inflated by other jobs than wall time.

/// CPU time of the calling thread [s] (`CLOCK_THREAD_CPUTIME_ID`, ns resolution).
pub fn thread() -> Option<f64> {
    #[cfg(target_os = "linux")]
    {
        Some(seconds(rustix::time::clock_gettime(
            rustix::time::ClockId::ThreadCPUTime,
        )))
    }
    #[cfg(not(target_os = "linux"))]
    {
        None
    }
}

/// CPU time of the process, all threads [s] (`CLOCK_PROCESS_CPUTIME_ID`).
pub fn process() -> Option<f64> {
    #[cfg(target_os = "linux")]
    {
        Some(seconds(rustix::time::clock_gettime(
            rustix::time::ClockId::ProcessCPUTime,
        )))
    }
    #[cfg(not(target_os = "linux"))]
    {
        None
    }
}

#[cfg(target_os = "linux")]
fn seconds(t: rustix::time::Timespec) -> f64 {
    t.tv_sec as f64 + 1e-9 * t.tv_nsec as f64
}

#[cfg(test)]
mod tests {
    /// Busy work makes both clocks advance, and the thread clock never exceeds the process one.
    #[cfg(target_os = "linux")]
    #[test]
    fn clocks_advance() {
        let (t0, p0) = (super::thread().unwrap(), super::process().unwrap());
        let mut x = 0.0f64;
        for i in 0..2_000_000 {
            x += (i as f64).sqrt();
        }
        std::hint::black_box(x);
        let (t1, p1) = (super::thread().unwrap(), super::process().unwrap());
        assert!(t1 > t0 && p1 > p0, "{t0} {t1} {p0} {p1}");
        assert!(t1 <= p1 + 1e-6, "thread {t1} s > process {p1} s");
    }
}
