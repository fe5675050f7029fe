//! The impulses the sand gives the links of one multibody in the sand,
//! solved together by block Gauss-Seidel (see `couple`), with each foot's
//! law asked again at the twist it ends the step with.

use nalgebra::{Matrix6, Vector6};

use super::hull::{Hull, MAX_POINTS};
use super::settle::{relax, Move, Rounds};
use super::Mobility;

/// The law of foot `i` (N, N m about its link's centre of mass) for its link
/// moving with a twist (m/s, rad/s); `None` if it cannot be had.
pub(crate) type LawAt<'a> = dyn FnMut(usize, &Vector6<f64>) -> Option<Vector6<f64>> + 'a;

/// Block Gauss-Seidel sweeps at most; a robot's feet settle in a few tens
/// (the sweep stops once no impulse changes by more than 1e-12 of the largest).
const SWEEPS: usize = 100;

/// Rounds of the law asked again at the feet's end-of-step twists, by
/// default. Measured on the hexapod world at 1 ms against 1/16 ms
/// (docs/plugin.md): none +3.9 % on the distance, one +1.7 %, two 0.0 %.
pub const LEADING_ROUNDS: usize = 2;

/// Rounds that can add to a foot's hull (it holds zero and at most
/// `MAX_POINTS - 1` laws, the first at the free twist); more are not taken.
pub const LEADING_ROUNDS_MAX: usize = MAX_POINTS - 2;

/// Sweeps at most, and their stopping rule, in the rounds after the first:
/// the hulls' minimisers are exact only to rounding, and a looser rule moves
/// the hexapod's distance by under 1e-4 of itself (docs/plugin.md).
const ROUND_SWEEPS: usize = 10;
const ROUND_TOLERANCE: f64 = 1e-9;

/// A new law joins a foot's hull only if its first-order gain in energy
/// over the foot's impulse `p` (the Frank-Wolfe gap) is more than this
/// fraction of `|u_end . p|`, `u_end` the foot's end-of-step twist (below
/// it, the round has nothing left to find).
const GAP: f64 = 1e-6;

/// A link in the sand: the law's wrench on it (force, torque about its
/// centre of mass) and its free twist at the end of the step.
pub(crate) struct Foot {
    /// Index of the link in the mobility.
    pub link: usize,
    /// The law's wrench, N and N m.
    pub law: Vector6<f64>,
    /// The free twist, m/s and rad/s.
    pub free: Vector6<f64>,
}

/// The impulses (N s, N m s about each centre of mass) the sand gives the
/// `feet` of one multibody over a step of `dt` (s): zero for every link of
/// the mobility not among them. Returns `None` if the solve is not finite.
///
/// The law is rate-independent: its wrench depends on the direction a link
/// moves, which sets its leading facets. The first sweep takes each foot's
/// law at its free twist (`Foot::law`). Each of up to `rounds` further
/// rounds asks `law_at(foot, twist)` (`foot` an index into `feet`) for the law of every foot that is not
/// held at the twist the foot ends the step with, and re-solves with each
/// foot's impulse the one of least kinetic energy among the convex
/// combinations of zero and its laws so far (the medium's impulses form a
/// convex set of which each law is an extreme point, `hull`). That holds
/// for a law of maximum dissipation ([`Rounds::Hull`]); for one that is not
/// (RFT), each round moves every foot's law towards the law at its end
/// twist instead ([`Rounds::Settle`], `settle`). `law_at` may return `None`
/// (the foot keeps what it has).
#[cfg(test)]
pub(crate) fn solve(
    mobility: &Mobility,
    feet: &[Foot],
    dt: f64,
    rounds: Rounds,
    law_at: &mut LawAt,
) -> Option<Vec<Vector6<f64>>> {
    solve_from(mobility, feet, &[], dt, rounds, law_at).map(|s| s.impulses)
}

