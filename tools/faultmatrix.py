#!/usr/bin/env python3
"""The fault matrix of docs/reliability.md "Faults in the loop": each fault x {curve,
static-map, popup}, one `helinav simulate --json` run each (seed 1), in parallel (2 workers,
niced). Prints a Markdown table of reached / collisions / mean error / reactions.

Usage: tools/faultmatrix.py [--bin target/release/helinav] [--jobs 2] [--out DIR]
"""
import argparse
import concurrent.futures as cf
import json
import os
import subprocess
import sys

FAULTS = [
    ("none", ""),
    ("drop 30 %", "drop_rate = 0.3"),
    ("corrupt 10 %", "corrupt_rate = 0.1"),
    ("outliers 10 %", "outlier_rate = 0.1"),
    ("latency spikes", "latency_spike_rate = 0.02\nlatency_spike_frames = 3\nlatency_spike_length = 15"),
    ("coil 1 open at 20 s", "coil_fail = { coil = 1, at_s = 20.0 }"),
    ("coil 3 stuck 1 A at 20 s", "coil_stuck = { coil = 3, at_s = 20.0, current_a = 1.0 }"),
    ("obstacle on robot at 30 s", "obstacle_on_robot = { at_s = 30.0 }"),
    ("goal walled in at 30 s", "goal_unreachable = { at_s = 30.0 }"),
    ("camera stops at 30 s", "camera_stop = { at_s = 30.0 }"),
]
SCENARIOS = ["curve", "static-map", "popup"]


def run(binary, root, out, scen, fault):
    name, body = fault
    src = open(os.path.join(root, "scenarios", scen + ".toml")).read()
    tag = f"{scen}-{FAULTS.index(fault)}"
    path = os.path.join(out, tag + ".toml")
    with open(path, "w") as f:
        f.write(src + ("\n[faults]\n" + body + "\n" if body else ""))
    p = subprocess.run(
        ["nice", binary, "simulate", path, "--out", os.path.join(out, tag), "--json"],
        capture_output=True, text=True)
    try:
        m = json.loads(p.stdout)
    except json.JSONDecodeError:
        return scen, name, None, p.stderr.strip()[-300:]
    return scen, name, m.get("metrics", m), None


def cell(m, err):
    if m is None:
        return f"error: {err}"
    r = m.get("reactions") or {}
    f = m.get("faults") or {}
    bits = []
    inj = {k: v for k, v in f.items() if v}
    if inj:
        bits.append("inj " + ", ".join(f"{k} {v}" for k, v in inj.items()))
    for k in ("coil_faults_detected", "reallocations", "outliers_rejected", "watchdog_trips", "replans"):
        if r.get(k):
            bits.append(f"{k} {r[k]}")
    bits.append(f"coasted {r.get('coasted_frames', 0)}")
    status = "reached" if m["reached_goal"] else "**not reached**"
    why = "" if m["reached_goal"] else f" ({m.get('failure')})"
    saf = m.get("safety") or {}
    ok = "safety ok" if saf.get("passed") else "**SAFETY FAILED**"
    return (f"{status}{why}; collisions {m['collisions']}; mean error {m['mean_error_um']:.2f} µm; "
            f"{'; '.join(bits)}; {ok}")


def main():
    ap = argparse.ArgumentParser()
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--bin", default=os.path.join(root, "target", "release", "helinav"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="/tmp/helinav-faultmatrix")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    jobs = [(s, f) for f in FAULTS for s in SCENARIOS]
    res = {}
    with cf.ThreadPoolExecutor(a.jobs) as ex:
        for scen, name, m, err in ex.map(lambda j: run(a.bin, root, a.out, *j), jobs):
            res[(scen, name)] = (m, err)
            print(f"done {scen} / {name}", file=sys.stderr)
    json.dump({f"{s} / {n}": v[0] for (s, n), v in res.items()}, open(os.path.join(a.out, "matrix.json"), "w"), indent=1)
    for scen in SCENARIOS:
        print(f"\n#### {scen}\n")
        print("| fault | result |")
        print("|---|---|")
        for name, _ in FAULTS:
            m, err = res[(scen, name)]
            print(f"| {name} | {cell(m, err)} |")


if __name__ == "__main__":
    main()
