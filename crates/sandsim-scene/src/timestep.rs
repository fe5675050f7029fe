//! The time-step check: the time scales of a world's granular dynamics, and
//! what they allow of its step.
//!
//! Three time scales, each from the built world (docs/numerics.md derives
//! them and gives the measurements behind the factors):
//!
//! - **The medium's stiffness** on a dynamic body or a robot:
//!   `tau = sqrt(m / (K A))`, with `K = alpha mu rho g (1 - U/Uc)` and `A`
//!   the largest projected area of its tracked facets among the vertical
//!   where it starts and its colliders' own three axes (a projection along
//!   `d` is `sum max(0, n . d) dA`), so that `K A` estimates the largest
//!   stiffness `dF/dz` the law gives the body wholly buried, in its start
//!   pose or turned onto a side (an estimate: a body may turn a larger
//!   projection down, at most half its area); for a robot `m` is its whole
//!   mass and `A` that of all its feet. A step longer than
//!   `tau` is refused: on the reference drops the final depth is off by up
//!   to 2.4 % at `tau`, 29 % at `1.5 tau` and 66 % at `2 tau`, the stability
//!   limit of an explicit step for that stiffness (`omega dt = 2`), past
//!   which only the hold keeps a body bounded.
//! - **The inertial drag** on a dynamic body at the speed it reaches the
//!   surface with (falling freely): `tau = m / (C rho A v)`. The drag is
//!   integrated exactly over a step at any `b v dt / m`, so a longer step is
//!   inaccurate, not unstable: a note only. (`A` is the same area, which
//!   bounds `b / (C rho)` from above for a descent along its direction.)
//! - **The gait**: the shortest phase of a robot's controller (stance or
//!   swing of a tripod, half a trot stride, a burrow's push or return).
//!   Fewer than ten steps to a phase cannot follow it: refused.
//!
//! Each time scale also gives a largest *sensible* step, past which a note
//! says that the answer depends on the step, and by how much on a reference
//! case.

use nalgebra::Vector3;
use sandsim_law::{Effect, FacetMesh};
use sandsim_rapier::GranularForces;
use sandsim_rapier::adapter::isometry_from_rapier;
use sandsim_urdf::gait::Gait;

use crate::error::SceneError;
use crate::exact::lowest_point;
use crate::model::Motion;
use crate::sim::Sim;

/// A step of more than this many `tau` of the medium's stiffness is
/// refused (see the module doc).
pub const STIFFNESS_LIMIT: f64 = 1.0;
/// Largest sensible step, in `tau` of the medium's stiffness: a flat
/// cylinder released at the surface and a sphere entering at the speed of
/// a 20 cm fall end within 0.4 % of their exact depths at a quarter of it
/// (docs/numerics.md).
pub const STIFFNESS_SENSIBLE: f64 = 0.25;
/// Largest sensible step, in `tau` of the inertial drag at entry: a sphere
/// entering at 100 m/s ends within 0.3 % of its exact depth at one.
pub const DRAG_SENSIBLE: f64 = 1.0;
/// Fewest steps to a gait's shortest phase: fewer are refused.
pub const PHASE_STEPS_MIN: f64 = 10.0;
/// Steps to a gait's shortest phase below which a note is given: the
/// shipped hexapod and quadruped walk within 2.5 % of their 1 ms distance
/// at a hundred.
pub const PHASE_STEPS_SENSIBLE: f64 = 100.0;

/// What sets a time scale.
#[derive(Clone, Debug, PartialEq)]
pub enum TimeScaleKind {
    /// The medium's stiffness on a body or robot.
    Stiffness {
        /// Mass, kg (a robot's whole mass).
        mass: f64,
        /// Largest projected area of the tracked facets (see the module
        /// doc), m^2 (a robot's: of all its feet).
        area: f64,
        /// Whether it is a robot's (its feet's area under its whole mass).
        robot: bool,
        /// `K A`, N/m.
        stiffness: f64,
    },
    /// The inertial drag at the speed the body reaches the surface with.
    Drag {
        /// Mass, kg.
        mass: f64,
        /// `b = C rho A`, kg/m.
        coefficient: f64,
        /// Speed at the surface, m/s.
        speed: f64,
    },
    /// The shortest phase of a robot's gait.
    Gait {
        /// Which phase, e.g. `stance` or `swing`.
        phase: &'static str,
    },
}

