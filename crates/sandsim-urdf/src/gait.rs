//! The built-in gaits, as scene files write them (`[robots.controller]`,
//! `type = "tripod"` and so on) and as the controllers run them.
//!
//! Angles are stored in rad; the scene file gives them in degrees (keys
//! ending in `_deg`). Every parameter but the joints has a default.

use serde::{Deserialize, Deserializer};

/// A built-in open-loop controller, with the joints it moves: `J` names a
/// joint, by default an index into [`Actuators::drives`](crate::actuators::Actuators::drives)
/// (a scene names them by URDF joint name, `Gait<String>`, and
/// [`Gait::map_joints`] turns one into the other).
///
/// ```
/// use sandsim_urdf::gait::Gait;
/// let gait: Gait<String> = toml::from_str(
///     "type = \"tripod\"\ntripod_a = [\"a\"]\ntripod_b = [\"b\"]\nstance_sweep_deg = 90.0",
/// ).unwrap();
/// match gait {
///     Gait::Tripod { stance_sweep, period, .. } => {
///         assert_eq!(stance_sweep, 90f64.to_radians());
///         assert_eq!(period, 1.0); // the default, s
///     }
///     _ => unreachable!(),
/// }
/// ```
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(
    tag = "type",
    rename_all = "snake_case",
    deny_unknown_fields,
    bound(deserialize = "J: Deserialize<'de>")
)]
pub enum Gait<J = usize> {
    /// Every joint holds its initial position. (A struct variant, so that
    /// keys of other gaits given with `type = "hold"` are refused.)
    Hold {},
    /// RHex tripod gait.
    Tripod {
        /// Period of one leg turn, s (default 1).
        #[serde(default = "one_second")]
        period: f64,
        /// Angle swept during stance, rad (centred on the initial angle;
        /// scene key `stance_sweep_deg`, default 60 degrees).
        #[serde(
            rename = "stance_sweep_deg",
            deserialize_with = "degrees",
            default = "sweep_60"
        )]
        stance_sweep: f64,
        /// Fraction of the period spent in stance, in (0, 1) (default 0.5).
        #[serde(default = "half")]
        duty: f64,
        /// The legs of the first tripod.
        tripod_a: Vec<J>,
        /// The legs of the second tripod, half a period later.
        tripod_b: Vec<J>,
        /// +1 or -1: the sense of rotation that drives the robot forward (default 1).
        #[serde(default = "plus_one")]
        direction: f64,
    },
    /// Quadruped trot.
    Trot {
        /// Period of a stride, s (default 0.5).
        #[serde(default = "half")]
        period: f64,
        /// Hip swing amplitude, rad (scene key `hip_amplitude_deg`, default 20 degrees).
        #[serde(
            rename = "hip_amplitude_deg",
            deserialize_with = "degrees",
            default = "hip_20"
        )]
        hip_amplitude: f64,
        /// Knee flexion at the top of the swing, rad (scene key
        /// `knee_lift_deg`, default 40 degrees).
        #[serde(
            rename = "knee_lift_deg",
            deserialize_with = "degrees",
            default = "knee_40"
        )]
        knee_lift: f64,
        /// Hip and knee joints of the first diagonal pair: `(hip, knee)`.
        pair_a: Vec<(J, J)>,
        /// Of the second pair, half a period later.
        pair_b: Vec<(J, J)>,
    },
    /// The given joints at a constant velocity.
    Velocity {
        /// The joints.
        joints: Vec<J>,
        /// Their velocity, rad/s (revolute, continuous) or m/s (prismatic).
        velocity: f64,
    },
    /// Burrowing cycle of a ram.
    Burrow {
        /// The ram (a prismatic joint whose positive direction digs).
        ram: J,
        /// How far each push asks to go beyond where the last one got, m (default 0.05).
        #[serde(default = "stroke_5cm")]
        stroke: f64,
        /// Period of a cycle, s (default 1).
        #[serde(default = "one_second")]
        period: f64,
        /// Fraction of the period spent pushing, in (0, 1] (default 0.5).
        #[serde(default = "half")]
        push: f64,
    },
}

fn one_second() -> f64 {
    1.0
}
fn half() -> f64 {
    0.5
}
fn plus_one() -> f64 {
    1.0
}
fn stroke_5cm() -> f64 {
    0.05
}
fn sweep_60() -> f64 {
    60f64.to_radians()
}
fn hip_20() -> f64 {
    20f64.to_radians()
}
fn knee_40() -> f64 {
    40f64.to_radians()
}

/// An angle given in degrees, stored in rad.
fn degrees<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    f64::deserialize(d).map(f64::to_radians)
}

/// A parameter of a gait out of its range: the scene key and what is wrong.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct GaitError {
    /// The scene key at fault, e.g. `duty` or `joints`.
    pub field: &'static str,
    /// What is wrong, one line.
    pub message: String,
}

/// `v` within `[min, max]` (in the units the scene file uses).
fn within(field: &'static str, v: f64, min: f64, max: f64) -> Result<(), GaitError> {
    if v.is_finite() && (min..=max).contains(&v) {
        return Ok(());
    }
    Err(GaitError {
        field,
        message: format!("must be a finite number within [{min}, {max}], got {v}"),
    })
}

