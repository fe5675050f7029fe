//! # sandsim-rapier
//!
//! Granular resistive forces (the law of [`sandsim_law`]) for rapier3d 0.36
//! bodies. Mark the colliders that touch the sand (by handle with
//! [`GranularForces::track`], or on the builder with [`Granular::granular`]
//! and then [`GranularForces::track_marked`]), then call
//! [`GranularForces::apply`] once per step, before rapier's step:
//!
//! ```
//! use rapier3d::prelude::*;
//! use sandsim_rapier::GranularForces;
//!
//! let mut bodies = RigidBodySet::new();
//! let mut colliders = ColliderSet::new();
//! let body = bodies.insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, 0.0)));
//! let foot = colliders.insert_with_parent(ColliderBuilder::ball(0.02).density(2000.0), body, &mut bodies);
//!
//! let mut sand = GranularForces::new(sandsim_law::Medium::default());
//! sand.track(&colliders, foot, Some(0.002)).unwrap();
//! let gravity = Vector::new(0.0, 0.0, -9.81); // z up
//! let params = IntegrationParameters { dt: 1e-3, ..IntegrationParameters::default() };
//! sand.apply(&mut bodies, &colliders, &params, gravity);
//! // ... then step rapier with the same parameters and gravity.
//! assert!(sand.collider_wrench(foot).is_some());
//! ```
//!
//! ## Stability: a velocity-level clamp of the granular impulse
//!
//! The granular force is a one-sided, friction-like resistance: it can stop a
//! body but never push it back out. Each step, for every dynamic body with
//! tracked colliders, the plugin
//!
//! 1. predicts the velocity the body would have at the end of the step without
//!    the granular force, `u_free = (v + g dt, omega)`;
//! 2. evaluates the law with that twist (the law is rate-independent, so the
//!    predicted direction of motion decides which facets lead: a body at rest
//!    under gravity is resisted by its lower surface) at the pose predicted a
//!    fraction `alpha = (N - 1)/(2N)` of the step ahead, `N` being rapier's
//!    `num_solver_iterations`. Rapier integrates a constant force over `N`
//!    substeps, which moves the body by `v dt + c a dt^2` with
//!    `c = (N + 1)/(2N)`; evaluating the force at `x + (1 - c) v dt` makes the
//!    step area-preserving for a spring-like force (the determinant of the
//!    step's matrix is `1 + (omega dt)^2 (1 - c - alpha)`), so the penetration
//!    depth is second-order accurate in `dt` instead of first (N = 1 is
//!    symplectic Euler with `alpha = 0`);
//! 3. if that wrench `W` could dissipate the whole kinetic energy of `u_free`
//!    within the step (`-(u_free . W) dt >= u_free . M u_free`), the medium
//!    *holds* the body: it applies the wrench that brings the twist exactly to
//!    zero. A body whose load is below the yield force therefore stays at rest,
//!    without jitter or drift, like static friction with a depth-dependent
//!    limit; for a vertical load the test is exactly `m g <= F_yield`.
//!    Otherwise it applies `W`, scaled by
//!    `lambda = min(1, -(u_free . J) / (J . M^-1 J))` (`J = W dt`): the largest
//!    fraction that does not carry the velocity past zero along `M^-1 J`.
//!    Either way the kinetic energy after the step never exceeds that of
//!    `u_free`: the medium is dissipative. (A single scaled impulse alone is
//!    not enough: it removes one component of the twist, and a body could sink
//!    while slowly rotating, the rotation paying for the sinking.)
//!
//! **Inertial drag** is quadratic in the speed and switches on abruptly when a
//! flat face enters the sand, so it is integrated over the step rather than
//! sampled once:
//! 1. the end-of-step velocity is estimated with the drag at `u_free` (its
//!    impulse divided by `1 + b |v| dt / m`, the exact factor for pure drag);
//! 2. the drag per squared speed, `D(t)`, is sampled at the poses of the step,
//!    first at its start, middle and end; an interval is halved while the
//!    trapezoid estimate over it and the one over its two halves differ by
//!    more than 1e-3 of the step's drag impulse (or 1e-7 of the body's
//!    momentum), so a face that enters the sand mid-step is found at its
//!    crossing time (to `dt / 4096`);
//! 3. the impulse follows the speed panel by panel: under each panel's mean
//!    drag the speed decays as under pure drag (`v / (1 + kappa v t)`, whose
//!    squared speed integrates in closed form), with gravity and the
//!    quasi-static force along the motion added half before and half after
//!    (Strang splitting). This is exact for pure drag at any `b v dt / m`,
//!    and a face that enters mid-step slows the body only from where it
//!    enters.
//!
//! The poses are those of the interval from `-h/2` to `dt - h/2`: rapier's
//! velocity lags its position by half a substep (below), and the step carries
//! the velocity across exactly that interval. For a body whose rotation moves
//! its points by more than 1e-3 of its translation the drag does not scale
//! with the squared speed; it is then sampled at the actual twist along the
//! estimated speed profile and integrated by the same adaptive trapezoid rule.
//! The drag is part of `W`, so the hold rule and the clamp keep a large
//! `b v^2 dt` from reversing the motion. Rapier keeps user forces and torques
//! between steps (and resets them separately), so `apply` resets both for the
//! bodies it drives: add your own after it.
//!
//! **Order in `dt`** (final depth of the paper's cylinder dropped into the
//! bed, against the exact solution for its facet mesh, `tests/dt_order.rs`):
//! without drag second order (observed 2.5 to 2.7; 1.0e-5 of the depth at
//! 1 ms); with drag C = 2 observed 1.5 to 2.1, 2e-5 of the depth at 1 ms and
//! rapier's f32 resolution of the depth (~1e-6) by 0.25 ms. Released at rest
//! up to 50 cm above the bed, entering mid-step: within 2.8e-5 at 1 ms
//! (`tests/drops_from_rest.rs`). A 100 m/s impact at 1 ms (`b v dt / m` =
//! 0.75 in the first step) stops 0.55 % past the exact depth, without any
//! reversal (`tests/fast_impact.rs`).

//! ## Cost
//!
//! Only what is needed is evaluated, and every shortcut gives exactly the
//! result of the full evaluation:
//! - a body whose tracked colliders' bounding spheres lie wholly above the
//!   surface, even after this step's motion, is skipped (the law would give
//!   exactly zero);
//! - a body whose pose, twist, mass properties, step and collider offsets are
//!   bit-identical to the last step's (at rest in the sand: the hold leaves
//!   rapier's state unchanged) gets the last wrench again
//!   ([`GranularForces::invalidate`] turns this off for one step);
//! - when the quasi-static term alone already holds a body, the (dissipative)
//!   drag is not evaluated: it could not change the hold;
//! - effects the medium does not enable are never evaluated.
//!
//! [`GranularForces::stats`] counts each case (`tests/effect_counters.rs`,
//! `tests/rest_is_free.rs`).
//!
//! ## Initial velocities: half a substep behind
//!
//! Rapier integrates each of its `N` substeps `h = dt / N` by symplectic
//! Euler (velocity first, then position with the new velocity). Its velocity
//! therefore lives half a substep behind its position: a body given velocity
//! `v0` follows the exact trajectory of initial velocity `v0 + a h / 2`. For a
//! body released at rest this does not matter, but a body launched at `v0`
//! into the sand carries an energy error `m v0 . a h / 2` that makes its final
//! depth *first* order in `dt` (measured: 7.5e-4 of the depth at 1 ms for the
//! paper's cylinder entering at 1 m/s). [`staggered_velocity`] gives the
//! velocity to hand rapier instead; with it the final depth of a drop without
//! drag is second order (`tests/dt_order.rs`).
//!
//! **Bodies moved by joints or contacts.** By default `u_free` knows gravity
//! only: forces you add after `apply`, contacts and joint impulses are not in
//! it, and `M` is the body's own mass matrix. For a robot's foot that is
//! wrong twice: the robot's weight reaches the foot through its joints (held
//! against its own weight only, the foot lets the robot sink at the yield
//! force), and a foot a joint lifts is predicted to sink. For such bodies call
//! [`GranularForces::follow_constraints`]: their free twist is then predicted
//! with the constraint wrench they received over the last step, measured from
//! their change of twist (`J = m (v - v_before)/dt - m g - F_before`). Under a
//! steady load this is exact, and a standing robot is held with exactly its
//! weight, bit-identically at rest (`tests/jointed_standing.rs`); under a
//! changing load the prediction lags one step.
//! When the medium holds a body, the per-collider read-back is each collider's
//! law wrench scaled by the hold's projection onto it; only the body wrench
//! ([`GranularForces::body_wrench`]) is exactly what rapier receives.
//! Non-finite states or wrenches are never applied (the body gets no granular
//! force that step, and [`GranularForces::rejected`] counts it).
#![warn(missing_docs)]

