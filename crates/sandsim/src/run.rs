//! `sandsim run`: a scene stepped in rapier3d with the granular forces of
//! [`sandsim_rapier`], its summary (DESIGN.md §4), CSV trajectories and plots.
//!
//! Each body becomes one rapier body with one collider of its shape (a mesh
//! body collides through the convex hull of its mesh; its mass properties are
//! those of the mesh itself at uniform density); the granular force is computed on the body's own facet
//! mesh, the one `sandsim force` uses. A `floor` in the medium becomes a fixed
//! slab whose top is at that height. Dynamic bodies start with the scene's
//! velocity handed to rapier half a substep behind
//! ([`sandsim_rapier::staggered_velocity`]); kinematic bodies move at their
//! prescribed velocity and the granular force on them is read back.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use nalgebra::{Point3, Vector3};
use rapier3d::prelude::{
    ColliderBuilder, MassProperties, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle, Vector,
};
use sandsim_exact::analytic::Intruder;
use sandsim_exact::impact::{LinearImpact, SphereDrag, SphereImpact};
use sandsim_law::{Effect, FacetMesh, Law, Medium};
use sandsim_rapier::adapter::{isometry_from_rapier, vector_from_rapier, vector_to_rapier};
use sandsim_rapier::{staggered_velocity, GranularForces};
use serde_json::{json, Value};

use crate::cli::Failure;
use crate::plot::{xy_plot, Series};
use crate::robots::{LiveRobot, RobotRun};
use crate::scene::{Body, Motion, Scene, Shape};

/// A body is at rest when no point of it moves faster than this (its
/// origin's speed plus its angular speed times its reach), m/s (the
/// acceptance bound of DESIGN.md §2 for rest).
pub const REST_SPEED: f64 = 1e-6;

/// At most this many samples per body are kept for the CSV files and plots
/// (every step for shorter runs); the summary uses every step.
pub const MAX_SAMPLES: usize = 20_000;

/// One recorded instant of a body.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// Time, s.
    pub time: f64,
    /// Position of the body origin, m, world frame.
    pub position: Vector3<f64>,
    /// Velocity of the body origin, m/s, world frame.
    pub velocity: Vector3<f64>,
    /// Angular velocity, rad/s, world frame.
    pub angular_velocity: Vector3<f64>,
    /// Depth of the lowest point below the free surface, m (negative above it).
    pub depth: f64,
    /// Granular force applied over the step that ends here, N, world frame.
    pub force: Vector3<f64>,
    /// Depth of the lowest point at the start of that step, m: where the
    /// force on a kinematic body was evaluated (the force plots pair them).
    pub force_depth: f64,
    /// Its torque about the centre of mass, N m, world frame.
    pub torque: Vector3<f64>,
}

/// What happened to one body.
#[derive(Clone, Debug)]
pub struct BodyRun {
    /// The body's name.
    pub name: String,
    /// Facets of its granular mesh.
    pub facets: usize,
    /// The force tolerance its resolution was chosen for, if any.
    pub tolerance: Option<crate::scene::ToleranceChoice>,
    /// Whether it was kinematic.
    pub kinematic: bool,
    /// Samples (at most [`MAX_SAMPLES`]).
    pub samples: Vec<Sample>,
    /// Final position of the body origin, m.
    pub final_position: Vector3<f64>,
    /// Final velocity of the body origin, m/s.
    pub final_velocity: Vector3<f64>,
    /// Final depth of the lowest point, m.
    pub final_depth: f64,
    /// Largest depth of the lowest point, m.
    pub max_depth: f64,
    /// From when on the body stayed at rest to the end, s.
    pub time_to_rest: Option<f64>,
    /// Largest magnitude of the granular force, N.
    pub max_force: f64,
    /// The exact final depth of the drop (upright sphere or flat cylinder
    /// moving vertically, no floor in reach), m.
    pub exact_final_depth: Option<f64>,
    /// The closed form of the quasi-static force of an upright sphere,
    /// cylinder or cone (for the force plot).
    pub intruder: Option<Intruder>,
}

/// A finished run.
#[derive(Clone, Debug)]
pub struct RunResult {
    /// Steps taken.
    pub steps: usize,
    /// Time step, s.
    pub timestep: f64,
    /// Simulated time, s.
    pub duration: f64,
    /// Per body, in scene order.
    pub bodies: Vec<BodyRun>,
    /// Per robot, in scene order.
    pub robots: Vec<RobotRun>,
    /// Wall-clock time of the stepping, s.
    pub wall_time: f64,
}

