//! A scene robot in the rapier world: its URDF read and checked, its joints
//! as one multibody with servos and the built-in controller, its feet
//! tracked by the plugin.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use nalgebra::Point3;
use rapier3d::prelude::PhysicsWorld;
use sandsim_law::input::{listed, shown};
use sandsim_rapier::GranularForces;
use sandsim_urdf::actuators::Actuators;
use sandsim_urdf::controllers::Controller;
use sandsim_urdf::urdf_rs::{Joint, JointType};
use sandsim_urdf::{RobotDescription, UrdfError, describe};

use super::place::Place;
use crate::check::CheckedRobot;
use crate::error::SceneError;
use crate::model::{Armature, Robot, Scene};
use crate::sim::{SimFoot, SimRobot};

/// A robot whose URDF is read and checked, with its name.
pub(crate) struct DescribedRobot {
    pub name: String,
    pub description: RobotDescription,
}

/// Where a relative path of a scene is looked for: the scene's folder, then
/// each folder above it (so `robots/...` works from `worlds/`).
fn find(dir: &Path, relative: &Path) -> Option<PathBuf> {
    if relative.is_absolute() {
        return Some(relative.to_path_buf());
    }
    dir.ancestors()
        .map(|d| d.join(relative))
        .find(|p| p.is_file())
}

/// Package folders for `package://` meshes: every `robots/` folder from the
/// scene's folder up.
fn packages(dir: &Path) -> Vec<PathBuf> {
    dir.ancestors()
        .map(|d| d.join("robots"))
        .filter(|p| p.is_dir())
        .collect()
}

/// Reads robot `r`'s URDF and names it; `taken` holds the names of the robots
/// before it.
pub(crate) fn describe_robot(
    r: &Robot,
    checked: &CheckedRobot,
    scene: &Scene,
    taken: &mut HashSet<String>,
) -> Result<DescribedRobot, SceneError> {
    let place = Place::new(&scene.file, checked.field());
    // A scene named without a folder lies in the current one, whose
    // ancestors are searched too.
    let dir = match scene.folder() {
        d if d.as_os_str().is_empty() => Path::new("."),
        d => d,
    };
    let dir = &std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
    let urdf = find(dir, &r.urdf).ok_or_else(|| {
        place.at(
            "urdf",
            format!(
                "URDF file {:?} not found (looked in {} and the folders above it)",
                r.urdf,
                dir.display()
            ),
        )
    })?;
    let description = describe(&urdf, &r.feet, &packages(dir), checked.resolution.clone())
        .map_err(|e| {
            // The field at fault: the pattern's list, else the URDF itself.
            let field = match &e {
                UrdfError::NoMatch {
                    what: "resolution", ..
                } => "link_resolution",
                UrdfError::NoMatch { .. } | UrdfError::FootWithoutCollision { .. } => "feet",
                UrdfError::BadPattern { pattern, .. } if r.feet.contains(pattern) => "feet",
                UrdfError::BadPattern { .. } => "link_resolution",
                _ => "urdf",
            };
            place.at(field, e.to_string())
        })?;
    let name = r
        .name
        .clone()
        .unwrap_or_else(|| description.robot.name.clone());
    if name.trim().is_empty() {
        return Err(place.at("name", "must not be empty"));
    }
    if !taken.insert(name.clone()) {
        return Err(place.at("name", format!("duplicate robot name {}", shown(&name))));
    }
    // The controller's joints must be actuated joints of this robot.
    r.controller.gait.map_joints(|key, joint| {
        let field = format!("controller.{key}");
        actuated(&description, joint, &field, &place)?;
        if key == "ram" {
            prismatic(&description, joint, &field, &place)?;
        }
        Ok::<_, SceneError>(())
    })?;
    // So must the joints given an armature by name.
    if let Some(Armature::Joints(joints)) = &r.armature {
        for joint in joints.keys() {
            actuated(&description, joint, &format!("armature.{joint}"), &place)?;
        }
    }
    Ok(DescribedRobot { name, description })
}

