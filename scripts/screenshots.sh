#!/usr/bin/env bash
# Regenerates the README's pictures: runs `helinav demo` into a temporary folder, takes a
# headless-Chromium screenshot of its replay.html at t = ${REPLAY_T:-50} s (docs/img/replay.png),
# copies the demo's navigation.png and errors.png into docs/img/, and (unless
# SKIP_FIGURES=1) writes the paper's figure set with `helinav figures --out docs/img`.
# Needs Debian's chromium (.ci/setup-browser.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/.."
t="${REPLAY_T:-50}"
browser="${HELINAV_CHROMIUM:-/usr/bin/chromium}"
[ -x "$browser" ] || { echo "screenshots: no browser at $browser (run .ci/setup-browser.sh)" >&2; exit 1; }
cargo build --release -q -p helinav
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
./target/release/helinav demo --out "$work/demo" >/dev/null
mkdir -p docs/img
"$browser" --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --user-data-dir="$work/profile" --hide-scrollbars \
    --window-size=1320,760 --virtual-time-budget=3000 --screenshot="$PWD/docs/img/replay.png" \
    "file://$work/demo/replay.html#t=$t" >/dev/null 2>&1
cp "$work/demo/navigation.png" "$work/demo/errors.png" docs/img/
if [ "${SKIP_FIGURES:-0}" != 1 ]; then
    ./target/release/helinav figures --out "$work/figures" --runs "${FIGURE_RUNS:-50}" >/dev/null
    cp "$work"/figures/*.png docs/img/
fi
for f in docs/img/replay.png docs/img/navigation.png docs/img/errors.png; do
    printf '%s %d KB\n' "$f" $(( $(stat -c %s "$f") / 1024 ))
done
printf 'runs/demo replay.html %d KB\n' $(( $(stat -c %s "$work/demo/replay.html") / 1024 ))