pub mod adapter;
pub mod shapes;

use std::collections::HashMap;

use nalgebra::{Matrix3, Point3, Vector3};
use rapier3d::prelude::{
    ColliderHandle, ColliderSet, IntegrationParameters, RigidBodyHandle, RigidBodySet, Vector,
};
use sandsim_law::{try_evaluate, BodyState, Effect, Effects, EvalStats, FacetMesh, Medium, Wrench};

use crate::adapter::{isometry_from_rapier, vector_from_rapier, vector_to_rapier};
pub use crate::shapes::ShapeError;

/// What can go wrong when a collider is tracked.
#[derive(Debug, thiserror::Error)]
pub enum PluginError {
    /// The handle is not in the collider set.
    #[error("collider {0:?} is not in the collider set")]
    UnknownCollider(ColliderHandle),
    /// The collider is not attached to a rigid body.
    #[error("collider {0:?} has no parent rigid body")]
    NoParent(ColliderHandle),
    /// The facet edge length is not a positive finite number.
    #[error("collider {collider:?}: facet edge length must be > 0 and finite, got {value}")]
    BadResolution {
        /// The collider.
        collider: ColliderHandle,
        /// The offending edge length, m.
        value: f64,
    },
    /// Its shape cannot be turned into facets.
    #[error("collider {collider:?}: {source}")]
    Shape {
        /// The collider.
        collider: ColliderHandle,
        /// Why.
        source: ShapeError,
    },
}

struct Tracked {
    collider: ColliderHandle,
    body: RigidBodyHandle,
    facets: FacetMesh,
    /// Centre and radius of the facets' bounding sphere, collider frame, m,
    /// in f32 for the quick culling test.
    sphere: (Vector, f32),
    /// Applied wrench of the last step (world frame, torque about the collider origin).
    last: Option<Wrench>,
    stats: EvalStats,
}

/// What a body did at the last `apply`: its twist then and the granular
/// wrench it was given.
#[derive(Clone, Copy)]
struct Before {
    linvel: Vector3<f64>,
    angvel: Vector3<f64>,
    force: Vector3<f64>,
    torque: Vector3<f64>,
}

/// Tracked colliders of one body (indices into `tracked`).
struct Group {
    body: RigidBodyHandle,
    members: Vec<usize>,
    /// The body's granular wrench of the last step (world frame, torque about
    /// its centre of mass); `None` if the body is gone or the step was rejected.
    last: Option<Wrench>,
    /// Whether `apply` left a granular force on the body in the last step (to
    /// be reset once the body leaves the sand).
    forced: bool,
    /// The bits of everything the last evaluation depended on (empty if the
    /// last step did not evaluate the body).
    key: Vec<u64>,
    /// Whether the body was culled in the last step (its colliders' read-back
    /// is then already the zero wrench).
    culled: bool,
    /// Whether the free motion is predicted with the constraint wrench measured
    /// over the last step ([`GranularForces::follow_constraints`]).
    follow: bool,
    /// The twist at the last `apply` and the granular wrench applied then
    /// (about the centre of mass), for the measured constraint wrench.
    before: Option<Before>,
}

/// Cumulative counters of what [`GranularForces::apply`] did, since the
/// plugin was created or [`GranularForces::reset_stats`] was called.
///
/// They show what a world costs: with the `quasi_static` effect alone,
/// `drag_evaluations`, `drag_facets` and `tangential_facets` stay zero.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PluginStats {
    /// Calls of [`GranularForces::apply`].
    pub steps: u64,
    /// Bodies for which the law was evaluated (summed over steps).
    pub bodies_evaluated: u64,
    /// Bodies whose pose, twist and step were bit-identical to the last
    /// step's (at rest in the sand): the last wrench was applied again without
    /// evaluating the law, which would give the same result (summed over steps).
    pub bodies_reused: u64,
    /// Bodies skipped because every tracked collider's bounding sphere lay
    /// wholly above the surface, even after this step's motion (summed over steps).
    pub bodies_culled: u64,
    /// Evaluations of the law (one per collider and evaluation).
    pub law_evaluations: u64,
    /// Evaluations of the inertial drag term: per collider and step in the
    /// sand, one for the end-velocity estimate and at least three for the
    /// impulse over the step (more where a face enters the sand); none while
    /// the quasi-static term alone holds the body.
    pub drag_evaluations: u64,
    /// Facets that contributed to the quasi-static term.
    pub quasi_static_facets: u64,
    /// Facets that contributed to the inertial drag.
    pub drag_facets: u64,
    /// Facets that contributed to a tangential term (tangential law or friction).
    pub tangential_facets: u64,
    /// Facets clipped at the surface or at the leading line.
    pub clipped_facets: u64,
    /// Facets the normal law summed a whole group at a time in closed form
    /// (see [`EvalStats::grouped_facets`]).
    pub grouped_facets: u64,
}

impl PluginStats {
    /// Adds the evaluation counters of `other` (not the body counts).
    fn merge(&mut self, other: &PluginStats) {
        self.law_evaluations += other.law_evaluations;
        self.drag_evaluations += other.drag_evaluations;
        self.quasi_static_facets += other.quasi_static_facets;
        self.drag_facets += other.drag_facets;
        self.tangential_facets += other.tangential_facets;
        self.clipped_facets += other.clipped_facets;
        self.grouped_facets += other.grouped_facets;
    }

    fn add(&mut self, stats: &EvalStats) {
        self.law_evaluations += 1;
        self.quasi_static_facets += stats.quasi_static_facets as u64;
        self.drag_facets += stats.drag_facets as u64;
        self.tangential_facets += stats.tangential_facets as u64;
        self.clipped_facets += stats.clipped_facets as u64;
        self.grouped_facets += stats.grouped_facets as u64;
    }
}

/// Granular forces for a set of tracked colliders (see the crate doc).
pub struct GranularForces {
    medium: Medium,
    /// The medium without inertial drag, and the drag alone, when drag is on:
    /// the drag is evaluated at the mid-step velocity (see `apply_body`).
    split: Option<(Medium, Medium)>,
    tracked: Vec<Tracked>,
    index: HashMap<ColliderHandle, usize>,
    /// Tracked colliders grouped by body, rebuilt by `track`.
    groups: Vec<Group>,
    /// Index of each body's group.
    group_index: HashMap<RigidBodyHandle, usize>,
    scratch: Scratch,
    rejected: usize,
    stats: PluginStats,
    /// Bodies whose free motion is predicted with their measured constraint wrench.
    following: Vec<RigidBodyHandle>,
}

impl GranularForces {
    /// A plugin for `medium` with no tracked collider.
    pub fn new(medium: Medium) -> Self {
        let split = if medium.has(Effect::InertialDrag) && medium.drag_density() > 0.0 {
            let without = medium.with_effects(medium.effects().without(Effect::InertialDrag));
            let only = medium.with_effects(Effects::none().with(Effect::InertialDrag));
            without.ok().zip(only.ok())
        } else {
            None
        };
        GranularForces {
            medium,
            split,
            tracked: Vec::new(),
            index: HashMap::new(),
            groups: Vec::new(),
            group_index: HashMap::new(),
            scratch: Scratch::default(),
            rejected: 0,
            stats: PluginStats::default(),
            following: Vec::new(),
        }
    }