/// What [`solve_from`] found.
pub(crate) struct Solved {
    /// Per link of the mobility, N s and N m s about its centre of mass.
    pub impulses: Vec<Vector6<f64>>,
    /// Per foot, the law its sweeps and rounds ended with (N, N m about its
    /// centre of mass): under [`Rounds::Settle`] the law its rounds settled
    /// on after their last move (a foot no round moved, held or stopped in
    /// every round, keeps the law it started from); under [`Rounds::Hull`]
    /// its first law.
    pub laws: Vec<Vector6<f64>>,
}

/// The impulses the sand gives the `feet` over a step of `dt`, as
/// [`solve`] describes, with the laws each foot's settling rounds start
/// from: `starts[f]` for foot `f` if given (the law it settled on in the
/// last step), else its law at the free twist (`Foot::law`). The start is
/// also the law of the first sweep, whose holds it decides. Only
/// [`Rounds::Settle`] uses `starts` (an empty slice: none). Returns `None`
/// if the solve is not finite.
pub(crate) fn solve_from(
    mobility: &Mobility,
    feet: &[Foot],
    starts: &[Option<Vector6<f64>>],
    dt: f64,
    rounds: Rounds,
    law_at: &mut LawAt,
) -> Option<Solved> {
    let mut impulses = vec![Vector6::zeros(); mobility.len()];
    if feet.is_empty() || dt <= 0.0 {
        let laws = feet.iter().map(|f| f.law).collect();
        return Some(Solved { impulses, laws });
    }
    let masses: Vec<Matrix6<f64>> = feet
        .iter()
        .map(|f| pseudo_inverse(mobility.block(f.link, f.link)))
        .collect();
    // Per foot: the hull of zero and its laws once a round has found a
    // second one, and whether the last sweep held it.
    let mut hulls: Vec<Option<Hull>> = feet.iter().map(|_| None).collect();
    let mut held = vec![false; feet.len()];
    // Per foot: the law its sweeps use (the first law, but under
    // `Rounds::Settle`, which starts from `starts` where given).
    let settling = matches!(rounds, Rounds::Settle(_));
    let mut laws: Vec<Vector6<f64>> = feet
        .iter()
        .enumerate()
        .map(|(f, foot)| match starts.get(f) {
            Some(Some(start)) if settling => *start,
            _ => foot.law,
        })
        .collect();
    let count = rounds.count();
    let mut moves = vec![Move::default(); feet.len()];
    for round in 0..=count {
        let (sweeps, tolerance) = if round == 0 {
            (SWEEPS, 1e-12)
        } else {
            (ROUND_SWEEPS, ROUND_TOLERANCE)
        };
        for _ in 0..sweeps {
            let mut change: f64 = 0.0;
            let mut largest: f64 = 0.0;
            for (f, (foot, mass)) in feet.iter().zip(&masses).enumerate() {
                let own = impulses[foot.link];
                let a = mobility.block(foot.link, foot.link);
                // The twist this link would end the step with, given the others.
                let u = foot.free + mobility.response(foot.link, &impulses) - a * own;
                let (next, hold) = resist(a, mass, &laws[f], &u, dt);
                held[f] = hold;
                let next = match &mut hulls[f] {
                    Some(hull) if !hold => hull.least_energy(&u),
                    _ => next,
                };
                // A hull keeps its last finite point when asked about a
                // twist that is not: refuse the solve instead.
                if !(u.iter().chain(next.iter()).all(|x| x.is_finite())) {
                    return None;
                }
                change = change.max((next - own).amax());
                largest = largest.max(next.amax());
                impulses[foot.link] = next;
            }
            if change <= tolerance * largest {
                break;
            }
        }
        if round == count {
            break;
        }
        let more = match rounds {
            Rounds::Hull(_) => grow(mobility, feet, dt, &impulses, &held, &mut hulls, law_at),
            Rounds::Settle(_) => relax(&mut laws, &mut moves, |f| {
                let end = (!held[f])
                    .then(|| moving_end(mobility, &feet[f], &impulses))
                    .flatten()?;
                law_at(f, &end)
            }),
        };
        if !more {
            break;
        }
    }
    // The sweep's fixed point lowers the kinetic energy of the free motion
    // in practice; so that it does in every case, the impulses are scaled
    // back (by the factor that minimises the energy, never above 1) if they
    // would raise it.
    let (gain, quad) = energy_terms(mobility, feet, &impulses);
    if gain + 0.5 * quad > 0.0 {
        let scale = if gain < 0.0 && quad > 0.0 {
            (-gain / quad).min(1.0)
        } else {
            0.0
        };
        for p in &mut impulses {
            *p *= scale;
        }
    }
    impulses
        .iter()
        .all(|p| p.iter().all(|x| x.is_finite()))
        .then_some(Solved { impulses, laws })
}

