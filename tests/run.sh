#!/usr/bin/env bash
# Runs every test of acaps: lints, the Rust unit/integration/doc tests, and
# the cross-language tests in tests/ (Python driving the CLI).
# This is the README's test command and what .ci/run calls.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== clippy (warnings are errors)"
cargo clippy --workspace --all-targets --locked -- -D warnings

echo "== cargo test"
cargo test --workspace --locked

echo "== cross-language tests (pytest)"
cargo build --locked -p acaps-cli
ACAPS_BIN="$PWD/target/debug/acaps" python3 -m pytest tests -q