    /// The medium.
    pub fn medium(&self) -> &Medium {
        &self.medium
    }

    /// Tracks collider `handle`: builds its facet mesh once from its shape
    /// (curved parts at facet edge length `edge_length` in m, default 1/50 of
    /// the shape's bounding radius) and caches it. Tracking a collider again
    /// replaces its mesh.
    pub fn track(
        &mut self,
        colliders: &ColliderSet,
        handle: ColliderHandle,
        edge_length: Option<f64>,
    ) -> Result<(), PluginError> {
        let collider = colliders
            .get(handle)
            .ok_or(PluginError::UnknownCollider(handle))?;
        let edge = match edge_length {
            Some(e) if e.is_finite() && e > 0.0 => e,
            Some(e) => {
                return Err(PluginError::BadResolution {
                    collider: handle,
                    value: e,
                })
            }
            None => {
                let radius = collider.shape().compute_local_bounding_sphere().radius as f64;
                (radius / 50.0).max(1e-6)
            }
        };
        let mesh =
            shapes::shape_mesh(collider.shape(), edge).map_err(|source| PluginError::Shape {
                collider: handle,
                source,
            })?;
        self.track_mesh(colliders, handle, mesh)
    }

    /// Tracks collider `handle` with a surface mesh of your own, in the
    /// collider's local frame (m): for example the mesh a robot description
    /// gives, which the collision shape may only approximate. The mesh is
    /// checked and cached as by [`GranularForces::track`].
    pub fn track_mesh(
        &mut self,
        colliders: &ColliderSet,
        handle: ColliderHandle,
        mesh: sandsim_law::TriMesh,
    ) -> Result<(), PluginError> {
        let collider = colliders
            .get(handle)
            .ok_or(PluginError::UnknownCollider(handle))?;
        let body = collider.parent().ok_or(PluginError::NoParent(handle))?;
        let facets = FacetMesh::new(mesh).map_err(|e| PluginError::Shape {
            collider: handle,
            source: ShapeError::Mesh(e),
        })?;
        let center = facets.center();
        let entry = Tracked {
            collider: handle,
            body,
            sphere: (
                Vector::new(center.x as f32, center.y as f32, center.z as f32),
                facets.center_radius() as f32,
            ),
            facets,
            last: None,
            stats: EvalStats::default(),
        };
        match self.index.get(&handle) {
            Some(&i) => self.tracked[i] = entry,
            None => {
                self.index.insert(handle, self.tracked.len());
                self.tracked.push(entry);
            }
        }
        let forced: Vec<RigidBodyHandle> = self
            .groups
            .iter()
            .filter(|g| g.forced)
            .map(|g| g.body)
            .collect();
        self.groups.clear();
        for (i, t) in self.tracked.iter().enumerate() {
            match self.groups.iter_mut().find(|g| g.body == t.body) {
                Some(g) => g.members.push(i),
                None => self.groups.push(Group {
                    body: t.body,
                    members: vec![i],
                    last: None,
                    forced: forced.contains(&t.body),
                    key: Vec::new(),
                    culled: false,
                    follow: self.following.contains(&t.body),
                    before: None,
                }),
            }
        }
        self.group_index = self
            .groups
            .iter()
            .enumerate()
            .map(|(i, g)| (g.body, i))
            .collect();
        Ok(())
    }

    /// Tracks every collider marked with [`Granular::granular`] (or
    /// [`GRANULAR_TAG`] in its user data) that is not tracked yet, at facet
    /// edge length `edge_length` (m; `None`: the default of
    /// [`GranularForces::track`]). Returns how many it added.
    ///
    /// ```
    /// use rapier3d::prelude::*;
    /// use sandsim_rapier::{Granular, GranularForces};
    ///
    /// let mut world = PhysicsWorld::new();
    /// world.insert(
    ///     RigidBodyBuilder::dynamic(),
    ///     ColliderBuilder::ball(0.02).mass(0.3).granular(),
    /// );
    /// world.insert(RigidBodyBuilder::dynamic(), ColliderBuilder::ball(0.02)); // not in the sand
    /// let mut sand = GranularForces::new(sandsim_law::Medium::default());
    /// assert_eq!(sand.track_marked(&world.colliders, Some(0.002)).unwrap(), 1);
    /// assert_eq!(sand.track_marked(&world.colliders, Some(0.002)).unwrap(), 0);
    /// ```
    pub fn track_marked(
        &mut self,
        colliders: &ColliderSet,
        edge_length: Option<f64>,
    ) -> Result<usize, PluginError> {
        let marked: Vec<ColliderHandle> = colliders
            .iter()
            .filter(|(h, c)| {
                c.user_data & GRANULAR_TAG_MASK == GRANULAR_TAG && !self.index.contains_key(h)
            })
            .map(|(h, _)| h)
            .collect();
        for &h in &marked {
            self.track(colliders, h, edge_length)?;
        }
        Ok(marked.len())
    }

    /// Predicts the free motion of `body` (which must have tracked colliders)
    /// with the constraint wrench it received over its last step: what joints,
    /// contacts and forces added after [`apply`](Self::apply) did to it,
    /// measured from its change of twist. Use it for bodies that carry or are
    /// driven by other bodies, such as the links of a robot: a foot standing
    /// in the sand under the robot's weight is then held with that weight
    /// (up to the yield force), and a foot a joint lifts is not predicted to
    /// sink. Returns `false` if `body` has no tracked collider.
    ///
    /// The measured wrench lags by one step, so the prediction is exact for
    /// slowly varying loads (standing, quasi-static walking); it is the
    /// constraint force of the step before, net of gravity and of the granular
    /// wrench applied then (gyroscopic terms are neglected).
    pub fn follow_constraints(&mut self, body: RigidBodyHandle) -> bool {
        if !self.following.contains(&body) {
            self.following.push(body);
        }
        match self.group_index.get(&body) {
            Some(&g) => {
                self.groups[g].follow = true;
                true
            }
            None => false,
        }
    }

    /// The facet mesh of a tracked collider (collider frame).
    pub fn facets(&self, handle: ColliderHandle) -> Option<&FacetMesh> {
        self.index.get(&handle).map(|&i| &self.tracked[i].facets)
    }

    /// The granular wrench applied to a tracked collider in the last step
    /// (world frame, N and N m about the collider origin; `point` is where
    /// that origin was at the start of the step).
    pub fn collider_wrench(&self, handle: ColliderHandle) -> Option<Wrench> {
        self.index.get(&handle).and_then(|&i| self.tracked[i].last)
    }

    /// What the kernel did for a tracked collider in the last step.
    pub fn collider_stats(&self, handle: ColliderHandle) -> Option<EvalStats> {
        self.index.get(&handle).map(|&i| self.tracked[i].stats)
    }

    /// The total granular wrench applied to a body in the last step
    /// (world frame, N and N m about its centre of mass; zero while the body
    /// is above the sand, with `point` where it left it).
    pub fn body_wrench(&self, handle: RigidBodyHandle) -> Option<Wrench> {
        self.group_index
            .get(&handle)
            .and_then(|&i| self.groups[i].last)
    }

    /// How many times a body's granular force was withheld because a state or
    /// result was not finite.
    pub fn rejected(&self) -> usize {
        self.rejected
    }

    /// What `apply` did so far (cumulative counters).
    pub fn stats(&self) -> PluginStats {
        self.stats
    }

    /// Makes the next [`GranularForces::apply`] evaluate every body, even one
    /// whose state is bit-identical to the last step's (see the crate doc,
    /// "Cost"). The plugin notices changes of pose, velocity, mass
    /// properties, collider offsets, time step and gravity by itself; call
    /// this after changing anything else it depends on, or to benchmark a
    /// full evaluation.
    pub fn invalidate(&mut self) {
        for g in &mut self.groups {
            g.key.clear();
        }
    }

