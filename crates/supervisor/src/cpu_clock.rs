//! The calling thread's CPU time (the `cpu-time` crate: `clock_gettime(CLOCK_THREAD_CPUTIME_ID)`
//! on Unix), for per-frame and per-replan compute figures that a shared machine's scheduler
//! does not inflate the way it inflates wall time.

/// This thread's CPU time since it started, s; `None` where the platform has no thread clock.
pub fn thread_cpu_s() -> Option<f64> {
    cpu_time::ThreadTime::try_now()
        .ok()
        .map(|t| t.as_duration().as_secs_f64())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_thread_clock_advances_with_work_and_not_with_sleep() {
        let Some(a) = thread_cpu_s() else {
            return;
        };
        std::thread::sleep(std::time::Duration::from_millis(30));
        let b = thread_cpu_s().unwrap();
        // Sleeping costs (almost) no CPU.
        assert!(b - a < 0.02, "slept 30 ms, CPU advanced {} s", b - a);
        let mut x = 0u64;
        let t0 = std::time::Instant::now();
        while t0.elapsed().as_millis() < 30 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
        }
        std::hint::black_box(x);
        let c = thread_cpu_s().unwrap();
        assert!(c > b, "busy work must advance the thread clock");
    }
}
