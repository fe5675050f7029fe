//! Inserting a checked robot into a rapier world: one multibody (or rigid
//! bodies held by impulse joints), mesh collision shapes as convex hulls, no
//! self-collision, feet tracked by the granular plugin.

use std::path::{Path, PathBuf};

use nalgebra::Isometry3;
use rapier3d::prelude::{
    ColliderBuilder, ColliderHandle, Group, ImpulseJointHandle, InteractionGroups,
    InteractionTestMode, MultibodyJointHandle, PhysicsWorld, RigidBodyHandle,
};
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot};
use sandsim_rapier::adapter::{isometry_to_rapier, vector_to_rapier};
use sandsim_rapier::GranularForces;

use crate::describe::{geometry_mesh, pose};
use crate::urdf_rs::Geometry;
use crate::{RobotDescription, UrdfError};

/// Most vertices of the convex hull that stands for a mesh collision shape
/// in rapier's contacts.
pub const HULL_VERTICES_MAX: usize = 96;

/// Collision groups of a robot's collision shapes: they collide with
/// everything but robot links (no self-collision, no robot-robot contact).
pub const ROBOT_GROUPS: InteractionGroups = InteractionGroups::new(
    Group::GROUP_32,
    Group::ALL.difference(Group::GROUP_32),
    InteractionTestMode::And,
);

/// How a robot's joints are simulated in rapier (a scene's `joints =
/// "multibody" | "impulse"`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointModel {
    /// One multibody in joint coordinates (reduced coordinates): the joints
    /// hold exactly, the joint-space mass matrix is built and factored every
    /// substep.
    #[default]
    Multibody,
    /// A rigid body per link, held together by impulse joints that rapier's
    /// solver enforces iteratively with the contacts: cheaper per step, the
    /// joints may open a little under load (the walking hexapod's by up to
    /// 0.1 mm at dt = 1 ms), and the feet can only be judged each alone.
    Impulse,
}

/// A robot's joint in rapier, as [`JointModel`] chose it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointHandle {
    /// A link of the robot's multibody.
    Multibody(MultibodyJointHandle),
    /// An impulse joint between two link bodies.
    Impulse(ImpulseJointHandle),
}

/// A foot in the rapier world.
#[derive(Clone, Debug)]
pub struct FootHandles {
    /// Link name.
    pub link: String,
    /// The link's rigid body.
    pub body: RigidBodyHandle,
    /// The colliders the plugin tracks, one per part of [`Foot::parts`](crate::Foot::parts)
    /// (sensors in the link frame: they carry the granular force, contacts
    /// go through the link's collision shapes).
    pub colliders: Vec<ColliderHandle>,
}

/// A robot inserted into a rapier world.
#[derive(Clone, Debug)]
pub struct RobotHandles {
    /// The rigid body of each URDF link, in link order (`None` for a link the
    /// loader merged into its parent: an empty link on a fixed joint).
    pub links: Vec<Option<RigidBodyHandle>>,
    /// The rapier joint of each URDF joint, in joint order (`None` for a
    /// joint merged away).
    pub joints: Vec<Option<JointHandle>>,
    /// The feet, as in [`RobotDescription::feet`].
    pub feet: Vec<FootHandles>,
}