    /// Sets the counters of [`GranularForces::stats`] back to zero.
    pub fn reset_stats(&mut self) {
        self.stats = PluginStats::default();
    }

    /// Computes and applies the granular forces for the next rapier step with
    /// `params` (its `dt` and `num_solver_iterations`) under `gravity` (m/s^2,
    /// world frame; both must be those of the step). Call it before rapier's
    /// step; it resets the user forces of the dynamic bodies it drives.
    ///
    /// Kinematic bodies are evaluated at their current pose and velocity (use
    /// velocity-based kinematic bodies, whose `linvel` is the prescribed
    /// velocity): their wrench is read back, not applied. Bodies whose tracked
    /// colliders lie wholly above the surface, even after this step's motion,
    /// are skipped (their wrench reads back as zero).
    pub fn apply(
        &mut self,
        bodies: &mut RigidBodySet,
        colliders: &ColliderSet,
        params: &IntegrationParameters,
        gravity: Vector,
    ) {
        let g = vector_from_rapier(gravity);
        let dt = params.dt as f64;
        let n = params.num_solver_iterations.max(1) as f64;
        let ahead = (n - 1.0) / (2.0 * n) * dt;
        self.stats.steps += 1;
        let step = Step {
            gravity: g,
            dt,
            ahead,
            substep: dt / n,
        };
        // Grouped by body once, in `track`.
        let mut groups = std::mem::take(&mut self.groups);
        let mut scratch = std::mem::take(&mut self.scratch);
        for group in &mut groups {
            self.apply_body(bodies, colliders, group, &step, &mut scratch);
        }
        self.groups = groups;
        self.scratch = scratch;
    }

    /// Whether every tracked collider of a body lies wholly above the surface
    /// at any pose up to `ahead` seconds on: then the law gives exactly zero
    /// and nothing needs evaluating.
    fn above_surface(
        &self,
        colliders: &ColliderSet,
        members: &[usize],
        world_from_body: &nalgebra::Isometry3<f64>,
        motion: &Motion,
    ) -> bool {
        let Motion {
            com,
            speed,
            spin,
            ahead,
        } = *motion;
        let surface = self.medium.params().surface;
        members.iter().all(|&i| {
            let t = &self.tracked[i];
            let Some(collider) = colliders.get(t.collider) else {
                return true;
            };
            let body_from_collider = collider
                .position_wrt_parent()
                .map(isometry_from_rapier)
                .unwrap_or_else(nalgebra::Isometry3::identity);
            let center = world_from_body * (body_from_collider * t.facets.center());
            let radius = t.facets.center_radius();
            // How far any point of the collider can move before the predicted pose.
            let travel = ahead * (speed + spin * ((center - com).norm() + radius));
            let margin = 1e-9 * (1.0 + radius);
            center.z - radius - travel - margin > surface
        })
    }

    /// The quick culling test, in rapier's f32: every tracked collider's
    /// bounding sphere lies above the surface, with a margin for the rounding,
    /// at any pose up to `horizon` seconds on. Conservative: where it says
    /// yes, the exact test would too.
    fn surely_above(
        &self,
        colliders: &ColliderSet,
        members: &[usize],
        body: &rapier3d::prelude::RigidBody,
        step: &Step,
        horizon: f64,
    ) -> bool {
        let surface = self.medium.params().surface as f32;
        let pose = body.position();
        let com = body.mass_properties().world_com;
        let v = body.linvel();
        let g = vector_to_rapier(&step.gravity) * body.gravity_scale();
        let speed = v.length().max((v + g * step.dt as f32).length());
        let spin = body.angvel().length();
        let horizon = horizon as f32;
        if !(speed.is_finite() && spin.is_finite()) {
            return false;
        }
        // Plain scalars: glam's vector temporaries stalled on store forwarding here.
        let rotate = |q: &rapier3d::math::Rotation, p: [f32; 3]| -> [f32; 3] {
            // p + 2 w (u x p) + 2 u x (u x p), u the vector part of q.
            let (w, u) = (q.w, [q.x, q.y, q.z]);
            let t = [
                2.0 * (u[1] * p[2] - u[2] * p[1]),
                2.0 * (u[2] * p[0] - u[0] * p[2]),
                2.0 * (u[0] * p[1] - u[1] * p[0]),
            ];
            [
                p[0] + w * t[0] + (u[1] * t[2] - u[2] * t[1]),
                p[1] + w * t[1] + (u[2] * t[0] - u[0] * t[2]),
                p[2] + w * t[2] + (u[0] * t[1] - u[1] * t[0]),
            ]
        };
        let transform = |pose: &rapier3d::math::Pose, p: [f32; 3]| -> [f32; 3] {
            let r = rotate(&pose.rotation, p);
            [
                r[0] + pose.translation.x,
                r[1] + pose.translation.y,
                r[2] + pose.translation.z,
            ]
        };
        let (cx, cy, cz) = (com.x, com.y, com.z);
        members.iter().all(|&i| {
            let t = &self.tracked[i];
            let Some(collider) = colliders.get(t.collider) else {
                return true;
            };
            let (local, radius) = t.sphere;
            let local = [local.x, local.y, local.z];
            let in_body = match collider.position_wrt_parent() {
                Some(offset) => transform(offset, local),
                None => local,
            };
            let c = transform(pose, in_body);
            let lever = ((c[0] - cx).powi(2) + (c[1] - cy).powi(2) + (c[2] - cz).powi(2)).sqrt();
            let travel = horizon * (speed + spin * (lever + radius));
            // f32 rounding of the poses and of these sums, generously.
            let size = c[0].abs().max(c[1].abs()).max(c[2].abs());
            let margin = 1e-5 * (size + radius + surface.abs()) + 1e-9;
            c[2] - radius - travel - margin > surface
        })
    }

    /// A step whose state or result was not finite: no granular force at all.
    fn reject(
        &mut self,
        group: &mut Group,
        body: &mut rapier3d::prelude::RigidBody,
        dynamic: bool,
    ) {
        self.rejected += 1;
        if dynamic {
            body.reset_forces(false);
            body.reset_torques(false);
        }
        group.forced = false;
        group.last = None;
        group.key.clear();
        group.before = None;
    }

    /// A body wholly above the sand this step: zero wrench, nothing evaluated;
    /// the user forces of `body` (given if it has any) are reset.
    fn cull(
        &mut self,
        group: &mut Group,
        com: Vector,
        body: Option<&mut rapier3d::prelude::RigidBody>,
    ) {
        self.stats.bodies_culled += 1;
        let com = Point3::from(vector_from_rapier(com));
        if !group.culled {
            // Newly culled: zero the read-back, which stays zero while culled.
            for &i in &group.members {
                let t = &mut self.tracked[i];
                t.last = Some(Wrench::zero(com));
                t.stats = EvalStats {
                    facets: t.facets.len(),
                    culled: true,
                    ..EvalStats::default()
                };
            }
            group.last = Some(Wrench::zero(com));
            group.culled = true;
        }
        // The contract: `apply` resets the user forces of the dynamic bodies
        // it drives, in the sand or not.
        if let Some(body) = body {
            body.reset_forces(false);
            body.reset_torques(false);
        }
        group.forced = false;
        group.key.clear();
        group.before = None;
    }

