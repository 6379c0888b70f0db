#!/usr/bin/env python3
"""OpenCV cross-check of helinav-vision's moments (issue 5).

For every PNG in a directory: threshold with OpenCV's Otsu (dark = value <= t, as
THRESH_BINARY_INV), 8-connected components (cv2.connectedComponentsWithStats, >= MIN_AREA px),
and for each component
  * binary moments of its mask (cv2.moments(mask, binaryImage=True)),
  * intensity-weighted moments (cv2.moments of a float image) with helinav's weighting rule:
    w = (background - I) / (background - foreground) over the component's pixels and the ring
    of pixels within RING px (square dilation) that lie neither in nor within RING px of
    another component,
giving centroids (pixel (i, j) at (i, j)) and body axes (-1/2 atan2(2 mu11, mu20 - mu02),
from +u toward -v, in (-pi/2, pi/2]). Writes one JSON document (the committed fixture
crates/vision/tests/fixtures/opencv_moments.json); the Rust test
crates/vision/tests/opencv_crosscheck.rs runs helinav-vision with the same levels and compares.

Run (the tests do not need it):
  python3 -m venv /tmp/cv && /tmp/cv/bin/pip install opencv-python-headless numpy
  /tmp/cv/bin/python tools/opencv_moments.py crates/vision/tests/fixtures \
      > crates/vision/tests/fixtures/opencv_moments.json
"""
import json
import math
import os
import sys

import cv2
import numpy as np

MIN_AREA = 20  # VisionParams::min_blob_area_px default
RING = 4  # VisionParams::ring_px default


def axis(mu20, mu11, mu02):
    th = -0.5 * math.atan2(2.0 * mu11, mu20 - mu02)
    if th <= -math.pi / 2:
        th += math.pi
    return th


def centroid_axis(m):
    cu, cv = m["m10"] / m["m00"], m["m01"] / m["m00"]
    return cu, cv, axis(m["mu20"], m["mu11"], m["mu02"])


def frame_blobs(path):
    img = cv2.imread(path, cv2.IMREAD_GRAYSCALE)
    if img is None:
        raise SystemExit(f"{path}: cannot read")
    t, mask = cv2.threshold(img, 0, 255, cv2.THRESH_BINARY_INV + cv2.THRESH_OTSU)
    t = int(t)
    background = float(np.median(img[img > t]))
    foreground = float(np.median(img[img <= t]))
    n, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8)
    kept = [k for k in range(1, n) if stats[k, cv2.CC_STAT_AREA] >= MIN_AREA]
    kernel = np.ones((2 * RING + 1, 2 * RING + 1), np.uint8)
    weights = (background - img.astype(np.float64)) / (background - foreground)
    blobs = []
    for k in kept:
        own = (labels == k).astype(np.uint8)
        other = np.isin(labels, [j for j in kept if j != k]).astype(np.uint8)
        own_near = cv2.dilate(own, kernel)
        other_near = cv2.dilate(other, kernel)
        counted = (own == 1) | ((own_near == 1) & (other == 0) & (other_near == 0))
        wimg = np.where(counted, weights, 0.0)
        mb = cv2.moments(own, binaryImage=True)
        mw = cv2.moments(wimg)
        bu, bv, ba = centroid_axis(mb)
        wu, wv, wa = centroid_axis(mw)
        blobs.append(
            {
                "pixel_count": int(mb["m00"]),
                "binary_u": bu,
                "binary_v": bv,
                "binary_axis_rad": ba,
                "weighted_u": wu,
                "weighted_v": wv,
                "weighted_axis_rad": wa,
            }
        )
    return {
        "file": os.path.basename(path),
        "threshold": t,
        "background": background,
        "foreground": foreground,
        "blobs": blobs,
    }


def main():
    if len(sys.argv) != 2:
        raise SystemExit("usage: opencv_moments.py DIR_WITH_PNGS > opencv_moments.json")
    d = sys.argv[1]
    files = sorted(f for f in os.listdir(d) if f.lower().endswith(".png"))
    out = {
        "opencv": cv2.__version__,
        "min_area_px": MIN_AREA,
        "ring_px": RING,
        "frames": [frame_blobs(os.path.join(d, f)) for f in files],
    }
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
