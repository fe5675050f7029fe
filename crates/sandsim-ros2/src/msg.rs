//! ROS 2 message types, field for field as their `.msg` definitions (ROS 2
//! Jazzy), in the order the definitions give: serde then encodes them in the
//! CDR layout DDS carries. Each type names its definition and its DDS type
//! name (`pkg::msg::dds_::Name_`). Units follow REP 103: s, m, N, N m, rad.

use serde::{Deserialize, Serialize};

/// A ROS 2 message type: its package, name and definition.
pub trait RosMessage {
    /// Package, e.g. `geometry_msgs`.
    const PACKAGE: &'static str;
    /// Type name, e.g. `WrenchStamped`.
    const NAME: &'static str;
    /// The `.msg` definition (fields only, comments left out).
    const DEFINITION: &'static str;
    /// The types it uses, each `(pkg/Name, definition)`, depth first.
    const DEPENDENCIES: &'static [(&'static str, &'static str)];

    /// The DDS type name, e.g. `geometry_msgs::msg::dds_::WrenchStamped_`.
    fn dds_type_name() -> String {
        format!("{}::msg::dds_::{}_", Self::PACKAGE, Self::NAME)
    }

    /// `pkg/msg/Name`, as MCAP and ROS 2 bags name a schema.
    fn schema_name() -> String {
        format!("{}/msg/{}", Self::PACKAGE, Self::NAME)
    }

    /// The full `ros2msg` schema: the definition, then each dependency after
    /// a line of 80 `=` and `MSG: pkg/Name` (the format of ROS 2 bags).
    fn schema() -> String {
        let mut text = Self::DEFINITION.to_string();
        for (name, definition) in Self::DEPENDENCIES {
            text.push_str(&format!("{}\nMSG: {name}\n{definition}", "=".repeat(80)));
        }
        text
    }
}

const TIME: (&str, &str) = ("builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n");
const HEADER: (&str, &str) = (
    "std_msgs/Header",
    "builtin_interfaces/Time stamp\nstring frame_id\n",
);
const VECTOR3: (&str, &str) = ("geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n");
const QUATERNION: (&str, &str) = (
    "geometry_msgs/Quaternion",
    "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
);
const WRENCH: (&str, &str) = ("geometry_msgs/Wrench", "Vector3 force\nVector3 torque\n");
const TRANSFORM: (&str, &str) = (
    "geometry_msgs/Transform",
    "Vector3 translation\nQuaternion rotation\n",
);
const TRANSFORM_STAMPED: (&str, &str) = (
    "geometry_msgs/TransformStamped",
    "std_msgs/Header header\nstring child_frame_id\nTransform transform\n",
);

macro_rules! ros_message {
    ($t:ty, $package:literal, $name:literal, $definition:expr, [$($dep:expr),*]) => {
        impl RosMessage for $t {
            const PACKAGE: &'static str = $package;
            const NAME: &'static str = $name;
            const DEFINITION: &'static str = $definition;
            const DEPENDENCIES: &'static [(&'static str, &'static str)] = &[$($dep),*];
        }
    };
}

/// `builtin_interfaces/msg/Time`
/// (<https://github.com/ros2/rcl_interfaces/blob/jazzy/builtin_interfaces/msg/Time.msg>):
/// `int32 sec`, `uint32 nanosec`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds within the second, below 1e9.
    pub nanosec: u32,
}
ros_message!(Time, "builtin_interfaces", "Time", TIME.1, []);

impl Time {
    /// The time `seconds` (s) rounded to the nearest nanosecond; `None` if it
    /// is negative, not finite or beyond `i32::MAX` s.
    ///
    /// ```
    /// use sandsim_ros2::msg::Time;
    /// assert_eq!(Time::from_seconds(1.25), Some(Time { sec: 1, nanosec: 250_000_000 }));
    /// assert_eq!(Time::from_seconds(0.9999999999), Some(Time { sec: 1, nanosec: 0 }));
    /// assert_eq!(Time::from_seconds(-1.0), None);
    /// ```
    pub fn from_seconds(seconds: f64) -> Option<Time> {
        if !seconds.is_finite() || seconds < 0.0 || seconds >= i32::MAX as f64 {
            return None;
        }
        let ns = (seconds * 1e9).round();
        let sec = (ns / 1e9).floor();
        let nanosec = ns - sec * 1e9;
        Some(Time {
            sec: sec as i32,
            nanosec: nanosec as u32,
        })
    }

    /// The time in seconds.
    pub fn seconds(&self) -> f64 {
        self.sec as f64 + self.nanosec as f64 * 1e-9
    }
}

/// `std_msgs/msg/Header`
/// (<https://github.com/ros2/common_interfaces/blob/jazzy/std_msgs/msg/Header.msg>):
/// `builtin_interfaces/Time stamp`, `string frame_id`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// When the data was valid (simulation time).
    pub stamp: Time,
    /// The frame the data is expressed in.
    pub frame_id: String,
}
ros_message!(Header, "std_msgs", "Header", HEADER.1, [TIME]);

/// `rosgraph_msgs/msg/Clock`
/// (<https://github.com/ros2/rcl_interfaces/blob/jazzy/rosgraph_msgs/msg/Clock.msg>):
/// `builtin_interfaces/Time clock`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Clock {
    /// The simulation time.
    pub clock: Time,
}
ros_message!(
    Clock,
    "rosgraph_msgs",
    "Clock",
    "builtin_interfaces/Time clock\n",
    [TIME]
);

/// `geometry_msgs/msg/Vector3`
/// (<https://github.com/ros2/common_interfaces/blob/jazzy/geometry_msgs/msg/Vector3.msg>):
/// `float64 x`, `float64 y`, `float64 z`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
    /// z component.
    pub z: f64,
}
ros_message!(Vector3, "geometry_msgs", "Vector3", VECTOR3.1, []);

