"""Decodes raw CDR payloads of geometry_msgs/msg/PoseStamped with rosbags' Jazzy type store
(an independent, pure-Python CDR implementation). Input: one hex payload per line (with its
4-byte encapsulation header). Output: one JSON object per line
(stamp, frame_id, and the seven doubles as IEEE-754 bit patterns)."""
import json
import struct
import sys

from rosbags.typesys import Stores, get_typestore

store = get_typestore(Stores.ROS2_JAZZY)
for line in open(sys.argv[1]):
    line = line.strip()
    if not line:
        continue
    m = store.deserialize_cdr(bytes.fromhex(line), "geometry_msgs/msg/PoseStamped")
    p, q = m.pose.position, m.pose.orientation
    # Doubles as their IEEE-754 bits (hex), so the comparison is exact.
    bits = [struct.pack(">d", v).hex() for v in (p.x, p.y, p.z, q.x, q.y, q.z, q.w)]
    print(json.dumps({
        "sec": m.header.stamp.sec, "nanosec": m.header.stamp.nanosec,
        "frame_id": m.header.frame_id, "bits": bits,
    }))
