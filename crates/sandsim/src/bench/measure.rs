//! How the bench measures: time per call (median of rounds) and the slope of
//! a convergence on log-log axes.

use std::time::{Duration, Instant};

/// Seconds per call of `f`: the median over 5 rounds of the mean over as
/// many calls as fill `budget / 5` (at least one).
pub(super) fn seconds_per_call(budget: Duration, mut f: impl FnMut()) -> f64 {
    f(); // warm caches and lazy tables
    let round = budget / 5;
    let mut means: Vec<f64> = (0..5)
        .map(|_| {
            let start = Instant::now();
            let mut calls = 0u32;
            while calls == 0 || start.elapsed() < round {
                f();
                calls += 1;
            }
            start.elapsed().as_secs_f64() / calls as f64
        })
        .collect();
    means.sort_by(f64::total_cmp);
    means[2]
}

/// Least-squares slope of log(y) against log(x) over the finite, positive
/// points with `y > floor` (at least 3); `None` if too few.
pub(super) fn log_slope(points: &[(f64, f64)], floor: f64) -> Option<f64> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0 && *y > floor)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    Some(sxy / sxx)
}
