#!/usr/bin/env bash
# The ROS 2 tests' independent CDR decoder: the pure-Python `rosbags` package (Jazzy message
# types) in a venv under target/ (docs/ros.md, "Tests"). Idempotent and quiet.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/ros-venv
if [ -x "$venv/bin/python" ] && "$venv/bin/python" -c 'import rosbags' 2>/dev/null; then
    exit 0
fi
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check 'rosbags==0.11.9'