/// One time scale of a world's granular dynamics.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeScale {
    /// The scene field of the body or robot, e.g. `bodies[0]`, `robots[1]`.
    pub field: String,
    /// Its name in the scene.
    pub name: String,
    /// What sets it.
    pub kind: TimeScaleKind,
    /// The time scale, s.
    pub seconds: f64,
    /// The largest sensible step, s.
    pub sensible: f64,
    /// The largest accepted step, s (`None`: any step is accepted).
    pub limit: Option<f64>,
}

impl TimeScale {
    fn stiffness(
        field: String,
        name: &str,
        (mass, area, robot): (f64, f64, bool),
        k: f64,
    ) -> Option<TimeScale> {
        let stiffness = k * area;
        let seconds = (mass / stiffness).sqrt();
        (seconds.is_finite() && seconds > 0.0).then(|| TimeScale {
            field,
            name: name.to_string(),
            kind: TimeScaleKind::Stiffness {
                mass,
                area,
                robot,
                stiffness,
            },
            seconds,
            sensible: STIFFNESS_SENSIBLE * seconds,
            limit: Some(STIFFNESS_LIMIT * seconds),
        })
    }

    /// One line: what it is and what it allows.
    fn describe(&self) -> String {
        let what = match &self.kind {
            TimeScaleKind::Stiffness {
                mass,
                area,
                robot,
                stiffness,
            } => format!(
                "the sand's stiffness under it, sqrt(m/(K A)) = {} ({} kg on {:.3e} m^2 of {}projected area, K A = {:.3e} N/m)",
                ms(self.seconds),
                fig(*mass),
                area,
                if *robot { "its feet's " } else { "" },
                stiffness
            ),
            TimeScaleKind::Drag {
                mass,
                coefficient,
                speed,
            } => format!(
                "the inertial drag as it reaches the sand, m/(b v) = {} ({} kg, b = {:.3e} kg/m, v = {} m/s)",
                ms(self.seconds),
                fig(*mass),
                coefficient,
                fig(*speed)
            ),
            TimeScaleKind::Gait { phase } => {
                format!("its gait's {phase}, {}", ms(self.seconds))
            }
        };
        format!(
            "{} {}: {what}",
            self.field,
            sandsim_law::input::shown(&self.name)
        )
    }
}

/// The time scales of `sim`'s granular dynamics (see the module doc), in
/// scene order: bodies first, then robots.
pub fn time_scales(sim: &Sim) -> Vec<TimeScale> {
    let medium = sim.medium();
    let k = if medium.has(Effect::QuasiStatic) {
        medium.pressure_gradient()
    } else {
        0.0
    };
    let drag = if medium.has(Effect::InertialDrag) {
        medium.drag_density()
    } else {
        0.0
    };
    let g = sim.gravity().norm();
    let world = sim.world();
    let sand = sim.granular();
    let mut scales = Vec::new();
    for (i, b) in sim.bodies().iter().enumerate() {
        if b.motion == Motion::Kinematic {
            continue;
        }
        let Some(rb) = world.bodies.get(b.handle) else {
            continue;
        };
        let field = format!("bodies[{i}]");
        let mass = rb.mass() as f64;
        let area = projected_area(sand, &world.colliders, rb.colliders());
        if k > 0.0 {
            scales.extend(TimeScale::stiffness(
                field.clone(),
                &b.name,
                (mass, area, false),
                k,
            ));
        }
        let pose = isometry_from_rapier(rb.position());
        let height = (lowest_point(&b.facets, &pose) - medium.surface()).max(0.0);
        let speed = (b.initial_velocity.norm_squared() + 2.0 * g * height).sqrt();
        let coefficient = drag * area;
        let seconds = mass / (coefficient * speed);
        if coefficient > 0.0 && seconds.is_finite() && seconds > 0.0 {
            scales.push(TimeScale {
                field,
                name: b.name.clone(),
                kind: TimeScaleKind::Drag {
                    mass,
                    coefficient,
                    speed,
                },
                seconds,
                sensible: DRAG_SENSIBLE * seconds,
                limit: None,
            });
        }
    }
    for (i, r) in sim.robots().iter().enumerate() {
        let field = format!("robots[{i}]");
        let area: f64 = r
            .feet()
            .iter()
            .filter_map(|f| world.bodies.get(f.body))
            .map(|rb| projected_area(sand, &world.colliders, rb.colliders()))
            .sum();
        if k > 0.0 {
            let of = (r.mass(), area, true);
            scales.extend(TimeScale::stiffness(field.clone(), r.name(), of, k));
        }
        if let Some((phase, seconds)) = shortest_phase(r.gait()) {
            scales.push(TimeScale {
                field,
                name: r.name().to_string(),
                kind: TimeScaleKind::Gait { phase },
                seconds,
                sensible: seconds / PHASE_STEPS_SENSIBLE,
                limit: Some(seconds / PHASE_STEPS_MIN),
            });
        }
    }
    scales
}