impl RobotDescription {
    /// Inserts the robot into `world` with its root link at `world_from_root`
    /// (m, world frame), its joints as `joints` says, its masses from
    /// the URDF's inertials, and every foot tracked by `sand`. rapier3d-urdf
    /// builds the links and the primitive collision shapes; each mesh
    /// collision shape is added here as the convex hull of the mesh (rapier's
    /// loader would skip it), without mass.
    pub fn insert(
        &self,
        world: &mut PhysicsWorld,
        sand: &mut GranularForces,
        world_from_root: &Isometry3<f64>,
        fixed_root: bool,
        joints: JointModel,
    ) -> Result<RobotHandles, UrdfError> {
        let options = UrdfLoaderOptions {
            shift: isometry_to_rapier(world_from_root),
            make_roots_fixed: fixed_root,
            // rapier's loader drops an empty root on a fixed joint and welds
            // its child to the world, whatever `make_roots_fixed` says: a
            // mobile robot's `base_footprint` would pin it. Empty links stay
            // (a multibody takes links without mass) and the scene decides.
            squeeze_empty_fixed_links: false,
            ..UrdfLoaderOptions::default()
        };
        let folder = self.urdf.parent().unwrap_or(Path::new("."));
        let loaded = UrdfRobot::from_robot(&self.robot, options, folder);
        let link_of: Vec<usize> = loaded.links.iter().map(|l| l.urdf_link_index).collect();
        let joint_of: Vec<usize> = loaded
            .joints
            .iter()
            .map(|j| j.source_urdf_joint_index())
            .collect();
        // A rigid body without mass does not move under impulses: with
        // impulse joints every link the loader keeps is a body of its own.
        if joints == JointModel::Impulse {
            if let Some(&k) = link_of
                .iter()
                .find(|&&k| self.robot.links[k].inertial.mass.value == 0.0)
            {
                return Err(UrdfError::Inertia {
                    file: self.urdf.clone(),
                    link: self.robot.links[k].name.clone(),
                    message: "has no mass: with joints = \"impulse\" each link is a rigid body \
                              of its own and needs one (multibody joints take links without mass)"
                        .into(),
                });
            }
        }
        let (bodies, inserted): (Vec<RigidBodyHandle>, Vec<Option<JointHandle>>) = match joints {
            JointModel::Multibody => {
                let h = loaded.insert_using_multibody_joints(
                    &mut world.bodies,
                    &mut world.colliders,
                    &mut world.multibody_joints,
                    UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
                );
                // rapier damps every free angular coordinate of a multibody
                // by 0.1 N m s/rad unless told otherwise: the hips' servos
                // would damp by that much more than their gains say, and the
                // base's free rotation would be damped too. The URDF gives
                // no damping, so there is none.
                for joint in h.joints.iter().filter_map(|j| j.joint) {
                    if let Some((multibody, _)) = world.multibody_joints.get_mut(joint) {
                        multibody.damping_mut().fill(0.0);
                    }
                }
                let bodies = h.links.iter().map(|l| l.body).collect();
                let inserted = h
                    .joints
                    .iter()
                    .map(|j| j.joint.map(JointHandle::Multibody))
                    .collect();
                (bodies, inserted)
            }
            JointModel::Impulse => {
                // No self-contacts either way: the robot's collision
                // groups (below) keep its links apart.
                let h = loaded.insert_using_impulse_joints(
                    &mut world.bodies,
                    &mut world.colliders,
                    &mut world.impulse_joints,
                );
                let bodies = h.links.iter().map(|l| l.body).collect();
                let inserted = h
                    .joints
                    .iter()
                    .map(|j| Some(JointHandle::Impulse(j.joint)))
                    .collect();
                (bodies, inserted)
            }
        };
        let mut links = vec![None; self.robot.links.len()];
        for (k, body) in bodies.into_iter().enumerate() {
            links[link_of[k]] = Some(body);
        }
        let mut joints = vec![None; self.robot.joints.len()];
        for (k, joint) in inserted.into_iter().enumerate() {
            joints[joint_of[k]] = joint;
        }
        // Mesh collision shapes, which rapier's loader skips. Links of one
        // mesh at one pose (a hexapod's six legs) share one hull.
        let mut hulls: Vec<(Vec<rapier3d::prelude::Vector>, ColliderBuilder)> = Vec::new();
        for (index, link) in self.robot.links.iter().enumerate() {
            let Some(body) = links[index] else { continue };
            for collision in &link.collision {
                let Geometry::Mesh { filename, .. } = &collision.geometry else {
                    continue;
                };
                let mesh = geometry_mesh(&self.urdf, &link.name, &collision.geometry, None)?
                    .transformed(&pose(&collision.origin));
                let points: Vec<_> = mesh
                    .vertices
                    .iter()
                    .map(|p| vector_to_rapier(&p.coords))
                    .collect();
                if let Some((_, hull)) = hulls.iter().find(|(known, _)| *known == points) {
                    world.colliders.insert_with_parent(
                        hull.clone().density(0.0).collision_groups(ROBOT_GROUPS),
                        body,
                        &mut world.bodies,
                    );
                    continue;
                }
                let degenerate = || UrdfError::MeshUnreadable {
                    file: self.urdf.clone(),
                    link: link.name.clone(),
                    path: PathBuf::from(filename),
                    message: "its convex hull is degenerate (flat or too few points)".into(),
                };
                let mut hull = ColliderBuilder::convex_hull(&points).ok_or_else(degenerate)?;
                // Rapier bounds a hull by scanning all its vertices every step:
                // a fine mesh's hull is replaced by the hull of an even subset
                // of its vertices (a slightly smaller contact shape).
                let corners: Vec<_> = hull
                    .shape
                    .as_convex_polyhedron()
                    .map(|c| c.points().to_vec())
                    .unwrap_or_default();
                if corners.len() > HULL_VERTICES_MAX {
                    let stride = corners.len().div_ceil(HULL_VERTICES_MAX);
                    let subset: Vec<_> = corners.iter().step_by(stride).copied().collect();
                    if let Some(coarse) = ColliderBuilder::convex_hull(&subset) {
                        hull = coarse;
                    }
                }
                hulls.push((points, hull.clone()));
                world.colliders.insert_with_parent(
                    hull.density(0.0).collision_groups(ROBOT_GROUPS),
                    body,
                    &mut world.bodies,
                );
            }
        }
        // No self-collision: the loader's primitives join the group too.
        for body in links.iter().flatten() {
            let own: Vec<ColliderHandle> = world.bodies[*body].colliders().to_vec();
            for c in own {
                if let Some(c) = world.colliders.get_mut(c) {
                    c.set_collision_groups(ROBOT_GROUPS);
                }
            }
        }
        let mut feet = Vec::new();
        for foot in &self.feet {
            let body = links[foot.link_index].ok_or_else(|| UrdfError::FootWithoutCollision {
                file: self.urdf.clone(),
                link: foot.link.clone(),
            })?;
            let mut colliders = Vec::new();
            for (k, part) in foot.parts.iter().enumerate() {
                // A carrier for the granular force: it takes part in no
                // contact or intersection test.
                let handle = world.colliders.insert_with_parent(
                    ColliderBuilder::ball(1e-3)
                        .sensor(true)
                        .density(0.0)
                        .collision_groups(InteractionGroups::none()),
                    body,
                    &mut world.bodies,
                );
                sand.track_mesh(&world.colliders, handle, part.clone())
                    .map_err(|e| {
                        // Name the collision element and its file, not the
                        // carrier collider.
                        let message = match e {
                            sandsim_rapier::PluginError::Shape { source, .. } => source.to_string(),
                            e => e.to_string(),
                        };
                        let geometry = self.robot.links[foot.link_index]
                            .collision
                            .get(k)
                            .map(|c| &c.geometry);
                        match geometry {
                            Some(Geometry::Mesh { filename, .. }) => UrdfError::MeshUnreadable {
                                file: self.urdf.clone(),
                                link: foot.link.clone(),
                                path: PathBuf::from(filename),
                                message,
                            },
                            _ => UrdfError::BadValue {
                                file: self.urdf.clone(),
                                place: format!(
                                    "foot link {} collision[{k}] geometry",
                                    crate::shown(&foot.link)
                                ),
                                message,
                            },
                        }
                    })?;
                colliders.push(handle);
            }
            // The robot's weight reaches the foot through its joints.
            sand.follow_constraints(body);
            feet.push(FootHandles {
                link: foot.link.clone(),
                body,
                colliders,
            });
        }
        Ok(RobotHandles {
            links,
            joints,
            feet,
        })
    }
}
