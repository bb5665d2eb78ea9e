//! What the benches share.

use std::time::Instant;

/// Best of `repeats` timings of `n` calls, in microseconds per call.
pub fn time_per_call(n: usize, repeats: usize, mut f: impl FnMut(usize)) -> f64 {
    (0..repeats)
        .map(|_| {
            let start = Instant::now();
            for k in 0..n {
                f(k);
            }
            start.elapsed().as_secs_f64() * 1e6 / n as f64
        })
        .fold(f64::INFINITY, f64::min)
}
