//! What an evaluation returns: the body state it is given, the wrench, and
//! the counters of what the kernel did.

use nalgebra::{Isometry3, Point3, Vector3};

/// Pose and twist of a rigid body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyState {
    /// Pose of the body frame in the world (m).
    pub world_from_body: Isometry3<f64>,
    /// Velocity of the body origin in the world frame, m/s.
    pub linear_velocity: Vector3<f64>,
    /// Angular velocity in the world frame, rad/s.
    pub angular_velocity: Vector3<f64>,
}

impl BodyState {
    /// A body at `world_from_body` moving with `linear_velocity` (m/s, world frame) without rotating.
    pub fn translating(world_from_body: Isometry3<f64>, linear_velocity: Vector3<f64>) -> Self {
        BodyState {
            world_from_body,
            linear_velocity,
            angular_velocity: Vector3::zeros(),
        }
    }
}

/// A force and a torque about a reference point, world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wrench {
    /// Force, N (world frame).
    pub force: Vector3<f64>,
    /// Torque about `point`, N m (world frame).
    pub torque: Vector3<f64>,
    /// The point the torque is taken about (world frame, m); the body origin for [`evaluate`](crate::evaluate).
    pub point: Point3<f64>,
}

impl Wrench {
    /// The zero wrench about `point`.
    pub fn zero(point: Point3<f64>) -> Self {
        Wrench {
            force: Vector3::zeros(),
            torque: Vector3::zeros(),
            point,
        }
    }

    /// The torque of this wrench about another world point `p` (N m).
    pub fn torque_about(&self, p: &Point3<f64>) -> Vector3<f64> {
        self.torque + (self.point - p).cross(&self.force)
    }

    /// The same wrench with its torque taken about `p`.
    pub fn about(&self, p: Point3<f64>) -> Wrench {
        Wrench {
            force: self.force,
            torque: self.torque_about(&p),
            point: p,
        }
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.force
            .iter()
            .chain(self.torque.iter())
            .all(|x| x.is_finite())
    }
}

impl std::ops::Add for Wrench {
    type Output = Wrench;
    /// Sum of two wrenches, with the torque about the left operand's point.
    fn add(self, rhs: Wrench) -> Wrench {
        Wrench {
            force: self.force + rhs.force,
            torque: self.torque + rhs.torque_about(&self.point),
            point: self.point,
        }
    }
}

/// Counters of one evaluation: what the kernel actually did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EvalStats {
    /// Facets in the mesh.
    pub facets: usize,
    /// Facets with some part below the free surface (0 when the bounding box is above it).
    pub submerged_facets: usize,
    /// Facets that were clipped (at the surface or at the leading line) and integrated piecewise.
    pub clipped_facets: usize,
    /// Facets of the normal law summed a whole group at a time in closed form
    /// (groups of neighbouring facets wholly submerged and wholly leading or
    /// wholly trailing) instead of one by one; also counted in
    /// `submerged_facets` and, when leading, `quasi_static_facets`.
    pub grouped_facets: usize,
    /// Facets that contributed to the quasi-static term.
    pub quasi_static_facets: usize,
    /// Facets that contributed to the inertial drag (0 unless enabled).
    pub drag_facets: usize,
    /// Facets that contributed to a tangential term: the tangential law or
    /// tangential friction (0 unless one is in use).
    pub tangential_facets: usize,
    /// Whether the whole body was culled by its bounding box (wholly above the surface).
    pub culled: bool,
    /// Whether [`evaluate`](crate::evaluate) refused a non-finite state or result and returned a
    /// zero wrench (see [`try_evaluate`](crate::try_evaluate) for the reason).
    pub rejected: bool,
}

/// A wrench and the counters of the evaluation that produced it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluation {
    /// Granular wrench, torque about the body origin, world frame.
    pub wrench: Wrench,
    /// What the kernel did.
    pub stats: EvalStats,
}
