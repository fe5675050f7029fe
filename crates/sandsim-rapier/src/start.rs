//! The velocity a dynamic body starts with: rapier's velocity lags its
//! position by half a substep, so a body is handed its start velocity less
//! half a substep of the acceleration it has at the start. That acceleration
//! is gravity's, unless the medium holds the body where it starts: then it
//! is none, and the body does not move at all.

use nalgebra::Point3;
use rapier3d::prelude::{
    ColliderSet, IntegrationParameters, RigidBodyHandle, RigidBodySet, Vector,
};

use crate::adapter::{isometry_from_rapier, vector_from_rapier};
use crate::evaluate::BodyEvaluator;
use crate::hold::BodyInertia;
use crate::predict::{staggered_velocity, Step};
use crate::stats::PluginStats;
use crate::tracking::GranularForces;

impl GranularForces {
    /// The velocity to hand rapier for the dynamic body `body`, placed where
    /// it starts with its colliders tracked, that should start at `velocity`
    /// (m/s, of its centre of mass, world frame) under `gravity` (m/s^2) in
    /// steps of `params`.
    ///
    /// Usually [`staggered_velocity`] under gravity (times the body's gravity
    /// scale). But if the medium holds the body where it starts (its
    /// quasi-static resistance, for the motion gravity gives it, can stop
    /// it within the first step, as for a body placed at rest in the sand
    /// with less load than the yield force there), it starts in balance: no
    /// acceleration, so `velocity` unchanged. Staggered by gravity instead,
    /// such a body at rest would start with half a substep of upward speed
    /// that the hold stops only at the end of the step: it would rise by
    /// `g h^2 (N - 1) / 4` (11 um at 5 ms with 4 substeps), pushed out of
    /// the sand.
    ///
    /// Kinematic bodies, and bodies this plugin does not know, get
    /// `velocity` and the gravity-staggered velocity respectively.
    ///
    /// ```
    /// use rapier3d::prelude::*;
    /// use sandsim_rapier::GranularForces;
    ///
    /// let mut bodies = RigidBodySet::new();
    /// let mut colliders = ColliderSet::new();
    /// let gravity = Vector::new(0.0, 0.0, -9.81);
    /// let params = IntegrationParameters { dt: 5e-3, ..IntegrationParameters::default() };
    /// // A 0.1 kg ball of 2 cm radius, its lowest point 4 cm deep: held.
    /// let ball = bodies.insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.0, 0.0, -0.02)));
    /// let collider = ColliderBuilder::ball(0.02).mass(0.1);
    /// let foot = colliders.insert_with_parent(collider, ball, &mut bodies);
    /// let mut sand = GranularForces::new(sandsim_law::Medium::default());
    /// sand.track(&colliders, foot, Some(0.002)).unwrap();
    /// let v = sand.start_velocity(&bodies, &colliders, ball, Vector::ZERO, &params, gravity);
    /// assert_eq!(v, Vector::ZERO);
    /// ```
    pub fn start_velocity(
        &self,
        bodies: &RigidBodySet,
        colliders: &ColliderSet,
        body: RigidBodyHandle,
        velocity: Vector,
        params: &IntegrationParameters,
        gravity: Vector,
    ) -> Vector {
        let Some(rb) = bodies.get(body) else {
            return velocity;
        };
        if !rb.is_dynamic() {
            return velocity;
        }
        let staggered = staggered_velocity(velocity, gravity * rb.gravity_scale(), params);
        let Some(group) = self.group_index.get(&body).map(|&g| &self.groups[g]) else {
            return staggered;
        };
        let step = Step::new(params, gravity);
        let g = step.gravity * rb.gravity_scale() as f64;
        let v = vector_from_rapier(velocity);
        let w = vector_from_rapier(rb.angvel());
        let v_free = v + g * step.dt;
        let mut eval = BodyEvaluator {
            tracked: &self.tracked,
            colliders,
            members: &group.members,
            world_from_body: isometry_from_rapier(rb.position()),
            com: Point3::from(vector_from_rapier(rb.mass_properties().world_com)),
            v,
            spin: None,
            options: self.options,
            counted: PluginStats::default(),
        };
        // The quasi-static term alone: drag only adds to what holds a body.
        let medium = self.split.as_ref().map_or(&self.medium, |(quasi, _)| quasi);
        let mut shares = Vec::new();
        let still = nalgebra::Vector3::zeros();
        let law = eval.at(medium, &v_free, &w, step.ahead, &still, &mut shares);
        match law {
            Some(law)
                if law.is_finite() && BodyInertia::of(rb).holds(&law, &v_free, &w, step.dt) =>
            {
                velocity
            }
            _ => staggered,
        }
    }
}