/// An angle stored in rad within `[min, max]` degrees.
fn within_degrees(field: &'static str, rad: f64, min: f64, max: f64) -> Result<(), GaitError> {
    if rad.is_finite() && rad >= min.to_radians() && rad <= max.to_radians() {
        return Ok(());
    }
    // Printed to 12 significant digits: the degrees as written, not their
    // round trip through radians.
    let deg = format!("{:.12e}", rad.to_degrees())
        .parse::<f64>()
        .unwrap_or(f64::NAN);
    Err(GaitError {
        field,
        message: format!("must be a finite number within [{min}, {max}], got {deg}"),
    })
}

/// A fraction strictly inside (0, 1), or in (0, 1] if `closed`.
fn fraction(field: &'static str, v: f64, closed: bool) -> Result<(), GaitError> {
    within(field, v, 0.0, 1.0)?;
    if v <= 0.0 || (!closed && v >= 1.0) {
        return Err(GaitError {
            field,
            message: format!("must lie strictly between 0 and 1, got {v}"),
        });
    }
    Ok(())
}

impl<J> Gait<J> {
    /// Checks every parameter against its range (periods from 1 ms to 1e6 s,
    /// fractions in (0, 1), angles and lengths in physical bounds); the
    /// joints are checked when the gait is bound to a robot.
    pub fn check(&self) -> Result<(), GaitError> {
        let period = |p: f64| within("period", p, 1e-3, 1e6);
        match self {
            Gait::Hold {} => Ok(()),
            Gait::Tripod {
                period: p,
                stance_sweep,
                duty,
                direction,
                ..
            } => {
                if *direction != 1.0 && *direction != -1.0 {
                    return Err(GaitError {
                        field: "direction",
                        message: format!("must be 1 or -1, got {direction}"),
                    });
                }
                within_degrees("stance_sweep_deg", *stance_sweep, 1.0, 359.0)?;
                period(*p)?;
                fraction("duty", *duty, false)
            }
            Gait::Trot {
                period: p,
                hip_amplitude,
                knee_lift,
                ..
            } => {
                period(*p)?;
                within_degrees("hip_amplitude_deg", *hip_amplitude, 0.0, 90.0)?;
                within_degrees("knee_lift_deg", *knee_lift, -120.0, 120.0)
            }
            Gait::Burrow {
                stroke,
                period: p,
                push,
                ..
            } => {
                within("stroke", *stroke, 1e-6, 1e3)?;
                period(*p)?;
                fraction("push", *push, true)
            }
            Gait::Velocity { joints, velocity } => {
                if joints.is_empty() {
                    return Err(GaitError {
                        field: "joints",
                        message: "must name at least one joint".into(),
                    });
                }
                within("velocity", *velocity, -1e4, 1e4)
            }
        }
    }

    /// The gait's period, s: a leg turn, a stride or a burrowing cycle
    /// (`None` for `hold` and `velocity`, which do not repeat).
    pub fn period(&self) -> Option<f64> {
        match self {
            Gait::Tripod { period, .. }
            | Gait::Trot { period, .. }
            | Gait::Burrow { period, .. } => Some(*period),
            Gait::Hold {} | Gait::Velocity { .. } => None,
        }
    }

    /// The same gait with every joint turned by `f`, which is given the
    /// joint's scene key (e.g. `tripod_a[2]`, `pair_b[0][1]`, `ram`) and the
    /// joint; the first error stops it.
    pub fn map_joints<K, E>(
        &self,
        mut f: impl FnMut(&str, &J) -> Result<K, E>,
    ) -> Result<Gait<K>, E> {
        let mut all = |key: &str, v: &[J]| {
            v.iter()
                .enumerate()
                .map(|(i, j)| f(&format!("{key}[{i}]"), j))
                .collect::<Result<Vec<K>, E>>()
        };
        Ok(match self {
            Gait::Hold {} => Gait::Hold {},
            Gait::Tripod {
                period,
                stance_sweep,
                duty,
                tripod_a,
                tripod_b,
                direction,
            } => Gait::Tripod {
                period: *period,
                stance_sweep: *stance_sweep,
                duty: *duty,
                tripod_a: all("tripod_a", tripod_a)?,
                tripod_b: all("tripod_b", tripod_b)?,
                direction: *direction,
            },
            Gait::Trot {
                period,
                hip_amplitude,
                knee_lift,
                pair_a,
                pair_b,
            } => {
                let mut pairs = |key: &str, v: &[(J, J)]| {
                    v.iter()
                        .enumerate()
                        .map(|(i, (h, k))| {
                            Ok((
                                f(&format!("{key}[{i}][0]"), h)?,
                                f(&format!("{key}[{i}][1]"), k)?,
                            ))
                        })
                        .collect::<Result<Vec<_>, E>>()
                };
                Gait::Trot {
                    period: *period,
                    hip_amplitude: *hip_amplitude,
                    knee_lift: *knee_lift,
                    pair_a: pairs("pair_a", pair_a)?,
                    pair_b: pairs("pair_b", pair_b)?,
                }
            }
            Gait::Velocity { joints, velocity } => Gait::Velocity {
                joints: all("joints", joints)?,
                velocity: *velocity,
            },
            Gait::Burrow {
                ram,
                stroke,
                period,
                push,
            } => Gait::Burrow {
                ram: f("ram", ram)?,
                stroke: *stroke,
                period: *period,
                push: *push,
            },
        })
    }
}
