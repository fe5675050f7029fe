//! The free surface and the twist in a body's frame, as every part of the
//! kernel sees them.

use nalgebra::Vector3;

use crate::rft::{RftCoefficients, RftMode};

/// Surface and twist in the body frame.
pub(crate) struct Frame {
    /// Up direction (world +z) in the body frame.
    pub(crate) u: Vector3<f64>,
    /// Depth below the free surface of the body origin, m.
    pub(crate) h0: f64,
    /// Velocity of the body origin, body frame, divided by `speed_scale` (m/s over the scale).
    pub(crate) v: Vector3<f64>,
    /// Angular velocity, body frame, divided by `speed_scale`.
    pub(crate) w: Vector3<f64>,
    /// |w| (scaled).
    pub(crate) w_norm: f64,
    /// Width of the neutral band of (scaled) normal velocities.
    pub(crate) tol: f64,
    /// The power of two the twist was divided by, so that the rate-independent
    /// classification neither underflows nor overflows; drag multiplies it back.
    pub(crate) speed_scale: f64,
}

impl Frame {
    pub(crate) fn depth(&self, p: &Vector3<f64>) -> f64 {
        self.h0 - self.u.dot(p)
    }
    pub(crate) fn velocity(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.v + self.w.cross(p)
    }
}

/// Inputs of the lane loop, body frame.
#[derive(Clone, Copy)]
pub(crate) struct LaneFrame {
    pub u: [f64; 3],
    pub h0: f64,
    pub v: [f64; 3],
    pub w: [f64; 3],
    /// |v| and |w|.
    pub v_norm: f64,
    pub w_norm: f64,
    pub thr: f64,
    /// Whether whole groups are summed in closed form (see [`EvalOptions`](crate::EvalOptions)).
    pub group_sums: bool,
    /// The fit of the RFT law (read only by the loops compiled for it).
    pub rft: RftCoefficients,
    /// How the RFT law's stress varies over this evaluation's facets.
    pub rft_mode: RftMode,
}
