//! Joint actuators: per-joint PD position or velocity control (rapier's
//! implicit joint motors) within the URDF's effort and velocity limits, and
//! effort commands.
//!
//! A position command `(q_ref, v_ref)` drives the joint with the force
//! `stiffness (q_ref - q) + damping (v_ref - v)`, integrated implicitly by
//! rapier's solver (stable for any gains) and clamped to the joint's effort
//! limit. The reference itself never moves faster than the joint's velocity
//! limit: a far target is approached at that speed. A velocity command is the
//! same with the reference following the velocity. Angles are unwrapped: a
//! continuous joint driven at constant speed has a position that grows without
//! bound, as its reference does.
//!
//! Units: revolute and continuous joints in rad, rad/s, N m, N m/rad and
//! N m s/rad; prismatic joints in m, m/s, N, N/m and N s/m.

use rapier3d::prelude::{JointAxis, MotorModel, PhysicsWorld};

use crate::joints;
use crate::urdf_rs::JointType;
use crate::{JointHandle, RobotDescription, RobotHandles};

/// Gains of a PD joint servo (a scene's `gains = { stiffness, damping }`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    /// Stiffness: N m/rad (revolute) or N/m (prismatic).
    pub stiffness: f64,
    /// Damping: N m s/rad (revolute) or N s/m (prismatic).
    pub damping: f64,
}

/// What a joint is asked to do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Command {
    /// Follow a position (rad or m) with a feed-forward velocity (rad/s or m/s).
    Position {
        /// Target position.
        position: f64,
        /// Target velocity (the position's rate of change), 0 to hold.
        velocity: f64,
    },
    /// Turn or slide at a velocity (rad/s or m/s).
    Velocity(f64),
    /// Apply an effort (N m or N), clamped to the effort limit; the joint
    /// speeds up to at most its velocity limit.
    Effort(f64),
    /// No actuation: the joint moves freely.
    Free,
}

/// One actuated joint.
#[derive(Clone, Debug)]
pub struct Drive {
    /// URDF joint name.
    pub name: String,
    /// Whether the joint slides (prismatic, m) rather than turns (rad).
    pub linear: bool,
    /// The rapier joint.
    pub handle: JointHandle,
    /// Effort limit from the URDF (N m or N); infinite where the URDF gives none.
    pub effort_limit: f64,
    /// Velocity limit from the URDF (rad/s or m/s); infinite where none is given.
    pub velocity_limit: f64,
    /// Servo gains.
    pub gains: Gains,
    /// The current command.
    pub command: Command,
    /// The rate-limited reference the servo follows (position, velocity).
    reference: Option<(f64, f64)>,
    /// The position at the last [`Actuators::apply`] (rad or m): an impulse
    /// joint's angle is unwrapped against it.
    last_position: f64,
}

impl Command {
    /// Whether every number of the command is finite.
    pub fn is_finite(&self) -> bool {
        match *self {
            Command::Position { position, velocity } => {
                position.is_finite() && velocity.is_finite()
            }
            Command::Velocity(v) | Command::Effort(v) => v.is_finite(),
            Command::Free => true,
        }
    }
}

impl Drive {
    fn axis(&self) -> JointAxis {
        if self.linear {
            JointAxis::LinX
        } else {
            JointAxis::AngX
        }
    }
}

/// The actuated joints of a robot (revolute, continuous and prismatic).
#[derive(Clone, Debug)]
pub struct Actuators {
    /// One per actuated joint, in URDF joint order.
    pub drives: Vec<Drive>,
    refused: usize,
}

/// Damping of the saturated servo that applies an effort command (N m s/rad
/// or N s/m): it holds the effort exactly until the joint is within
/// `effort / EFFORT_DAMPING` of its velocity limit.
const EFFORT_DAMPING: f64 = 1e6;
/// The speed an effort-driven joint without a velocity limit is pushed
/// towards (rad/s or m/s): never reached in practice.
const EFFORT_SPEED: f64 = 1e3;

/// How fast a servo's damping brings its joint to the reference's speed
/// ([`Actuators::settling`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Settling {
    /// URDF joint name.
    pub joint: String,
    /// Whether the joint slides (units in m) rather than turns (rad).
    pub linear: bool,
    /// The joint coordinate's apparent inertia, every other coordinate free
    /// (its armature included): kg m^2, or kg for a slide.
    pub inertia: f64,
    /// The servo's damping gain: N m s/rad, or N s/m.
    pub damping: f64,
}

impl Settling {
    /// `inertia / damping`, s: the time constant of the servo's fast mode.
    pub fn time(&self) -> f64 {
        self.inertia / self.damping
    }
}

/// Position (rad or m) and velocity (rad/s or m/s) of a joint.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointState {
    /// Position, unwrapped for turning joints.
    pub position: f64,
    /// Velocity.
    pub velocity: f64,
}