/// The check of `sim`'s step `dt` (s) against its time scales: an error
/// naming `simulation.timestep` past a hard limit, else the notes (one line
/// each) for the time scales the step is not sensible for.
pub(crate) fn check(sim: &Sim, dt: f64) -> Result<Vec<String>, SceneError> {
    let scales = time_scales(sim);
    let sensible = scales
        .iter()
        .map(|s| s.sensible)
        .fold(f64::INFINITY, f64::min);
    if let Some(worst) = scales
        .iter()
        .filter_map(|s| Some((s, s.limit.filter(|&limit| dt > limit)?)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(s, _)| s)
    {
        // The tightest limit the step breaks: the one to name.
        let limit = worst.limit.unwrap_or(f64::INFINITY);
        let why = match worst.kind {
            TimeScaleKind::Gait { .. } => {
                format!("fewer than {PHASE_STEPS_MIN} steps to a phase cannot follow the gait")
            }
            _ => "a step longer than tau cannot resolve the sand's stiffness: the motion would mean nothing".to_string(),
        };
        return Err(SceneError::new(
            sim.file(),
            "simulation.timestep",
            format!(
                "{} is longer than the {} this world allows for {} ({why}); the largest sensible step is {}",
                ms(dt),
                ms(limit),
                worst.describe(),
                ms(sensible)
            ),
        ));
    }
    Ok(scales
        .iter()
        .filter(|s| dt > s.sensible)
        .map(|s| {
            format!(
                "simulation.timestep: {} is longer than the {} sensible for {}, so the answer depends on the step; the largest sensible step for this world is {}",
                ms(dt),
                ms(s.sensible),
                s.describe(),
                ms(sensible)
            )
        })
        .collect())
}

/// The largest projected area (m^2) of the tracked facets of each of
/// `colliders`, among the vertical where they are and their own axes,
/// summed over the colliders.
fn projected_area(
    sand: &GranularForces,
    colliders: &rapier3d::prelude::ColliderSet,
    handles: &[rapier3d::prelude::ColliderHandle],
) -> f64 {
    handles
        .iter()
        .filter_map(|&h| Some((colliders.get(h)?, sand.facets(h)?)))
        .map(|(c, facets)| {
            let rotation = isometry_from_rapier(c.position()).rotation;
            let down = rotation.inverse() * -Vector3::z();
            [down, Vector3::x(), Vector3::y(), Vector3::z()]
                .iter()
                .map(|d| projection(facets, d))
                .fold(0.0, f64::max)
        })
        .sum()
}

/// `sum max(0, n . d) dA` of `facets` for `d` in their frame: their area
/// projected along `d` (of a closed mesh, the same along `-d`).
fn projection(facets: &FacetMesh, down: &Vector3<f64>) -> f64 {
    (0..facets.len())
        .map(|f| {
            let [a, b, c] = facets.facet(f);
            let area = 0.5 * (b - a).cross(&(c - a)).norm();
            facets.normal(f).dot(down).max(0.0) * area
        })
        .sum()
}

/// The shortest phase of `gait` and its length, s (`None` for a gait
/// without phases: holding still, or joints at a constant velocity).
fn shortest_phase(gait: &Gait) -> Option<(&'static str, f64)> {
    let split = |t: f64, first: &'static str, f: f64, second: &'static str| {
        if f <= 0.5 {
            (first, f * t)
        } else if f < 1.0 {
            (second, (1.0 - f) * t)
        } else {
            (first, t)
        }
    };
    let phase = match gait {
        Gait::Hold {} => return None,
        Gait::Tripod { period, duty, .. } => split(*period, "stance", *duty, "swing"),
        Gait::Trot { period, .. } => ("half stride", period / 2.0),
        Gait::Burrow { period, push, .. } => split(*period, "push", *push, "return"),
        // Joints driven at a constant velocity: no phases to follow.
        Gait::Velocity { .. } => return None,
    };
    (phase.1.is_finite() && phase.1 > 0.0).then_some(phase)
}

/// `s` in ms, 3 significant figures.
fn ms(s: f64) -> String {
    format!("{} ms", fig(s * 1e3))
}

/// 3 significant figures, without trailing zeros.
fn fig(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (2 - x.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}
