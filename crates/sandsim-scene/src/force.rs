//! The granular wrench on every body and robot foot of a scene at its
//! initial state, without stepping (`sandsim force`).

use std::collections::HashSet;

use nalgebra::{Point3, Vector3};
use rapier3d::prelude::PhysicsWorld;
use sandsim_law::{BodyState, Effect, FacetMesh, Wrench, try_evaluate};
use sandsim_rapier::GranularForces;
use sandsim_rapier::adapter::isometry_from_rapier;
use serde::Serialize;

use crate::build::Place;
use crate::build::body::{body_facets_of, body_mesh};
use crate::build::robot::describe_robot;
use crate::error::SceneError;
use crate::model::Scene;

/// The initial wrenches of a scene (N, N m, world frame).
#[derive(Clone, Debug, Serialize)]
pub struct InitialWrenches {
    /// Per body: torque about the body origin.
    pub bodies: Vec<BodyWrench>,
    /// Per robot: each foot pressed straight down at the initial pose
    /// (joints at zero), torque about the link origin.
    pub robots: Vec<RobotWrenches>,
}

/// The wrench on one body.
#[derive(Clone, Debug, Serialize)]
pub struct BodyWrench {
    /// The body's name.
    pub name: String,
    /// Force, N.
    pub force: [f64; 3],
    /// Torque, N m.
    pub torque: [f64; 3],
    /// Facets of its mesh.
    pub facets: usize,
    /// Of which wholly or partly below the surface.
    pub submerged_facets: usize,
}

/// A foot's wrench, named by its link.
#[derive(Clone, Debug, Serialize)]
pub struct FootWrench {
    /// Link name.
    pub link: String,
    /// Force, N.
    pub force: [f64; 3],
    /// Torque about the link origin, N m.
    pub torque: [f64; 3],
    /// Facets of the foot's meshes.
    pub facets: usize,
    /// Of which wholly or partly below the surface.
    pub submerged_facets: usize,
}

/// One robot's feet.
#[derive(Clone, Debug, Serialize)]
pub struct RobotWrenches {
    /// The robot's name.
    pub name: String,
    /// Per foot, in link order.
    pub feet: Vec<FootWrench>,
}

/// The granular wrench on every body of `scene` at its initial state, and on
/// every robot foot pressed straight down at the robot's initial pose (the
/// yield of the quasi-static terms: no drag, nothing moves).
pub fn initial_wrenches(scene: &Scene) -> Result<InitialWrenches, SceneError> {
    let checked = scene.check()?;
    let mut bodies = Vec::new();
    for b in &checked.bodies {
        let place = Place::new(&scene.file, b.field());
        let (mesh, _) = body_mesh(b, &place)?;
        let facets = body_facets_of(b, mesh, &place)?;
        let state = BodyState {
            world_from_body: b.world_from_body,
            linear_velocity: b.velocity,
            angular_velocity: b.angular_velocity,
        };
        let e = try_evaluate(&checked.medium, &facets, &state)
            .map_err(|err| place.whole(err.to_string()))?;
        bodies.push(BodyWrench {
            name: scene.bodies[b.index].name.clone(),
            force: e.wrench.force.into(),
            torque: e.wrench.torque.into(),
            facets: facets.len(),
            submerged_facets: e.stats.submerged_facets,
        });
    }
    let mut robots = Vec::new();
    let mut names = HashSet::new();
    for (c, r) in checked.robots.iter().zip(&scene.robots) {
        let place = Place::new(&scene.file, c.field());
        let described = describe_robot(r, c, scene, &mut names)?;
        let mut world = PhysicsWorld::new();
        let mut sand = GranularForces::new(checked.medium.clone());
        let handles = described
            .description
            .insert(&mut world, &mut sand, &c.world_from_root, true, r.joints)
            .map_err(|e| place.at("urdf", e.to_string()))?;
        let effects = checked.medium.effects().without(Effect::InertialDrag);
        let medium = checked
            .medium
            .with_effects(effects)
            .map_err(|e| place.at("urdf", e.to_string()))?;
        let mut feet = Vec::new();
        for (foot, h) in described.description.feet.iter().zip(&handles.feet) {
            let pose = isometry_from_rapier(world.bodies[h.body].position());
            let mut total = Wrench::zero(Point3::from(pose.translation.vector));
            let (mut facets, mut submerged) = (0, 0);
            for part in &foot.parts {
                let mesh = FacetMesh::new(part.clone())
                    .map_err(|e| place.at("feet", format!("link {:?}: {e}", foot.link)))?;
                let state = BodyState::translating(pose, -Vector3::z());
                let e = try_evaluate(&medium, &mesh, &state)
                    .map_err(|e| place.at("position", format!("link {:?}: {e}", foot.link)))?;
                total = total + e.wrench;
                facets += mesh.len();
                submerged += e.stats.submerged_facets;
            }
            feet.push(FootWrench {
                link: foot.link.clone(),
                force: total.force.into(),
                torque: total.torque.into(),
                facets,
                submerged_facets: submerged,
            });
        }
        robots.push(RobotWrenches {
            name: described.name,
            feet,
        });
    }
    Ok(InitialWrenches { bodies, robots })
}
