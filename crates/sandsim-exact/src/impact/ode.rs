//! The reference integrator: adaptive Dormand-Prince 5(4) with the stop located exactly.

use super::*;

// ---------------------------------------------------------------------------------------
// Reference ODE integrator
// ---------------------------------------------------------------------------------------

/// Integrates `m dv/dt = m g - force(z) - drag(z) v^2`, `dz/dt = v` from `z = 0`,
/// `v = v0` with an adaptive Dormand-Prince 5(4) method until `v` first reaches 0, and
/// returns the stopping depth \[m\] and time \[s\].
///
/// `mass` \[kg\] > 0; `gravity` \[m/s^2\] any finite value (negative allowed, for effective
/// gravities); `force(z)` \[N\] and `drag(z)` \[kg/m\] are evaluated at the depths `z` \[m\]
/// of the Runge-Kutta stages (`z >= 0` up to stage overshoot); the drag term is
/// `drag(z) v^2`, analytic through `v = 0`, which the stop location relies on;
/// `v0` \[m/s\] >= 0; `rtol` in (0, 1) is the per-step relative tolerance (values below
/// 1e-15 are raised to 1e-15). The absolute tolerances are `rtol` times the largest
/// depth and speed reached so far. The stop is located by re-stepping from the last
/// accepted state with the step size that makes `v` vanish (Illinois iteration), so it
/// has the accuracy of the integrator itself. If `v0 = 0` and the net force at entry is
/// not downward the body does not move and `(0, 0)` is returned.
pub fn integrate_drop_ode<F, B>(
    mass: f64,
    gravity: f64,
    force: F,
    drag: B,
    v0: f64,
    rtol: f64,
) -> Result<ImpactOutcome, ImpactError>
where
    F: Fn(f64) -> f64,
    B: Fn(f64) -> f64,
{
    let m = check_mass(mass)?;
    let g = check_finite("gravity", gravity)?;
    let v0 = check_speed(v0)?;
    check_finite("rtol", rtol)?;
    if !(rtol > 0.0 && rtol < 1.0) {
        return Err(ImpactError::InvalidTolerance(rtol));
    }
    let rtol = rtol.max(1e-15);
    let f0 = force(0.0);
    if !f0.is_finite() {
        return Err(ImpactError::NonFiniteModel { what: "force" });
    }
    if !drag(0.0).is_finite() {
        return Err(ImpactError::NonFiniteModel { what: "drag" });
    }
    let rhs = |y: [f64; 2]| -> [f64; 2] {
        let (z, v) = (y[0], y[1]);
        [v, g - force(z) / m - drag(z) * v * v / m]
    };
    let a0 = rhs([0.0, v0])[1];
    if v0 == 0.0 && a0 <= 0.0 {
        return Ok(ImpactOutcome {
            depth: 0.0,
            time: 0.0,
        });
    }

    const MAX_STEPS: usize = 5_000_000;
    let mut y = [0.0, v0];
    let mut t = 0.0_f64;
    let mut h = if v0 > 0.0 && a0.abs() > 0.0 {
        1e-3 * v0 / a0.abs()
    } else {
        1e-6
    };
    let mut zmax = 0.0_f64;
    let mut vmax = v0;
    let mut steps = 0usize;
    loop {
        if steps >= MAX_STEPS {
            return Err(ImpactError::OdeDidNotStop { steps, time: t });
        }
        if h.is_nan() || h <= 1e-15 * t.max(1e-300) {
            return Err(ImpactError::OdeStepUnderflow { time: t });
        }
        steps += 1;
        let (yn, err) = dopri_step(&rhs, y, h);
        let mut norm = 0.0;
        for i in 0..2 {
            let scale = if i == 0 { zmax } else { vmax };
            let sc = rtol * scale.max(y[i].abs()).max(yn[i].abs()).max(1e-300);
            norm += (err[i] / sc) * (err[i] / sc);
        }
        let norm = (0.5 * norm).sqrt();
        if !norm.is_finite() || !yn[0].is_finite() || !yn[1].is_finite() {
            h *= 0.2;
            continue;
        }
        if norm <= 1.0 {
            if yn[1] <= 0.0 {
                let (s, z_stop) = locate_zero_speed(&rhs, y, h, t);
                return Ok(ImpactOutcome {
                    depth: z_stop,
                    time: t + s,
                });
            }
            t += h;
            y = yn;
            zmax = zmax.max(y[0].abs());
            vmax = vmax.max(y[1].abs());
            let fac = if norm == 0.0 {
                5.0
            } else {
                (0.9 * norm.powf(-0.2)).clamp(0.2, 5.0)
            };
            h *= fac;
        } else {
            h *= (0.9 * norm.powf(-0.2)).clamp(0.2, 0.9);
        }
    }
}