    fn apply_body(
        &mut self,
        bodies: &mut RigidBodySet,
        colliders: &ColliderSet,
        group: &mut Group,
        step: &Step,
        scratch: &mut Scratch,
    ) {
        let dt = step.dt;
        // Read-only first: rapier's `get_mut` marks a body as modified, which
        // costs rapier work in its step; a body above the sand is only looked at.
        let Some(body) = bodies.get(group.body) else {
            group.last = None;
            return;
        };
        let dynamic = body.is_dynamic();
        // The drag is integrated over the whole step.
        let horizon = match (dynamic, self.split.is_some()) {
            (true, true) => dt,
            (true, false) => step.ahead,
            (false, _) => 0.0,
        };
        if self.surely_above(colliders, &group.members, body, step, horizon) {
            let forced = dynamic
                && (body.user_force() != Vector::ZERO || body.user_torque() != Vector::ZERO);
            let com = body.mass_properties().world_com;
            self.cull(
                group,
                com,
                if forced {
                    bodies.get_mut(group.body)
                } else {
                    None
                },
            );
            return;
        }
        let Some(body) = bodies.get_mut(group.body) else {
            return;
        };
        // Rapier applies gravity times the body's gravity scale.
        let scaled_gravity = step.gravity * body.gravity_scale() as f64;
        let g = &scaled_gravity;
        // Kinematic bodies: the law at the current pose and velocity.
        let ahead = if dynamic { step.ahead } else { 0.0 };
        let world_from_body = isometry_from_rapier(body.position());
        let com = Point3::from(vector_from_rapier(body.mass_properties().world_com));
        let v = vector_from_rapier(body.linvel());
        let w = vector_from_rapier(body.angvel());
        // The twist the body would have without the granular force: under
        // gravity alone, or (following its constraints) also under the
        // constraint wrench measured over the last step,
        // J = m (v - v_before) / dt - m g - F_before, likewise for the torque.
        let mut w_free = w;
        let v_free = match (dynamic, group.follow, group.before) {
            (true, true, Some(b)) if body.mass() > 0.0 => {
                w_free = w + (w - b.angvel) - inverse_inertia(body) * b.torque * dt;
                v + (v - b.linvel) - b.force * (dt / body.mass() as f64)
            }
            (true, _, _) => v + g * dt,
            (false, _, _) => v,
        };
        let speed = v.norm().max(v_free.norm());
        let culled = speed.is_finite()
            && w.norm().is_finite()
            && self.above_surface(
                colliders,
                &group.members,
                &world_from_body,
                &Motion {
                    com,
                    speed,
                    spin: w.norm(),
                    ahead: horizon,
                },
            );
        if culled {
            let com = body.mass_properties().world_com;
            self.cull(group, com, dynamic.then_some(body));
            return;
        }
        group.culled = false;
        // From here on the law and the hold see the free twist.
        let w_now = w;
        let w = w_free;
        // Bit-identical inputs give a bit-identical result: a body at rest in
        // the sand (rapier leaves its pose and twist unchanged) reuses the last
        // step's wrench without evaluating the law.
        scratch.key.clear();
        let pose = body.position();
        let f32s = [
            pose.translation.x,
            pose.translation.y,
            pose.translation.z,
            pose.rotation.x,
            pose.rotation.y,
            pose.rotation.z,
            pose.rotation.w,
            body.linvel().x,
            body.linvel().y,
            body.linvel().z,
            body.angvel().x,
            body.angvel().y,
            body.angvel().z,
        ];
        scratch.key.extend(f32s.iter().map(|x| x.to_bits() as u64));
        // The hold and the clamp depend on the mass properties.
        let mp = body.mass_properties();
        let i = mp.effective_world_inv_inertia;
        let inertia = [
            body.mass(),
            mp.world_com.x,
            mp.world_com.y,
            mp.world_com.z,
            i.m11,
            i.m12,
            i.m13,
            i.m22,
            i.m23,
            i.m33,
        ];
        scratch
            .key
            .extend(inertia.iter().map(|x| x.to_bits() as u64));
        scratch.key.push(body.body_type() as u64);
        scratch.key.push(body.gravity_scale().to_bits() as u64);
        scratch
            .key
            .extend([dt, ahead, g.x, g.y, g.z].iter().map(|x| x.to_bits()));
        if let (true, Some(b)) = (group.follow, group.before) {
            let before = [b.linvel, b.angvel, b.force, b.torque];
            scratch
                .key
                .extend(before.iter().flat_map(|x| x.iter().map(|c| c.to_bits())));
        }
        for &i in &group.members {
            if let Some(p) = colliders
                .get(self.tracked[i].collider)
                .and_then(|c| c.position_wrt_parent())
            {
                let c = [
                    p.translation.x,
                    p.translation.y,
                    p.translation.z,
                    p.rotation.x,
                    p.rotation.y,
                    p.rotation.z,
                    p.rotation.w,
                ];
                scratch.key.extend(c.iter().map(|x| x.to_bits() as u64));
            }
        }
        let before = |applied: &Wrench| Before {
            linvel: v,
            angvel: w_now,
            force: applied.force,
            torque: applied.torque,
        };
        if let (true, Some(applied)) = (group.key == scratch.key, group.last) {
            self.stats.bodies_reused += 1;
            if dynamic {
                group.forced = set_user_wrench(body, &applied);
                group.before = Some(before(&applied));
            }
            return;
        }
        std::mem::swap(&mut group.key, &mut scratch.key);
        self.stats.bodies_evaluated += 1;
        let mut counted = PluginStats::default();
        let tracked = &self.tracked;
        // The law on every tracked collider of the body for a twist (velocity
        // of the centre of mass, angular velocity) at the pose `tau` seconds on
        // (translated by v tau + accel tau^2 / 2, rotated by w tau about the
        // centre of mass). Returns the total wrench about the current centre
        // of mass; the per-collider wrenches, about each collider's current
        // origin, go to `parts`.
        let mut evaluate_all = |medium: &Medium,
                                v_com: &Vector3<f64>,
                                w: &Vector3<f64>,
                                tau: f64,
                                accel: &Vector3<f64>,
                                parts: &mut Vec<Part>|
         -> Option<Wrench> {
            parts.clear();
            let shift = v * tau + accel * (0.5 * tau * tau);
            let moved = nalgebra::Translation3::from(shift)
                * nalgebra::Isometry3::rotation_wrt_point(
                    nalgebra::UnitQuaternion::from_scaled_axis(w * tau),
                    com,
                );
            let com_then = com + shift;
            let mut total = Wrench::zero(com);
            for &i in &group.members {
                let t = &tracked[i];
                let Some(collider) = colliders.get(t.collider) else {
                    continue;
                };
                let body_from_collider = collider
                    .position_wrt_parent()
                    .map(isometry_from_rapier)
                    .unwrap_or_else(nalgebra::Isometry3::identity);
                let world_from_collider_now = world_from_body * body_from_collider;
                let world_from_collider = moved * world_from_collider_now;
                let origin = Point3::from(world_from_collider.translation.vector);
                let state = BodyState {
                    world_from_body: world_from_collider,
                    // rapier's linvel is that of the centre of mass.
                    linear_velocity: v_com + w.cross(&(origin - com_then)),
                    angular_velocity: *w,
                };
                let e = try_evaluate(medium, &t.facets, &state).ok()?;
                counted.add(&e.stats);
                if medium.has(Effect::InertialDrag) && medium.drag_density() > 0.0 {
                    counted.drag_evaluations += 1;
                }
                // Moments about the body-fixed points where they act at the
                // evaluated pose (the centre of mass and collider origin there),
                // labelled with those points' current positions.
                total = total
                    + Wrench {
                        force: e.wrench.force,
                        torque: e.wrench.torque_about(&com_then),
                        point: com,
                    };
                let origin_now = Point3::from(world_from_collider_now.translation.vector);
                parts.push((
                    i,
                    Wrench {
                        force: e.wrench.force,
                        torque: e.wrench.torque_about(&origin),
                        point: origin_now,
                    },
                    e.stats,
                ));
            }
            Some(total)
        };
        let Scratch { parts, extra, .. } = scratch;
        let still = Vector3::zeros();
        let evaluated = match (&self.split, dynamic) {
            (Some((quasi, drag)), true) => (|| {
                // The quasi-static term at the predicted pose (crate doc).
                let q = evaluate_all(quasi, &v_free, &w, ahead, &still, parts)?;
                // Drag is dissipative: if the rest of the law already holds
                // the body, the drag cannot change the outcome (a resting
                // body costs one evaluation, not several).
                if q.is_finite() && holds(body, &q, &v_free, &w, dt) {
                    return Some(q);
                }
                let mass = body.mass() as f64;
                if mass <= 0.0 {
                    return None;
                }
                // The drag at the predicted pose with the free velocity
                // estimates the end velocity. Over a step, v' = -(b/m) v^2
                // takes v to v / (1 + beta), beta = b |v| dt / m: the drag
                // impulse shrinks by 1/(1 + beta), which keeps the estimate
                // right for a fast impact at coarse dt.
                let d0 = evaluate_all(drag, &v_free, &w, ahead, &still, extra)?;
                let speed = v_free.norm();
                let beta = if speed > 0.0 {
                    d0.force.norm() * dt / (mass * speed)
                } else {
                    0.0
                };
                let mut v_end = v_free + (q.force + d0.force / (1.0 + beta)) * (dt / mass);
                if v_end.dot(&v_free) < 0.0 {
                    v_end = Vector3::zeros(); // the medium stops it within the step
                }
                // Rapier's velocities lag its positions by half a substep
                // (crate doc): the step takes the velocity from its value at
                // pose time -h/2 to the one at dt - h/2, so the drag impulse is
                // integrated over the poses of that interval.
                let lag = step.substep / 2.0;
                let tolerance = DRAG_MOMENTUM_TOLERANCE * mass * v.norm().max(g.norm() * dt);
                // The drag impulse over the step, integrated adaptively in time
                // (see `integrate_drag`): exact for pure drag, and a face that
                // enters the sand within the step is caught where it enters.
                // Where it did enter, the speed profile assumed drag over the
                // whole step: redo it with the end velocity that impulse gives.
                let Some(direction) = (v + v_end).try_normalize(0.0) else {
                    return Some(q);
                };
                let accel = (v_end - v) / dt;
                // How far a point of the body is from the centre of mass, m.
                let lever = group
                    .members
                    .iter()
                    .filter_map(|&i| {
                        let t = &tracked[i];
                        let c = colliders.get(t.collider)?;
                        let center = world_from_body
                            * (c.position_wrt_parent()
                                .map(isometry_from_rapier)
                                .unwrap_or_else(nalgebra::Isometry3::identity)
                                * t.facets.center());
                        Some((center - com).norm() + t.facets.center_radius())
                    })
                    .fold(0.0, f64::max);
                let homogeneous = w.norm() * lever <= 1e-3 * v.norm();
                let samples = integrate_drag(
                    &SpeedProfile::new(v.norm(), v_end.norm(), dt, homogeneous),
                    dt,
                    tolerance,
                    |tau, speed| {
                        let mut p = Vec::new();
                        let d = evaluate_all(
                            drag,
                            &(direction * speed),
                            &w,
                            tau - lag,
                            &accel,
                            &mut p,
                        )?;
                        Some((d, p))
                    },
                )?;
                // Translating: the speed follows the drag panel by panel
                // (pure-drag decay under each panel's mean drag, plus gravity
                // and the quasi-static force along the motion), so a face that
                // enters mid-step slows the body only from where it enters.
                let (impulse, drag_parts) = if homogeneous {
                    let other = (g + q.force / mass).dot(&direction);
                    samples.impulse_along(v.norm(), other, mass, &direction)
                } else {
                    samples.impulse(&SpeedProfile::new(v.norm(), v_end.norm(), dt, false))
                };
                for (part, more) in parts.iter_mut().zip(drag_parts.iter()) {
                    part.1 = part.1
                        + Wrench {
                            force: more.1.force / dt,
                            torque: more.1.torque / dt,
                            point: part.1.point,
                        };
                    part.2.drag_facets = more.2.drag_facets;
                    part.2.clipped_facets += more.2.clipped_facets;
                }
                Some(
                    q + Wrench {
                        force: impulse.force / dt,
                        torque: impulse.torque / dt,
                        point: com,
                    },
                )
            })(),
            (_, true) => evaluate_all(&self.medium, &v_free, &w, ahead, &still, parts),
            // Kinematic: the law at the current pose and velocity.
            _ => evaluate_all(&self.medium, &v_free, &w, 0.0, &still, parts),
        };
        self.stats.merge(&counted);
        let total = match evaluated {
            Some(total) if total.is_finite() => total,
            _ => {
                self.reject(group, body, dynamic);
                return;
            }
        };
        // The torque is about the (current) centre of mass, where rapier applies it.
        let (scale, applied) = if dynamic {
            resist(body, &total, &v_free, &w, dt)
        } else {
            (1.0, total)
        };
        for (i, wrench, stats) in parts.iter() {
            let applied = Wrench {
                force: wrench.force * scale,
                torque: wrench.torque * scale,
                point: wrench.point,
            };
            self.tracked[*i].last = Some(applied);
            self.tracked[*i].stats = *stats;
        }
        if dynamic {
            let f32_force = vector_to_rapier(&applied.force);
            let f32_torque = vector_to_rapier(&applied.torque);
            if !(f32_force.is_finite() && f32_torque.is_finite()) {
                // Finite in f64 but beyond f32: never hand rapier an infinity.
                self.reject(group, body, true);
                return;
            }
            group.forced = set_user_wrench(body, &applied);
            group.before = Some(before(&applied));
        }
        group.last = Some(applied);
    }
}

