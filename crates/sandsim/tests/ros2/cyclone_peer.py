"""A ROS 2 peer on Eclipse Cyclone DDS (its Python binding), independent of
sandsim's RustDDS: it listens to sandsim's topics and commands one joint.

    python cyclone_peer.py NAMESPACE FOOT JOINT TARGET SECONDS

Prints `ready` on a line of its own once its readers and writer exist (the
test starts sandsim then: importing Cyclone DDS can take seconds on a busy
machine), then one JSON object: every clock stamp, the wrenches and joint
states it received (stamp in ns, values), and when it sent its command.
"""
import json
import sys
import time
from dataclasses import dataclass

from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import float64, int32, sequence, uint32
from cyclonedds.pub import DataWriter
from cyclonedds.qos import Policy, Qos
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration


@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32
    nanosec: uint32


@dataclass
class Clock(IdlStruct, typename="rosgraph_msgs::msg::dds_::Clock_"):
    clock: Time


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time
    frame_id: str


@dataclass
class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: float64
    y: float64
    z: float64


@dataclass
class Wrench(IdlStruct, typename="geometry_msgs::msg::dds_::Wrench_"):
    force: Vector3
    torque: Vector3


@dataclass
class WrenchStamped(IdlStruct, typename="geometry_msgs::msg::dds_::WrenchStamped_"):
    header: Header
    wrench: Wrench


@dataclass
class JointState(IdlStruct, typename="sensor_msgs::msg::dds_::JointState_"):
    header: Header
    name: sequence[str]
    position: sequence[float64]
    velocity: sequence[float64]
    effort: sequence[float64]


def ns(t):
    return t.sec * 1_000_000_000 + t.nanosec


def samples(reader):
    """The data samples taken from `reader`: not the instance-state
    notifications (Cyclone delivers one as an invalid sample when the writer
    goes away at the end of the run)."""
    return [s for s in reader.take(50) if hasattr(s, "header") or hasattr(s, "clock")]


def main():
    namespace, foot, joint, target, seconds = sys.argv[1:6]
    qos = Qos(Policy.Reliability.Reliable(duration(seconds=1)), Policy.History.KeepLast(50))
    dp = DomainParticipant(0)
    clock = DataReader(dp, Topic(dp, "rt/clock", Clock), qos=qos)
    wrench = DataReader(dp, Topic(dp, f"rt/{namespace}/{foot}/granular_wrench", WrenchStamped), qos=qos)
    joints = DataReader(dp, Topic(dp, f"rt/{namespace}/joint_states", JointState), qos=qos)
    commands = DataWriter(dp, Topic(dp, f"rt/{namespace}/joint_commands", JointState), qos=qos)
    out = {"clock": [], "wrench": [], "joints": [], "commanded_at": None}
    print("ready", flush=True)
    start = time.time()
    while time.time() - start < float(seconds):
        for s in samples(clock):
            out["clock"].append(ns(s.clock))
        for s in samples(wrench):
            f = s.wrench.force
            out["wrench"].append([ns(s.header.stamp), s.header.frame_id, f.x, f.y, f.z])
        for s in samples(joints):
            out["joints"].append([ns(s.header.stamp), list(s.name), list(s.position)])
        if out["joints"]:
            # Keep commanding (volatile QoS: until sandsim has heard it).
            if out["commanded_at"] is None:
                out["commanded_at"] = out["joints"][-1][0]
            stamp = Time(0, 0)
            commands.write(JointState(Header(stamp, ""), [joint], [float(target)], [], []))
        time.sleep(0.02)
    print(json.dumps(out))


main()
