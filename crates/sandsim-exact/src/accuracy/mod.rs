//! What a resolution buys: exact granular forces on the true shapes that
//! sandsim generates, and the cheapest facet edge length that meets a force
//! tolerance.
//!
//! # Exact forces
//! [`ExactShape::exact_force`] integrates the quasi-static normal law
//! `dF = K z (-n) dA` (K = [`Medium::pressure_gradient`], N/m^3) over the
//! leading, submerged part of the *true* surface, not of a triangulation:
//! - sphere and cone, descending vertically: the closed forms of
//!   [`analytic`];
//! - cylinder, any orientation, any translation: the caps in closed form
//!   (circular-segment moments), the lateral surface analytically along the
//!   axis and by Gauss-Legendre quadrature around it, split at every angle
//!   where the integrand is not smooth (the leading line, and where the
//!   waterline reaches a rim), which makes it exact to rounding;
//! - cuboid, any orientation, any translation: each leading face clipped at
//!   the surface exactly (a polygon; the depth is linear on it).
//!
//! # Choosing a resolution for a tolerance
//! [`resolution_for`] walks a ladder of facet edge lengths `size/n`
//! (`n = 1, 2, 3, 4, 5, 6, 8, ...`, about 19 % finer per rung; `size` is the
//! radius, or a box's longest edge) from coarse to fine, and returns the first
//! (the one with the fewest facets, so the cheapest: a kernel evaluation costs
//! in proportion to its facets) whose force error is at most
//! [`TOLERANCE_MARGIN`] times the tolerance in every check state of
//! [`check_states`]: 32 depths of the lowest point from 0.1 `size` to 1.5
//! times the shape's height, upright and (except the cone, whose closed form is
//! for an upright cone) in two tilts, descending vertically and (cylinder,
//! box) in two oblique directions. The error of a state is `|F_facets - F_exact| / |F_exact|`.
//! A box is exact at any resolution (its faces are flat), so it gets the
//! coarsest mesh; a mesh file is used as written (its facets are the shape).
//!
//! ```
//! use sandsim_exact::accuracy::{resolution_for, ExactShape};
//! let sphere = ExactShape::Sphere { radius: 0.0254 };
//! let choice = resolution_for(&sphere, 1e-2).unwrap();
//! assert!(choice.worst_error <= 1e-2);
//! println!("{} facets, edge {} m", choice.facets, choice.edge_length);
//! ```

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use sandsim_law::mesh::MAX_GENERATED_TRIANGLES;
use sandsim_law::{BodyState, FacetMesh, Medium, MeshError, TriMesh, evaluate};

use crate::analytic::{self, Intruder};

mod true_shapes;
use true_shapes::{cuboid_force, cylinder_force};

/// A shape whose granular force sandsim knows exactly, in the body frames of
/// the scene format (centred on the origin, axis along z, a cone's apex down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ExactShape {
    /// Sphere, radius in m.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// Flat-ended cylinder along z, m.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Height, m.
        height: f64,
    },
    /// Cone along z, apex down at `-height/2`, m.
    Cone {
        /// Base radius, m.
        radius: f64,
        /// Height, m.
        height: f64,
    },
    /// Box with full edge lengths `size`, m.
    Cuboid {
        /// Edge lengths along x, y, z, m.
        size: Vector3<f64>,
    },
}

/// Why an exact force or a resolution could not be given.
#[derive(Debug, thiserror::Error)]
pub enum AccuracyError {
    /// The state is outside what the exact integral covers.
    #[error("no exact force for the {shape} in this state: {why}")]
    Unsupported {
        /// Which shape.
        shape: &'static str,
        /// What is missing.
        why: &'static str,
    },
    /// The tolerance is not a number in (0, 1).
    #[error("tolerance must be a number in (0, 1), got {0}")]
    BadTolerance(f64),
    /// No resolution up to the mesh size limit meets the tolerance.
    #[error(
        "a force tolerance of {tolerance:e} is not reached below {facets} facets (best error {best:.2e}); ask for a looser tolerance"
    )]
    Unreachable {
        /// The tolerance asked for.
        tolerance: f64,
        /// Facets of the finest mesh tried.
        facets: usize,
        /// The smallest worst-case error seen.
        best: f64,
    },
    /// The shape's mesh could not be generated.
    #[error(transparent)]
    Mesh(#[from] MeshError),
}

/// Fraction of the tolerance that the worst checked error may reach: the
/// error between two checked depths can exceed both (kinks where the surface
/// crosses a ring of vertices); 10 % headroom covers that on every validation
/// shape (the `tolerance_budget` test).
pub const TOLERANCE_MARGIN: f64 = 0.9;

