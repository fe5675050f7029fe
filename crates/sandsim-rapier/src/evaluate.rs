//! The law on every tracked collider of one body, at a pose predicted some
//! time into the step.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::ColliderSet;
use sandsim_law::{try_evaluate_with, BodyState, Effect, EvalOptions, EvalStats, Medium, Wrench};

use crate::adapter::collider_offset;
use crate::stats::PluginStats;
use crate::tracked::Tracked;

/// One collider's share of an evaluation.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Share {
    /// Index of the collider in the plugin's tracked list.
    pub tracked: usize,
    /// Its wrench, torque about the collider origin.
    pub wrench: Wrench,
    /// What the kernel did for it.
    pub stats: EvalStats,
}

/// Evaluates the law on one body's tracked colliders.
pub(crate) struct BodyEvaluator<'a> {
    pub tracked: &'a [Tracked],
    pub colliders: &'a ColliderSet,
    pub members: &'a [usize],
    /// The body's pose now.
    pub world_from_body: Isometry3<f64>,
    /// Its centre of mass now, world frame, m.
    pub com: Point3<f64>,
    /// The velocity of its centre of mass now, m/s.
    pub v: Vector3<f64>,
    /// The spin that carries its pose `tau` on, rad/s; `None`: the twist's.
    pub spin: Option<Vector3<f64>>,
    pub options: EvalOptions,
    /// What the evaluations did.
    pub counted: PluginStats,
}

impl BodyEvaluator<'_> {
    /// The law in `medium` on every tracked collider of the body for a twist
    /// (`v_com` of the centre of mass, m/s; `w`, rad/s) at the pose `tau`
    /// seconds on (translated by `v tau + accel tau^2 / 2`, rotated by
    /// `spin tau`, or `w tau`, about the centre of mass). Returns the total wrench about the current
    /// centre of mass; the per-collider wrenches, about each collider's
    /// current origin, go to `shares`. `None` if an evaluation was refused.
    pub fn at(
        &mut self,
        medium: &Medium,
        v_com: &Vector3<f64>,
        w: &Vector3<f64>,
        tau: f64,
        accel: &Vector3<f64>,
        shares: &mut Vec<Share>,
    ) -> Option<Wrench> {
        shares.clear();
        let com = self.com;
        let shift = self.v * tau + accel * (0.5 * tau * tau);
        let moved = Translation3::from(shift)
            * Isometry3::rotation_wrt_point(
                UnitQuaternion::from_scaled_axis(self.spin.unwrap_or(*w) * tau),
                com,
            );
        let com_then = com + shift;
        let mut total = Wrench::zero(com);
        for &i in self.members {
            let t = &self.tracked[i];
            let Some(collider) = self.colliders.get(t.collider) else {
                continue;
            };
            let world_from_collider_now = self.world_from_body * collider_offset(collider);
            let world_from_collider = moved * world_from_collider_now;
            let origin = Point3::from(world_from_collider.translation.vector);
            let state = BodyState {
                world_from_body: world_from_collider,
                // rapier's linvel is that of the centre of mass.
                linear_velocity: v_com + w.cross(&(origin - com_then)),
                angular_velocity: *w,
            };
            let e = try_evaluate_with(medium, &t.facets, &state, &self.options).ok()?;
            self.counted.add(&e.stats);
            if medium.has(Effect::InertialDrag) && medium.drag_density() > 0.0 {
                self.counted.drag_evaluations += 1;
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
            shares.push(Share {
                tracked: i,
                wrench: Wrench {
                    force: e.wrench.force,
                    torque: e.wrench.torque_about(&origin),
                    point: origin_now,
                },
                stats: e.stats,
            });
        }
        Some(total)
    }

    /// How far a point of the body can be from its centre of mass, m (the
    /// tracked colliders' bounding spheres).
    pub fn lever(&self) -> f64 {
        self.members
            .iter()
            .filter_map(|&i| {
                let t = &self.tracked[i];
                let c = self.colliders.get(t.collider)?;
                let center = self.world_from_body * (collider_offset(c) * t.facets.center());
                Some((center - self.com).norm() + t.facets.center_radius())
            })
            .fold(0.0, f64::max)
    }
}
