//! Building the rapier world of a scene: z-up gravity, the scene's time step
//! and substeps, the bed's floor, the bodies and the robots.

pub(crate) mod body;
mod place;
pub(crate) mod robot;

use std::collections::HashSet;

use rapier3d::prelude::{ColliderBuilder, PhysicsWorld, RigidBodyBuilder, Vector};
use sandsim_rapier::GranularForces;
use sandsim_rapier::adapter::vector_to_rapier;

pub(crate) use place::Place;

use crate::error::SceneError;
use crate::model::Scene;
use crate::sim::Sim;

impl Sim {
    /// Builds the world of `scene` (validated again first): every body's
    /// facet mesh (generated at its resolution, read from its file, or sized
    /// for its force tolerance), one rapier body per scene body, each robot
    /// from its URDF with servos and its controller, and a fixed slab for
    /// the bed's floor. Dynamic bodies start with the scene's velocity handed
    /// to rapier half a substep behind ([`sandsim_rapier::staggered_velocity`]),
    /// unless the medium holds them where they start. The step is checked
    /// against the world's time scales ([`time_scales`](crate::time_scales)):
    /// refused past a hard limit, noted ([`Sim::notes`]) past a sensible one.
    pub fn build(scene: &Scene) -> Result<Sim, SceneError> {
        let checked = scene.check()?;
        let mut world = PhysicsWorld::new();
        world.gravity = vector_to_rapier(&checked.gravity);
        world.integration_parameters.dt = scene.simulation.timestep as f32;
        world.integration_parameters.num_solver_iterations = scene.simulation.substeps as usize;
        // rapier caps every body's speed at 400 m/s by default, silently; a
        // scene's speeds are bounded by its own checks (SPEED_MAX) instead.
        world.integration_parameters.normalized_max_linear_velocity = f32::MAX;
        let floor = scene.medium.floor;
        if let Some(floor) = floor {
            // A slab 2 m thick and 2 km wide whose top is the floor.
            let bed = world
                .bodies
                .insert(RigidBodyBuilder::fixed().translation(Vector::new(
                    0.0,
                    0.0,
                    (floor - 1.0) as f32,
                )));
            world.colliders.insert_with_parent(
                ColliderBuilder::cuboid(1e3, 1e3, 1.0),
                bed,
                &mut world.bodies,
            );
        }
        let mut sand = GranularForces::new(checked.medium.clone());
        sand.set_leading_rounds(scene.simulation.leading_rounds as usize);
        let mut bodies = Vec::with_capacity(checked.bodies.len());
        for (b, model) in checked.bodies.iter().zip(&scene.bodies) {
            let place = Place::new(&scene.file, b.field());
            bodies.push(body::insert(
                b,
                &model.name,
                &checked.medium,
                &checked.gravity,
                floor,
                &mut world,
                &mut sand,
                &place,
            )?);
        }
        if !scene.robots.is_empty() {
            // Rapier sweeps every fast body's colliders for tunnelling (CCD),
            // recomputing a convex hull's mass properties each time: for robot
            // legs whirling through sand that was most of the step. Nothing here
            // can tunnel: the sand is no collider and the floor slab is 2 m thick.
            world.integration_parameters.max_ccd_substeps = 0;
        }
        let mut names = HashSet::new();
        let described = checked
            .robots
            .iter()
            .zip(&scene.robots)
            .map(|(c, r)| robot::describe_robot(r, c, scene, &mut names))
            .collect::<Result<Vec<_>, _>>()?;
        let mut robots = Vec::with_capacity(described.len());
        for ((c, r), d) in checked.robots.iter().zip(&scene.robots).zip(described) {
            robots.push(robot::insert(r, c, d, scene, &mut world, &mut sand)?);
        }
        let mut sim = Sim::new(
            scene,
            checked.medium,
            checked.gravity,
            world,
            sand,
            bodies,
            robots,
        );
        // Past a hard limit the step is refused; past a sensible one, noted.
        sim.step_notes = crate::timestep::check(&sim, scene.simulation.timestep)?;
        Ok(sim)
    }
}
