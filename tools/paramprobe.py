#!/usr/bin/env python3
"""Absurd values for every numeric scenario key (docs/reliability.md "Bad input and fuzzing").

For each numeric key that `helinav scenarios --defaults` lists, sets it, one at a time, to each
of the given values in a copy of SCENARIO (shortened to DURATION seconds), runs
`helinav simulate`, and prints every outcome that is neither exit 0 nor exit 2 nor an ordinary
task failure (the end or the goal not reached in the short run): a panic, a hang (TIMEOUT s),
a plant failure, a safe stop. Ends with the count of exit codes.

Usage: tools/paramprobe.py SCENARIO [--duration 3] [--values 1e30,-1,0,1e-30]
                           [--bin target/release/helinav] [--timeout 60] [--only PREFIX]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import tomllib
from collections import Counter

ORDINARY = ("not reached within", "from the end of the path", "before the goal was reached")


def flat(d, prefix=""):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from flat(v, prefix + k + ".")
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            yield prefix + k, v


def fmt(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, list):
        return "[" + ", ".join(fmt(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {fmt(x)}" for k, x in v.items()) + " }"
    raise TypeError(v)


def emit(d):
    """TOML for a scenario table: scalars first, then one [section] per sub-table (their own
    sub-tables inline)."""
    out, tables = [], []
    for k, v in d.items():
        (tables if isinstance(v, dict) else out).append((k, v))
    lines = [f"{k} = {fmt(v)}" for k, v in out]
    for k, v in tables:
        lines.append(f"[{k}]")
        lines += [f"{kk} = {fmt(vv)}" for kk, vv in v.items()]
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("--duration", type=float, default=3.0)
    ap.add_argument("--values", default="1e30,-1,0,1e-30")
    ap.add_argument("--bin", default="target/release/helinav")
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--only", default="")
    a = ap.parse_args()
    binary = os.path.abspath(a.bin)
    values = [float(v) for v in a.values.split(",")]
    defaults_text = subprocess.run([binary, "scenarios", "--defaults"], capture_output=True,
                                   text=True, check=True).stdout
    defaults = dict(flat(tomllib.loads(defaults_text)))
    with open(a.scenario, "rb") as f:
        base = tomllib.load(f)
    base["duration_s"] = a.duration
    # The copy sits beside the scenario so that a relative map path still resolves.
    folder = os.path.dirname(os.path.abspath(a.scenario))
    codes = Counter()
    with tempfile.TemporaryDirectory() as out:
        fd, path = tempfile.mkstemp(suffix=".toml", prefix=".paramprobe-", dir=folder)
        os.close(fd)
        try:
            for key, default in defaults.items():
                if not key.startswith(a.only):
                    continue
                for val in values:
                    d = json.loads(json.dumps(base))
                    section, _, name = key.rpartition(".")
                    t = d
                    for s in section.split(".") if section else []:
                        t = t.setdefault(s, {})
                    whole = isinstance(default, int) and val == int(val) and abs(val) < 2**62
                    t[name] = int(val) if whole else val
                    with open(path, "w") as f:
                        f.write(emit(d))
                    try:
                        p = subprocess.run([binary, "simulate", path, "--out",
                                            os.path.join(out, "run")],
                                           capture_output=True, text=True, timeout=a.timeout)
                        code, err = p.returncode, (p.stderr.strip().splitlines() or [""])[-1]
                    except subprocess.TimeoutExpired:
                        code, err = "timeout", f"no answer within {a.timeout} s"
                    subprocess.run(["rm", "-rf", os.path.join(out, "run")])
                    codes[str(code)] += 1
                    ordinary = code in (0, 2) or (code == 1 and any(o in err for o in ORDINARY)
                                                  and "safe" not in err)
                    if not ordinary:
                        print(f"{key} = {val}: exit {code}: {err[:300]}", flush=True)
        finally:
            os.remove(path)
    print(dict(codes))


if __name__ == "__main__":
    sys.exit(main())