/// Replaces the user force and torque of `body` by `applied` (torque about
/// the centre of mass); returns whether a non-zero wrench was set.
fn set_user_wrench(body: &mut rapier3d::prelude::RigidBody, applied: &Wrench) -> bool {
    body.reset_forces(false);
    body.reset_torques(false);
    if applied.force.norm() > 0.0 || applied.torque.norm() > 0.0 {
        body.add_force(vector_to_rapier(&applied.force), true);
        body.add_torque(vector_to_rapier(&applied.torque), true);
        true
    } else {
        false
    }
}

/// The velocity to give rapier for a body that should start at `velocity`
/// (m/s) under acceleration `acceleration` (m/s^2, usually gravity): rapier's
/// velocity lags its position by half a substep (see the crate doc), so this
/// is `velocity - acceleration h / 2` with `h = dt / num_solver_iterations`.
///
/// ```
/// use rapier3d::prelude::*;
/// let params = IntegrationParameters { dt: 1e-3, ..IntegrationParameters::default() };
/// let v = sandsim_rapier::staggered_velocity(
///     Vector::new(0.0, 0.0, -1.0),
///     Vector::new(0.0, 0.0, -9.81),
///     &params,
/// );
/// // 4 substeps of 0.25 ms: 9.81 * 0.125e-3 m/s less downward speed.
/// assert!((v.z - (-1.0 + 9.81 * 0.125e-3)).abs() < 1e-7);
/// ```
pub fn staggered_velocity(
    velocity: Vector,
    acceleration: Vector,
    params: &IntegrationParameters,
) -> Vector {
    let h = params.dt / params.num_solver_iterations.max(1) as f32;
    velocity - acceleration * (h / 2.0)
}

/// The drag impulse over a step is refined until two estimates agree within
/// this fraction of the step's drag impulse ...
const DRAG_IMPULSE_TOLERANCE: f64 = 1e-3;

/// ... or of the body's momentum (`m max(|v|, g dt)`), whichever is larger.
const DRAG_MOMENTUM_TOLERANCE: f64 = 1e-7;

/// How often an interval of the drag integration may be halved (a step is
/// resolved down to `dt / 2^12` where a face enters the sand).
const DRAG_MAX_DEPTH: u32 = 12;

