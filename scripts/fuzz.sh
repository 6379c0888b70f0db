#!/usr/bin/env bash
# Coverage-guided fuzzing of one helinav fuzz target (crates/helinav/tests/fuzz.rs) for a
# bounded time, on the stable toolchain (libFuzzer without sanitizers).
#
#   scripts/fuzz.sh TARGET SECONDS      e.g. scripts/fuzz.sh scenario_toml 600
#   scripts/fuzz.sh list                the targets
#
# The corpus it grows is tests/__fuzz__/fuzz__TARGET/corpus (committed, replayed by
# `cargo test -p helinav --test fuzz`); crashes land in tests/__fuzz__/fuzz__TARGET/crashes.
# Installs cargo-bolero (0.13) when it is missing. Run it niced on a shared machine.
set -euo pipefail
cd "$(dirname "$0")/.."
TARGETS="scenario_toml movingai_map movingai_scen image_map locate_bytes locate_image"
if [[ "${1:-}" == "list" ]]; then
    for t in $TARGETS; do echo "$t"; done
    exit 0
fi
if [[ $# -ne 2 ]]; then
    echo "usage: scripts/fuzz.sh TARGET SECONDS   (targets: $TARGETS)" >&2
    exit 2
fi
TARGET=$1
SECONDS_BUDGET=$2
if ! [[ " $TARGETS " == *" $TARGET "* ]]; then
    echo "scripts/fuzz.sh: unknown target \`$TARGET\` (targets: $TARGETS)" >&2
    exit 2
fi
if ! [[ "$SECONDS_BUDGET" =~ ^[0-9]+$ ]] || [[ "$SECONDS_BUDGET" -lt 1 ]]; then
    echo "scripts/fuzz.sh: SECONDS must be a positive integer, got \`$SECONDS_BUDGET\`" >&2
    exit 2
fi
if ! cargo bolero --version >/dev/null 2>&1; then
    echo "scripts/fuzz.sh: installing cargo-bolero 0.13 …" >&2
    cargo install cargo-bolero --version '^0.13' --locked --quiet
fi
# Each target has its own build folder so that two can run at once.
export CARGO_TARGET_DIR="${FUZZ_TARGET_DIR:-target/fuzz}"
cargo bolero test "$TARGET" \
    --package helinav \
    --sanitizer NONE \
    --profile release \
    --target-dir "$CARGO_TARGET_DIR" \
    -T "${SECONDS_BUDGET}s" \
    --max-input-length 65536 \
    --engine libfuzzer
