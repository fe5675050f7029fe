//! Inertial drag over a step. The drag is quadratic in the speed and switches
//! on abruptly when a flat face enters the sand, so it is integrated over the
//! step rather than sampled once:
//! 1. the end-of-step velocity is estimated with the drag at the free
//!    velocity (its impulse divided by `1 + b |v| dt / m`, the exact factor for
//!    pure drag);
//! 2. the drag per squared speed, `D(t)`, is sampled at the poses of the step,
//!    first at its start, middle and end; an interval is halved while the
//!    trapezoid estimate over it and the one over its two halves differ by
//!    more than [`DRAG_IMPULSE_TOLERANCE`] of the step's drag impulse (or
//!    [`DRAG_MOMENTUM_TOLERANCE`] of the body's momentum), so a face that
//!    enters the sand mid-step is found at its crossing time (to `dt / 4096`);
//! 3. the impulse follows the speed panel by panel: under each panel's mean
//!    drag the speed decays as under pure drag (`v / (1 + kappa v t)`, whose
//!    squared speed integrates in closed form), with gravity and the
//!    quasi-static force along the motion added half before and half after
//!    (Strang splitting). This is exact for pure drag at any `b v dt / m`.
//!
//! The poses are those of the interval from `-h/2` to `dt - h/2` (`h` the
//! substep): rapier's velocity lags its position by half a substep. A body
//! whose rotation moves its points by more than 1e-3 of its translation is
//! sampled at its actual twist along the estimated speed profile instead.

use nalgebra::Vector3;
use sandsim_law::{Medium, Wrench};

use crate::evaluate::{BodyEvaluator, Share};
use crate::hold::BodyInertia;
use crate::predict::{Step, Twist};

/// The granular wrench on a dynamic body over the step with inertial drag
/// on: the quasi-static term `quasi` at the predicted pose, then, unless that
/// alone holds the body (the dissipative drag could not change a hold), the
/// drag in `drag` integrated over the step. `g` is the body's gravity (m/s^2),
/// `shares` receives each collider's share (`extra` is scratch). Returns the
/// total about the current centre of mass, `None` if an evaluation was refused.
#[allow(clippy::too_many_arguments)]
pub(crate) fn quasi_static_and_drag(
    eval: &mut BodyEvaluator,
    quasi: &Medium,
    drag: &Medium,
    inertia: &BodyInertia,
    twist: &Twist,
    step: &Step,
    g: &Vector3<f64>,
    shares: &mut Vec<Share>,
    extra: &mut Vec<Share>,
) -> Option<Wrench> {
    let (v, v_free, w) = (twist.v, twist.v_free, twist.w_free);
    let (dt, ahead) = (step.dt, step.ahead);
    let still = Vector3::zeros();
    // The quasi-static term at the predicted pose.
    let q = eval.at(quasi, &v_free, &w, ahead, &still, shares)?;
    // Drag is dissipative: if the rest of the law already holds the body,
    // the drag cannot change the outcome (a resting body costs one
    // evaluation, not several).
    if q.is_finite() && inertia.holds(&q, &v_free, &w, dt) {
        return Some(q);
    }
    let mass = inertia.mass;
    if mass <= 0.0 {
        return None;
    }
    // The drag at the predicted pose with the free velocity estimates the
    // end velocity. Over a step, v' = -(b/m) v^2 takes v to v / (1 + beta),
    // beta = b |v| dt / m: the drag impulse shrinks by 1/(1 + beta), which
    // keeps the estimate right for a fast impact at coarse dt.
    let d0 = eval.at(drag, &v_free, &w, ahead, &still, extra)?;
    let speed = v_free.norm();
    let beta = if speed > 0.0 {
        d0.force.norm() * dt / (mass * speed)
    } else {
        0.0
    };
    let mut v_end = v_free + (q.force + d0.force / (1.0 + beta)) * (dt / mass);
    if v_end.dot(&v_free) < 0.0 {
        v_end = Vector3::zeros(); // the medium stops it within the step
    }
    // Rapier's velocities lag its positions by half a substep: the step
    // takes the velocity from its value at pose time -h/2 to the one at
    // dt - h/2, so the drag impulse is integrated over the poses of that
    // interval.
    let lag = step.substep / 2.0;
    let tolerance = DRAG_MOMENTUM_TOLERANCE * mass * v.norm().max(g.norm() * dt);
    let Some(direction) = (v + v_end).try_normalize(0.0) else {
        return Some(q);
    };
    let accel = (v_end - v) / dt;
    let homogeneous = w.norm() * eval.lever() <= 1e-3 * v.norm();
    let samples = integrate_drag(
        &SpeedProfile::new(v.norm(), v_end.norm(), dt, homogeneous),
        dt,
        tolerance,
        |tau, speed| {
            let mut p = Vec::new();
            let d = eval.at(drag, &(direction * speed), &w, tau - lag, &accel, &mut p)?;
            Some((d, p))
        },
    )?;
    // Translating: the speed follows the drag panel by panel (pure-drag
    // decay under each panel's mean drag, plus gravity and the quasi-static
    // force along the motion), so a face that enters mid-step slows the body
    // only from where it enters.
    let (impulse, drag_shares) = if homogeneous {
        let other = (g + q.force / mass).dot(&direction);
        samples.impulse_along(v.norm(), other, mass, &direction)
    } else {
        samples.impulse(&SpeedProfile::new(v.norm(), v_end.norm(), dt, false))
    };
    for (share, more) in shares.iter_mut().zip(drag_shares.iter()) {
        share.wrench = share.wrench
            + Wrench {
                force: more.wrench.force / dt,
                torque: more.wrench.torque / dt,
                point: share.wrench.point,
            };
        share.stats.drag_facets = more.stats.drag_facets;
        share.stats.clipped_facets += more.stats.clipped_facets;
    }
    Some(
        q + Wrench {
            force: impulse.force / dt,
            torque: impulse.torque / dt,
            point: eval.com,
        },
    )
}