/// One round's new laws: every foot not held, at the twist it ends the step
/// with under `impulses`, whose law offers an impulse that would leave it
/// less energy (by more than `GAP` of what it has) gets that impulse added to
/// its hull. Returns whether any hull grew.
#[allow(clippy::too_many_arguments)]
fn grow(
    mobility: &Mobility,
    feet: &[Foot],
    dt: f64,
    impulses: &[Vector6<f64>],
    held: &[bool],
    hulls: &mut [Option<Hull>],
    law_at: &mut LawAt,
) -> bool {
    let mut grown = false;
    for (f, foot) in feet.iter().enumerate() {
        if held[f] || hulls[f].as_ref().is_some_and(Hull::is_full) {
            continue;
        }
        let Some(end) = moving_end(mobility, foot, impulses) else {
            continue;
        };
        let Some(law) = law_at(f, &end) else {
            continue;
        };
        let candidate = law * dt;
        let own = impulses[foot.link];
        // The candidate's first-order gain in energy over the impulse the
        // foot has (the Frank-Wolfe gap).
        let gap = end.dot(&own) - end.dot(&candidate);
        if candidate.iter().all(|x| x.is_finite()) && gap > GAP * end.dot(&own).abs() {
            let a = mobility.block(foot.link, foot.link);
            match &mut hulls[f] {
                Some(hull) => hull.add(a, &candidate),
                None => hulls[f] = Some(Hull::new(a, &[foot.law * dt, candidate])),
            }
            grown = true;
        }
    }
    grown
}

/// The twist `foot` ends the step with under `impulses`, if it still moves:
/// a foot stopped (to a billionth of its free twist, the rounding of the
/// minimisers) has no direction to ask the law about.
fn moving_end(mobility: &Mobility, foot: &Foot, impulses: &[Vector6<f64>]) -> Option<Vector6<f64>> {
    let end = foot.free + mobility.response(foot.link, impulses);
    let stopped = end.amax() <= 1e-9 * foot.free.amax() || end.amax() < f32::MIN_POSITIVE as f64;
    (!stopped).then_some(end)
}

/// The two terms of the change of kinetic energy that `impulses` give the
/// free motion of `feet`, `sum_i u_i . p_i` and `p . A p` (J, in the
/// multibody's joint-space metric): the change is the first plus half the
/// second.
fn energy_terms(mobility: &Mobility, feet: &[Foot], impulses: &[Vector6<f64>]) -> (f64, f64) {
    let gain: f64 = feet.iter().map(|f| f.free.dot(&impulses[f.link])).sum();
    let quad: f64 = (0..mobility.len())
        .map(|i| impulses[i].dot(&mobility.response(i, impulses)))
        .sum();
    (gain, quad)
}

/// The change of kinetic energy that `impulses` give the free motion of `feet`, J.
#[cfg(test)]
fn energy_change(mobility: &Mobility, feet: &[Foot], impulses: &[Vector6<f64>]) -> f64 {
    let (gain, quad) = energy_terms(mobility, feet, impulses);
    gain + 0.5 * quad
}

