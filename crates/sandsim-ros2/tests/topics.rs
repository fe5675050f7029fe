//! The bridge's topics carry what it is given: a ROS 2 node in the same DDS
//! domain receives `/clock`, each foot's wrench and the joint states with the
//! published values, and the bridge receives the joint commands it sends.
//! (The node here is ros2-client too; interoperability with an independent
//! DDS is tested against Cyclone DDS.) Runs in its own network namespace.
use std::time::{Duration, Instant};

use ros2_client::qos::{Durability, History, WhenFull};
use ros2_client::{
    Context, ContextOptions, MessageTypeName, Name, NodeName, NodeOptions, QosProfile,
};
use sandsim_ros2::bridge::{Bridge, BridgeConfig, RobotConfig};
use sandsim_ros2::msg::*;

fn qos() -> QosProfile {
    QosProfile::publisher_default()
        .reliability_reliable(WhenFull::DEFAULT)
        .durability(Durability::Volatile)
        .history(History::KeepLast { depth: 10 })
}

#[test]
fn a_node_in_the_domain_hears_the_bridge_and_is_heard() {
    if !sandsim_ros2::netns::inside("a_node_in_the_domain_hears_the_bridge_and_is_heard") {
        return;
    }
    let config = BridgeConfig {
        domain_id: 7,
        robots: vec![RobotConfig {
            namespace: "/probe".into(),
            feet: vec!["foot".into()],
        }],
    };
    let bridge = Bridge::new(&config).unwrap();
    assert_eq!(bridge.domain_id(), 7);

    let context = Context::with_options(ContextOptions::new().domain_id(7)).unwrap();
    let mut node = context
        .new_node(
            NodeName::new("/", "listener").unwrap(),
            NodeOptions::new().enable_rosout(false),
        )
        .unwrap();
    let topic = |node: &mut ros2_client::Node, ns: &str, base: &str, pkg: &str, ty: &str| {
        node.create_topic(
            &Name::new(ns, base).unwrap(),
            MessageTypeName::new(pkg, ty),
            &qos(),
        )
        .unwrap()
    };
    let t = topic(&mut node, "/", "clock", "rosgraph_msgs", "Clock");
    let clock = node.create_subscription::<Clock>(&t, None).unwrap();
    let t = topic(
        &mut node,
        "/probe/foot",
        "granular_wrench",
        "geometry_msgs",
        "WrenchStamped",
    );
    let wrench = node.create_subscription::<WrenchStamped>(&t, None).unwrap();
    let t = topic(
        &mut node,
        "/probe",
        "joint_states",
        "sensor_msgs",
        "JointState",
    );
    let joints = node.create_subscription::<JointState>(&t, None).unwrap();
    let t = topic(
        &mut node,
        "/probe",
        "joint_commands",
        "sensor_msgs",
        "JointState",
    );
    let commands = node.create_publisher::<JointState>(&t, None).unwrap();

    let stamp = Time::from_seconds(1.5).unwrap();
    let sent_wrench = WrenchStamped::from_wrench(
        stamp,
        "world",
        &sandsim_law::Wrench {
            force: nalgebra::Vector3::new(0.0, 0.5, 9.81),
            torque: nalgebra::Vector3::new(-0.1, 0.0, 0.0),
            point: nalgebra::Point3::origin(),
        },
    );
    let sent_joints = JointState {
        header: Header {
            stamp,
            frame_id: String::new(),
        },
        name: vec!["slide".into()],
        position: vec![-0.05],
        velocity: vec![0.0],
        effort: vec![9.3],
    };
    let command = JointState {
        name: vec!["slide".into()],
        position: vec![-0.1],
        ..JointState::default()
    };
    // Volatile topics: what is sent before discovery is lost, so keep
    // sending until each side has heard the other (10 s at most).
    let start = Instant::now();
    let (mut got_clock, mut got_wrench, mut got_joints, mut got_command) = (None, None, None, None);
    while start.elapsed() < Duration::from_secs(10)
        && (got_clock.is_none()
            || got_wrench.is_none()
            || got_joints.is_none()
            || got_command.is_none())
    {
        bridge.publish_clock(stamp).unwrap();
        bridge
            .publish_wrenches(0, std::slice::from_ref(&sent_wrench))
            .unwrap();
        bridge.publish_joint_states(0, sent_joints.clone()).unwrap();
        commands.publish(command.clone()).unwrap();
        std::thread::sleep(Duration::from_millis(50));
        if let Ok(Some((m, _))) = clock.take() {
            got_clock = Some(m);
        }
        if let Ok(Some((m, _))) = wrench.take() {
            got_wrench = Some(m);
        }
        if let Ok(Some((m, _))) = joints.take() {
            got_joints = Some(m);
        }
        if let Some(m) = bridge.take_commands(0).into_iter().next() {
            got_command = Some(m);
        }
    }
    eprintln!("all heard after {:?}", start.elapsed());
    assert_eq!(got_clock, Some(Clock { clock: stamp }));
    assert_eq!(got_wrench.as_ref(), Some(&sent_wrench));
    assert_eq!(got_joints.as_ref(), Some(&sent_joints));
    assert_eq!(got_command.as_ref(), Some(&command));
}