/// The drag impulse over a step is refined until two estimates agree within
/// this fraction of the step's drag impulse ...
pub(crate) const DRAG_IMPULSE_TOLERANCE: f64 = 1e-3;

/// ... or of the body's momentum (`m max(|v|, g dt)`), whichever is larger.
pub(crate) const DRAG_MOMENTUM_TOLERANCE: f64 = 1e-7;

/// How often an interval of the drag integration may be halved (a step is
/// resolved down to `dt / 2^12` where a face enters the sand).
pub(crate) const DRAG_MAX_DEPTH: u32 = 12;

/// The speed over a step, from `v0` at its start to `v1` at its end: for a
/// body slowing down, the profile of pure quadratic drag
/// `v0 / (1 + s t)`, for which the drag impulse is then exact; for one
/// speeding up (gravity wins), linear.
pub(crate) struct SpeedProfile {
    v0: f64,
    v1: f64,
    dt: f64,
    /// Whether the drag scales with the squared speed (the body translates;
    /// its rotation moves no point by more than 1e-3 of the translation).
    /// Otherwise the drag is sampled at the actual twist and integrated as is.
    homogeneous: bool,
    /// `s` of the hyperbolic profile, 1/s; `None` for the linear one.
    rate: Option<f64>,
}

impl SpeedProfile {
    pub(crate) fn new(v0: f64, v1: f64, dt: f64, homogeneous: bool) -> Self {
        let rate = (v1 > 0.0 && v1 < v0).then(|| (v0 / v1 - 1.0) / dt);
        SpeedProfile {
            v0,
            v1,
            dt,
            homogeneous,
            rate,
        }
    }

    /// The weight of a sample over `[a, b]`: the integral of the squared
    /// speed for a homogeneous drag (samples are per squared speed), else the
    /// length of the interval, s.
    fn weight(&self, a: f64, b: f64) -> f64 {
        if self.homogeneous {
            self.squared_integral(a, b)
        } else {
            b - a
        }
    }

    /// Speed at time `t` into the step, m/s.
    fn at(&self, t: f64) -> f64 {
        match self.rate {
            Some(s) => self.v0 / (1.0 + s * t),
            None => self.v0 + (self.v1 - self.v0) * t / self.dt,
        }
    }