/// The speed over a step, from `v0` at its start to `v1` at its end: for a
/// body slowing down, the profile of pure quadratic drag
/// `v0 / (1 + s t)`, for which the drag impulse is then exact; for one
/// speeding up (gravity wins), linear.
struct SpeedProfile {
    v0: f64,
    v1: f64,
    dt: f64,
    /// Whether the drag scales with the squared speed (the body translates;
    /// its rotation moves no point by more than 1e-3 of the translation).
    /// Otherwise the drag is sampled at the actual twist and integrated as is.
    homogeneous: bool,
    /// `s` of the hyperbolic profile, 1/s; `None` for the linear one.
    rate: Option<f64>,
}

impl SpeedProfile {
    fn new(v0: f64, v1: f64, dt: f64, homogeneous: bool) -> Self {
        let rate = (v1 > 0.0 && v1 < v0).then(|| (v0 / v1 - 1.0) / dt);
        SpeedProfile {
            v0,
            v1,
            dt,
            homogeneous,
            rate,
        }
    }

    /// The weight of a sample over `[a, b]`: the integral of the squared
    /// speed for a homogeneous drag (samples are per squared speed), else the
    /// length of the interval, s.
    fn weight(&self, a: f64, b: f64) -> f64 {
        if self.homogeneous {
            self.squared_integral(a, b)
        } else {
            b - a
        }
    }

    /// Speed at time `t` into the step, m/s.
    fn at(&self, t: f64) -> f64 {
        match self.rate {
            Some(s) => self.v0 / (1.0 + s * t),
            None => self.v0 + (self.v1 - self.v0) * t / self.dt,
        }
    }

    /// The integral of the squared speed from `a` to `b`, m^2/s.
    fn squared_integral(&self, a: f64, b: f64) -> f64 {
        if self.v1 <= 0.0 {
            return 0.0; // the medium stops the body within the step
        }
        match self.rate {
            Some(s) => self.v0 * self.v0 / s * (1.0 / (1.0 + s * a) - 1.0 / (1.0 + s * b)),
            None => {
                let slope = (self.v1 - self.v0) / self.dt;
                if slope.abs() * self.dt <= 1e-12 * self.v1 {
                    self.v0 * self.v0 * (b - a)
                } else {
                    let at = |t: f64| self.v0 + slope * t;
                    (at(b).powi(3) - at(a).powi(3)) / (3.0 * slope)
                }
            }
        }
    }
}

/// A drag evaluation at one instant of the step, per squared speed: total
/// (about the centre of mass) and per collider.
struct DragSample {
    tau: f64,
    total: Wrench,
    parts: Vec<Part>,
}

/// Samples the drag per squared speed `D` over `[0, dt]`, adaptively; the
/// impulse then follows for any speed profile ([`DragSamples::impulse`]).
///
/// The drag is `D(t) v(t)^2`, `v(t)` the speed profile and `D` the drag per
/// squared speed at the pose of time `t` (which `eval(t, speed)` gives at that
/// speed). Over a panel, `D` is taken linear between its ends and the squared
/// speed integrated exactly: exact for pure drag, second order where `D` is
/// smooth. An interval is halved while that estimate and the one from its two
/// halves differ by more than 1e-3 of the step's drag impulse or `tolerance`
/// (N s), whichever is larger, both scaled to the interval, so that a flat
/// face entering the sand mid-step is caught at its crossing time.
fn integrate_drag(
    profile: &SpeedProfile,
    dt: f64,
    tolerance: f64,
    mut eval: impl FnMut(f64, f64) -> Option<(Wrench, Vec<Part>)>,
) -> Option<DragSamples> {
    let mut sample = |tau: f64| -> Option<DragSample> {
        // Per squared speed: at zero speed taken at the larger end speed. At
        // the actual twist otherwise (the rotation drags at any speed).
        let speed = match profile.at(tau) {
            s if s > 0.0 || !profile.homogeneous => s.max(0.0),
            _ => profile.v1.max(profile.v0).max(f64::MIN_POSITIVE.sqrt()),
        };
        let (total, parts) = eval(tau, speed)?;
        let per = if profile.homogeneous {
            1.0 / (speed * speed)
        } else {
            1.0
        };
        Some(DragSample {
            tau,
            total: scaled(&total, per),
            parts: parts
                .into_iter()
                .map(|(i, w, st)| (i, scaled(&w, per), st))
                .collect(),
        })
    };
    // The impulse of an interval with D linear between its ends.
    let panel = |a: &DragSample, b: &DragSample| -> f64 { profile.weight(a.tau, b.tau) * 0.5 };
    let mut samples = vec![sample(0.0)?, sample(dt / 2.0)?, sample(dt)?];
    // The scale of the step's drag impulse, from the first three samples.
    let scale = {
        let (a, m, b) = (&samples[0], &samples[1], &samples[2]);
        ((a.total.force + m.total.force) * panel(a, m)
            + (m.total.force + b.total.force) * panel(m, b))
        .norm()
    };
    // (start, middle, end) sample indices and depth.
    let mut stack = vec![(0usize, 1usize, 2usize, 1u32)];
    let mut panels = Vec::new();
    while let Some((ia, im, ib, depth)) = stack.pop() {
        let (a, m, b) = (&samples[ia], &samples[im], &samples[ib]);
        let difference = |f: fn(&Wrench) -> Vector3<f64>| {
            ((f(&a.total) + f(&b.total)) * panel(a, b)
                - (f(&a.total) + f(&m.total)) * panel(a, m)
                - (f(&m.total) + f(&b.total)) * panel(m, b))
            .norm()
        };
        let allowed = (tolerance + DRAG_IMPULSE_TOLERANCE * scale) * (b.tau - a.tau) / dt;
        // Torques are compared as N m s per metre of lever.
        let converged = difference(|w| w.force) <= allowed && difference(|w| w.torque) <= allowed;
        if converged || depth >= DRAG_MAX_DEPTH {
            panels.push((ia, im));
            panels.push((im, ib));
            continue;
        }
        let (ta, tm, tb) = (a.tau, m.tau, b.tau);
        let left = sample((ta + tm) / 2.0)?;
        let right = sample((tm + tb) / 2.0)?;
        samples.push(left);
        samples.push(right);
        let (il, ir) = (samples.len() - 2, samples.len() - 1);
        stack.push((ia, il, im, depth + 1));
        stack.push((im, ir, ib, depth + 1));
    }
    Some(DragSamples { samples, panels })
}

/// The drag per squared speed sampled over a step, and the panels (pairs of
/// sample indices) that cover it.
struct DragSamples {
    samples: Vec<DragSample>,
    panels: Vec<(usize, usize)>,
}

impl DragSamples {
    /// The impulse of a homogeneous (per squared speed) drag over the step
    /// for a body starting at speed `v0` (m/s) along `direction`, with the
    /// other accelerations along it summing to `other` (m/s^2): panel by
    /// panel, the speed decays as under pure drag with the panel's mean drag
    /// (`v / (1 + kappa v t)`, whose squared speed integrates to
    /// `v^2 t / (1 + kappa v t)`), with `other` added half before and half
    /// after (Strang splitting).
    fn impulse_along(
        &self,
        v0: f64,
        other: f64,
        mass: f64,
        direction: &Vector3<f64>,
    ) -> (Wrench, Vec<Part>) {
        let mut speed = v0;
        self.integrate(|x, y| {
            let t = y.tau - x.tau;
            speed = (speed + other * t / 2.0).max(0.0);
            let mean = (x.total.force + y.total.force) * 0.5;
            let kappa = (-mean.dot(direction) / mass).max(0.0);
            let decay = 1.0 + kappa * speed * t;
            let weight = 0.5 * speed * speed * t / decay;
            speed = (speed / decay + other * t / 2.0).max(0.0);
            weight
        })
    }

    /// The impulse over the step for the speed `profile` (N s, N m s about
    /// the centre of mass) and its per-collider shares.
    fn impulse(&self, profile: &SpeedProfile) -> (Wrench, Vec<Part>) {
        self.integrate(|x, y| profile.weight(x.tau, y.tau) * 0.5)
    }

