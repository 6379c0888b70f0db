#!/usr/bin/env bash
# Per-frame vision time on 2048×1536 frames, helinav-vision (criterion) beside OpenCV
# (threshold + findContours + moments) on the same frames, in the same run (issue 5).
#
#   python3 -m venv /tmp/cv && /tmp/cv/bin/pip install opencv-python-headless numpy
#   tools/bench_vision.sh [FRAME_DIR]        # PYTHON=/tmp/cv/bin/python by default
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
TD=${CARGO_TARGET_DIR:-$ROOT/target}
FR=${1:-/tmp/helinav-bench-frames}
PY=${PYTHON:-/tmp/cv/bin/python}
cargo run --release -q -p helinav-vision --example gen_frames -- bench "$FR"
HELINAV_BENCH_FRAMES="$FR" cargo bench -q -p helinav-vision --bench vision 2>&1 | tee "$FR/criterion.log" >&2
HALF=$(grep -o 'ROI [0-9]*' "$FR/criterion.log" | head -1 | awk '{print ($2 - 1) / 2}')
"$PY" tools/opencv_bench.py "$FR" "$HALF" > "$FR/opencv.json"
cargo run --release -q -p helinav-vision --example cpu_time -- "$FR" > "$FR/cpu.json"
"$PY" - "$TD/criterion/vision" "$FR/opencv.json" "$FR/cpu.json" <<'PYEOF'
import json, sys, os
crit, cv, cpu = sys.argv[1], json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
def est(name):
    e = json.load(open(os.path.join(crit, name, "new", "estimates.json")))
    smp = json.load(open(os.path.join(crit, name, "new", "sample.json")))
    fastest = min(t / n for t, n in zip(smp["times"], smp["iters"]))
    return e["median"]["point_estimate"] / 1e6, fastest / 1e6
rows = [
    ("full frame 2048x1536", est("full_frame_locate"), (cv["full_frame_ms"]["median"], cv["full_frame_ms"]["min"])),
    ("full frame 2048x1536, helinav threads = 2", est("full_frame_locate_2_threads"), (cv["full_frame_ms"]["median"], cv["full_frame_ms"]["min"])),
    ("ROI %dx%d" % tuple(cv["roi_px"]), est("roi_detect"), (cv["roi_ms"]["median"], cv["roi_ms"]["min"])),
]
print("| per frame, ms (median / fastest sample) | helinav-vision | OpenCV %s threshold+findContours+moments (%d threads) |" % (cv["opencv"], cv["threads"]))
print("|---|---|---|")
for name, h, o in rows:
    print("| %s | %.3f / %.3f | %.3f / %.3f |" % (name, h[0], h[1], o[0], o[1]))
t = est("tracker_roi_update")
print("| tracker update (ROI, incl. tracking) | %.3f / %.3f | - |" % t)
print()
print("| CPU time per frame, ms (own threads) | helinav-vision (1 thread) | OpenCV (all its threads) |")
print("|---|---|---|")
print("| full frame 2048x1536 | %.3f | %.3f |" % (cpu["full_frame_cpu_ms"], cv["full_frame_cpu_ms"]))
print("| ROI %dx%d | %.4f | %.4f |" % (cv["roi_px"][0], cv["roi_px"][1], cpu["roi_cpu_ms"], cv["roi_cpu_ms"]))
PYEOF