/// Whether a joint is driven by a servo: revolute, continuous or prismatic.
fn moving(j: &&Joint) -> bool {
    matches!(
        j.joint_type,
        JointType::Revolute | JointType::Continuous | JointType::Prismatic
    )
}

/// Checks that `name` is an actuated joint of the robot.
fn actuated(
    d: &RobotDescription,
    name: &str,
    field: &str,
    place: &Place,
) -> Result<(), SceneError> {
    if d.robot.joints.iter().filter(moving).any(|j| j.name == name) {
        return Ok(());
    }
    let names: Vec<&str> = d
        .robot
        .joints
        .iter()
        .filter(moving)
        .map(|j| j.name.as_str())
        .collect();
    Err(place.at(
        field,
        format!(
            "{} is not an actuated joint of {} (its revolute, continuous and prismatic joints: {})",
            shown(name),
            d.urdf.display(),
            listed(names)
        ),
    ))
}

/// As [`actuated`], and the joint must slide (the burrowing stroke is a length).
fn prismatic(
    d: &RobotDescription,
    name: &str,
    field: &str,
    place: &Place,
) -> Result<(), SceneError> {
    match d.robot.joints.iter().find(|j| j.name == name) {
        Some(j) if j.joint_type == JointType::Prismatic => Ok(()),
        _ => Err(place.at(
            field,
            format!(
                "{} must be a prismatic joint: the burrowing stroke is a length",
                shown(name)
            ),
        )),
    }
}

/// Gives the robot's drives their armature (the joints it names were checked
/// by [`describe_robot`]).
fn set_armature(
    actuators: &Actuators,
    armature: &Armature,
    world: &mut PhysicsWorld,
    place: &Place,
) -> Result<(), SceneError> {
    for (i, d) in actuators.drives.iter().enumerate() {
        let a = armature.of(&d.name);
        if a != 0.0 && !actuators.set_armature(world, i, a) {
            return Err(place.at(
                "armature",
                format!(
                    "joint {:?} has no multibody coordinate to give an armature",
                    d.name
                ),
            ));
        }
    }
    Ok(())
}

/// Inserts a described robot into `world`, its feet tracked by `sand`.
pub(crate) fn insert(
    r: &Robot,
    checked: &CheckedRobot,
    described: DescribedRobot,
    scene: &Scene,
    world: &mut PhysicsWorld,
    sand: &mut GranularForces,
) -> Result<SimRobot, SceneError> {
    let place = Place::new(&scene.file, checked.field());
    let DescribedRobot { name, description } = described;
    let handles = description
        .insert(world, sand, &checked.world_from_root, r.fixed, r.joints)
        .map_err(|e| place.at("urdf", e.to_string()))?;
    if r.effective_coupling() == crate::model::Coupling::Multibody {
        for foot in &handles.feet {
            sand.couple_multibody(foot.body);
        }
    }
    let mut actuators = Actuators::new(&description, &handles, r.gains);
    if let Some(armature) = &r.armature {
        set_armature(&actuators, armature, world, &place)?;
    }
    let notes = settling_note(&actuators, world, scene.simulation.timestep, &place)
        .into_iter()
        .collect();
    actuators.hold_current(world);
    let gait = r.controller.gait.map_joints(|_, joint| {
        actuators.index(joint).ok_or_else(|| {
            place.at(
                "controller",
                format!("joint {joint:?} was merged away by the URDF loader"),
            )
        })
    })?;
    let mut controller = Controller::new(gait, &actuators, world);
    controller.start = r.controller.start;
    // The root link: the one that is no joint's child.
    let urdf = &description.robot;
    let root = urdf
        .links
        .iter()
        .position(|l| !urdf.joints.iter().any(|j| j.child.link == l.name))
        .and_then(|i| handles.links[i])
        .or_else(|| handles.links.iter().flatten().next().copied())
        .ok_or_else(|| place.at("urdf", "the robot has no links"))?;
    // Feet of one mesh (a hexapod's six legs) share its hull's computation.
    let mut hulls: Vec<(&sandsim_law::TriMesh, Vec<Point3<f64>>)> = Vec::new();
    let mut feet = Vec::with_capacity(description.feet.len());
    for (foot, h) in description.feet.iter().zip(&handles.feet) {
        let mut hull = Vec::new();
        for part in &foot.parts {
            match hulls.iter().find(|(mesh, _)| *mesh == part) {
                Some((_, known)) => hull.extend_from_slice(known),
                None => {
                    let vertices = hull_vertices(part);
                    hull.extend_from_slice(&vertices);
                    hulls.push((part, vertices));
                }
            }
        }
        feet.push(SimFoot {
            link: foot.link.clone(),
            body: h.body,
            hull,
        });
    }
    let links = urdf
        .links
        .iter()
        .zip(&handles.links)
        .filter_map(|(l, h)| h.map(|h| (l.name.clone(), h)))
        .collect();
    let mass = urdf.links.iter().map(|l| l.inertial.mass.value).sum();
    Ok(SimRobot {
        name,
        mass,
        start: r.controller.start,
        start_position: checked.world_from_root.translation.vector,
        links,
        external: Default::default(),
        actuators,
        controller,
        root,
        feet,
        notes,
    })
}