    /// The sum over the panels, in time order, of the panel's end samples
    /// times `weight(start, end)`, for the total and each collider (whose
    /// counters are those of the last sample).
    fn integrate(
        &self,
        mut weight: impl FnMut(&DragSample, &DragSample) -> f64,
    ) -> (Wrench, Vec<Part>) {
        let mut panels = self.panels.clone();
        panels.sort_by(|a, b| self.samples[a.0].tau.total_cmp(&self.samples[b.0].tau));
        let first = &self.samples[0];
        let mut impulse = Wrench::zero(first.total.point);
        let mut shares: Vec<Part> = first
            .parts
            .iter()
            .map(|(i, w, st)| (*i, Wrench::zero(w.point), *st))
            .collect();
        for (ia, ib) in panels {
            let (x, y) = (&self.samples[ia], &self.samples[ib]);
            let w = weight(x, y);
            impulse.force += (x.total.force + y.total.force) * w;
            impulse.torque += (x.total.torque + y.total.torque) * w;
            for (share, (px, py)) in shares.iter_mut().zip(x.parts.iter().zip(&y.parts)) {
                share.1.force += (px.1.force + py.1.force) * w;
                share.1.torque += (px.1.torque + py.1.torque) * w;
                share.2 = py.2;
            }
        }
        (impulse, shares)
    }
}

fn scaled(w: &Wrench, factor: f64) -> Wrench {
    Wrench {
        force: w.force * factor,
        torque: w.torque * factor,
        point: w.point,
    }
}

/// The mark that [`Granular::granular`] puts in the top 16 bits of a
/// collider's `user_data` (the low 112 bits stay yours).
pub const GRANULAR_TAG: u128 = 0x5A4D_u128 << 112;
const GRANULAR_TAG_MASK: u128 = 0xFFFF_u128 << 112;

/// Marks a collider builder as touching the sand, for
/// [`GranularForces::track_marked`].
pub trait Granular {
    /// This collider interacts with the granular medium.
    fn granular(self) -> Self;
}

impl Granular for rapier3d::prelude::ColliderBuilder {
    fn granular(mut self) -> Self {
        self.user_data = (self.user_data & !GRANULAR_TAG_MASK) | GRANULAR_TAG;
        self
    }
}

/// One collider's share of an evaluation: index into `tracked`, its wrench
/// (torque about the collider origin) and the kernel's counters.
type Part = (usize, Wrench, EvalStats);

/// Buffers reused by every step (no allocation per step once warm).
#[derive(Default)]
struct Scratch {
    parts: Vec<Part>,
    extra: Vec<Part>,
    key: Vec<u64>,
}

/// The wrench the medium exerts on a dynamic body this step, from the law's
/// wrench `law` (torque about the centre of mass) and the free twist
/// (`v_free`, `w`); returns it with the factor by which the law's wrench was
/// scaled (for the per-collider read-back).
///
/// If the law's wrench can dissipate the whole kinetic energy of the free twist
/// within the step (`-(v.F + w.T) dt >= v.M v + w.I w`), the medium holds the
/// body: the wrench that brings the twist exactly to zero. Otherwise the law's
/// wrench applies, scaled by `lambda = min(1, -(u.J)/(J.M^-1 J))` so that it
/// cannot carry the velocity past zero along `M^-1 J`. Either way the kinetic
/// energy after the step does not exceed that of the free twist.
fn resist(
    body: &rapier3d::prelude::RigidBody,
    law: &Wrench,
    v_free: &Vector3<f64>,
    w: &Vector3<f64>,
    dt: f64,
) -> (f64, Wrench) {
    let mass = body.mass() as f64;
    let inv_inertia = inverse_inertia(body);
    let zero = (0.0, Wrench::zero(law.point));
    if mass <= 0.0 || dt <= 0.0 {
        return zero;
    }
    if holds(body, law, v_free, w, dt) {
        // Hold: cancel the free twist exactly. Components below f32's smallest
        // normal number are left alone: rapier cannot apply so small a change
        // exactly (subnormal rounding), and cancelling them would swap their
        // sign every step instead of letting the body rest bit-identically.
        let normal = |x: f64| {
            if x.abs() < f32::MIN_POSITIVE as f64 {
                0.0
            } else {
                x
            }
        };
        let force = -v_free.map(normal) * (mass / dt);
        let torque = -inertia_times(body, &w.map(normal)) / dt;
        let f2 = law.force.norm_squared();
        let scale = if f2 > 0.0 {
            (force.dot(&law.force) / f2).max(0.0)
        } else {
            0.0
        };
        return (
            scale,
            Wrench {
                force,
                torque,
                point: law.point,
            },
        );
    }
    let j_lin = law.force * dt;
    let j_ang = law.torque * dt;
    let quad = j_lin.dot(&(j_lin / mass)) + j_ang.dot(&(inv_inertia * j_ang));
    let work = -(v_free.dot(&j_lin) + w.dot(&j_ang));
    if quad.is_nan() || quad <= 0.0 {
        return zero;
    }
    let lambda = (work / quad).clamp(0.0, 1.0);
    (
        lambda,
        Wrench {
            force: law.force * lambda,
            torque: law.torque * lambda,
            point: law.point,
        },
    )
}

/// How far a body can move before its predicted pose.
struct Motion {
    /// Centre of mass, world frame, m.
    com: Point3<f64>,
    /// Largest speed of the centre of mass over the step, m/s.
    speed: f64,
    /// Angular speed, rad/s.
    spin: f64,
    /// How far ahead the pose is predicted, s.
    ahead: f64,
}

/// The world inertia tensor of `body` times `w` (through a pseudo-inverse of
/// rapier's inverse inertia; zero if even that fails).
fn inertia_times(body: &rapier3d::prelude::RigidBody, w: &Vector3<f64>) -> Vector3<f64> {
    // A pseudo-inverse: rapier zeroes the inverse inertia of locked axes,
    // whose rotation then carries no kinetic energy, while the free axes keep theirs.
    let inv = inverse_inertia(body);
    let eps = 1e-12 * inv.norm();
    inv.pseudo_inverse(eps)
        .ok()
        .filter(|m| m.iter().all(|x| x.is_finite()))
        .map_or_else(Vector3::zeros, |i| i * w)
}

/// Whether the law's wrench `law` (torque about the centre of mass) can
/// dissipate the whole kinetic energy of the free twist within the step:
/// `-(v.F + w.T) dt >= v.M v + w.I w` (see [`resist`]).
fn holds(
    body: &rapier3d::prelude::RigidBody,
    law: &Wrench,
    v_free: &Vector3<f64>,
    w: &Vector3<f64>,
    dt: f64,
) -> bool {
    let mass = body.mass() as f64;
    if mass <= 0.0 || dt <= 0.0 {
        return false;
    }
    let needed = mass * v_free.norm_squared() + w.dot(&inertia_times(body, w));
    let available = -(v_free.dot(&law.force) + w.dot(&law.torque)) * dt;
    needed > 0.0 && available >= needed
}

/// What `apply` knows of the coming step.
struct Step {
    /// Gravity, m/s^2, world frame.
    gravity: Vector3<f64>,
    /// Time step, s.
    dt: f64,
    /// How far ahead the pose is predicted, s.
    ahead: f64,
    /// Rapier's substep `dt / num_solver_iterations`, s.
    substep: f64,
}

/// World-frame inverse inertia tensor of a body (1/(kg m^2)).
fn inverse_inertia(body: &rapier3d::prelude::RigidBody) -> Matrix3<f64> {
    let i = body.mass_properties().effective_world_inv_inertia;
    let c = |x: f32| x as f64;
    Matrix3::new(
        c(i.m11),
        c(i.m12),
        c(i.m13),
        c(i.m12),
        c(i.m22),
        c(i.m23),
        c(i.m13),
        c(i.m23),
        c(i.m33),
    )
}
