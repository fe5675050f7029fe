//! # sandsim-ros2
//!
//! The ROS 2 side of sandsim: [`link::Ros2Link`], an observer of a
//! `sandsim_scene::Sim` that publishes its state and takes joint commands
//! (free run or lockstep), over [`bridge::Bridge`], a ROS 2 node on
//! ros2-client (pure Rust, no ROS installation), and/or into an MCAP file
//! ([`record`]). The messages (docs/ros2.md): `/clock` as [`msg::Clock`], each
//! foot's granular wrench as [`msg::WrenchStamped`], the joints as
//! [`msg::JointState`] and the link poses as [`msg::TFMessage`], each a
//! struct that mirrors its ROS 2 definition field for field, so that serde
//! encodes it in the CDR layout a ROS 2 node reads off DDS. No socket opens
//! until a bridge is started.
//!
//! ```
//! use sandsim_ros2::msg::{Clock, RosMessage, Time, WrenchStamped};
//! assert_eq!(WrenchStamped::dds_type_name(), "geometry_msgs::msg::dds_::WrenchStamped_");
//! let now = Clock { clock: Time::from_seconds(2.5).unwrap() };
//! assert_eq!(now.clock.seconds(), 2.5);
//! ```
#![warn(missing_docs)]

pub mod bridge;
pub mod link;
mod mean;
pub mod msg;
pub mod netns;
pub mod record;