impl RunResult {
    /// The summary of DESIGN.md §4 (deterministic: no wall time in it).
    pub fn summary(&self) -> Value {
        let v3 = |v: &Vector3<f64>| json!([v.x, v.y, v.z]);
        let bodies: Vec<Value> = self
            .bodies
            .iter()
            .map(|b| {
                json!({
                    "name": b.name,
                    "motion": if b.kinematic { "kinematic" } else { "dynamic" },
                    "facets": b.facets,
                    "tolerance": b.tolerance.map(|t| json!({
                        "requested": t.requested, "worst_error": t.worst_error, "facets": t.facets,
                    })),
                    "final_position": v3(&b.final_position),
                    "final_velocity": v3(&b.final_velocity),
                    "final_depth": b.final_depth,
                    "max_depth": b.max_depth,
                    "time_to_rest": b.time_to_rest,
                    "max_force": b.max_force,
                    "exact_final_depth": b.exact_final_depth,
                })
            })
            .collect();
        json!({
            "timestep": self.timestep,
            "duration": self.duration,
            "steps": self.steps,
            "bodies": bodies,
            "robots": self.robots.iter().map(RobotRun::summary).collect::<Vec<_>>(),
        })
    }
}

/// Progress on stderr when it is a terminal: a bar redrawn at most 10 times a second.
struct Progress {
    enabled: bool,
    last: Instant,
    label: String,
}

impl Progress {
    fn new(label: &str, enabled: bool) -> Self {
        Progress {
            enabled: enabled && std::io::stderr().is_terminal(),
            last: Instant::now() - Duration::from_secs(1),
            label: label.to_string(),
        }
    }

    fn update(&mut self, done: usize, total: usize, time: f64) {
        if !self.enabled || self.last.elapsed() < Duration::from_millis(100) {
            return;
        }
        self.last = Instant::now();
        let fraction = done as f64 / total.max(1) as f64;
        let width = 30;
        let filled = ((fraction * width as f64) as usize).min(width);
        eprint!(
            "\r{} [{}{}] {:3.0}% t = {time:.3} s",
            self.label,
            "#".repeat(filled),
            "-".repeat(width - filled),
            fraction * 100.0
        );
    }

    fn finish(&mut self) {
        if self.enabled {
            eprint!("\r\x1b[2K");
        }
    }
}

struct Live {
    handle: RigidBodyHandle,
    facets: FacetMesh,
    reach: f64,
    run: BodyRun,
    rest_since: Option<f64>,
    /// Depth at the last sample, m.
    last_depth: f64,
}

/// Steps `scene` for its duration. `progress` draws a bar on stderr if it is a terminal.
pub fn simulate(scene: &Scene, progress: bool) -> Result<RunResult, Failure> {
    simulate_with(scene, progress, |_| {})
}

/// As [`simulate`], calling `observe` with the plugin after every step.
pub fn simulate_with(
    scene: &Scene,
    progress: bool,
    mut observe: impl FnMut(&GranularForces),
) -> Result<RunResult, Failure> {
    let dt = scene.simulation.timestep;
    let (mut world, mut sand, mut live, mut robots) = build(scene)?;
    let steps = (scene.simulation.duration / dt).round().max(1.0) as usize;
    let stride = steps.div_ceil(MAX_SAMPLES).max(1);
    let surface = scene.medium.surface();
    let mut bar = Progress::new(
        &scene
            .file
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        progress,
    );
    // The ROS 2 bridge and the MCAP recording, only where asked for.
    let mut bridge = if scene.ros2.is_some() || scene.record.is_some() {
        Some(Ros2Link::start(scene, &robots, dt)?)
    } else {
        None
    };
    let started = Instant::now();
    for (l, body) in live.iter_mut().zip(&scene.bodies) {
        let mut s = sample(&world, l, &sand, surface, 0.0);
        // Rapier holds the staggered start velocity: report the scene's.
        s.velocity = body.velocity;
        s.force_depth = s.depth;
        l.last_depth = s.depth;
        if s.velocity.norm() + s.angular_velocity.norm() * l.reach < REST_SPEED {
            l.rest_since = Some(0.0);
        }
        l.run.samples.push(s);
        l.run.max_depth = s.depth;
    }
    for r in &mut robots {
        r.record(&world, &sand, 0.0, dt, true)
            .map_err(|e| runtime(scene, e))?;
    }
    if let Some(b) = &mut bridge {
        b.after_step(0, 0.0, &mut robots, &world, &sand, started)
            .map_err(|e| runtime(scene, e))?;
    }
    for step in 1..=steps {
        sand.apply(
            &mut world.bodies,
            &world.colliders,
            &world.integration_parameters,
            world.gravity,
        );
        let started_at = (step - 1) as f64 * dt;
        if let Some(b) = &bridge {
            b.take_commands(&mut robots);
        }
        for r in &mut robots {
            r.command(started_at, &mut world, dt);
        }
        world.step();
        observe(&sand);
        let time = step as f64 * dt;
        for l in &mut live {
            let s = sample(&world, l, &sand, surface, time);
            l.last_depth = s.depth;
            let finite = s.position.iter().all(|x| x.is_finite())
                && s.velocity.iter().all(|x| x.is_finite())
                && s.angular_velocity.iter().all(|x| x.is_finite());
            if !finite {
                bar.finish();
                return Err(Failure::Runtime(anyhow::anyhow!(
                    "{}: body {:?} reached a non-finite state at t = {time} s",
                    scene.file.display(),
                    l.run.name
                )));
            }
            l.run.max_depth = l.run.max_depth.max(s.depth);
            l.run.max_force = l.run.max_force.max(s.force.norm());
            // No point faster than the origin's speed plus |w| times the reach.
            let speed = s.velocity.norm() + s.angular_velocity.norm() * l.reach;
            if speed < REST_SPEED {
                l.rest_since.get_or_insert(time);
            } else {
                l.rest_since = None;
            }
            if step % stride == 0 || step == steps {
                l.run.samples.push(s);
            }
        }
        let keep = step % stride == 0 || step == steps;
        for r in &mut robots {
            if let Err(e) = r.record(&world, &sand, time, dt, keep) {
                bar.finish();
                return Err(runtime(scene, e));
            }
        }
        if let Some(b) = &mut bridge {
            b.after_step(step, time, &mut robots, &world, &sand, started)
                .map_err(|e| runtime(scene, e))?;
        }
        bar.update(step, steps, time);
    }
    bar.finish();
    if let Some(b) = bridge {
        b.finish().map_err(|e| runtime(scene, e))?;
    }
    let wall_time = started.elapsed().as_secs_f64();
    let bodies = live
        .into_iter()
        .map(|mut l| {
            let last = *l.run.samples.last().expect("the initial sample");
            l.run.final_position = last.position;
            l.run.final_velocity = last.velocity;
            l.run.final_depth = last.depth;
            l.run.time_to_rest = l.rest_since;
            l.run
        })
        .collect();
    let duration = steps as f64 * dt;
    Ok(RunResult {
        steps,
        timestep: dt,
        duration,
        bodies,
        robots: robots.into_iter().map(|r| r.finish(duration)).collect(),
        wall_time,
    })
}

