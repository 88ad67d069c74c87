//! CPU time of the calling thread and of the whole process [s], for benchmarks and
//! `mooring simulate --timing` (Linux `clock_gettime`; `None` on other systems). On a shared
//! machine CPU time is far less inflated by other jobs than wall time.

/// CPU time of the calling thread [s] (`CLOCK_THREAD_CPUTIME_ID`, ns resolution).
pub fn thread() -> Option<f64> {
    read(Clock::Thread)
}

/// CPU time of the process, all threads [s] (`CLOCK_PROCESS_CPUTIME_ID`).
pub fn process() -> Option<f64> {
    read(Clock::Process)
}

#[derive(Clone, Copy)]
enum Clock {
    Thread,
    Process,
}

#[cfg(target_os = "linux")]
fn read(clock: Clock) -> Option<f64> {
    use rustix::time::{clock_gettime, ClockId};
    let t = clock_gettime(match clock {
        Clock::Thread => ClockId::ThreadCPUTime,
        Clock::Process => ClockId::ProcessCPUTime,
    });
    Some(t.tv_sec as f64 + 1e-9 * t.tv_nsec as f64)
}

#[cfg(not(target_os = "linux"))]
fn read(_: Clock) -> Option<f64> {
    None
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
