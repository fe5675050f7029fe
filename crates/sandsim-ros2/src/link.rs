//! The ROS 2 link of a simulation: an [`Observer`] that publishes the state
//! on the bridge's topics and/or records it to MCAP, takes joint commands,
//! and paces the run (free run at a multiple of real time, or lockstep with
//! the controller).

use std::collections::BTreeSet;
use std::path::Path;
use std::time::{Duration, Instant};

use sandsim_scene::model::Ros2;
use sandsim_scene::{Observer, ObserverError, Sim};
use sandsim_urdf::actuators::Command;

use crate::bridge::{Bridge, BridgeConfig, BridgeError, RobotConfig, WORLD_FRAME};
use crate::mean::FootMeans;
use crate::msg::{Clock, Header, JointState, TFMessage, Time, TransformStamped, WrenchStamped};
use crate::record::{RecordError, Recorder};

/// What can go wrong when the link starts.
#[derive(Debug, thiserror::Error)]
pub enum LinkError {
    /// The bridge could not start (its DDS participant, a name).
    #[error(transparent)]
    Bridge(#[from] BridgeError),
    /// The recording could not be created.
    #[error(transparent)]
    Record(#[from] RecordError),
}

/// The bridge and the recording of a run: which steps publish, where to,
/// and how the run is paced.
pub struct Ros2Link {
    bridge: Option<Bridge>,
    recorder: Option<Recorder>,
    /// Each robot's namespace, e.g. `/hexapod`.
    namespaces: Vec<String>,
    /// Each robot's foot links.
    feet: Vec<Vec<String>>,
    /// Publish after every this many steps.
    every: usize,
    real_time_factor: Option<f64>,
    lockstep_timeout: Option<f64>,
    /// Joint names already warned about (unknown, or a non-finite target), per robot.
    warned: Vec<BTreeSet<String>>,
    /// When the run started (wall clock), for the pacing.
    started: Instant,
    /// The foot wrenches since the last message.
    means: FootMeans,
}

impl Ros2Link {
    /// The link for `sim`: the bridge if `ros2` is given (its DDS sockets
    /// open now), the MCAP recording if `record` is. With the recording
    /// alone the run goes as fast as it can.
    pub fn start(
        sim: &Sim,
        ros2: Option<&Ros2>,
        record: Option<&Path>,
    ) -> Result<Ros2Link, LinkError> {
        let prefix = ros2.and_then(|r| r.namespace.clone());
        let robots = sim.robots();
        let namespaces: Vec<String> = robots
            .iter()
            .map(|r| match (&prefix, robots.len()) {
                (Some(ns), 1) => ns.clone(),
                (Some(ns), _) => format!("{}/{}", ns.trim_end_matches('/'), r.name()),
                (None, _) => format!("/{}", r.name()),
            })
            .collect();
        let feet: Vec<Vec<String>> = robots
            .iter()
            .map(|r| r.feet().iter().map(|f| f.link.clone()).collect())
            .collect();
        let bridge = match ros2 {
            Some(r) => Some(Bridge::new(&BridgeConfig {
                domain_id: r.domain_id,
                robots: namespaces
                    .iter()
                    .zip(&feet)
                    .map(|(ns, feet)| RobotConfig {
                        namespace: ns.clone(),
                        feet: feet.clone(),
                    })
                    .collect(),
            })?),
            None => None,
        };
        let recorder = record.map(Recorder::create).transpose()?;
        let settings = ros2.cloned().unwrap_or_else(|| Ros2 {
            // Recording alone: as fast as possible.
            real_time_factor: 0.0,
            ..Ros2::default()
        });
        Ok(Ros2Link {
            bridge,
            recorder,
            namespaces,
            feet,
            every: ((1.0 / (settings.publish_rate * sim.timestep())).round() as usize).max(1),
            real_time_factor: settings.pace(),
            lockstep_timeout: ros2.and(settings.lockstep_timeout()),
            warned: vec![BTreeSet::new(); robots.len()],
            started: Instant::now(),
            means: FootMeans::new(sim),
        })
    }

    /// Joint commands received over ROS 2 for robot `r` (sensor_msgs/JointState:
    /// joints by name; the position target if given, else the velocity, else
    /// the effort). A commanded joint leaves the built-in controller for good.
    /// Unknown joints and non-finite targets are ignored, each warned once
    /// on stderr.
    fn apply_commands(&mut self, sim: &mut Sim, r: usize, messages: Vec<JointState>) {
        let robot = &mut sim.robots_mut()[r];
        let warned = &mut self.warned[r];
        for m in messages {
            for (k, name) in m.name.iter().enumerate() {
                let Some(i) = robot.joint_index(name) else {
                    if warned.insert(name.clone()) {
                        eprintln!(
                            "sandsim: ros2: robot {:?} has no actuated joint {name:?}: its commands are ignored",
                            robot.name()
                        );
                    }
                    continue;
                };
                let command = match (m.position.get(k), m.velocity.get(k), m.effort.get(k)) {
                    (Some(&p), v, _) => Command::Position {
                        position: p,
                        velocity: v.copied().unwrap_or(0.0),
                    },
                    (None, Some(&v), _) => Command::Velocity(v),
                    (None, None, Some(&e)) => Command::Effort(e),
                    (None, None, None) => continue,
                };
                if !robot.override_joint(i, command) && warned.insert(format!("{name} non-finite"))
                {
                    eprintln!(
                        "sandsim: ros2: robot {:?}, joint {name:?}: non-finite target refused",
                        robot.name()
                    );
                }
            }
        }
    }

    /// Publishes (and records) the state at `stamp`: clock, foot wrenches
    /// (each the mean over the steps since the last message), joint states, tf.
    fn publish(&mut self, stamp: Time, sim: &Sim) -> Result<(), ObserverError> {
        let fail = |e: BridgeError| ObserverError(format!("ros2: {e}"));
        let record = |e: RecordError| ObserverError(format!("recording: {e}"));
        let ns = stamp.sec as u64 * 1_000_000_000 + stamp.nanosec as u64;
        let clock = Clock { clock: stamp };
        if let Some(b) = &self.bridge {
            b.publish_clock(stamp).map_err(fail)?;
        }
        if let Some(r) = &mut self.recorder {
            r.record("/clock", ns, &clock).map_err(record)?;
        }
        let mut tf = TFMessage::default();
        for (i, robot) in sim.robots().iter().enumerate() {
            let wrenches: Vec<WrenchStamped> = self
                .means
                .mean(sim, i)
                .iter()
                .map(|w| WrenchStamped::from_wrench(stamp, WORLD_FRAME, w))
                .collect();
            let states = sim.joint_states(i);
            let joints = JointState {
                header: Header {
                    stamp,
                    frame_id: String::new(),
                },
                name: robot.joint_names().map(str::to_string).collect(),
                position: states.iter().map(|s| s.position).collect(),
                velocity: states.iter().map(|s| s.velocity).collect(),
                effort: sim.joint_efforts(i),
            };
            if let Some(r) = &mut self.recorder {
                for (link, w) in self.feet[i].iter().zip(&wrenches) {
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
            tf.transforms.extend(
                sim.link_poses(i)
                    .iter()
                    .map(|(name, pose)| TransformStamped {
                        header: Header {
                            stamp,
                            frame_id: WORLD_FRAME.into(),
                        },
                        child_frame_id: name.to_string(),
                        transform: pose.into(),
                    }),
            );
        }
        if let Some(r) = &mut self.recorder {
            r.record("/tf", ns, &tf).map_err(record)?;
        }
        if let Some(b) = &self.bridge {
            b.publish_tf(tf).map_err(fail)?;
        }
        Ok(())
    }

    /// After step `sim.steps_taken()` (0: the initial state): every `every`
    /// steps, publishes the state; then, in free run, waits until the wall
    /// clock catches up with the paced time, or, in lockstep, until every
    /// robot's command stamped with this state's time has come (the state is
    /// sent again every 100 ms meanwhile: a controller that has just started
    /// may have missed it).
    fn published(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
        if sim.steps_taken() % self.every != 0 {
            return Ok(());
        }
        let time = sim.time();
        let stamp = Time::from_seconds(time)
            .ok_or_else(|| ObserverError(format!("ros2: time {time} s has no ROS 2 stamp")))?;
        self.publish(stamp, sim)?;
        self.means.reset();
        let (Some(timeout), true) = (self.lockstep_timeout, self.bridge.is_some()) else {
            if let Some(f) = self.real_time_factor {
                let due = Duration::try_from_secs_f64(time / f).map_err(|_| {
                    ObserverError(format!(
                        "ros2: real_time_factor {f} gives no wall time for t = {time} s"
                    ))
                })?;
                let elapsed = self.started.elapsed();
                if due > elapsed {
                    std::thread::sleep(due - elapsed);
                }
            }
            return Ok(());
        };
        let robots = sim.robots().len();
        let waiting = Instant::now();
        let mut answered = vec![false; robots];
        let mut sent = Instant::now();
        while !answered.iter().all(|&a| a) {
            for (i, done) in answered.iter_mut().enumerate() {
                // Only the answer to this state counts (a controller may
                // answer a repeated state twice): that keeps runs repeatable.
                let messages: Vec<_> = self
                    .bridge
                    .as_ref()
                    .map(|b| b.take_commands(i))
                    .unwrap_or_default()
                    .into_iter()
                    .filter(|m| m.header.stamp == stamp && !*done)
                    .take(1)
                    .collect();
                *done |= !messages.is_empty();
                self.apply_commands(sim, i, messages);
            }
            if waiting.elapsed().as_secs_f64() > timeout {
                let missing: Vec<&str> = sim
                    .robots()
                    .iter()
                    .zip(&answered)
                    .filter(|(_, a)| !**a)
                    .map(|(r, _)| r.name())
                    .collect();
                return Err(ObserverError(format!(
                    "ros2 lockstep: no joint_commands stamped t = {time} s for robot(s) {} within {timeout} s (is the controller running in this DDS domain, and does it copy the state's stamp?)",
                    missing.join(", ")
                )));
            }
            if sent.elapsed() > Duration::from_millis(100) {
                self.publish(stamp, sim)?;
                sent = Instant::now();
            }
            std::thread::sleep(Duration::from_micros(200));
        }
        Ok(())
    }
}

impl Observer for Ros2Link {
    fn start(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
        self.started = Instant::now();
        self.published(sim)
    }

    /// Free run: the commands that came since the last step. (In lockstep
    /// the commands are taken while waiting for them, after the step.)
    fn before_step(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
        if self.lockstep_timeout.is_some() {
            return Ok(());
        }
        let Some(bridge) = &self.bridge else {
            return Ok(());
        };
        let taken: Vec<Vec<JointState>> = (0..sim.robots().len())
            .map(|i| bridge.take_commands(i))
            .collect();
        for (i, messages) in taken.into_iter().enumerate() {
            self.apply_commands(sim, i, messages);
        }
        Ok(())
    }

    fn after_step(&mut self, sim: &mut Sim) -> Result<(), ObserverError> {
        self.means.add(sim);
        self.published(sim)
    }

    /// Closes the recording.
    fn finish(&mut self, _sim: &mut Sim) -> Result<(), ObserverError> {
        match self.recorder.take() {
            Some(r) => r
                .finish()
                .map_err(|e| ObserverError(format!("recording: {e}"))),
            None => Ok(()),
        }
    }
}