/// The bridge and the recording of a run: which steps publish, where to,
/// and how the run is paced.
struct Ros2Link {
    bridge: Option<sandsim_ros2::bridge::Bridge>,
    recorder: Option<sandsim_ros2::record::Recorder>,
    /// Each robot's namespace, e.g. `/hexapod`.
    namespaces: Vec<String>,
    /// Publish after every this many steps.
    every: usize,
    real_time_factor: Option<f64>,
    lockstep_timeout: Option<f64>,
    dt: f64,
}

impl Ros2Link {
    fn start(scene: &Scene, robots: &[LiveRobot], dt: f64) -> Result<Ros2Link, Failure> {
        let prefix = scene.ros2.as_ref().and_then(|r| r.namespace.clone());
        let namespaces: Vec<String> = robots
            .iter()
            .map(|r| match (&prefix, robots.len()) {
                (Some(ns), 1) => ns.clone(),
                (Some(ns), _) => format!("{}/{}", ns.trim_end_matches('/'), r.name()),
                (None, _) => format!("/{}", r.name()),
            })
            .collect();
        let bridge =
            match &scene.ros2 {
                Some(r) => {
                    let config = sandsim_ros2::bridge::BridgeConfig {
                        domain_id: r.domain_id,
                        robots: robots
                            .iter()
                            .zip(&namespaces)
                            .map(|(robot, ns)| sandsim_ros2::bridge::RobotConfig {
                                namespace: ns.clone(),
                                feet: robot.foot_links(),
                            })
                            .collect(),
                    };
                    Some(sandsim_ros2::bridge::Bridge::new(&config).map_err(|e| {
                        Failure::Input(format!("{}: ros2: {e}", scene.file.display()))
                    })?)
                }
                None => None,
            };
        let recorder = match &scene.record {
            Some(path) => Some(
                sandsim_ros2::record::Recorder::create(path)
                    .map_err(|e| Failure::Runtime(anyhow::anyhow!("--record: {e}")))?,
            ),
            None => None,
        };
        let r = scene.ros2.clone().unwrap_or_else(|| crate::scene::Ros2 {
            // Recording alone: as fast as possible.
            real_time_factor: None,
            ..crate::scene::Ros2::default()
        });
        Ok(Ros2Link {
            bridge,
            recorder,
            namespaces,
            every: ((1.0 / (r.publish_rate * dt)).round() as usize).max(1),
            real_time_factor: r.real_time_factor,
            lockstep_timeout: scene.ros2.as_ref().and(r.lockstep_timeout),
            dt,
        })
    }

    /// Closes the recording.
    fn finish(self) -> Result<(), String> {
        match self.recorder {
            Some(r) => r.finish().map_err(|e| format!("--record: {e}")),
            None => Ok(()),
        }
    }

