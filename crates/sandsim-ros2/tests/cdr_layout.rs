//! The message structs encode to exactly the CDR bytes a ROS 2 node expects
//! for their `.msg` definitions (little endian, each primitive aligned to its
//! size, strings as a u32 length counting the terminating NUL, sequences as a
//! u32 count), and decode back to the same values.
use byteorder::LittleEndian;
use sandsim_ros2::msg::*;
use serde::{de::DeserializeOwned, Serialize};

fn cdr<T: Serialize>(v: &T) -> Vec<u8> {
    cdr_encoding::to_vec::<T, LittleEndian>(v).unwrap()
}

fn round_trip<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(v: &T) {
    let bytes = cdr(v);
    let (back, used) = cdr_encoding::from_bytes::<T, LittleEndian>(&bytes).unwrap();
    assert_eq!(&back, v);
    assert_eq!(used, bytes.len());
}

fn u32le(x: u32) -> [u8; 4] {
    x.to_le_bytes()
}

#[test]
fn clock_is_two_little_endian_words() {
    let c = Clock {
        clock: Time {
            sec: 3,
            nanosec: 500_000_000,
        },
    };
    let mut want = Vec::new();
    want.extend(3i32.to_le_bytes());
    want.extend(u32le(500_000_000));
    assert_eq!(cdr(&c), want);
    round_trip(&c);
}

#[test]
fn wrench_stamped_pads_the_doubles_after_the_frame_name() {
    let w = WrenchStamped {
        header: Header {
            stamp: Time { sec: 1, nanosec: 2 },
            frame_id: "world".into(),
        },
        wrench: Wrench {
            force: Vector3 {
                x: 1.0,
                y: 2.0,
                z: 3.0,
            },
            torque: Vector3 {
                x: -1.0,
                y: -2.0,
                z: -3.0,
            },
        },
    };
    let mut want = Vec::new();
    want.extend(1i32.to_le_bytes());
    want.extend(u32le(2));
    want.extend(u32le(6)); // "world" and its NUL
    want.extend(b"world\0");
    // 8 + 4 + 6 = 18 bytes so far: the doubles start at the next multiple of 8.
    want.extend([0u8; 6]);
    for x in [1.0f64, 2.0, 3.0, -1.0, -2.0, -3.0] {
        want.extend(x.to_le_bytes());
    }
    assert_eq!(cdr(&w), want);
    round_trip(&w);
}

#[test]
fn joint_state_is_a_header_and_four_sequences() {
    let j = JointState {
        header: Header {
            stamp: Time { sec: 0, nanosec: 1 },
            frame_id: String::new(),
        },
        name: vec!["hip".into()],
        position: vec![0.5],
        velocity: vec![],
        effort: vec![-2.0],
    };
    let mut want = Vec::new();
    want.extend(0i32.to_le_bytes());
    want.extend(u32le(1));
    want.extend(u32le(1)); // "" is its NUL alone
    want.push(0);
    want.extend([0u8; 3]); // to 4 for the sequence count
    want.extend(u32le(1)); // one name
    want.extend(u32le(4));
    want.extend(b"hip\0");
    want.extend(u32le(1)); // one position, at offset 28: its double at 32 needs no padding
    want.extend(0.5f64.to_le_bytes());
    want.extend(u32le(0)); // no velocity (offset 40)
    want.extend(u32le(1)); // one effort (offset 44); its double at 48
    want.extend((-2.0f64).to_le_bytes());
    assert_eq!(cdr(&j), want);
    round_trip(&j);
}

#[test]
fn tf_message_and_types_names() {
    let iso = nalgebra::Isometry3::new(
        nalgebra::Vector3::new(1.0, 2.0, 3.0),
        nalgebra::Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2),
    );
    let t = TFMessage {
        transforms: vec![TransformStamped {
            header: Header {
                stamp: Time::from_seconds(0.001).unwrap(),
                frame_id: "world".into(),
            },
            child_frame_id: "base".into(),
            transform: Transform::from(&iso),
        }],
    };
    round_trip(&t);
    let q = t.transforms[0].transform.rotation;
    // A quarter turn about z: (0, 0, sin 45 deg, cos 45 deg).
    assert!((q.z - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-15 && q.x == 0.0);
    assert_eq!(Time::from_seconds(0.001).unwrap().nanosec, 1_000_000);
    assert_eq!(Clock::dds_type_name(), "rosgraph_msgs::msg::dds_::Clock_");
    assert_eq!(
        TFMessage::dds_type_name(),
        "tf2_msgs::msg::dds_::TFMessage_"
    );
    assert_eq!(
        JointState::dds_type_name(),
        "sensor_msgs::msg::dds_::JointState_"
    );
    assert_eq!(Quaternion::default().w, 1.0);
}