/// The single-link rule of `hold` with the 6x6 mobility `a` (and its
/// pseudo-inverse `mass`): the impulse that stops the twist `u` if the law's
/// wrench `law` can dissipate its kinetic energy within `dt`, else the law's
/// impulse scaled so that it cannot carry the twist past zero.
fn resist(
    a: &Matrix6<f64>,
    mass: &Matrix6<f64>,
    law: &Vector6<f64>,
    u: &Vector6<f64>,
    dt: f64,
) -> (Vector6<f64>, bool) {
    // Components below f32's smallest normal number are left alone: rapier
    // cannot apply so small a change exactly (see `hold`).
    let u = u.map(|x| {
        if x.abs() < f32::MIN_POSITIVE as f64 {
            0.0
        } else {
            x
        }
    });
    let j = law * dt;
    let needed = u.dot(&(mass * u));
    let available = -u.dot(&j);
    if needed > 0.0 && available >= needed {
        return (-(mass * u), true);
    }
    let quad = j.dot(&(a * j));
    if quad.is_nan() || quad <= 0.0 {
        return (Vector6::zeros(), false);
    }
    ((available / quad).clamp(0.0, 1.0) * j, false)
}

/// The pseudo-inverse of a symmetric positive semi-definite 6x6 matrix:
/// directions it does not move (eigenvalues below 1e-9 of the largest) get
/// no inertia.
fn pseudo_inverse(a: &Matrix6<f64>) -> Matrix6<f64> {
    let sym = (a + a.transpose()) * 0.5;
    // A link of a free-floating robot moves every way: its mobility is
    // positive definite and Cholesky inverts it at a tenth of the cost of
    // the eigendecomposition. Only if that fails (or is ill-conditioned
    // beyond 1e9) do the directions it cannot move need sorting out.
    if let Some(c) = sym.cholesky() {
        let diag = c.l_dirty().diagonal();
        let (lo, hi) = (diag.min(), diag.max());
        if lo > 0.0 && hi * hi < 1e9 * lo * lo {
            return c.inverse();
        }
    }
    let eigen = sym.symmetric_eigen();
    let top = eigen.eigenvalues.amax();
    let mut out = Matrix6::zeros();
    if !(top > 0.0 && top.is_finite()) {
        return out;
    }
    for k in 0..6 {
        let l = eigen.eigenvalues[k];
        if l > 1e-9 * top {
            let v = eigen.eigenvectors.column(k);
            out += (v * v.transpose()) / l;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two feet on one body of mass `m` (no rotation, feet at its centre of
    /// mass): each foot's impulse moves both alike.
    fn two_feet_on(m: f64) -> Mobility {
        let mut a = Matrix6::zeros();
        for k in 0..3 {
            a[(k, k)] = 1.0 / m;
        }
        // Rotation a thousand times stiffer: these tests are about translation.
        for k in 3..6 {
            a[(k, k)] = 1e-3 / m;
        }
        Mobility::from_blocks(2, vec![a; 4])
    }

    #[test]
    fn two_feet_that_can_hold_a_falling_body_stop_it_together() {
        // 5 kg falling at 0.1 m/s; each foot's law pushes up 300 N, far more
        // than the 500 N s/s it takes to stop the body within 1 ms (5 kg x
        // 0.1 m/s / 1 ms = 500 N together).
        let mobility = two_feet_on(5.0);
        let free = Vector6::new(0.0, 0.0, -0.1, 0.0, 0.0, 0.0);
        let law = Vector6::new(0.0, 0.0, 300.0, 0.0, 0.0, 0.0);
        let feet = [Foot { link: 0, law, free }, Foot { link: 1, law, free }];
        let dt = 1e-3;
        let p = solve(&mobility, &feet, dt, Rounds::Hull(0), &mut |_, _| None).unwrap();
        let end = free + mobility.response(0, &p);
        // Held: the body ends the step at rest (1e-12 m/s: the sweep's
        // stopping rule, 1e-12 of the impulses).
        assert!(end.norm() < 1e-12, "{end}");
        // Together they carry exactly the momentum 0.5 N s, none of it with a
        // pull or a sideways push.
        let total = p[0] + p[1];
        assert!((total[2] - 0.5).abs() < 1e-12, "{total}");
        assert!(p.iter().all(|p| p[2] >= 0.0 && p[0] == 0.0 && p[1] == 0.0));
    }

    #[test]
    fn feet_too_weak_to_hold_give_their_whole_law_and_never_reverse_the_body() {
        let mobility = two_feet_on(5.0);
        let dt = 1e-3;
        // 1 m/s down; 100 N a foot cannot stop 5 kg in 1 ms (5000 N needed).
        let free = Vector6::new(0.0, 0.0, -1.0, 0.0, 0.0, 0.0);
        let law = Vector6::new(0.0, 0.0, 100.0, 0.0, 0.0, 0.0);
        let feet = [Foot { link: 0, law, free }, Foot { link: 1, law, free }];
        let p = solve(&mobility, &feet, dt, Rounds::Hull(0), &mut |_, _| None).unwrap();
        for p in &p {
            assert_eq!(*p, law * dt);
        }
        // Slow enough to be stopped by one foot alone: the two share it and
        // the body does not bounce (ends at rest, not moving up).
        let free = Vector6::new(0.0, 0.0, -0.01, 0.0, 0.0, 0.0);
        let feet = [Foot { link: 0, law, free }, Foot { link: 1, law, free }];
        let p = solve(&mobility, &feet, dt, Rounds::Hull(0), &mut |_, _| None).unwrap();
        let end = free + mobility.response(0, &p);
        assert!(end[2].abs() < 1e-12 && end.norm() < 1e-12, "{end}");
    }

    #[test]
    fn the_solve_never_adds_kinetic_energy() {
        // A coupled pair with rotation, the free twists of one motion of the
        // pair (`u_k = A_k. q` for a generalised velocity, here A itself
        // applied to a vector), laws in every direction: the energy change of
        // the impulses is never positive (1e-15 J: rounding of terms near 1e-3).
        let mut a = Matrix6::identity() * 0.2;
        a[(0, 4)] = 0.05;
        a[(4, 0)] = 0.05;
        let c = Matrix6::identity() * 0.15;
        let mobility = Mobility::from_blocks(2, vec![a, c, c, a]);
        let dt = 1e-3;
        let mut seed = 12345u64;
        let mut next = move || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for case in 0..500 {
            let q = [0; 2].map(|_| Vector6::from_fn(|_, _| next()));
            let free = [0, 1].map(|i| mobility.response(i, &q));
            let scale = 10f64.powf(3.0 * next());
            let law = [0; 2].map(|_| Vector6::from_fn(|_, _| scale * next()));
            let feet = [
                Foot {
                    link: 0,
                    law: law[0],
                    free: free[0],
                },
                Foot {
                    link: 1,
                    law: law[1],
                    free: free[1],
                },
            ];
            let p = solve(&mobility, &feet, dt, Rounds::Hull(0), &mut |_, _| None).unwrap();
            let change = energy_change(&mobility, &feet, &p);
            assert!(change <= 1e-15, "case {case}: energy rose by {change}");
            // With the law asked again (a box-shaped medium of the law's
            // size), the impulses of least energy among the laws found.
            let force = law[0].amax().max(law[1].amax());
            let asked = solve(&mobility, &feet, dt, Rounds::Hull(3), &mut |_, t| {
                Some(box_law(force, t))
            })
            .unwrap();
            let lower = energy_change(&mobility, &feet, &asked);
            assert!(
                lower <= 1e-15,
                "case {case}, rounds: energy rose by {lower}"
            );
            // Each round only widens the feet's choices, and every block
            // step lowers the energy: never more left than with the law
            // taken once (1e-12 of it: the sweeps' stopping rules).
            let slack = 1e-12 * change.abs().max(1e-15);
            assert!(
                lower <= change + slack,
                "case {case}: {lower} J against {change} J"
            );
        }
    }

    #[test]
    fn a_link_that_moves_one_way_only_is_held_along_it() {
        // Mobility of rank one (a slider along z): the pseudo-inverse gives it
        // inertia along z only, and the hold stops that motion.
        let mut a = Matrix6::zeros();
        a[(2, 2)] = 0.5;
        let mass = pseudo_inverse(&a);
        assert!((mass[(2, 2)] - 2.0).abs() < 1e-12 && mass[(0, 0)] == 0.0);
        let mobility = Mobility::from_blocks(1, vec![a]);
        let free = Vector6::new(0.0, 0.0, -0.01, 0.0, 0.0, 0.0);
        let law = Vector6::new(0.0, 0.0, 100.0, 0.0, 0.0, 0.0);
        let p = solve(
            &mobility,
            &[Foot { link: 0, law, free }],
            1e-3,
            Rounds::Hull(0),
            &mut |_, _| None,
        )
        .unwrap();
        let end = free + mobility.response(0, &p);
        assert!(end.norm() < 1e-15, "{end}");
    }

    /// The law of a medium that resists each axis of a link's twist with its
    /// own fixed force, `-force * sign(u_k)` (none along an axis that does
    /// not move): its reachable impulses form a box.
    fn box_law(force: f64, twist: &Vector6<f64>) -> Vector6<f64> {
        twist.map(|u| {
            if u > 0.0 {
                -force
            } else if u < 0.0 {
                force
            } else {
                0.0
            }
        })
    }

    #[test]
    fn a_foot_sliding_obliquely_stops_along_the_axis_the_medium_can_stop() {
        // 1 kg (A = I) sliding at (2, 0.5) m/s over a medium that resists
        // each axis with 1000 N, for 1 ms: 1 N s an axis. The exact step
        // (the impulse of least energy the medium can give) stops y
        // (0.5 N s is within its 1 N s) and slows x to 1 m/s.
        let mobility = Mobility::from_blocks(1, vec![Matrix6::identity()]);
        let free = Vector6::new(2.0, 0.5, 0.0, 0.0, 0.0, 0.0);
        let law = box_law(1000.0, &free);
        let feet = [Foot { link: 0, law, free }];
        let dt = 1e-3;
        // The law taken at the free twist alone, (-1, -1) N s, scaled not to
        // reverse the motion along itself: it reverses y.
        let p = solve(&mobility, &feet, dt, Rounds::Hull(0), &mut |_, _| None).unwrap();
        let end = free + mobility.response(0, &p);
        assert!(end[1] < -0.4, "{end}");
        // Asked again at the end twist, the law gives (-1, +1) N s: the
        // combination of the two reaches the exact step.
        let mut asked = 0;
        let p = solve(&mobility, &feet, dt, Rounds::Hull(2), &mut |_, twist| {
            asked += 1;
            Some(box_law(1000.0, twist))
        })
        .unwrap();
        let end = free + mobility.response(0, &p);
        // 1e-11: the hull's ridge (1e-12 of its Gram entries of order 1).
        let exact = Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        assert!((end - exact).norm() < 1e-11, "{end}");
        // One new law found it; the second round's adds nothing (its gap is
        // zero), so the law was asked twice.
        assert_eq!(asked, 2);
    }

    #[test]
    fn a_held_foot_is_not_asked_again() {
        // Slow enough for the law at its free twist to stop it: held, the
        // foot ends at rest and its law is not evaluated again.
        let mobility = Mobility::from_blocks(1, vec![Matrix6::identity() * 0.2]);
        let free = Vector6::new(0.0, 0.0, -0.01, 0.0, 0.0, 0.0);
        let law = Vector6::new(0.0, 0.0, 100.0, 0.0, 0.0, 0.0);
        let mut asked = 0;
        let p = solve(
            &mobility,
            &[Foot { link: 0, law, free }],
            1e-3,
            Rounds::Hull(2),
            &mut |_, _| {
                asked += 1;
                None
            },
        )
        .unwrap();
        let end = free + mobility.response(0, &p);
        assert!(end.norm() < 1e-15, "{end}");
        assert_eq!(asked, 0);
    }
}