/// Largest mesh [`resolution_for`] builds (facets): beyond this a tolerance
/// is reported as unreachable rather than left to take minutes.
pub const TOLERANCE_FACETS_MAX: usize = 4_000_000;

/// The result of [`resolution_for`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Choice {
    /// Facet edge length to generate the shape with, m.
    pub edge_length: f64,
    /// Facets of that mesh.
    pub facets: usize,
    /// Worst relative force error over the check states.
    pub worst_error: f64,
    /// Rungs of the ladder evaluated.
    pub tried: usize,
}

impl From<Intruder> for ExactShape {
    fn from(intruder: Intruder) -> Self {
        match intruder {
            Intruder::Cylinder { radius, height } => ExactShape::Cylinder { radius, height },
            Intruder::Cone { half_angle, height } => ExactShape::Cone {
                radius: height * half_angle.tan(),
                height,
            },
            Intruder::Sphere { radius } => ExactShape::Sphere { radius },
        }
    }
}

/// A shape and the states it is judged in: one row family of `sandsim bench`.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Human-readable name.
    pub label: String,
    /// The true shape.
    pub shape: ExactShape,
    /// States (surface at z = 0) whose largest force error is the case's error.
    pub states: Vec<BodyState>,
}

/// A state of `shape` with `rotation`, its lowest point `depth` (m) below a
/// surface at z = 0, translating with `velocity` (m/s).
pub fn state_at_depth(
    shape: &ExactShape,
    rotation: UnitQuaternion<f64>,
    depth: f64,
    velocity: Vector3<f64>,
) -> BodyState {
    let mut pose = Isometry3::from_parts(Default::default(), rotation);
    pose.translation.vector.z = shape.lowest_depth(0.0, &pose) - depth;
    BodyState::translating(pose, velocity)
}

/// The cases of `sandsim bench`: the paper's sphere (R = 2.54 cm), flat
/// cylinder (R = 1.27 cm) and 30-degree cone, each lowered vertically through
/// its validation depths ([`paper_intruders`](crate::validation::paper_intruders));
/// a cylinder (R = 1.27 cm, H = 10 cm) tilted by 25 degrees and a 6 x 4 x 2 cm
/// box foot (yawed 20, pitched 10 degrees), both pushed in obliquely (down at
/// 45 degrees), 8 depths each.
pub fn cases() -> Vec<Case> {
    let paper = crate::validation::paper_intruders();
    let mut out: Vec<Case> = ["sphere R=2.54cm", "cylinder R=1.270cm", "cone 30deg"]
        .iter()
        .filter_map(|label| paper.iter().find(|p| p.label == *label))
        .map(|p| {
            let shape = ExactShape::from(p.intruder);
            Case {
                label: format!("{} (vertical)", p.label),
                shape,
                states: p
                    .depths
                    .iter()
                    .map(|&d| {
                        state_at_depth(
                            &shape,
                            UnitQuaternion::identity(),
                            d,
                            Vector3::new(0.0, 0.0, -crate::validation::SWEEP_SPEED),
                        )
                    })
                    .collect(),
            }
        })
        .collect();
    let oblique = Vector3::new(0.007, 0.0, -0.007);
    let cylinder = ExactShape::Cylinder {
        radius: 0.0127,
        height: 0.1,
    };
    let tilt = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 25f64.to_radians());
    out.push(Case {
        label: "cylinder tilted 25deg (oblique)".into(),
        shape: cylinder,
        states: (1..=8)
            .map(|i| state_at_depth(&cylinder, tilt, 0.01 * i as f64, oblique))
            .collect(),
    });
    let foot = ExactShape::Cuboid {
        size: Vector3::new(0.06, 0.04, 0.02),
    };
    let pose = UnitQuaternion::from_euler_angles(0.0, 10f64.to_radians(), 20f64.to_radians());
    out.push(Case {
        label: "box foot 6x4x2cm (oblique)".into(),
        shape: foot,
        states: (1..=8)
            .map(|i| state_at_depth(&foot, pose, 0.004 * i as f64, oblique))
            .collect(),
    });
    out
}