    /// Free run: the commands that came since the last step. (In lockstep
    /// the commands are taken while waiting for them, in `after_step`.)
    fn take_commands(&self, robots: &mut [LiveRobot]) {
        let Some(bridge) = &self.bridge else { return };
        if self.lockstep_timeout.is_some() {
            return;
        }
        for (i, r) in robots.iter_mut().enumerate() {
            r.ros_commands(bridge.take_commands(i));
        }
    }

    /// Publishes (and records) the state at `stamp`: clock, foot wrenches,
    /// joint states, tf.
    fn publish(
        &mut self,
        stamp: sandsim_ros2::msg::Time,
        robots: &[LiveRobot],
        world: &PhysicsWorld,
        sand: &GranularForces,
    ) -> Result<(), String> {
        let fail = |e: sandsim_ros2::bridge::BridgeError| format!("ros2: {e}");
        let record = |e: sandsim_ros2::record::RecordError| format!("--record: {e}");
        let ns = stamp.sec as u64 * 1_000_000_000 + stamp.nanosec as u64;
        let clock = sandsim_ros2::msg::Clock { clock: stamp };
        if let Some(b) = &self.bridge {
            b.publish_clock(stamp).map_err(fail)?;
        }
        if let Some(r) = &mut self.recorder {
            r.record("/clock", ns, &clock).map_err(record)?;
        }
        let mut tf = sandsim_ros2::msg::TFMessage::default();
        for (i, robot) in robots.iter().enumerate() {
            let wrenches = robot.foot_wrenches(world, sand, stamp);
            let joints = robot.joint_state(world, stamp, self.dt);
            if let Some(r) = &mut self.recorder {
                for (link, w) in robot.foot_links().iter().zip(&wrenches) {
                    let topic = format!("{}/{link}/granular_wrench", self.namespaces[i]);
                    r.record(&topic, ns, w).map_err(record)?;
                }
                let topic = format!("{}/joint_states", self.namespaces[i]);
                r.record(&topic, ns, &joints).map_err(record)?;
            }
            if let Some(b) = &self.bridge {
                b.publish_wrenches(i, &wrenches).map_err(fail)?;
                b.publish_joint_states(i, joints).map_err(fail)?;
            }
            tf.transforms.extend(robot.transforms(world, stamp));
        }
        if let Some(r) = &mut self.recorder {
            r.record("/tf", ns, &tf).map_err(record)?;
        }
        if let Some(b) = &self.bridge {
            b.publish_tf(tf).map_err(fail)?;
        }
        Ok(())
    }

    /// After step `step` (ending at `time`; step 0 is the initial state):
    /// every `every` steps, publishes the state; then, in free run, waits
    /// until the wall clock catches up with the paced time, or, in lockstep,
    /// until every robot's command stamped with this state's time has come
    /// (the state is sent again every 100 ms meanwhile: a controller that
    /// has just started may have missed it).
    #[allow(clippy::too_many_arguments)]
    fn after_step(
        &mut self,
        step: usize,
        time: f64,
        robots: &mut [LiveRobot],
        world: &PhysicsWorld,
        sand: &GranularForces,
        started: Instant,
    ) -> Result<(), String> {
        if step % self.every != 0 {
            return Ok(());
        }
        let stamp = sandsim_ros2::msg::Time::from_seconds(time)
            .ok_or_else(|| format!("ros2: time {time} s has no ROS 2 stamp"))?;
        self.publish(stamp, robots, world, sand)?;
        let (Some(timeout), Some(_)) = (self.lockstep_timeout, &self.bridge) else {
            if let Some(f) = self.real_time_factor {
                let due = Duration::from_secs_f64(time / f);
                let elapsed = started.elapsed();
                if due > elapsed {
                    std::thread::sleep(due - elapsed);
                }
            }
            return Ok(());
        };
        let waiting = Instant::now();
        let mut answered = vec![false; robots.len()];
        let mut sent = Instant::now();
        while !answered.iter().all(|&a| a) {
            for (i, r) in robots.iter_mut().enumerate() {
                // Only the answer to this state counts (a controller may
                // answer a repeated state twice): that keeps runs repeatable.
                let messages: Vec<_> = self
                    .bridge
                    .as_ref()
                    .map(|b| b.take_commands(i))
                    .unwrap_or_default()
                    .into_iter()
                    .filter(|m| m.header.stamp == stamp && !answered[i])
                    .take(1)
                    .collect();
                answered[i] |= !messages.is_empty();
                r.ros_commands(messages);
            }
            if waiting.elapsed().as_secs_f64() > timeout {
                let missing: Vec<&str> = robots
                    .iter()
                    .zip(&answered)
                    .filter(|(_, a)| !**a)
                    .map(|(r, _)| r.name())
                    .collect();
                return Err(format!(
                    "ros2 lockstep: no joint_commands stamped t = {time} s for robot(s) {} within {timeout} s (is the controller running in this DDS domain, and does it copy the state's stamp?)",
                    missing.join(", ")
                ));
            }
            if sent.elapsed() > Duration::from_millis(100) {
                self.publish(stamp, robots, world, sand)?;
                sent = Instant::now();
            }
            std::thread::sleep(Duration::from_micros(200));
        }
        Ok(())
    }
}

