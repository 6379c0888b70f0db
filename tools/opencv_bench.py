#!/usr/bin/env python3
"""Times OpenCV's threshold + findContours + moments on the benchmark frames (issue 5), full
frame and on the tracker's region of interest around the robot, to set beside
helinav-vision's criterion numbers (tools/bench_vision.sh runs both and prints the table).

usage: opencv_bench.py FRAME_DIR ROI_HALF_PX > opencv.json   (FRAME_DIR holds truth.json)
"""
import json
import os
import statistics
import sys
import time

import cv2


def pipeline(img):
    _, mask = cv2.threshold(img, 0, 255, cv2.THRESH_BINARY_INV + cv2.THRESH_OTSU)
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    return [cv2.moments(c) for c in contours]


def timeit(fn, reps):
    fn()  # warm-up
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts) * 1e3, min(ts) * 1e3


def cpu_ms(fn, reps):
    """Process CPU time per call (all of OpenCV's threads), ms."""
    fn()
    t0 = time.process_time()
    for _ in range(reps):
        fn()
    return (time.process_time() - t0) / reps * 1e3


def main():
    d, half = sys.argv[1], float(sys.argv[2])
    truth = {t["file"]: t for t in json.load(open(os.path.join(d, "truth.json")))}
    full, roi, full_cpu, roi_cpu = [], [], [], []
    for name in sorted(truth):
        img = cv2.imread(os.path.join(d, name), cv2.IMREAD_GRAYSCALE)
        t = truth[name]
        u0, u1 = int(round(t["u"] - half)), int(round(t["u"] + half)) + 1
        v0, v1 = int(round(t["v"] - half)), int(round(t["v"] + half)) + 1
        crop = img[v0:v1, u0:u1].copy()
        full.append(timeit(lambda: pipeline(img), 60))
        roi.append(timeit(lambda: pipeline(crop), 2000))
        full_cpu.append(cpu_ms(lambda: pipeline(img), 100))
        roi_cpu.append(cpu_ms(lambda: pipeline(crop), 3000))
    out = {
        "opencv": cv2.__version__,
        "threads": cv2.getNumThreads(),
        "full_frame_ms": {"median": statistics.median(f[0] for f in full), "min": min(f[1] for f in full)},
        "roi_ms": {"median": statistics.median(r[0] for r in roi), "min": min(r[1] for r in roi)},
        "roi_px": [v1 - v0, u1 - u0],
        "full_frame_cpu_ms": statistics.mean(full_cpu),
        "roi_cpu_ms": statistics.mean(roi_cpu),
    }
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