impl From<nalgebra::Vector3<f64>> for Vector3 {
    fn from(v: nalgebra::Vector3<f64>) -> Self {
        Vector3 {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    }
}

/// `geometry_msgs/msg/Quaternion`
/// (<https://github.com/ros2/common_interfaces/blob/jazzy/geometry_msgs/msg/Quaternion.msg>):
/// `float64 x`, `y`, `z`, `w` (default the identity, w = 1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x of the vector part.
    pub x: f64,
    /// y of the vector part.
    pub y: f64,
    /// z of the vector part.
    pub z: f64,
    /// Scalar part.
    pub w: f64,
}
ros_message!(Quaternion, "geometry_msgs", "Quaternion", QUATERNION.1, []);

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

/// `geometry_msgs/msg/Wrench`
/// (<https://github.com/ros2/common_interfaces/blob/jazzy/geometry_msgs/msg/Wrench.msg>):
/// `Vector3 force`, `Vector3 torque`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Wrench {
    /// Force, N.
    pub force: Vector3,
    /// Torque, N m.
    pub torque: Vector3,
}
ros_message!(Wrench, "geometry_msgs", "Wrench", WRENCH.1, [VECTOR3]);

/// `geometry_msgs/msg/WrenchStamped`
/// (<https://github.com/ros2/common_interfaces/blob/jazzy/geometry_msgs/msg/WrenchStamped.msg>):
/// `std_msgs/Header header`, `Wrench wrench`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WrenchStamped {
    /// Time and the frame the wrench is expressed in.
    pub header: Header,
    /// The wrench.
    pub wrench: Wrench,
}
ros_message!(
    WrenchStamped,
    "geometry_msgs",
    "WrenchStamped",
    "std_msgs/Header header\nWrench wrench\n",
    [HEADER, TIME, WRENCH, VECTOR3]
);

impl WrenchStamped {
    /// A granular wrench of sandsim (force in N, torque in N m about
    /// `wrench.point`, world frame) at time `stamp`, expressed in the world
    /// frame `frame_id` with the torque about `wrench.point`.
    pub fn from_wrench(stamp: Time, frame_id: &str, wrench: &sandsim_law::Wrench) -> Self {
        WrenchStamped {
            header: Header {
                stamp,
                frame_id: frame_id.to_string(),
            },
            wrench: Wrench {
                force: wrench.force.into(),
                torque: wrench.torque.into(),
            },
        }
    }
}

/// `geometry_msgs/msg/Transform`
/// (<https://github.com/ros2/common_interfaces/blob/jazzy/geometry_msgs/msg/Transform.msg>):
/// `Vector3 translation`, `Quaternion rotation`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// Translation, m.
    pub translation: Vector3,
    /// Rotation.
    pub rotation: Quaternion,
}
ros_message!(
    Transform,
    "geometry_msgs",
    "Transform",
    TRANSFORM.1,
    [VECTOR3, QUATERNION]
);

impl From<&nalgebra::Isometry3<f64>> for Transform {
    fn from(iso: &nalgebra::Isometry3<f64>) -> Self {
        let q = iso.rotation.quaternion();
        Transform {
            translation: iso.translation.vector.into(),
            rotation: Quaternion {
                x: q.i,
                y: q.j,
                z: q.k,
                w: q.w,
            },
        }
    }
}

/// `geometry_msgs/msg/TransformStamped`
/// (<https://github.com/ros2/common_interfaces/blob/jazzy/geometry_msgs/msg/TransformStamped.msg>):
/// `std_msgs/Header header`, `string child_frame_id`, `Transform transform`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TransformStamped {
    /// Time and the parent frame.
    pub header: Header,
    /// The frame this transform places in the parent frame.
    pub child_frame_id: String,
    /// Pose of the child frame in the parent frame.
    pub transform: Transform,
}
ros_message!(
    TransformStamped,
    "geometry_msgs",
    "TransformStamped",
    TRANSFORM_STAMPED.1,
    [HEADER, TIME, TRANSFORM, VECTOR3, QUATERNION]
);

/// `tf2_msgs/msg/TFMessage`
/// (<https://github.com/ros2/geometry2/blob/jazzy/tf2_msgs/msg/TFMessage.msg>):
/// `geometry_msgs/TransformStamped[] transforms`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct TFMessage {
    /// The transforms.
    pub transforms: Vec<TransformStamped>,
}
ros_message!(
    TFMessage,
    "tf2_msgs",
    "TFMessage",
    "geometry_msgs/TransformStamped[] transforms\n",
    [
        TRANSFORM_STAMPED,
        HEADER,
        TIME,
        TRANSFORM,
        VECTOR3,
        QUATERNION
    ]
);

/// `sensor_msgs/msg/JointState`
/// (<https://github.com/ros2/common_interfaces/blob/jazzy/sensor_msgs/msg/JointState.msg>):
/// `std_msgs/Header header`, `string[] name`, `float64[] position`,
/// `float64[] velocity`, `float64[] effort` (rad or m, rad/s or m/s, N m or
/// N; the arrays are as long as `name`, or empty).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JointState {
    /// Time of the state.
    pub header: Header,
    /// Joint names.
    pub name: Vec<String>,
    /// Positions, rad or m.
    pub position: Vec<f64>,
    /// Velocities, rad/s or m/s.
    pub velocity: Vec<f64>,
    /// Efforts, N m or N.
    pub effort: Vec<f64>,
}
ros_message!(
    JointState,
    "sensor_msgs",
    "JointState",
    "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n",
    [HEADER, TIME]
);
