//! The rounds of a law that is not a law of maximum dissipation (RFT): each
//! foot's law moved towards the law at the twist it ends the step with,
//! until the two agree.
//!
//! The hull of `hull` rests on the normal law's structure: its wrench at a
//! twist is, among all the wrenches it gives at any twist, the one that
//! dissipates most along that twist. The least-energy point of the hull is
//! then the law at the end twist. RFT's fit lacks that structure (docs/rft.md:
//! 997 of 10 176 pairs on a grid violate it): there the hull picks a
//! combination of wrenches found at other twists that dissipates more than
//! the law at the twist the foot ends with, so the sand is too stiff by a
//! first-order amount (the quadruped's distance +9.7 % and its sinkage -9.2 %
//! at 1 ms, each halving with the step). Here the rounds look instead for
//! the law's fixed point: the impulse `p = lambda law(u_end(p)) dt`.

use nalgebra::Vector6;

/// How the solve asks each foot's law again within the step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Rounds {
    /// Up to this many rounds, each adding the law at a foot's end twist to
    /// its hull (a law of maximum dissipation: the normal law).
    Hull(usize),
    /// Up to this many rounds, each moving every foot's law
    /// [`RELAX`] of the way to the law at its end twist, stopping once the
    /// law at every foot's end twist is within [`SETTLED`] of the law it
    /// has (RFT).
    Settle(usize),
}

impl Rounds {
    /// The rounds at most.
    pub fn count(self) -> usize {
        match self {
            Rounds::Hull(n) | Rounds::Settle(n) => n,
        }
    }
}

/// The fraction of the way to the law at the end twist that a round moves a
/// foot's law. Moved far, a foot that the law nearly stops swings between
/// two directions from round to round and the fixed point is not found:
/// with three rounds the quadruped's sinkage at 1 ms is 24 % off its
/// 1/16 ms value moved the whole way (1), the hexapod's 15 % at 0.7; at one
/// half and six rounds 1.2 % and 0.5 % (docs/rft.md).
pub(crate) const RELAX: f64 = 0.5;

/// A round's laws are settled once, for every foot, the law at its end
/// twist differs from the law it has by at most this fraction of that
/// law's largest component (force and torque alike, N and N m: a robot
/// foot's force is the larger). Measured on the quadruped world: 1e-2 moves its
/// distance at 1/16 ms by 0.5 %, 1e-3 by under 0.1 % against rounds that
/// never stop (docs/rft.md).
pub(crate) const SETTLED: f64 = 1e-3;

/// One settling round over the feet's `laws`: each foot for which
/// `law_at_end(f)` gives the law at the twist it ends the step with (a foot
/// not held that still moves) has its law moved [`RELAX`] of the way to it.
/// Returns whether any foot's law at its end twist was more than
/// [`SETTLED`] from its law (the last round's move is then not swept when
/// none was: it changes nothing that is used).
pub(crate) fn relax(
    laws: &mut [Vector6<f64>],
    mut law_at_end: impl FnMut(usize) -> Option<Vector6<f64>>,
) -> bool {
    let mut moved = false;
    for (f, current) in laws.iter_mut().enumerate() {
        let Some(law) = law_at_end(f).filter(|l| l.iter().all(|x| x.is_finite())) else {
            continue;
        };
        if (law - *current).amax() > SETTLED * current.amax() {
            moved = true;
        }
        *current = *current * (1.0 - RELAX) + law * RELAX;
    }
    moved
}
