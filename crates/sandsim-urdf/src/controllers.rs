//! Open-loop controllers: each step they turn the time into joint commands.
//!
//! - [`Gait::Hold`]: every joint holds its initial position (standing).
//! - [`Gait::Tripod`]: the RHex tripod gait of a hexapod with rotating
//!   C-shaped legs. Each leg turns continuously, following a Buehler clock:
//!   slowly through the stance sweep around its initial (downward) angle for
//!   the duty fraction of the period, fast around the rest of the turn
//!   otherwise; the two tripods are half a period apart.
//! - [`Gait::Trot`]: a quadruped trot. Diagonal leg pairs half a period
//!   apart; each hip swings sinusoidally, and the knee of a leg lifts it while
//!   its hip swings forward.
//! - [`Gait::Velocity`]: the given joints turn or slide at a constant
//!   velocity (the paper's probes lowered at constant speed).
//! - [`Gait::Burrow`]: a burrowing cycle. Each period the ram is pushed a
//!   stroke further than where the last push got it, then rests; in strong
//!   sand the push stalls at the effort limit and the stroke is not reached.
//!
//! Angles in rad, lengths in m, times in s. Commands are relative to the
//! joints' initial positions.

use std::f64::consts::TAU;

use rapier3d::prelude::PhysicsWorld;

use crate::actuators::{Actuators, Command};
use crate::gait::Gait;

/// A gait bound to a robot's actuators.
#[derive(Clone, Debug)]
pub struct Controller {
    /// The gait.
    pub gait: Gait,
    /// Until this time (s) every joint holds its initial position; the gait's
    /// clock starts then.
    pub start: f64,
    /// The joints' initial positions (rad or m).
    initial: Vec<f64>,
    /// Burrowing: the cycle under way, where its push started (m) and, once
    /// resting, where it rests (m).
    cycle: Option<(u64, f64, Option<f64>)>,
}

/// Angle (rad, unwrapped) of RHex's Buehler clock at phase `p` (in cycles)
/// and its rate (rad per cycle): stance from -sweep/2 to +sweep/2 over the
/// duty fraction, centred on phase 0, then the rest of the turn.
///
/// ```
/// use sandsim_urdf::controllers::buehler;
/// let (angle, _) = buehler(0.0, 1.0, 0.5);
/// assert_eq!(angle, 0.0);
/// let (turned, _) = buehler(1.0, 1.0, 0.5);
/// assert!((turned - std::f64::consts::TAU).abs() < 1e-12);
/// ```
pub fn buehler(p: f64, sweep: f64, duty: f64) -> (f64, f64) {
    // Shift so that each cycle starts at the beginning of stance.
    let q = p + duty / 2.0;
    let turns = q.floor();
    let f = q - turns;
    let (angle, rate) = if f < duty {
        (-sweep / 2.0 + sweep * f / duty, sweep / duty)
    } else {
        let swing = TAU - sweep;
        (
            sweep / 2.0 + swing * (f - duty) / (1.0 - duty),
            swing / (1.0 - duty),
        )
    };
    (turns * TAU + angle, rate)
}

impl Controller {
    /// Binds `gait` to the robot whose joints are now at their initial
    /// positions.
    pub fn new(gait: Gait, actuators: &Actuators, world: &PhysicsWorld) -> Controller {
        let initial = (0..actuators.drives.len())
            .map(|i| actuators.state(world, i).position)
            .collect();
        Controller {
            gait,
            start: 0.0,
            initial,
            cycle: None,
        }
    }

    /// Sets the commands for the step that starts at time `t` (s).
    pub fn update(&mut self, t: f64, actuators: &mut Actuators, world: &PhysicsWorld) {
        let standing = t < self.start;
        let t = t - self.start;
        let hold = |actuators: &mut Actuators, i: usize, position: f64, velocity: f64| {
            if let Some(d) = actuators.drives.get_mut(i) {
                d.command = Command::Position { position, velocity };
            }
        };
        match &self.gait {
            _ if standing => {
                for (i, &q0) in self.initial.iter().enumerate() {
                    hold(actuators, i, q0, 0.0);
                }
            }
            Gait::Hold {} => {
                for (i, &q0) in self.initial.iter().enumerate() {
                    hold(actuators, i, q0, 0.0);
                }
            }
            Gait::Tripod {
                period,
                stance_sweep,
                duty,
                tripod_a,
                tripod_b,
                direction,
            } => {
                // The first tripod starts in mid-stance; the second, half a
                // period on, is reached within the joints' velocity limit.
                for (legs, offset) in [(tripod_a, 0.0), (tripod_b, 0.5)] {
                    let (angle, rate) = buehler(t / period + offset, *stance_sweep, *duty);
                    for &i in legs {
                        let q0 = self.initial.get(i).copied().unwrap_or(0.0);
                        hold(
                            actuators,
                            i,
                            q0 + direction * angle,
                            direction * rate / period,
                        );
                    }
                }
            }
            Gait::Trot {
                period,
                hip_amplitude,
                knee_lift,
                pair_a,
                pair_b,
            } => {
                let w = TAU / period;
                for (pair, offset) in [(pair_a, 0.0), (pair_b, 0.5 * TAU)] {
                    let phase = w * t + offset;
                    let hip = hip_amplitude * phase.sin();
                    let hip_rate = hip_amplitude * w * phase.cos();
                    // Swing while the hip moves forward (cos < 0): lift the knee.
                    let lift = (-phase.cos()).max(0.0);
                    let knee = knee_lift * lift;
                    let knee_rate = if lift > 0.0 {
                        knee_lift * w * phase.sin()
                    } else {
                        0.0
                    };
                    for &(h, k) in pair {
                        let (h0, k0) = (
                            self.initial.get(h).copied().unwrap_or(0.0),
                            self.initial.get(k).copied().unwrap_or(0.0),
                        );
                        hold(actuators, h, h0 + hip, hip_rate);
                        hold(actuators, k, k0 + knee, knee_rate);
                    }
                }
            }
            Gait::Velocity { joints, velocity } => {
                for &i in joints {
                    if let Some(d) = actuators.drives.get_mut(i) {
                        d.command = Command::Velocity(*velocity);
                    }
                }
            }
            Gait::Burrow {
                ram,
                stroke,
                period,
                push,
            } => {
                let cycle = (t / period).floor().max(0.0) as u64;
                let now = actuators.state(world, *ram).position;
                let (start, rest) = match self.cycle {
                    Some((c, start, rest)) if c == cycle => (start, rest),
                    _ => (now, None),
                };
                let f = (t / period - cycle as f64) / push;
                let rest = if f < 1.0 {
                    hold(
                        actuators,
                        *ram,
                        start + stroke * f,
                        stroke / (push * period),
                    );
                    None
                } else {
                    // Rest: hold where the push got to, pushing no further.
                    let at = rest.unwrap_or(now);
                    hold(actuators, *ram, at, 0.0);
                    Some(at)
                };
                self.cycle = Some((cycle, start, rest));
            }
        }
    }
}