fn runtime(scene: &Scene, message: String) -> Failure {
    Failure::Runtime(anyhow::anyhow!("{}: {message}", scene.file.display()))
}

/// A scene as a rapier world: z-up gravity, the scene's time step, the bed
/// floor if any, and one tracked body per scene body.
pub struct SceneWorld {
    /// The rapier world.
    pub world: PhysicsWorld,
    /// The plugin, tracking every body's collider.
    pub sand: GranularForces,
    /// The rapier body of each scene body, in scene order.
    pub bodies: Vec<RigidBodyHandle>,
}

/// Builds the rapier world of `scene` (as `sandsim run` steps it).
pub fn scene_world(scene: &Scene) -> Result<SceneWorld, Failure> {
    let (world, sand, live, _) = build(scene)?;
    Ok(SceneWorld {
        world,
        sand,
        bodies: live.iter().map(|l| l.handle).collect(),
    })
}

type Built = (PhysicsWorld, GranularForces, Vec<Live>, Vec<LiveRobot>);

fn build(scene: &Scene) -> Result<Built, Failure> {
    let mut world = PhysicsWorld::new();
    world.gravity = vector_to_rapier(&scene.simulation.gravity);
    world.integration_parameters.dt = scene.simulation.timestep as f32;
    world.integration_parameters.num_solver_iterations = scene.simulation.substeps;
    if let Some(floor) = scene.floor {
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
    let mut sand = GranularForces::new(scene.medium.clone());
    let mut live = Vec::with_capacity(scene.bodies.len());
    for body in &scene.bodies {
        live.push(insert(scene, body, &mut world, &mut sand)?);
    }
    if !scene.robots.is_empty() {
        // Rapier sweeps every fast body's colliders for tunnelling (CCD),
        // recomputing a convex hull's mass properties each time: for robot
        // legs whirling through sand that was most of the step. Nothing here
        // can tunnel: the sand is no collider and the floor slab is 2 m thick.
        world.integration_parameters.max_ccd_substeps = 0;
    }
    let mut robots = Vec::with_capacity(scene.robots.len());
    for robot in &scene.robots {
        robots.push(LiveRobot::insert(robot, scene, &mut world, &mut sand)?);
    }
    Ok((world, sand, live, robots))
}

/// The rapier body and collider of a scene body, tracked by the plugin.
fn insert(
    scene: &Scene,
    body: &Body,
    world: &mut PhysicsWorld,
    sand: &mut GranularForces,
) -> Result<Live, Failure> {
    let mesh = body.mesh(&scene.file)?;
    let facets = body.facets(&scene.file)?;
    let kinematic = body.motion == Motion::Kinematic;
    let mass = match (body.mass, kinematic) {
        (Some(m), _) => m,
        (None, true) => 1.0, // irrelevant: a kinematic body's motion is prescribed
        (None, false) => {
            return Err(body
                .error(
                    &scene.file,
                    "mass",
                    "a dynamic body needs a mass (kg); or set motion = \"kinematic\"".into(),
                )
                .into())
        }
    };
    // The collider, in the body frame: parry's cylinders and cones have their
    // axis along y (a cone's apex at +y), ours along z (apex at -z).
    let quarter = std::f32::consts::FRAC_PI_2;
    let collider = match &body.shape {
        Shape::Sphere { radius } => ColliderBuilder::ball(*radius as f32),
        Shape::Cylinder { radius, height } => {
            ColliderBuilder::cylinder((height / 2.0) as f32, *radius as f32)
                .rotation(Vector::new(quarter, 0.0, 0.0))
        }
        Shape::Cone { radius, height } => {
            ColliderBuilder::cone((height / 2.0) as f32, *radius as f32)
                .rotation(Vector::new(-quarter, 0.0, 0.0))
        }
        Shape::Box { size } => ColliderBuilder::cuboid(
            (size.x / 2.0) as f32,
            (size.y / 2.0) as f32,
            (size.z / 2.0) as f32,
        ),
        Shape::Mesh { .. } => {
            let points: Vec<Vector> = mesh
                .vertices
                .iter()
                .map(|p| vector_to_rapier(&p.coords))
                .collect();
            let hull = ColliderBuilder::convex_hull(&points).ok_or_else(|| {
                body.error(
                    &scene.file,
                    "mesh",
                    "its convex hull is degenerate (flat or too few points)".into(),
                )
            })?;
            // Mass properties of the mesh itself (uniform density), not of
            // its hull: parry integrates the closed, outward-wound facets.
            let corners: Vec<Vector> = (0..facets.len())
                .flat_map(|i| facets.facet(i))
                .map(|p| vector_to_rapier(&p.coords))
                .collect();
            let triangles: Vec<[u32; 3]> = (0..facets.len() as u32)
                .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
                .collect();
            let density = (mass / facets.volume()) as f32;
            hull.mass_properties(MassProperties::from_trimesh(density, &corners, &triangles))
        }
    };
    let collider = match body.shape {
        Shape::Mesh { .. } => collider,
        _ => collider.mass(mass as f32),
    };
    let rotation = body.world_from_body.rotation.scaled_axis();
    let builder = if kinematic {
        RigidBodyBuilder::kinematic_velocity_based()
    } else {
        RigidBodyBuilder::dynamic()
    }
    .translation(vector_to_rapier(&body.world_from_body.translation.vector))
    .rotation(vector_to_rapier(&rotation))
    .angvel(vector_to_rapier(&body.angular_velocity));
    let (handle, collider_handle) = world.insert(builder, collider);
    // The scene gives the velocity of the body origin; rapier wants that of
    // the centre of mass.
    let rb = &world.bodies[handle];
    let com = vector_from_rapier(rb.mass_properties().world_com);
    let origin = body.world_from_body.translation.vector;
    let v_com = body.velocity + body.angular_velocity.cross(&(com - origin));
    let v_com = vector_to_rapier(&v_com);
    let v_start = if kinematic {
        v_com
    } else {
        staggered_velocity(v_com, world.gravity, &world.integration_parameters)
    };
    world.bodies[handle].set_linvel(v_start, true);
    // The granular mesh in the collider's frame.
    let body_from_collider = world.colliders[collider_handle]
        .position_wrt_parent()
        .map(isometry_from_rapier)
        .unwrap_or_else(nalgebra::Isometry3::identity);
    sand.track_mesh(
        &world.colliders,
        collider_handle,
        mesh.transformed(&body_from_collider.inverse()),
    )
    .map_err(|e| Failure::Input(format!("{}: {}: {e}", scene.file.display(), body.field())))?;
    let reach = facets.reach();
    let intruder = upright_intruder(body);
    let exact_final_depth = if kinematic {
        None
    } else {
        intruder.and_then(|i| exact_depth(scene, body, &i, mass, &facets))
    };
    Ok(Live {
        handle,
        reach,
        run: BodyRun {
            name: body.name.clone(),
            facets: facets.len(),
            tolerance: body.tolerance,
            kinematic,
            samples: Vec::new(),
            final_position: Vector3::zeros(),
            final_velocity: Vector3::zeros(),
            final_depth: 0.0,
            max_depth: f64::NEG_INFINITY,
            time_to_rest: None,
            max_force: 0.0,
            exact_final_depth,
            intruder,
        },
        facets,
        rest_since: None,
        last_depth: f64::NAN,
    })
}

/// The closed form of an upright (axis along z) sphere, cylinder or cone.
pub(crate) fn upright_intruder(body: &Body) -> Option<Intruder> {
    let axis = body.world_from_body.rotation * Vector3::z();
    let upright = (axis - Vector3::z()).norm() < 1e-9;
    match body.shape {
        Shape::Sphere { radius } => Some(Intruder::Sphere { radius }),
        Shape::Cylinder { radius, height } if upright => {
            Some(Intruder::Cylinder { radius, height })
        }
        Shape::Cone { radius, height } if upright => Some(Intruder::Cone {
            half_angle: (radius / height).atan(),
            height,
        }),
        _ => None,
    }
}

/// The exact final depth of a body falling vertically onto the bed, m: an
/// upright sphere or flat cylinder, without rotation or side motion, under
/// the normal law and vertical gravity, stopping above any floor.
pub(crate) fn exact_depth(
    scene: &Scene,
    body: &Body,
    intruder: &Intruder,
    mass: f64,
    facets: &FacetMesh,
) -> Option<f64> {
    let medium: &Medium = &scene.medium;
    let g = scene.simulation.gravity;
    let vertical = g.xy().norm() == 0.0
        && body.velocity.xy().norm() == 0.0
        && body.angular_velocity.norm() == 0.0
        && body.velocity.z <= 0.0
        && medium.law() == Law::Normal
        && medium.has(Effect::QuasiStatic)
        && !medium.has(Effect::TangentialFriction);
    if !vertical {
        return None;
    }
    let g = g.norm();
    let k = medium.pressure_gradient();
    let c_rho = if medium.has(Effect::InertialDrag) {
        medium.drag_density()
    } else {
        0.0
    };
    // Height of the lowest point above the surface, and speed at the surface.
    let lowest = lowest_point(facets, &body.world_from_body);
    let height = lowest - medium.surface();
    if height < 0.0 {
        return None; // starts in the sand: not a drop
    }
    let v0 = (body.velocity.z * body.velocity.z + 2.0 * g * height).sqrt();
    let depth = match *intruder {
        Intruder::Cylinder { radius, .. } => {
            let area = std::f64::consts::PI * radius * radius;
            LinearImpact::new(mass, g, k * area, c_rho * area, v0)
                .ok()?
                .depth()
                .ok()?
        }
        Intruder::Sphere { radius } => {
            let drag = if c_rho > 0.0 {
                SphereDrag::Element { c_rho }
            } else {
                SphereDrag::None
            };
            SphereImpact::new(mass, g, radius, k, drag, v0)
                .ok()?
                .depth()
                .ok()?
        }
        Intruder::Cone { .. } => return None,
    };
    match scene.floor {
        Some(floor) if medium.surface() - depth <= floor => None,
        _ => Some(depth),
    }
}

/// World height of the lowest vertex of `facets` at `pose`, m.
fn lowest_point(facets: &FacetMesh, pose: &nalgebra::Isometry3<f64>) -> f64 {
    let down_in_body = pose.rotation.inverse() * -Vector3::z();
    pose.translation.vector.z - facets.support(&down_in_body)
}

fn sample(
    world: &PhysicsWorld,
    l: &Live,
    sand: &GranularForces,
    surface: f64,
    time: f64,
) -> Sample {
    let rb = &world.bodies[l.handle];
    let pose = isometry_from_rapier(rb.position());
    let com = Point3::from(vector_from_rapier(rb.mass_properties().world_com));
    let w = vector_from_rapier(rb.angvel());
    let origin = Point3::from(pose.translation.vector);
    let velocity = vector_from_rapier(rb.linvel()) + w.cross(&(origin - com));
    let wrench = sand.body_wrench(l.handle);
    Sample {
        time,
        position: pose.translation.vector,
        velocity,
        angular_velocity: w,
        depth: surface - lowest_point(&l.facets, &pose),
        force_depth: l.last_depth,
        force: wrench.map_or_else(Vector3::zeros, |w| w.force),
        torque: wrench.map_or_else(Vector3::zeros, |w| w.torque),
    }
}

/// File names for the bodies: their names' letters, digits, `-` and `_`
/// (others become `_`), with the body's index appended where two would clash.
fn file_stems(bodies: &[BodyRun]) -> Vec<String> {
    let plain: Vec<String> = bodies.iter().map(|b| file_stem(&b.name)).collect();
    plain
        .iter()
        .enumerate()
        .map(|(i, stem)| {
            if plain.iter().filter(|s| *s == stem).count() > 1 {
                format!("{stem}_{i}")
            } else {
                stem.clone()
            }
        })
        .collect()
}

/// A file name made of the body name's letters, digits, `-` and `_`.
fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Writes `summary.json`, one CSV per body, `depth.svg` and one
/// `force_<body>.svg` per body, and per robot `robot_<robot>.csv` (base
/// position and each foot's force and depth against time) and
/// `feet_<robot>.svg` (each foot's vertical force against time) into `out`;
/// returns the files written.
pub fn write_outputs(result: &RunResult, medium: &Medium, out: &Path) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut written = Vec::new();
    let summary = out.join("summary.json");
    std::fs::write(
        &summary,
        serde_json::to_string_pretty(&result.summary())? + "\n",
    )
    .with_context(|| format!("cannot write {}", summary.display()))?;
    written.push(summary);
    let stems = file_stems(&result.bodies);
    for (i, b) in result.bodies.iter().enumerate() {
        let path = out.join(format!("{}.csv", stems[i]));
        let mut text = String::from(
            "time_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,depth_m,fx_n,fy_n,fz_n,tx_n_m,ty_n_m,tz_n_m,force_depth_m\n",
        );
        for s in &b.samples {
            let mut row = vec![s.time];
            row.extend(s.position.iter());
            row.extend(s.velocity.iter());
            row.extend(s.angular_velocity.iter());
            row.push(s.depth);
            row.extend(s.force.iter());
            row.extend(s.torque.iter());
            row.push(s.force_depth);
            let cells: Vec<String> = row.iter().map(|x| format!("{x:e}")).collect();
            text.push_str(&cells.join(","));
            text.push('\n');
        }
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
        written.push(path);
        let force_path = out.join(format!("force_{}.svg", stems[i]));
        let mut series = vec![Series {
            label: format!("{}: granular force (vertical)", b.name),
            // In the sand only: above it the force is zero.
            points: b
                .samples
                .iter()
                .filter(|s| s.force_depth >= 0.0)
                .map(|s| (s.force_depth, s.force.z))
                .collect(),
            markers: false,
            color: i,
        }];
        if let Some(intruder) = b.intruder {
            let k = medium.pressure_gradient();
            let max = b.max_depth.max(0.0);
            let analytic = (0..=200)
                .map(|j| {
                    let z = max * j as f64 / 200.0;
                    (z, intruder.force(medium.law(), k, z))
                })
                .collect();
            series.push(Series {
                label: "analytic quasi-static F(z)".into(),
                points: analytic,
                markers: false,
                color: i + 1,
            });
        }
        xy_plot(
            &force_path,
            &format!("{}: granular force against depth", b.name),
            "depth of the lowest point (m)",
            "vertical granular force (N)",
            &series,
        )?;
        written.push(force_path);
    }
    let robot_stems: Vec<String> = result.robots.iter().map(|r| file_stem(&r.name)).collect();
    for (i, r) in result.robots.iter().enumerate() {
        let stem = if robot_stems.iter().filter(|s| **s == robot_stems[i]).count() > 1 {
            format!("{}_{i}", robot_stems[i])
        } else {
            robot_stems[i].clone()
        };
        let path = out.join(format!("robot_{stem}.csv"));
        let mut header = vec![
            "time_s".to_string(),
            "base_x_m".into(),
            "base_y_m".into(),
            "base_z_m".into(),
        ];
        for f in &r.feet {
            let l = file_stem(&f.link);
            header.extend([
                format!("{l}_fx_n"),
                format!("{l}_fy_n"),
                format!("{l}_fz_n"),
                format!("{l}_depth_m"),
            ]);
        }
        let mut text = header.join(",") + "\n";
        for s in &r.samples {
            let mut row = vec![s.time, s.base.x, s.base.y, s.base.z];
            for f in &s.feet {
                row.extend([f.force.x, f.force.y, f.force.z, f.depth]);
            }
            let cells: Vec<String> = row.iter().map(|x| format!("{x:e}")).collect();
            text.push_str(&cells.join(","));
            text.push('\n');
        }
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
        written.push(path);
        let plot = out.join(format!("feet_{stem}.svg"));
        let series: Vec<Series> = r
            .feet
            .iter()
            .enumerate()
            .map(|(k, f)| Series {
                label: f.link.clone(),
                points: r
                    .samples
                    .iter()
                    .map(|s| (s.time, s.feet[k].force.z))
                    .collect(),
                markers: false,
                color: k,
            })
            .collect();
        xy_plot(
            &plot,
            &format!("{}: vertical granular force on each foot", r.name),
            "time (s)",
            "vertical granular force (N)",
            &series,
        )?;
        written.push(plot);
    }
    if result.bodies.is_empty() {
        return Ok(written);
    }
    let depth_path = out.join("depth.svg");
    let series: Vec<Series> = result
        .bodies
        .iter()
        .enumerate()
        .map(|(i, b)| Series {
            label: b.name.clone(),
            points: b.samples.iter().map(|s| (s.time, s.depth)).collect(),
            markers: false,
            color: i,
        })
        .collect();
    xy_plot(
        &depth_path,
        "depth of the lowest point against time",
        "time (s)",
        "depth (m)",
        &series,
    )?;
    written.push(depth_path);
    Ok(written)
}

