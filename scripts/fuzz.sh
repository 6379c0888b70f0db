#!/usr/bin/env bash
# Coverage-guided fuzzing of one helinav fuzz target (crates/fuzz/tests/fuzz.rs) for a
# bounded time, on the stable toolchain (libFuzzer without sanitizers).
#
#   scripts/fuzz.sh TARGET SECONDS      e.g. scripts/fuzz.sh scenario_toml 600
#   scripts/fuzz.sh list                the targets
#
# After the timed run the corpus is reduced (cargo bolero reduce) before it is committed.
#
# The corpus it grows is crates/fuzz/tests/__fuzz__/TARGET/corpus (committed, replayed
# by `cargo test -p helinav-fuzz`); crashes land in crates/fuzz/tests/__fuzz__/TARGET/crashes.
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
# One instrumented build (target/fuzz) serves every target; set FUZZ_TARGET_DIR to move it.
export CARGO_TARGET_DIR="${FUZZ_TARGET_DIR:-target/fuzz}"
cargo bolero test "$TARGET" \
    --package helinav-fuzz \
    --sanitizer NONE \
    --profile fuzz \
    --target-dir "$CARGO_TARGET_DIR" \
    -T "${SECONDS_BUDGET}s" \
    --max-input-length 65536 \
    --engine libfuzzer \
    --engine-args="-print_final_stats=1"
# Keep the committed corpus small: libFuzzer's merge keeps one input per new feature.
cargo bolero reduce "$TARGET" \
    --package helinav-fuzz \
    --sanitizer NONE \
    --profile fuzz \
    --target-dir "$CARGO_TARGET_DIR" \
    --engine libfuzzer