    /// The integral of the squared speed from `a` to `b`, m^2/s.
    fn squared_integral(&self, a: f64, b: f64) -> f64 {
        if self.v1 <= 0.0 {
            return 0.0; // the medium stops the body within the step
        }
        match self.rate {
            Some(s) => self.v0 * self.v0 / s * (1.0 / (1.0 + s * a) - 1.0 / (1.0 + s * b)),
            None => {
                let slope = (self.v1 - self.v0) / self.dt;
                if slope.abs() * self.dt <= 1e-12 * self.v1 {
                    self.v0 * self.v0 * (b - a)
                } else {
                    let at = |t: f64| self.v0 + slope * t;
                    (at(b).powi(3) - at(a).powi(3)) / (3.0 * slope)
                }
            }
        }
    }
}

/// A drag evaluation at one instant of the step, per squared speed: total
/// (about the centre of mass) and per collider.
struct DragSample {
    tau: f64,
    total: Wrench,
    parts: Vec<Share>,
}

/// Samples the drag per squared speed `D` over `[0, dt]`, adaptively; the
/// impulse then follows for any speed profile ([`DragSamples::impulse`]).
///
/// The drag is `D(t) v(t)^2`, `v(t)` the speed profile and `D` the drag per
/// squared speed at the pose of time `t` (which `eval(t, speed)` gives at that
/// speed). Over a panel, `D` is taken linear between its ends and the squared
/// speed integrated exactly: exact for pure drag, second order where `D` is
/// smooth. An interval is halved while that estimate and the one from its two
/// halves differ by more than 1e-3 of the step's drag impulse or `tolerance`
/// (N s), whichever is larger, both scaled to the interval, so that a flat
/// face entering the sand mid-step is caught at its crossing time.
pub(crate) fn integrate_drag(
    profile: &SpeedProfile,
    dt: f64,
    tolerance: f64,
    mut eval: impl FnMut(f64, f64) -> Option<(Wrench, Vec<Share>)>,
) -> Option<DragSamples> {
    let mut sample = |tau: f64| -> Option<DragSample> {
        // Per squared speed: at zero speed taken at the larger end speed. At
        // the actual twist otherwise (the rotation drags at any speed).
        let speed = match profile.at(tau) {
            s if s > 0.0 || !profile.homogeneous => s.max(0.0),
            _ => profile.v1.max(profile.v0).max(f64::MIN_POSITIVE.sqrt()),
        };
        let (total, parts) = eval(tau, speed)?;
        let per = if profile.homogeneous {
            1.0 / (speed * speed)
        } else {
            1.0
        };
        Some(DragSample {
            tau,
            total: scaled(&total, per),
            parts: parts
                .into_iter()
                .map(|s| Share {
                    wrench: scaled(&s.wrench, per),
                    ..s
                })
                .collect(),
        })
    };
    // The impulse of an interval with D linear between its ends.
    let panel = |a: &DragSample, b: &DragSample| -> f64 { profile.weight(a.tau, b.tau) * 0.5 };
    let mut samples = vec![sample(0.0)?, sample(dt / 2.0)?, sample(dt)?];
    // The scale of the step's drag impulse, from the first three samples.
    let scale = {
        let (a, m, b) = (&samples[0], &samples[1], &samples[2]);
        ((a.total.force + m.total.force) * panel(a, m)
            + (m.total.force + b.total.force) * panel(m, b))
        .norm()
    };
    // (start, middle, end) sample indices and depth.
    let mut stack = vec![(0usize, 1usize, 2usize, 1u32)];
    let mut panels = Vec::new();
    while let Some((ia, im, ib, depth)) = stack.pop() {
        let (a, m, b) = (&samples[ia], &samples[im], &samples[ib]);
        let difference = |f: fn(&Wrench) -> Vector3<f64>| {
            ((f(&a.total) + f(&b.total)) * panel(a, b)
                - (f(&a.total) + f(&m.total)) * panel(a, m)
                - (f(&m.total) + f(&b.total)) * panel(m, b))
            .norm()
        };
        let allowed = (tolerance + DRAG_IMPULSE_TOLERANCE * scale) * (b.tau - a.tau) / dt;
        // Torques are compared as N m s per metre of lever.
        let converged = difference(|w| w.force) <= allowed && difference(|w| w.torque) <= allowed;
        if converged || depth >= DRAG_MAX_DEPTH {
            panels.push((ia, im));
            panels.push((im, ib));
            continue;
        }
        let (ta, tm, tb) = (a.tau, m.tau, b.tau);
        let left = sample((ta + tm) / 2.0)?;
        let right = sample((tm + tb) / 2.0)?;
        samples.push(left);
        samples.push(right);
        let (il, ir) = (samples.len() - 2, samples.len() - 1);
        stack.push((ia, il, im, depth + 1));
        stack.push((im, ir, ib, depth + 1));
    }
    Some(DragSamples { samples, panels })
}