/// A note if some servos settle within half a step of `dt` (s), faster
/// than the step can follow ([`Actuators::settling`]): the robot's motion
/// then depends on the step. Half a step: a stiff velocity servo that just
/// keeps a probe's speed (the paper's probes, `worlds/probes_urdf.toml`:
/// 0.2 kg over 200 N s/m, one step) is no such case, a quadruped's light
/// shank (0.17 ms at 1 ms, its work 6 % off) is.
fn settling_note(
    actuators: &Actuators,
    world: &PhysicsWorld,
    dt: f64,
    place: &Place,
) -> Option<String> {
    let fast: Vec<_> = actuators
        .settling(world)
        .into_iter()
        .filter(|s| s.time() < 0.5 * dt)
        .collect();
    let quickest = fast.iter().min_by(|a, b| a.time().total_cmp(&b.time()))?;
    let joints: Vec<&str> = fast.iter().map(|s| s.joint.as_str()).collect();
    Some(format!(
        "{field}: the servos of {} settle within half of the {} ms step, faster than it can follow (joint {:?}: damping {} {} over an inertia of {:.2e} {}, every other joint free: {:.2} ms), so what the robot does depends on the step; give the joints their motors' armature ({field}.armature) or take a shorter step",
        joints.join(", "),
        dt * 1e3,
        quickest.joint,
        quickest.damping,
        if quickest.linear {
            "N s/m"
        } else {
            "N m s/rad"
        },
        quickest.inertia,
        if quickest.linear { "kg" } else { "kg m^2" },
        quickest.time() * 1e3,
        field = place.field,
    ))
}

/// The vertices of `mesh` that lie on its convex hull (the only candidates
/// for its lowest point), exactly as given; all of them if the hull fails.
fn hull_vertices(mesh: &sandsim_law::TriMesh) -> Vec<Point3<f64>> {
    let key = |p: &Point3<f64>| [p.x as f32, p.y as f32, p.z as f32].map(f32::to_bits);
    let points: Vec<_> = mesh
        .vertices
        .iter()
        .map(|p| rapier3d::prelude::Vector::new(p.x as f32, p.y as f32, p.z as f32))
        .collect();
    let Ok((hull, _)) = rapier3d::parry::transformation::try_convex_hull(&points) else {
        return mesh.vertices.clone();
    };
    let on_hull: HashSet<[u32; 3]> = hull
        .iter()
        .map(|v| [v.x, v.y, v.z].map(f32::to_bits))
        .collect();
    let kept: Vec<Point3<f64>> = mesh
        .vertices
        .iter()
        .filter(|p| on_hull.contains(&key(p)))
        .copied()
        .collect();
    if kept.is_empty() {
        mesh.vertices.clone()
    } else {
        kept
    }
}
