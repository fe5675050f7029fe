//! What the plugin keeps per tracked collider and per body: the facet mesh,
//! the culling sphere, and what the last step gave each.

use nalgebra::DVector;
use rapier3d::prelude::{ColliderHandle, MultibodyIndex, RigidBodyHandle, Vector};
use sandsim_law::{EvalStats, FacetMesh, Wrench};

use crate::predict::Before;
use crate::reuse::ReuseKey;

/// A tracked collider.
#[derive(Clone)]
pub(crate) struct Tracked {
    pub(crate) collider: ColliderHandle,
    pub(crate) body: RigidBodyHandle,
    pub(crate) facets: FacetMesh,
    /// Centre and radius of the facets' bounding sphere, collider frame, m,
    /// in f32 for the quick culling test.
    pub(crate) sphere: (Vector, f32),
    /// Applied wrench of the last step (world frame, torque about the collider origin).
    pub(crate) last: Option<Wrench>,
    /// The law's (unscaled) share of the last evaluation, for a link coupled
    /// through its multibody (scaled into `last` once the feet are solved).
    pub(crate) share: Option<Wrench>,
    pub(crate) stats: EvalStats,
}

/// Tracked colliders of one body (indices into `tracked`).
#[derive(Clone)]
pub(crate) struct Group {
    pub(crate) body: RigidBodyHandle,
    pub(crate) members: Vec<usize>,
    /// The body's granular wrench of the last step (world frame, torque about
    /// its centre of mass); `None` if the body is gone or the step was rejected.
    pub(crate) last: Option<Wrench>,
    /// Whether `apply` left a granular force on the body in the last step (to
    /// be reset once the body leaves the sand).
    pub(crate) forced: bool,
    /// The bits of everything the last evaluation depended on (invalid if
    /// the last step did not evaluate the body).
    pub(crate) key: ReuseKey,
    /// Whether the body was culled in the last step (its colliders' read-back
    /// is then already the zero wrench).
    pub(crate) culled: bool,
    /// Whether the free motion is predicted with the constraint wrench measured
    /// over the last step ([`GranularForces::follow_constraints`]).
    pub(crate) follow: bool,
    /// Whether it is held together with its multibody's other coupled links
    /// ([`GranularForces::couple_multibody`]).
    pub(crate) couple: bool,
    /// The twist at the last `apply` and the granular wrench applied then
    /// (about the centre of mass), for the measured constraint wrench.
    pub(crate) before: Option<Before>,
    /// The law's wrench of the last evaluation (about the centre of mass),
    /// for a link coupled through its multibody: reused with the key.
    pub(crate) law: Option<Wrench>,
}

/// What a multibody did over the last step, for the next prediction.
#[derive(Clone)]
pub(crate) struct JointMemory {
    pub(crate) multibody: MultibodyIndex,
    /// Its generalised velocity at the last `apply`.
    pub(crate) velocity: DVector<f64>,
    /// The generalised impulse the sand delivered over the last step.
    pub(crate) impulse: DVector<f64>,
    /// The servos' explicit generalised impulse over the last step
    /// ([`Servos`](crate::couple::Servos)).
    pub(crate) push: DVector<f64>,
    /// Per link in the sand under a law that settles (RFT) whose law a
    /// round moved: its group and the law its rounds settled on (N, N m
    /// about its centre of mass, in the link's frame), where the next
    /// step's rounds start.
    pub(crate) settled: Vec<(usize, nalgebra::Vector6<f64>)>,
}