/// One Dormand-Prince 5(4) step: the 5th-order solution and the error estimate.
pub(super) fn dopri_step<R: Fn([f64; 2]) -> [f64; 2]>(
    rhs: &R,
    y: [f64; 2],
    h: f64,
) -> ([f64; 2], [f64; 2]) {
    const A21: f64 = 1.0 / 5.0;
    const A31: f64 = 3.0 / 40.0;
    const A32: f64 = 9.0 / 40.0;
    const A41: f64 = 44.0 / 45.0;
    const A42: f64 = -56.0 / 15.0;
    const A43: f64 = 32.0 / 9.0;
    const A51: f64 = 19372.0 / 6561.0;
    const A52: f64 = -25360.0 / 2187.0;
    const A53: f64 = 64448.0 / 6561.0;
    const A54: f64 = -212.0 / 729.0;
    const A61: f64 = 9017.0 / 3168.0;
    const A62: f64 = -355.0 / 33.0;
    const A63: f64 = 46732.0 / 5247.0;
    const A64: f64 = 49.0 / 176.0;
    const A65: f64 = -5103.0 / 18656.0;
    const B1: f64 = 35.0 / 384.0;
    const B3: f64 = 500.0 / 1113.0;
    const B4: f64 = 125.0 / 192.0;
    const B5: f64 = -2187.0 / 6784.0;
    const B6: f64 = 11.0 / 84.0;
    const E1: f64 = 71.0 / 57600.0;
    const E3: f64 = -71.0 / 16695.0;
    const E4: f64 = 71.0 / 1920.0;
    const E5: f64 = -17253.0 / 339200.0;
    const E6: f64 = 22.0 / 525.0;
    const E7: f64 = -1.0 / 40.0;
    let add = |c: &[(f64, [f64; 2])]| -> [f64; 2] {
        let mut out = y;
        for i in 0..2 {
            let mut s = 0.0;
            for (a, k) in c {
                s += a * k[i];
            }
            out[i] += h * s;
        }
        out
    };
    let k1 = rhs(y);
    let k2 = rhs(add(&[(A21, k1)]));
    let k3 = rhs(add(&[(A31, k1), (A32, k2)]));
    let k4 = rhs(add(&[(A41, k1), (A42, k2), (A43, k3)]));
    let k5 = rhs(add(&[(A51, k1), (A52, k2), (A53, k3), (A54, k4)]));
    let k6 = rhs(add(&[
        (A61, k1),
        (A62, k2),
        (A63, k3),
        (A64, k4),
        (A65, k5),
    ]));
    let yn = add(&[(B1, k1), (B3, k3), (B4, k4), (B5, k5), (B6, k6)]);
    let k7 = rhs(yn);
    let mut err = [0.0; 2];
    for (i, e) in err.iter_mut().enumerate() {
        *e = h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
    }
    (yn, err)
}

/// Step size `s in (0, h]` from state `y` (with `v > 0`) at which the Dormand-Prince step
/// gives `v = 0`, and the depth there.
pub(super) fn locate_zero_speed<R: Fn([f64; 2]) -> [f64; 2]>(
    rhs: &R,
    y: [f64; 2],
    h: f64,
    t: f64,
) -> (f64, f64) {
    let (mut a, mut fa) = (0.0_f64, y[1]);
    let end = dopri_step(rhs, y, h).0;
    let (mut b, mut fb) = (h, end[1]);
    let mut zb = end[0];
    if fb == 0.0 {
        return (h, zb);
    }
    let mut za = y[0];
    let mut side = 0i8;
    for _ in 0..200 {
        let mut s = (a * fb - b * fa) / (fb - fa);
        if !(s > a && s < b) {
            s = 0.5 * (a + b);
        }
        let ys = dopri_step(rhs, y, s).0;
        let fs = ys[1];
        if fs == 0.0 {
            return (s, ys[0]);
        }
        if fs > 0.0 {
            a = s;
            fa = fs;
            za = ys[0];
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        } else {
            b = s;
            fb = fs;
            zb = ys[0];
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        }
        if b - a <= 4.0 * f64::EPSILON * (t + b) {
            break;
        }
    }
    // the depth is stationary at the stop: either end of the tiny bracket will do
    if fa.abs() < fb.abs() {
        (a, za)
    } else {
        (b, zb)
    }
}
