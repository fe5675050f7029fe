"""Reads an MCAP file with the independent `mcap` / `mcap-ros2-support`
readers and prints, as JSON, per topic: its schema name and message
encoding, and every message's log time (ns) with the decoded values the
test compares (clock stamps; wrench frame and force; joint names and
positions; tf child frames).

    python read_mcap.py FILE.mcap
"""
import json
import sys

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

out = {}
with open(sys.argv[1], "rb") as f:
    reader = make_reader(f, decoder_factories=[DecoderFactory()])
    for schema, channel, message, m in reader.iter_decoded_messages():
        t = out.setdefault(channel.topic, {"schema": schema.name, "encoding": channel.message_encoding, "messages": []})
        if channel.topic == "/clock":
            v = m.clock.sec * 1_000_000_000 + m.clock.nanosec
        elif channel.topic.endswith("granular_wrench"):
            v = [m.header.frame_id, m.wrench.force.x, m.wrench.force.y, m.wrench.force.z]
        elif channel.topic.endswith("joint_states"):
            v = [list(m.name), list(m.position)]
        else:
            v = [x.child_frame_id for x in m.transforms]
        t["messages"].append([message.log_time, v])
print(json.dumps(out))
