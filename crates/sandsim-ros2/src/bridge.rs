//! The DDS side: a ROS 2 node (ros2-client, pure Rust) that publishes what a
//! simulation does and reads the joint commands sent to it.
//!
//! Topics (docs/ros2.md; DDS topic names carry ROS 2's `rt/` prefix):
//!
//! | topic | type | what |
//! |---|---|---|
//! | `/clock` | rosgraph_msgs/msg/Clock | simulation time |
//! | `<ns>/<link>/granular_wrench` | geometry_msgs/msg/WrenchStamped | each foot's granular wrench, world frame, torque about the link origin: the mean over the steps since the last message |
//! | `<ns>/joint_states` | sensor_msgs/msg/JointState | every actuated joint |
//! | `/tf` | tf2_msgs/msg/TFMessage | every link's pose in the world frame |
//! | `<ns>/joint_commands` (in) | sensor_msgs/msg/JointState | targets by joint name |
//!
//! Nothing here opens a socket until [`Bridge::new`] is called.

use ros2_client::{
    qos::{Durability, History, WhenFull},
    Context, ContextOptions, MessageTypeName, Name, Node, NodeName, NodeOptions, Publisher,
    QosProfile, Subscription,
};

use crate::msg::{Clock, JointState, RosMessage, TFMessage, Time, WrenchStamped};

/// Name of the world frame of every stamped message (REP 105's fixed frame).
pub const WORLD_FRAME: &str = "world";

/// What can go wrong when the bridge starts or publishes.
#[derive(Debug, thiserror::Error)]
pub enum BridgeError {
    /// A namespace or link that makes no valid ROS 2 name.
    #[error("{what} {name:?} is not a valid ROS 2 name: {message}")]
    Name {
        /// What the name is of: `namespace`, `link`.
        what: &'static str,
        /// The name.
        name: String,
        /// Why.
        message: String,
    },
    /// The DDS participant, node, topic or endpoint could not be created.
    #[error("cannot start the ROS 2 bridge: {0}")]
    Dds(String),
    /// A message could not be sent.
    #[error("cannot publish {topic}: {message}")]
    Publish {
        /// The topic.
        topic: String,
        /// Why.
        message: String,
    },
}

/// How the bridge is set up.
#[derive(Clone, Debug, PartialEq)]
pub struct BridgeConfig {
    /// DDS domain id (ROS_DOMAIN_ID), 0 to 232.
    pub domain_id: u16,
    /// The robots, each with its topics' namespace.
    pub robots: Vec<RobotConfig>,
}

/// One robot's topics.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotConfig {
    /// ROS 2 namespace of the robot's topics, e.g. `/hexapod`.
    pub namespace: String,
    /// Its foot links, one wrench topic each.
    pub feet: Vec<String>,
}

/// One robot's topics.
struct RobotTopics {
    wrenches: Vec<(String, Publisher<WrenchStamped>)>,
    joint_states: Publisher<JointState>,
    commands: Subscription<JointState>,
}

/// A running ROS 2 node.
pub struct Bridge {
    node: Node,
    clock: Publisher<Clock>,
    tf: Publisher<TFMessage>,
    robots: Vec<RobotTopics>,
    // Kept alive with the node.
    _context: Context,
}

fn qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 })
}

fn dds(e: impl std::fmt::Debug) -> BridgeError {
    BridgeError::Dds(format!("{e:?}"))
}

/// `name` under `namespace` as a ROS 2 topic name.
fn topic_name(namespace: &str, path: &[&str]) -> Result<Name, BridgeError> {
    let (base, inner) = path.split_last().expect("a topic has a base name");
    let mut ns = namespace.trim_end_matches('/').to_string();
    for part in inner {
        ns.push('/');
        ns.push_str(part);
    }
    let ns = if ns.is_empty() { "/".to_string() } else { ns };
    Name::new(&ns, base).map_err(|e| BridgeError::Name {
        what: "topic",
        name: format!("{ns}/{base}"),
        message: format!("{e:?}"),
    })
}

