//! Tests of `sandsim_exact::impact`, the exact solutions of a vertical impact
//! into the bed: the flat punch and the sphere, one module each, against
//! exact special cases, an independent evaluation and the reference ODE.

use sandsim_exact::impact::*;

mod punch;
mod sphere;

const G: f64 = 9.81;

/// Per-step relative tolerance of the reference ODE integration. Dormand-Prince 5(4) at
/// this tolerance has a global error below ~2e-12 on these problems (~4e-14 against the
/// exact harmonic solution below; up to ~2e-12 for the sphere, whose F''' jumps at
/// z = R), more than two orders below the 1e-9 acceptance threshold. No corner of the
/// grids is ill-posed for it: even b = 10 kg/m, m = 0.01 kg, v0 = 100 m/s (deceleration
/// time m/(b v0) = 1e-5 s against a stop time of ~0.1 s) is resolved by the step control.
const ODE_RTOL: f64 = 1e-13;

fn linear_ode(m: f64, k: f64, b: f64, v0: f64) -> ImpactOutcome {
    integrate_drop_ode(m, G, |z| k * z, |_| b, v0, ODE_RTOL).expect("ODE reference failed")
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}