impl ExactShape {
    /// Name for messages.
    pub fn name(&self) -> &'static str {
        match self {
            ExactShape::Sphere { .. } => "sphere",
            ExactShape::Cylinder { .. } => "cylinder",
            ExactShape::Cone { .. } => "cone",
            ExactShape::Cuboid { .. } => "box",
        }
    }

    /// Characteristic size, m: the radius (a cone's base radius) or a box's longest edge.
    pub fn size(&self) -> f64 {
        match *self {
            ExactShape::Sphere { radius }
            | ExactShape::Cylinder { radius, .. }
            | ExactShape::Cone { radius, .. } => radius,
            ExactShape::Cuboid { size } => size.max(),
        }
    }

    /// Extent along the body z axis, m.
    pub fn height(&self) -> f64 {
        match *self {
            ExactShape::Sphere { radius } => 2.0 * radius,
            ExactShape::Cylinder { height, .. } | ExactShape::Cone { height, .. } => height,
            ExactShape::Cuboid { size } => size.z,
        }
    }

    /// The generated triangle mesh at facet edge length `edge_length` (m).
    pub fn mesh(&self, edge_length: f64) -> Result<TriMesh, MeshError> {
        match *self {
            ExactShape::Sphere { radius } => TriMesh::sphere(radius, edge_length),
            ExactShape::Cylinder { radius, height } => {
                TriMesh::cylinder(radius, height, edge_length)
            }
            ExactShape::Cone { radius, height } => TriMesh::cone(radius, height, edge_length),
            ExactShape::Cuboid { size } => TriMesh::cuboid(size, edge_length),
        }
    }

    /// Depth below the surface of the lowest point of the shape in `pose`, m.
    pub fn lowest_depth(&self, surface: f64, pose: &Isometry3<f64>) -> f64 {
        let down = pose.rotation.inverse() * -Vector3::z();
        let support = match *self {
            ExactShape::Sphere { radius } => radius,
            ExactShape::Cylinder { radius, height } => {
                height / 2.0 * down.z.abs() + radius * down.xy().norm()
            }
            ExactShape::Cone { radius, height } => {
                // apex (0, 0, -h/2) or a point of the base rim
                let apex = -height / 2.0 * down.z;
                let rim = height / 2.0 * down.z + radius * down.xy().norm();
                apex.max(rim)
            }
            ExactShape::Cuboid { size } => (size / 2.0).dot(&down.abs()),
        };
        surface - (pose.translation.vector.z - support)
    }

    /// Exact quasi-static normal force (N, world frame) on the true shape in
    /// `state`, for pressure gradient `k` (N/m^3) and free surface at height
    /// `surface` (m). See the module doc for what each shape covers; the
    /// angular velocity must be zero.
    pub fn exact_force(
        &self,
        k: f64,
        surface: f64,
        state: &BodyState,
    ) -> Result<Vector3<f64>, AccuracyError> {
        let unsupported = |why| AccuracyError::Unsupported {
            shape: self.name(),
            why,
        };
        if state.angular_velocity != Vector3::zeros() {
            return Err(unsupported("the body rotates"));
        }
        let v = state.linear_velocity;
        let pose = &state.world_from_body;
        let vertical_descent = v.x == 0.0 && v.y == 0.0 && v.z < 0.0;
        let depth = self.lowest_depth(surface, pose);
        match *self {
            ExactShape::Sphere { radius } => {
                if !vertical_descent {
                    return Err(unsupported("only vertical descent has a closed form"));
                }
                Ok(Vector3::z() * analytic::sphere_force(k, radius, depth))
            }
            ExactShape::Cone { radius, height } => {
                let axis = pose.rotation * Vector3::z();
                if !vertical_descent || (axis.z - 1.0).abs() > 1e-12 {
                    return Err(unsupported(
                        "only an upright cone descending vertically has a closed form",
                    ));
                }
                let phi = (radius / height).atan();
                Ok(Vector3::z() * analytic::cone_force(k, phi, height, depth))
            }
            ExactShape::Cylinder { radius, height } => {
                Ok(cylinder_force(k, surface, pose, radius, height, &v))
            }
            ExactShape::Cuboid { size } => Ok(cuboid_force(k, surface, pose, size, &v)),
        }
    }
}
/// The states [`resolution_for`] checks a shape in (see the module doc):
/// lowest point from 0.1 `size` to 1.5 heights deep below a surface at 0.
pub fn check_states(shape: &ExactShape) -> Vec<BodyState> {
    let lo = 0.1 * shape.size();
    let hi = 1.5 * shape.height();
    let depths: Vec<f64> = (0..32).map(|i| lo + (hi - lo) * i as f64 / 31.0).collect();
    let tilts = [
        UnitQuaternion::from_scaled_axis(Vector3::new(0.45, 0.3, 0.2)),
        UnitQuaternion::from_scaled_axis(Vector3::new(-0.3, 0.6, 1.1)),
    ];
    let mut poses = vec![UnitQuaternion::identity()];
    let mut velocities = vec![Vector3::new(0.0, 0.0, -0.01)];
    match shape {
        ExactShape::Cone { .. } => {}
        ExactShape::Sphere { .. } => poses.extend(tilts),
        ExactShape::Cylinder { .. } | ExactShape::Cuboid { .. } => {
            poses.extend(tilts);
            velocities.push(Vector3::new(0.006, -0.003, -0.007));
            velocities.push(Vector3::new(-0.005, 0.008, -0.004));
        }
    }
    let mut states = Vec::new();
    for rotation in &poses {
        for v in &velocities {
            for &d in &depths {
                states.push(state_at_depth(shape, *rotation, d, *v));
            }
        }
    }
    states
}