/// The summary as text, one line per body.
pub fn summary_text(result: &RunResult, world: &str) -> String {
    let mut text = format!(
        "{world}: {} steps of {} s ({} s simulated, {:.2} s wall, {:.1}x real time)\n",
        result.steps,
        result.timestep,
        result.duration,
        result.wall_time,
        result.duration / result.wall_time.max(1e-9)
    );
    for b in &result.bodies {
        let rest = b.time_to_rest.map_or("not at rest".to_string(), |t| {
            format!("at rest from {t:.4} s")
        });
        let exact = b
            .exact_final_depth
            .map_or(String::new(), |d| format!(" (exact {d:.6} m)"));
        text.push_str(&format!(
            "  {}: final depth {:.6} m{exact}, max depth {:.6} m, {rest}, max force {:.4} N\n",
            b.name, b.final_depth, b.max_depth, b.max_force
        ));
        if let Some(t) = b.tolerance {
            text.push_str(&format!(
                "    force tolerance {:e}: {} facets (largest checked error {:.2e})\n",
                t.requested, b.facets, t.worst_error
            ));
        }
    }
    for r in &result.robots {
        let cot = r
            .cost_of_transport
            .map_or("-".to_string(), |c| format!("{c:.2}"));
        text.push_str(&format!(
            "  robot {} ({:.3} kg): moved {:.4} m ({:.4} m/s), base sank {:.4} m, peak foot force {:.3} N, work {:.3} J, cost of transport {cot}\n",
            r.name,
            r.mass,
            r.distance,
            r.mean_speed,
            r.start_position.z - r.final_position.z,
            r.peak_foot_force(),
            r.work
        ));
        let sinkage: Vec<String> = r
            .feet
            .iter()
            .map(|f| format!("{} {:.4}", f.link, f.final_depth))
            .collect();
        text.push_str(&format!("    foot depths (m): {}\n", sinkage.join(", ")));
    }
    text
}
