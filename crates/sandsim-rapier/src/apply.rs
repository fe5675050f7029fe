//! One step of the plugin: for every body with tracked colliders, cull,
//! predict, reuse or evaluate, then hold or clamp, and hand rapier the
//! wrench (see the crate doc for the order and the guarantees).

use nalgebra::Point3;
use rapier3d::prelude::{ColliderSet, IntegrationParameters, RigidBody, RigidBodySet, Vector};
use sandsim_law::{EvalStats, Wrench};

use crate::adapter::{isometry_from_rapier, vector_from_rapier, vector_to_rapier};
use crate::cull::{above_surface, surely_above, Motion};
use crate::drag::quasi_static_and_drag;
use crate::evaluate::BodyEvaluator;
use crate::hold::BodyInertia;
use crate::predict::{Before, Step, Twist};
use crate::stats::PluginStats;
use crate::tracked::Group;
use crate::tracking::{GranularForces, Scratch};

impl GranularForces {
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
        self.stats.steps += 1;
        let step = Step::new(params, gravity);
        // Grouped by body once, in `track`.
        let mut groups = std::mem::take(&mut self.groups);
        let mut scratch = std::mem::take(&mut self.scratch);
        for group in &mut groups {
            self.apply_body(bodies, colliders, group, &step, &mut scratch);
        }
        self.groups = groups;
        self.scratch = scratch;
    }

    /// A step whose state or result was not finite: no granular force at all.
    fn reject(&mut self, group: &mut Group, body: &mut RigidBody, dynamic: bool) {
        self.rejected += 1;
        if dynamic {
            body.reset_forces(false);
            body.reset_torques(false);
        }
        group.forced = false;
        group.last = None;
        group.key.invalidate();
        group.before = None;
    }

    /// A body wholly above the sand this step: zero wrench, nothing evaluated;
    /// the user forces of `body` (given if it has any) are reset.
    fn cull(&mut self, group: &mut Group, com: Vector, body: Option<&mut RigidBody>) {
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
        group.key.invalidate();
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
        let surface = self.medium.surface();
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
        let members = &group.members;
        if surely_above(
            &self.tracked,
            colliders,
            members,
            body,
            step,
            horizon,
            surface,
        ) {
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
        let g = step.gravity * body.gravity_scale() as f64;
        // Kinematic bodies: the law at the current pose and velocity.
        let ahead = if dynamic { step.ahead } else { 0.0 };
        let world_from_body = isometry_from_rapier(body.position());
        let com = Point3::from(vector_from_rapier(body.mass_properties().world_com));
        let following = group.before.as_ref().filter(|_| group.follow);
        let twist = Twist::predict(body, dynamic, following, &g, dt);
        let speed = twist.v.norm().max(twist.v_free.norm());
        let culled = speed.is_finite()
            && twist.w.norm().is_finite()
            && above_surface(
                &self.tracked,
                colliders,
                members,
                &world_from_body,
                &Motion {
                    com,
                    speed,
                    spin: twist.w.norm(),
                    ahead: horizon,
                },
                surface,
            );
        if culled {
            let com = body.mass_properties().world_com;
            self.cull(group, com, dynamic.then_some(body));
            return;
        }
        group.culled = false;
        // Bit-identical inputs give a bit-identical result: a body at rest in
        // the sand (rapier leaves its pose and twist unchanged) reuses the last
        // step's wrench without evaluating the law.
        scratch.key.fill(
            body,
            colliders,
            members.iter().map(|&i| self.tracked[i].collider),
            [dt, ahead, g.x, g.y, g.z],
            following,
        );
        let before = |applied: &Wrench| Before {
            linvel: twist.v,
            angvel: twist.w,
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
        let mut eval = BodyEvaluator {
            tracked: &self.tracked,
            colliders,
            members,
            world_from_body,
            com,
            v: twist.v,
            options: self.options,
            counted: PluginStats::default(),
        };
        // From here on the law and the hold see the free twist.
        let (v_free, w) = (twist.v_free, twist.w_free);
        let still = nalgebra::Vector3::zeros();
        let inertia = dynamic.then(|| BodyInertia::of(body));
        let Scratch { shares, extra, .. } = scratch;
        let evaluated = match (&self.split, &inertia) {
            (Some((quasi, drag)), Some(inertia)) => quasi_static_and_drag(
                &mut eval, quasi, drag, inertia, &twist, step, &g, shares, extra,
            ),
            (_, Some(_)) => eval.at(&self.medium, &v_free, &w, ahead, &still, shares),
            // Kinematic: the law at the current pose and velocity.
            _ => eval.at(&self.medium, &v_free, &w, 0.0, &still, shares),
        };
        let counted = eval.counted;
        self.stats.merge(&counted);
        let total = match evaluated {
            Some(total) if total.is_finite() => total,
            _ => {
                self.reject(group, body, dynamic);
                return;
            }
        };
        // The torque is about the (current) centre of mass, where rapier applies it.
        let (scale, applied) = match &inertia {
            Some(inertia) => inertia.resist(&total, &v_free, &w, dt),
            None => (1.0, total),
        };
        for share in shares.iter() {
            let t = &mut self.tracked[share.tracked];
            t.last = Some(Wrench {
                force: share.wrench.force * scale,
                torque: share.wrench.torque * scale,
                point: share.wrench.point,
            });
            t.stats = share.stats;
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
fn set_user_wrench(body: &mut RigidBody, applied: &Wrench) -> bool {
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