impl Bridge {
    /// Starts a node `sandsim` in `config`'s domain with the topics of every
    /// robot of `config`.
    pub fn new(config: &BridgeConfig) -> Result<Bridge, BridgeError> {
        let context = Context::with_options(ContextOptions::new().domain_id(config.domain_id))
            .map_err(dds)?;
        let node_name = NodeName::new("/", "sandsim").map_err(dds)?;
        let mut node = context
            .new_node(node_name, NodeOptions::new().enable_rosout(false))
            .map_err(dds)?;
        let qos = qos();
        fn topic<M: RosMessage>(
            node: &mut Node,
            name: Name,
            qos: &QosProfile,
        ) -> Result<ros2_client::dds::rustdds::Topic, BridgeError> {
            node.create_topic(&name, MessageTypeName::new(M::PACKAGE, M::NAME), qos)
                .map_err(dds)
        }
        let clock_topic = topic::<Clock>(&mut node, topic_name("/", &["clock"])?, &qos)?;
        let clock = node.create_publisher(&clock_topic, None).map_err(dds)?;
        let tf_topic = topic::<TFMessage>(&mut node, topic_name("/", &["tf"])?, &qos)?;
        let tf = node.create_publisher(&tf_topic, None).map_err(dds)?;
        let mut robots = Vec::new();
        for robot in &config.robots {
            let namespace = if robot.namespace.starts_with('/') {
                robot.namespace.clone()
            } else {
                format!("/{}", robot.namespace)
            };
            let checked = |path: &[&str]| {
                topic_name(&namespace, path).map_err(|e| BridgeError::Name {
                    what: "namespace",
                    name: robot.namespace.clone(),
                    message: e.to_string(),
                })
            };
            let mut wrenches = Vec::new();
            for link in &robot.feet {
                let name = topic_name(&namespace, &[link, "granular_wrench"]).map_err(|_| {
                    BridgeError::Name {
                        what: "link",
                        name: link.clone(),
                        message: "link names become topic names: letters, digits and underscores"
                            .into(),
                    }
                })?;
                let t = topic::<WrenchStamped>(&mut node, name, &qos)?;
                wrenches.push((link.clone(), node.create_publisher(&t, None).map_err(dds)?));
            }
            let joints_topic = topic::<JointState>(&mut node, checked(&["joint_states"])?, &qos)?;
            let joint_states = node.create_publisher(&joints_topic, None).map_err(dds)?;
            let commands_topic =
                topic::<JointState>(&mut node, checked(&["joint_commands"])?, &qos)?;
            let commands = node
                .create_subscription(&commands_topic, None)
                .map_err(dds)?;
            robots.push(RobotTopics {
                wrenches,
                joint_states,
                commands,
            });
        }
        Ok(Bridge {
            node,
            clock,
            tf,
            robots,
            _context: context,
        })
    }

    /// Publishes the simulation time.
    pub fn publish_clock(&self, stamp: Time) -> Result<(), BridgeError> {
        self.clock
            .publish(Clock { clock: stamp })
            .map_err(|e| BridgeError::Publish {
                topic: "/clock".into(),
                message: format!("{e:?}"),
            })
    }

    /// Publishes each foot's wrench of robot `robot`, in the order of its
    /// `feet` in the [`BridgeConfig`].
    pub fn publish_wrenches(
        &self,
        robot: usize,
        wrenches: &[WrenchStamped],
    ) -> Result<(), BridgeError> {
        let Some(r) = self.robots.get(robot) else {
            return Ok(());
        };
        for ((link, publisher), w) in r.wrenches.iter().zip(wrenches) {
            publisher
                .publish(w.clone())
                .map_err(|e| BridgeError::Publish {
                    topic: format!("{link}/granular_wrench"),
                    message: format!("{e:?}"),
                })?;
        }
        Ok(())
    }

    /// Publishes the joint states of robot `robot`.
    pub fn publish_joint_states(&self, robot: usize, state: JointState) -> Result<(), BridgeError> {
        let Some(r) = self.robots.get(robot) else {
            return Ok(());
        };
        r.joint_states
            .publish(state)
            .map_err(|e| BridgeError::Publish {
                topic: "joint_states".into(),
                message: format!("{e:?}"),
            })
    }

    /// Publishes the link poses.
    pub fn publish_tf(&self, tf: TFMessage) -> Result<(), BridgeError> {
        self.tf.publish(tf).map_err(|e| BridgeError::Publish {
            topic: "/tf".into(),
            message: format!("{e:?}"),
        })
    }

    /// The joint commands robot `robot` received since the last call,
    /// oldest first.
    pub fn take_commands(&self, robot: usize) -> Vec<JointState> {
        let mut out = Vec::new();
        if let Some(r) = self.robots.get(robot) {
            while let Ok(Some((message, _))) = r.commands.take() {
                out.push(message);
            }
        }
        out
    }

    /// The DDS domain id the node runs in.
    pub fn domain_id(&self) -> u16 {
        self.node.domain_id()
    }
}