impl Actuators {
    /// The actuated joints of an inserted robot, each with `gains` and holding
    /// its initial position. The URDF's `limit effort` and `limit velocity`
    /// bound the servo (a missing or zero limit means none).
    pub fn new(robot: &RobotDescription, handles: &RobotHandles, gains: Gains) -> Actuators {
        let mut drives = Vec::new();
        for (joint, handle) in robot.robot.joints.iter().zip(&handles.joints) {
            let Some(handle) = *handle else { continue };
            let linear = match joint.joint_type {
                JointType::Revolute | JointType::Continuous => false,
                JointType::Prismatic => true,
                _ => continue,
            };
            let limit = |x: f64| if x > 0.0 { x } else { f64::INFINITY };
            drives.push(Drive {
                name: joint.name.clone(),
                linear,
                handle,
                effort_limit: limit(joint.limit.effort),
                velocity_limit: limit(joint.limit.velocity),
                gains,
                command: Command::Position {
                    position: 0.0,
                    velocity: 0.0,
                },
                reference: None,
                last_position: 0.0,
            });
        }
        Actuators { drives, refused: 0 }
    }

    /// The index of the joint named `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.drives.iter().position(|d| d.name == name)
    }

    /// Position and velocity of drive `i` now.
    pub fn state(&self, world: &PhysicsWorld, i: usize) -> JointState {
        let d = &self.drives[i];
        let Some((position, velocity)) = joints::read(world, d.handle, d.linear) else {
            return JointState::default();
        };
        let position = match d.handle {
            // Within a step a joint turns by far less than half a turn.
            JointHandle::Impulse(_) if !d.linear => {
                d.last_position + joints::wrapped(position - d.last_position)
            }
            _ => position,
        };
        JointState { position, velocity }
    }

    /// Gives drive `i` an armature: the inertia of its motor's rotor as the
    /// joint feels it through the gearbox (`N^2` times the rotor's own for a
    /// reduction `N`), kg m^2 for a turning joint, kg for a slide; added to
    /// the joint's diagonal of the multibody's mass matrix (rapier's
    /// `Multibody::armature`, MuJoCo's `armature`). URDF has no such field:
    /// without it a servo drives its link's own inertia alone, which for a
    /// light link can be far below the motor's. Returns false if the value
    /// is not finite and non-negative or the joint is not a multibody link
    /// (impulse joints have none); nothing is changed then.
    ///
    /// It takes effect from the next step (rapier rebuilds the multibody's
    /// mass matrix every step).
    pub fn set_armature(&self, world: &mut PhysicsWorld, i: usize, armature: f64) -> bool {
        let Some(d) = self.drives.get(i) else {
            return false;
        };
        armature.is_finite() && armature >= 0.0 && joints::set_armature(world, d.handle, armature)
    }

    /// Per drive of a multibody whose servo damps: how fast the damping
    /// settles the joint, `I / c` (s), `I` the joint coordinate's apparent
    /// inertia with every other coordinate free (`1 / (M^-1)_ii` at the
    /// current pose, armature included) and `c` the damping gain. A time step
    /// longer than this cannot follow the servo's fast mode: rapier's
    /// implicit motor stays stable but what the robot does then depends on
    /// the step (a light shank on a stiffly damped knee). The world is not
    /// changed (the mass matrices are assembled on copies).
    pub fn settling(&self, world: &PhysicsWorld) -> Vec<Settling> {
        let damped: Vec<&Drive> = self
            .drives
            .iter()
            .filter(|d| d.gains.damping > 0.0)
            .collect();
        let handles: Vec<JointHandle> = damped.iter().map(|d| d.handle).collect();
        damped
            .iter()
            .zip(joints::apparent_inertias(world, &handles))
            .filter_map(|(d, inertia)| {
                Some(Settling {
                    joint: d.name.clone(),
                    linear: d.linear,
                    inertia: inertia?,
                    damping: d.gains.damping,
                })
            })
            .collect()
    }

    /// Holds every joint where it is now (the initial pose).
    pub fn hold_current(&mut self, world: &PhysicsWorld) {
        for i in 0..self.drives.len() {
            let position = self.state(world, i).position;
            self.drives[i].command = Command::Position {
                position,
                velocity: 0.0,
            };
            self.drives[i].reference = None;
        }
    }

    /// Hands every command to rapier's joint motors for the next step of
    /// `dt` seconds (s). Everything goes through the motors, none through
    /// user forces. Call it every step, before the granular plugin's
    /// `apply_with_multibodies` (which predicts a coupled robot's motion with
    /// the servos' targets of the step; an impulse joint's angle is unwrapped
    /// against its position here, so it must not turn half a turn between
    /// calls). A
    /// command with a non-finite number is refused: the joint holds where it
    /// is (and [`Actuators::refused`] counts it); `dt` must be positive.
    pub fn apply(&mut self, world: &mut PhysicsWorld, dt: f64) {
        if !(dt.is_finite() && dt > 0.0) {
            return;
        }
        for i in 0..self.drives.len() {
            let state = self.state(world, i);
            let d = &mut self.drives[i];
            d.last_position = state.position;
            if !d.command.is_finite() {
                self.refused += 1;
                d.command = Command::Position {
                    position: state.position,
                    velocity: 0.0,
                };
                d.reference = None;
            }
            let vmax = d.velocity_limit;
            let limit = if d.effort_limit.is_finite() {
                d.effort_limit as f32
            } else {
                f32::MAX
            };
            // (reference position, reference velocity, gains, force bound).
            let (position, velocity, gains, max_force) = match d.command {
                Command::Position { position, velocity } => {
                    // The reference moves towards the target no faster than
                    // the velocity limit. Its feed-forward velocity stays the
                    // commanded one: a reference returning to a stalled joint
                    // must not drag it along.
                    let (last, _) = d.reference.unwrap_or((state.position, 0.0));
                    let step = (position - last).clamp(-vmax * dt, vmax * dt);
                    (last + step, velocity.clamp(-vmax, vmax), d.gains, limit)
                }
                Command::Velocity(v) => {
                    let v = v.clamp(-vmax, vmax);
                    let (last, _) = d.reference.unwrap_or((state.position, 0.0));
                    (last + v * dt, v, d.gains, limit)
                }
                Command::Effort(e) => {
                    // A saturated velocity servo: it pushes with exactly
                    // |e| (within the effort limit) towards the velocity
                    // limit, which it cannot exceed.
                    let e = e.clamp(-d.effort_limit, d.effort_limit);
                    let towards = if vmax.is_finite() { vmax } else { EFFORT_SPEED };
                    let gains = Gains {
                        stiffness: 0.0,
                        damping: EFFORT_DAMPING,
                    };
                    (state.position, towards.copysign(e), gains, e.abs() as f32)
                }
                Command::Free => (state.position, 0.0, d.gains, 0.0),
            };
            d.reference = match d.command {
                Command::Position { .. } | Command::Velocity(_) => Some((position, velocity)),
                _ => None,
            };
            // A servo without gains exerts nothing (rapier would lock it).
            let max_force = if gains.stiffness == 0.0 && gains.damping == 0.0 {
                0.0
            } else {
                max_force
            };
            let axis = d.axis();
            // rapier's impulse joint takes the shorter way to an angle
            // within a turn of its own, which lies in (-pi, pi].
            let position = match d.handle {
                JointHandle::Impulse(_) if !d.linear => joints::wrapped(position),
                _ => position,
            };
            let (position, velocity) = (position as f32, velocity as f32);
            let (stiffness, damping) = (gains.stiffness as f32, gains.damping as f32);
            let mut changed = false;
            let body = joints::edit(world, d.handle, |joint| {
                let motor = &joint.motors[axis as usize];
                changed = motor.target_pos != position
                    || motor.target_vel != velocity
                    || motor.stiffness != stiffness
                    || motor.damping != damping
                    || motor.max_force != max_force
                    || motor.model != MotorModel::ForceBased;
                joint
                    .set_motor_model(axis, MotorModel::ForceBased)
                    .set_motor(axis, position, velocity, stiffness, damping)
                    .set_motor_max_force(axis, max_force);
            });
            let Some(body) = body else { continue };
            // rapier lets a robot at rest for 0.5 s fall asleep, and a new
            // motor target does not wake it: a gait starting later would
            // never move it. A changed servo wakes its robot (one that
            // holds a fixed target may sleep).
            if changed {
                world.wake_up(body, true);
            }
        }
    }

    /// Commands refused so far for a non-finite number.
    pub fn refused(&self) -> usize {
        self.refused
    }

    /// The effort each drive exerted over the last step (N m or N): an
    /// estimate, the servo law at the end-of-step state, `stiffness
    /// ((q_ref + v_ref dt) - q) + damping (v_ref - v)` (what rapier's
    /// implicit motor solves for), clamped to the effort limit; effort
    /// commands as given (within the limit); zero for free joints.
    pub fn efforts(&self, world: &PhysicsWorld, dt: f64) -> Vec<f64> {
        (0..self.drives.len())
            .map(|i| {
                let d = &self.drives[i];
                match (d.command, d.reference) {
                    (Command::Effort(e), _) => e.clamp(-d.effort_limit, d.effort_limit),
                    (Command::Free, _) | (_, None) => 0.0,
                    (_, Some((position, velocity))) => {
                        let s = self.state(world, i);
                        (d.gains.stiffness * (position + velocity * dt - s.position)
                            + d.gains.damping * (velocity - s.velocity))
                            .clamp(-d.effort_limit, d.effort_limit)
                    }
                }
            })
            .collect()
    }
}