/// The drag per squared speed sampled over a step, and the panels (pairs of
/// sample indices) that cover it.
pub(crate) struct DragSamples {
    samples: Vec<DragSample>,
    panels: Vec<(usize, usize)>,
}

impl DragSamples {
    /// The impulse of a homogeneous (per squared speed) drag over the step
    /// for a body starting at speed `v0` (m/s) along `direction`, with the
    /// other accelerations along it summing to `other` (m/s^2): panel by
    /// panel, the speed decays as under pure drag with the panel's mean drag
    /// (`v / (1 + kappa v t)`, whose squared speed integrates to
    /// `v^2 t / (1 + kappa v t)`), with `other` added half before and half
    /// after (Strang splitting).
    pub(crate) fn impulse_along(
        &self,
        v0: f64,
        other: f64,
        mass: f64,
        direction: &Vector3<f64>,
    ) -> (Wrench, Vec<Share>) {
        let mut speed = v0;
        self.integrate(|x, y| {
            let t = y.tau - x.tau;
            speed = (speed + other * t / 2.0).max(0.0);
            let mean = (x.total.force + y.total.force) * 0.5;
            let kappa = (-mean.dot(direction) / mass).max(0.0);
            let decay = 1.0 + kappa * speed * t;
            let weight = 0.5 * speed * speed * t / decay;
            speed = (speed / decay + other * t / 2.0).max(0.0);
            weight
        })
    }

    /// The impulse over the step for the speed `profile` (N s, N m s about
    /// the centre of mass) and its per-collider shares.
    pub(crate) fn impulse(&self, profile: &SpeedProfile) -> (Wrench, Vec<Share>) {
        self.integrate(|x, y| profile.weight(x.tau, y.tau) * 0.5)
    }

    /// The sum over the panels, in time order, of the panel's end samples
    /// times `weight(start, end)`, for the total and each collider (whose
    /// counters are those of the last sample).
    fn integrate(
        &self,
        mut weight: impl FnMut(&DragSample, &DragSample) -> f64,
    ) -> (Wrench, Vec<Share>) {
        let mut panels = self.panels.clone();
        panels.sort_by(|a, b| self.samples[a.0].tau.total_cmp(&self.samples[b.0].tau));
        let first = &self.samples[0];
        let mut impulse = Wrench::zero(first.total.point);
        let mut shares: Vec<Share> = first
            .parts
            .iter()
            .map(|s| Share {
                wrench: Wrench::zero(s.wrench.point),
                ..*s
            })
            .collect();
        for (ia, ib) in panels {
            let (x, y) = (&self.samples[ia], &self.samples[ib]);
            let w = weight(x, y);
            impulse.force += (x.total.force + y.total.force) * w;
            impulse.torque += (x.total.torque + y.total.torque) * w;
            for (share, (px, py)) in shares.iter_mut().zip(x.parts.iter().zip(&y.parts)) {
                share.wrench.force += (px.wrench.force + py.wrench.force) * w;
                share.wrench.torque += (px.wrench.torque + py.wrench.torque) * w;
                share.stats = py.stats;
            }
        }
        (impulse, shares)
    }
}

