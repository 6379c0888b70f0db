#!/usr/bin/env bash
# The Python readers the MCAP test uses (crates/helinav/tests/mcap_read.rs): a venv under
# target/pyenv with PyPI `mcap` and `mcap-ros2-support`. Idempotent and quiet: installs only
# what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/pyenv
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c 'import mcap, mcap_ros2' >/dev/null 2>&1; then
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check \
        'mcap>=1.2,<2' 'mcap-ros2-support>=0.5,<1'
fi
