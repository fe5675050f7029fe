//! A scene robot in a running simulation: its servos, controller and feet,
//! and what can be read of and commanded to it.

use std::collections::BTreeMap;

use nalgebra::{Point3, Vector3};
use rapier3d::prelude::{PhysicsWorld, RigidBodyHandle};
use sandsim_urdf::actuators::{Actuators, Command};
use sandsim_urdf::controllers::Controller;

/// A foot of a robot in the simulation.
#[derive(Clone, Debug)]
pub struct SimFoot {
    /// Link name.
    pub link: String,
    /// The link's rigid body.
    pub body: RigidBodyHandle,
    /// Convex-hull vertices of the foot's parts, link frame, m (its lowest
    /// point is one of them).
    pub(crate) hull: Vec<Point3<f64>>,
}

/// A robot in the simulation.
#[derive(Clone)]
pub struct SimRobot {
    pub(crate) name: String,
    pub(crate) mass: f64,
    pub(crate) start: f64,
    pub(crate) start_position: Vector3<f64>,
    /// Every link's name and body.
    pub(crate) links: Vec<(String, RigidBodyHandle)>,
    /// Commands from outside (e.g. ROS 2), by drive: they override the controller.
    pub(crate) external: BTreeMap<usize, Command>,
    pub(crate) actuators: Actuators,
    pub(crate) controller: Controller,
    /// The root link (no joint's child).
    pub(crate) root: RigidBodyHandle,
    pub(crate) feet: Vec<SimFoot>,
    /// What the build noticed that is not an error (see [`Sim::notes`](crate::Sim::notes)).
    pub(crate) notes: Vec<String>,
}

impl SimRobot {
    /// Its name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Total mass from the URDF's inertials, kg.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// When its controller leaves the initial pose, s.
    pub fn start(&self) -> f64 {
        self.start
    }

    /// Where its root link's origin starts, m, world frame.
    pub fn start_position(&self) -> Vector3<f64> {
        self.start_position
    }

    /// Its controller's gait (joints as indices in [`SimRobot::joint_names`]).
    pub fn gait(&self) -> &sandsim_urdf::gait::Gait {
        &self.controller.gait
    }

    /// Its feet, in order.
    pub fn feet(&self) -> &[SimFoot] {
        &self.feet
    }

    /// The names of its actuated joints, in URDF order (the order of every
    /// joint array).
    pub fn joint_names(&self) -> impl Iterator<Item = &str> {
        self.actuators.drives.iter().map(|d| d.name.as_str())
    }

    /// Every link's name and rigid body.
    pub fn links(&self) -> &[(String, RigidBodyHandle)] {
        &self.links
    }

    /// Its root link's body.
    pub fn root(&self) -> RigidBodyHandle {
        self.root
    }

    /// The index of actuated joint `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.actuators.index(name)
    }

    /// What joint `joint` (an index in [`SimRobot::joint_names`]) was last
    /// commanded (by the controller, or an override), `None` for no such joint.
    pub fn joint_command(&self, joint: usize) -> Option<Command> {
        self.actuators.drives.get(joint).map(|d| d.command)
    }

    /// Drives joint `joint` (an index in [`SimRobot::joint_names`]) with
    /// `command` from the next step on, instead of the built-in controller
    /// (for good). Returns `false` for an unknown index or a non-finite command.
    pub fn override_joint(&mut self, joint: usize, command: Command) -> bool {
        if joint >= self.actuators.drives.len() || !command.is_finite() {
            return false;
        }
        self.external.insert(joint, command);
        true
    }

    /// Sets the joint commands for the step starting at `t` (s), before
    /// rapier's step.
    pub(crate) fn command(&mut self, t: f64, world: &mut PhysicsWorld, dt: f64) {
        self.controller.update(t, &mut self.actuators, world);
        for (&i, &c) in &self.external {
            self.actuators.drives[i].command = c;
        }
        self.actuators.apply(world, dt);
    }
}