fn scaled(w: &Wrench, factor: f64) -> Wrench {
    Wrench {
        force: w.force * factor,
        torque: w.torque * factor,
        point: w.point,
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point3;

    use super::*;

    const DT: f64 = 1e-3;

    /// The drag `-b s^2` along `direction` at speed `s`, as the sampler sees it.
    fn drag_at(b: f64, speed: f64, direction: &Vector3<f64>) -> Wrench {
        Wrench {
            force: -direction * (b * speed * speed),
            torque: Vector3::zeros(),
            point: Point3::origin(),
        }
    }

    /// Simpson's rule with `n` panels (even).
    fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
        let h = (b - a) / n as f64;
        let inner: f64 = (1..n)
            .map(|i| f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum();
        (f(a) + f(b) + inner) * h / 3.0
    }

    #[test]
    fn squared_speed_integrals_are_exact() {
        // Slowing (hyperbolic profile) and speeding up (linear), against Simpson.
        for (v0, v1) in [(3.0, 1.0), (1.0, 1.5), (2.0, 2.0)] {
            let p = SpeedProfile::new(v0, v1, DT, true);
            // The profile meets its ends: exactly at 0, to the rounding of
            // its rate ((v0/v1 - 1)/dt, a few ulps of v1) at dt.
            assert!((p.at(0.0) - v0).abs() < 1e-15 && (p.at(DT) - v1).abs() < 1e-12);
            let (a, b) = (0.2 * DT, 0.9 * DT);
            let numeric = simpson(|t| p.at(t).powi(2), a, b, 2000);
            // Simpson's error at 2000 panels is ~1e-14 of the integral.
            assert!((p.squared_integral(a, b) / numeric - 1.0).abs() < 1e-12);
        }
        // Stopped within the step: nothing to integrate.
        assert_eq!(
            SpeedProfile::new(1.0, 0.0, DT, true).squared_integral(0.0, DT),
            0.0
        );
    }

    #[test]
    fn pure_drag_impulse_is_exact_at_any_strength() {
        // v' = -(b/m) v^2 takes v0 to v0 / (1 + b v0 dt / m): the impulse is
        // m v0 beta / (1 + beta), also where beta = b v0 dt / m is large.
        let (mass, v0) = (0.2, 5.0);
        let direction = Vector3::new(0.0, 0.0, -1.0);
        for beta in [1e-3, 0.75, 20.0] {
            let b = beta * mass / (v0 * DT);
            let v1 = v0 / (1.0 + beta);
            let profile = SpeedProfile::new(v0, v1, DT, true);
            let samples = integrate_drag(&profile, DT, 0.0, |_, s| {
                Some((drag_at(b, s, &direction), Vec::new()))
            })
            .unwrap();
            let (impulse, _) = samples.impulse_along(v0, 0.0, mass, &direction);
            let exact = mass * v0 * beta / (1.0 + beta);
            // Rounding only: the panels compose the exact decay.
            assert!(
                (impulse.force.dot(&-direction) / exact - 1.0).abs() < 1e-12,
                "beta {beta}: {} vs {exact}",
                impulse.force.dot(&-direction)
            );
        }
    }

    #[test]
    fn a_face_entering_mid_step_slows_the_body_only_from_there() {
        // No drag until 0.3 dt, then pure drag: the body keeps v0 until the
        // face enters, then decays over the remaining 0.7 dt.
        let (mass, v0, beta) = (0.2, 5.0, 0.5);
        let b = beta * mass / (v0 * DT);
        let entry = 0.3 * DT;
        let direction = Vector3::new(0.0, 0.0, -1.0);
        let rest = beta * (1.0 - entry / DT);
        let profile = SpeedProfile::new(v0, v0 / (1.0 + beta), DT, true);
        let samples = integrate_drag(&profile, DT, 0.0, |tau, s| {
            let b = if tau >= entry { b } else { 0.0 };
            Some((drag_at(b, s, &direction), Vec::new()))
        })
        .unwrap();
        // The crossing is found by halving, down to dt / 4096.
        let mut taus: Vec<f64> = samples.samples.iter().map(|s| s.tau).collect();
        taus.sort_by(f64::total_cmp);
        let after = taus.iter().position(|&t| t >= entry).unwrap();
        let width = taus[after] - taus[after - 1];
        assert!(
            width <= DT / 2f64.powi(DRAG_MAX_DEPTH as i32) * (1.0 + 1e-9),
            "{width}"
        );
        let (impulse, _) = samples.impulse_along(v0, 0.0, mass, &direction);
        let exact = mass * v0 * rest / (1.0 + rest);
        let error = (impulse.force.dot(&-direction) / exact - 1.0).abs();
        // The panel that holds the crossing (dt / 4096 wide) is integrated as if
        // the drag were linear across it: at most dt / 4096 of the drag, over
        // the 0.7 dt it acts.
        eprintln!("a face entering at 0.3 dt: impulse error {error:.1e}");
        assert!(error < 1.0 / (4096.0 * 0.7), "{error}");
    }
}
