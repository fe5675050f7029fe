//! The settling rounds (`settle`) against a law whose fixed point is known.

use nalgebra::{Matrix6, Rotation3, Vector3, Vector6};

use super::settle::Rounds;
use super::solve::{solve, Foot};
use super::Mobility;

/// A medium that resists a translating link with a fixed force `force`
/// (N) turned by `turn` (rad, about z) away from straight against the
/// motion: rate-independent, and not of maximum dissipation (the force
/// found at another twist can dissipate more along this one).
fn turned_law(force: f64, turn: f64, twist: &Vector6<f64>) -> Vector6<f64> {
    let v = Vector3::new(twist[0], twist[1], twist[2]);
    let f = Rotation3::from_axis_angle(&Vector3::z_axis(), turn) * (-force * v.normalize());
    Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0)
}

/// A 1 kg link (translation only) sliding along x at 2 m/s, resisted by
/// 1 kN turned 30 degrees, over 1 ms: the law's impulse, 1 N s, slows it
/// without stopping it.
fn sliding() -> (Mobility, [Foot; 1], f64, f64) {
    let mut a = Matrix6::identity();
    // Rotation a thousand times stiffer: the case is about translation.
    for k in 3..6 {
        a[(k, k)] = 1e-3;
    }
    let free = Vector6::new(2.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    let turn = 30f64.to_radians();
    let law = turned_law(1e3, turn, &free);
    (
        Mobility::from_blocks(1, vec![a]),
        [Foot { link: 0, law, free }],
        1e-3,
        turn,
    )
}

/// The exact step: the end twist `u_end = s e` with `s e + R e = u`
/// (`R` the turn, `|u| = 2`, the impulse `-R e`), so that
/// `s^2 + 2 s cos(turn) + 1 = 4`, and `e = (s I + R)^-1 u`.
fn exact_end(turn: f64) -> Vector3<f64> {
    let s = -turn.cos() + (turn.cos().powi(2) + 3.0).sqrt();
    let m = nalgebra::Matrix2::new(s + turn.cos(), -turn.sin(), turn.sin(), s + turn.cos());
    let e = m.try_inverse().unwrap() * nalgebra::Vector2::new(2.0, 0.0);
    Vector3::new(s * e.x, s * e.y, 0.0)
}

#[test]
fn settling_finds_the_law_at_the_twist_the_link_ends_with() {
    let (mobility, feet, dt, turn) = sliding();
    let exact = exact_end(turn);
    let end_of = |p: &[Vector6<f64>]| {
        let u = feet[0].free + mobility.response(0, p);
        Vector3::new(u[0], u[1], u[2])
    };
    let mut asked = 0;
    let settled = solve(&mobility, &feet, dt, Rounds::Settle(6), &mut |_, t| {
        asked += 1;
        Some(turned_law(1e3, turn, t))
    })
    .unwrap();
    let once = solve(&mobility, &feet, dt, Rounds::Hull(0), &mut |_, _| None).unwrap();
    let hull = solve(&mobility, &feet, dt, Rounds::Hull(6), &mut |_, t| {
        Some(turned_law(1e3, turn, t))
    })
    .unwrap();
    let (e_settled, e_once, e_hull) = (end_of(&settled), end_of(&once), end_of(&hull));
    eprintln!("exact {exact:?}; settled {e_settled:?} after {asked} rounds; once {e_once:?}; hull {e_hull:?}");
    // The law taken once (at the free twist) and the hull both miss the
    // exact step by over 0.05 m/s; six settling rounds come within
    // 2e-3 m/s. Each round moves the law half-way (the moves never
    // reverse here), so the error halves a round at best (here 0.049,
    // 0.015, 0.0067, 0.0033, 0.0016, 8.2e-4 m/s): 2e-3 is what six rounds
    // reach, with a factor of 2.4 to spare.
    assert!((e_once - exact).norm() > 0.05, "{e_once:?}");
    assert!((e_hull - exact).norm() > 0.05, "{e_hull:?}");
    assert!((e_settled - exact).norm() < 2e-3, "{e_settled:?}");
    // The hull's answer dissipates more than the law can at the twist it
    // ends with: the stiffness the settling rounds remove.
    let energy = |u: &Vector3<f64>| 0.5 * u.norm_squared();
    assert!(energy(&e_hull) < energy(&exact) - 1e-3);
    // The settling rule (1e-3 of the law) did not stop it sooner: each round
    // still moved the law by more than that.
    assert_eq!(asked, 6);
}

#[test]
fn a_law_that_depends_on_nothing_settles_at_once() {
    // The same force whatever the twist: the first round finds its law
    // again, moves nothing, and the rounds stop.
    let (mobility, feet, dt, _) = sliding();
    let law = feet[0].law;
    let mut asked = 0;
    let settled = solve(&mobility, &feet, dt, Rounds::Settle(6), &mut |_, _| {
        asked += 1;
        Some(law)
    })
    .unwrap();
    let once = solve(&mobility, &feet, dt, Rounds::Hull(0), &mut |_, _| None).unwrap();
    assert_eq!(settled, once);
    assert_eq!(asked, 1);
}

#[test]
fn settling_never_adds_kinetic_energy_nor_reverses_the_link() {
    // Turns up to 80 degrees and laws from a tenth to a hundred times
    // what stops the link: the energy after the step never exceeds the
    // free motion's, and the link never ends moving against its free
    // twist along it (what the clamp and the final energy check hold,
    // whatever law the rounds settle on). Where the link keeps moving, the
    // rounds have settled: the impulse is the law at the end twist, to the
    // relaxation's residual.
    let (mobility, feet, dt, _) = sliding();
    for turn_deg in [0.0, 20.0, 45.0, 80.0, -60.0] {
        for force in [200.0, 2e3, 2e4, 2e5] {
            let turn = f64::to_radians(turn_deg);
            let free = feet[0].free;
            let foot = [Foot {
                link: 0,
                law: turned_law(force, turn, &free),
                free,
            }];
            let p = solve(&mobility, &foot, dt, Rounds::Settle(6), &mut |_, t| {
                Some(turned_law(force, turn, t))
            })
            .unwrap();
            let end = free + mobility.response(0, &p);
            // 1e-12: rounding of the 2 m/s twist's squares.
            assert!(
                end.norm_squared() <= free.norm_squared() * (1.0 + 1e-12),
                "{turn_deg} deg, {force} N: {end}"
            );
            assert!(end.dot(&free) >= -1e-12, "{turn_deg} deg, {force} N: {end}");
            // Moving on (the law too weak to stop it within the step): the
            // impulse against the law at the end twist, within 2 % of the
            // law's impulse. The law taken once is off by the turn of the
            // direction within the step, up to 0.1 rad here (0.2 N s turned
            // 80 degrees against 2 N s); six halvings leave 0.2 %.
            if force * dt < 1.0 {
                let at_end = turned_law(force, turn, &end) * dt;
                let gap = (p[0] - at_end).norm() / at_end.norm();
                assert!(gap < 0.02, "{turn_deg} deg, {force} N: {gap}");
            }
        }
    }
}

/// A medium whose side force jumps with the sign of the link's sideways
/// motion (a flat facet's force as its motion crosses its plane): `push`
/// (N) against x and `side` (N) against the sign of the y motion.
fn switching_law(push: f64, side: f64, twist: &Vector6<f64>) -> Vector6<f64> {
    let y = if twist[1] > 0.0 {
        -side
    } else if twist[1] < 0.0 {
        side
    } else {
        0.0
    };
    Vector6::new(-push, y, 0.0, 0.0, 0.0, 0.0)
}

#[test]
fn a_law_that_switches_settles_between_its_branches() {
    // The 1 kg link sliding at 2 m/s with 0.3 m/s sideways over 1 ms;
    // the side force (1 kN, 1 N s a step) could stop the sideways motion
    // three times over. Without a fixed point the law at the end twist
    // swings between its branches; the exact step slides, ending with no
    // sideways motion (the side impulse -0.3 N s, between the branches).
    let (mobility, _, dt, _) = sliding();
    let free = Vector6::new(2.0, 0.3, 0.0, 0.0, 0.0, 0.0);
    let law = |t: &Vector6<f64>| switching_law(500.0, 1e3, t);
    let foot = [Foot {
        link: 0,
        law: law(&free),
        free,
    }];
    let side_after = |rounds: usize| {
        let p = solve(&mobility, &foot, dt, Rounds::Settle(rounds), &mut |_, t| {
            Some(law(t))
        })
        .unwrap();
        (free + mobility.response(0, &p))[1]
    };
    let once = side_after(0);
    let (six, thirty) = (side_after(6), side_after(30));
    eprintln!("sideways end speed: once {once}, 6 rounds {six}, 30 rounds {thirty}");
    // Taken once, the side force reverses the sideways motion (-0.7 m/s).
    assert!(once.abs() > 0.5, "{once}");
    // The moves halve at each reversal, a bisection of the side impulse
    // between the branches (2 N s apart): six rounds leave 0.037 m/s,
    // 30 rounds 3e-7 m/s. Moved half-way every round, 0.044 m/s and, never
    // settling, 0.033 m/s after 30 rounds: the bounds lie between the two
    // rules (0.04 at six rounds; 1e-5 at 30, 30 times what bisection
    // leaves).
    assert!(six.abs() < 0.04, "{six}");
    assert!(thirty.abs() < 1e-5, "{thirty}");
}
