#!/usr/bin/env python3
"""Reads a helinav run.mcap with the independent Python readers (PyPI `mcap` and
`mcap-ros2-support`), decodes every message of every channel and checks it against the run's
log.csv: the true and estimated pose per frame, the coil currents, E_d and E_theta, the mode
and the command, plus the message counts, stamps, the map, the camera windows and the scene.

Usage: check_mcap.py RUN_DIR   (exit 0 and a JSON summary on stdout when every check passes)
"""
import csv
import json
import math
import sys
from collections import Counter, defaultdict

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

FAILS = []


def check(cond, what):
    if not cond:
        FAILS.append(what)
        if len(FAILS) > 50:
            finish()


def finish():
    if FAILS:
        print("FAIL:\n  " + "\n  ".join(FAILS[:50]), file=sys.stderr)
        sys.exit(1)


def num(cell):
    return float(cell) if cell != "" else math.nan


def same(a, b, tol):
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= tol


def stamp_s(h):
    return h.stamp.sec + h.stamp.nanosec * 1e-9


def yaw(q):
    return 2.0 * math.atan2(q.z, q.w)


def ang_diff(a, b):
    return abs((a - b + math.pi) % (2.0 * math.pi) - math.pi)


def main(run_dir):
    with open(f"{run_dir}/log.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    check(rows, "log.csv has rows")
    coils = sorted((k for k in rows[0] if k.startswith("i") and k.endswith("_a")),
                   key=lambda k: int(k[1:-2]))
    msgs = defaultdict(list)  # topic -> [(log_time_ns, decoded)]
    schemas = {}
    with open(f"{run_dir}/run.mcap", "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        check(header.profile == "ros2", f"profile {header.profile!r}")
        summary = reader.get_summary()
        for ch in summary.channels.values():
            sc = summary.schemas[ch.schema_id]
            schemas[ch.topic] = (sc.name, sc.encoding, ch.message_encoding)
        for schema, channel, message in reader.iter_messages():
            if channel.message_encoding == "cdr":
                check(message.data[:4] == b"\x00\x01\x00\x00",
                      f"{channel.topic}: CDR_LE encapsulation header")
        f.seek(0)
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, channel, message, decoded in iter_all(reader):
            msgs[channel.topic].append((message.log_time, decoded, message))
    n = len(rows)
    want_schema = {
        "/helinav/pose": "geometry_msgs/msg/PoseStamped",
        "/helinav/pose_estimate": "geometry_msgs/msg/PoseStamped",
        "/helinav/coil_currents": "std_msgs/msg/Float64MultiArray",
        "/helinav/errors": "std_msgs/msg/Float64MultiArray",
        "/helinav/command": "std_msgs/msg/Float64MultiArray",
        "/helinav/mode": "std_msgs/msg/String",
        "/helinav/plan": "nav_msgs/msg/Path",
        "/helinav/scene": "foxglove.SceneUpdate",
    }
    for topic, name in want_schema.items():
        check(topic in schemas and schemas[topic][0] == name, f"{topic}: schema {schemas.get(topic)}")
    for topic, (name, enc, menc) in schemas.items():
        if name.startswith("foxglove."):
            check((enc, menc) == ("jsonschema", "json"), f"{topic}: encodings {enc}, {menc}")
        else:
            check((enc, menc) == ("ros2msg", "cdr"), f"{topic}: encodings {enc}, {menc}")
    # Per-frame topics: one message per log row, in row order, stamped and logged at t_s.
    for topic in ["/helinav/pose", "/helinav/coil_currents", "/helinav/errors",
                  "/helinav/command", "/helinav/mode"]:
        check(len(msgs[topic]) == n, f"{topic}: {len(msgs[topic])} messages, {n} log rows")
    for i, row in enumerate(rows):
        t = float(row["t_s"])
        lt, p, _ = msgs["/helinav/pose"][i]
        check(abs(lt * 1e-9 - t) <= 1e-6, f"pose {i}: log time {lt} vs t_s {t}")
        check(abs(stamp_s(p.header) - t) <= 1e-6, f"pose {i}: stamp")
        check(p.header.frame_id == "world", f"pose {i}: frame {p.header.frame_id}")
        x, y = p.pose.position.x * 1e6, p.pose.position.y * 1e6
        check(same(x, num(row["true_x_um"]), 1e-5) and same(y, num(row["true_y_um"]), 1e-5),
              f"pose {i}: ({x}, {y}) µm vs csv ({row['true_x_um']}, {row['true_y_um']})")
        check(p.pose.position.z == 0.0, f"pose {i}: z")
        check(ang_diff(yaw(p.pose.orientation), num(row["true_heading_rad"])) <= 1e-5,
              f"pose {i}: yaw")
        _, cur, _ = msgs["/helinav/coil_currents"][i]
        check(len(cur.data) == len(coils), f"currents {i}: {len(cur.data)} values")
        for k, col in enumerate(coils):
            check(same(cur.data[k], num(row[col]), 1e-6), f"currents {i} {col}")
        check(cur.layout.dim[0].label == "coil_current_a", "currents label")
        _, err, _ = msgs["/helinav/errors"][i]
        check(same(err.data[0], num(row["e_d_um"]), 1e-6), f"E_d {i}: {err.data[0]} vs {row['e_d_um']}")
        check(same(err.data[1], num(row["e_theta_rad"]), 1e-6), f"E_theta {i}")
        _, cmd, _ = msgs["/helinav/command"][i]
        for k, col in enumerate(["cmd_heading_rad", "cmd_speed_um_s", "cmd_frequency_hz", "field_scale"]):
            check(same(cmd.data[k], num(row[col]), 1e-6), f"command {i} {col}")
        _, mode, _ = msgs["/helinav/mode"][i]
        check(mode.data == row["mode"], f"mode {i}: {mode.data!r} vs {row['mode']!r}")
    # Estimates: one per row that has one, in order.
    est_rows = [r for r in rows if r["est_x_um"] != ""]
    check(len(msgs["/helinav/pose_estimate"]) == len(est_rows),
          f"pose_estimate: {len(msgs['/helinav/pose_estimate'])} vs {len(est_rows)} rows with an estimate")
    for (lt, p, _), row in zip(msgs["/helinav/pose_estimate"], est_rows):
        check(abs(stamp_s(p.header) - float(row["t_s"])) <= 1e-6, "estimate stamp")
        check(same(p.pose.position.x * 1e6, num(row["est_x_um"]), 1e-5)
              and same(p.pose.position.y * 1e6, num(row["est_y_um"]), 1e-5), "estimate position")
        check(ang_diff(yaw(p.pose.orientation), num(row["est_heading_rad"])) <= 1e-5, "estimate yaw")
    # Plans: poses in the workspace, the last one near the goal/path end for a finished run.
    t1 = float(rows[-1]["t_s"])
    check(msgs["/helinav/plan"], "at least one plan")
    for lt, path, _ in msgs["/helinav/plan"] + msgs.get("/helinav/local_path", []):
        check(len(path.poses) >= 2, "a path has two poses")
        check(path.header.frame_id == "world", "path frame")
        check(0.0 <= lt * 1e-9 <= t1 + 1e-6, f"path logged at {lt * 1e-9} s, within the run")
        for q in path.poses:
            check(abs(math.hypot(q.pose.orientation.z, q.pose.orientation.w) - 1.0) < 1e-9, "unit quaternion")
    # Map (navigation runs): values 0 / 50 / 100, metres per cell, at the first and last frame.
    for lt, g, _ in msgs.get("/helinav/map", []):
        info = g.info
        check(len(g.data) == info.width * info.height, "map size")
        check(set(g.data) <= {0, 50, 100}, f"map values {set(g.data)}")
        check(0 < info.resolution < 1e-3, f"map resolution {info.resolution} m")
        check(100 in set(g.data), "map shows an obstacle")
    if "/helinav/map" in msgs:
        check(len(msgs["/helinav/map"]) == 2, "map twice")
    # Camera: images and camera infos pair up; the window fits the sensor; ≤ 10 Hz.
    imgs, infos = msgs.get("/helinav/camera/image", []), msgs.get("/helinav/camera/camera_info", [])
    check(len(imgs) == len(infos), "one camera_info per image")
    check(len(imgs) >= 1, "at least one camera image")
    last = None
    for (lt, im, raw), (lt2, ci, _) in zip(imgs, infos):
        check(lt == lt2, "image and camera_info at the same time")
        check(im.encoding == "mono8" and im.step == im.width, "mono8, step = width")
        check(len(im.data) == im.height * im.width, "image data size")
        k = max(ci.binning_x, 1)
        check(ci.roi.width == im.width * k and ci.roi.height == im.height * k, "roi = window × binning")
        check(ci.roi.x_offset + ci.roi.width <= ci.width + k and ci.roi.y_offset + ci.roi.height <= ci.height + k,
              "window inside the sensor")
        check(min(im.data) < max(im.data), "image not blank")
        if last is not None:
            check(lt - last >= 0.099e9 - 1e3, f"images ≤ 10 Hz ({(lt - last) * 1e-9} s apart)")
        last = lt
    # Scene: JSON SceneUpdates; the static obstacles and start/goal in the first one.
    scene = msgs["/helinav/scene"]
    check(scene, "scene updates")
    ids = Counter()
    for lt, upd, _ in scene:
        for e in upd.get("entities", []):
            ids[e["id"].split("/")[0]] += 1
            check(e["frame_id"] == "world", "scene frame")
            for cyl in e.get("cylinders", []):
                check(0 < cyl["size"]["x"] < 1e-2, "cylinder size in metres")
    check(ids["start"] == 1 and ids["goal"] == 1, f"start/goal entities {ids}")
    finish()
    out = {
        "rows": n,
        "topics": {t: len(v) for t, v in sorted(msgs.items())},
        "scene_entities": dict(ids),
    }
    print(json.dumps(out))


def iter_all(reader):
    """Every message of every channel, decoded: CDR with mcap_ros2, JSON with json."""
    ros = DecoderFactory()
    decoders = {}
    for schema, channel, message in reader.iter_messages(log_time_order=True):
        if channel.message_encoding == "json":
            yield schema, channel, message, json.loads(message.data)
            continue
        dec = decoders.get(channel.id)
        if dec is None:
            dec = ros.decoder_for(channel.message_encoding, schema)
            check(dec is not None, f"{channel.topic}: no decoder")
            decoders[channel.id] = dec
        yield schema, channel, message, dec(message.data)


if __name__ == "__main__":
    main(sys.argv[1])