/// Relative force error of `facets` against the exact force of `shape` in
/// each of `states`, under `medium` (its quasi-static normal law).
pub fn errors(
    medium: &Medium,
    shape: &ExactShape,
    facets: &FacetMesh,
    states: &[BodyState],
) -> Result<Vec<f64>, AccuracyError> {
    let k = medium.pressure_gradient();
    states
        .iter()
        .map(|s| {
            let exact = shape.exact_force(k, medium.surface(), s)?;
            let computed = evaluate(medium, facets, s).wrench.force;
            let e = (computed - exact).norm() / exact.norm();
            Ok(if e.is_finite() { e } else { f64::INFINITY })
        })
        .collect()
}

/// The ladder of divisions of the size: 1, 2, 3, 4, 5, 6, 8, 9, 11, 13, ...
/// (each about 2^(1/4) times the one before).
pub fn ladder() -> impl Iterator<Item = f64> {
    let mut last = 0.0f64;
    (0..).filter_map(move |i: i32| {
        let n = 2f64.powf(i as f64 / 4.0).round();
        (n > last).then(|| {
            last = n;
            n
        })
    })
}

/// The coarsest facet edge length of the ladder whose force error meets
/// `tolerance` (relative) in every check state (see the module doc).
///
/// # Errors
/// [`AccuracyError::BadTolerance`] unless `0 < tolerance < 1`;
/// [`AccuracyError::Unreachable`] if no mesh up to [`TOLERANCE_FACETS_MAX`]
/// facets meets it, or if the error's fall over the last two rungs
/// extrapolates to more than 8 times that many.
pub fn resolution_for(shape: &ExactShape, tolerance: f64) -> Result<Choice, AccuracyError> {
    if !(tolerance > 0.0 && tolerance < 1.0) {
        return Err(AccuracyError::BadTolerance(tolerance));
    }
    let medium = Medium::default();
    let states = check_states(shape);
    let mut best = f64::INFINITY;
    let mut last_facets = 0;
    let mut previous: Option<(usize, f64)> = None;
    for (tried, n) in ladder().enumerate() {
        let edge_length = shape.size() / n;
        let mesh = shape.mesh(edge_length)?;
        let facets = mesh.triangle_count();
        if facets > TOLERANCE_FACETS_MAX.min(MAX_GENERATED_TRIANGLES) {
            return Err(AccuracyError::Unreachable {
                tolerance,
                facets: last_facets,
                best,
            });
        }
        if facets == last_facets {
            continue; // the same mesh as the rung before
        }
        last_facets = facets;
        let facet_mesh = FacetMesh::new(mesh)?;
        let worst = errors(&medium, shape, &facet_mesh, &states)?
            .into_iter()
            .fold(0.0, f64::max);
        best = best.min(worst);
        if worst <= TOLERANCE_MARGIN * tolerance {
            return Ok(Choice {
                edge_length,
                facets,
                worst_error: worst,
                tried: tried + 1,
            });
        }
        // Where the error falls as a power of the facet count, extrapolate:
        // far beyond the limit, stop now rather than build meshes for minutes.
        if let Some((f0, e0)) = previous {
            let slope = (worst / e0).ln() / (facets as f64 / f0 as f64).ln();
            if slope < -0.25 {
                let needed =
                    facets as f64 * (TOLERANCE_MARGIN * tolerance / worst).powf(1.0 / slope);
                if needed > 8.0 * TOLERANCE_FACETS_MAX as f64 && tried >= 6 {
                    return Err(AccuracyError::Unreachable {
                        tolerance,
                        facets: TOLERANCE_FACETS_MAX,
                        best,
                    });
                }
            }
        }
        previous = Some((facets, worst));
    }
    unreachable!("the ladder is infinite")
}
