#!/usr/bin/env bash
# Runs every test of acaps: lints, the Rust unit/integration/doc tests, and
# the Python tests in tests/ (the CLI's outputs, and the `acaps` Python
# package against the CLI).
# This is the README's test command and what .ci/run calls.
#
# Needs: cargo, Python 3 with pip (PyPI reachable for the package's build
# backend maturin and the test extras numpy, matplotlib, plotly, pandas,
# pytest). Headless Chromium renders the 3-D globe page: installed here with
# apt-get when possible (root, Debian), else that one test is skipped with
# the reason printed.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== clippy (warnings are errors)"
cargo clippy --workspace --all-targets --locked -- -D warnings

echo "== cargo test"
cargo test --workspace --locked

echo "== the acaps CLI (debug build, for the cross-language tests)"
cargo build --locked -p acaps-cli

echo "== the Python package: pip install ./crates/acaps-py[test] (release build by maturin)"
python3 -m pip install --quiet --disable-pip-version-check "./crates/acaps-py[test]"
python3 -c "import acaps, sys; print('acaps', acaps.__version__, 'from', acaps.__file__, 'on Python', sys.version.split()[0])"

echo "== headless Chromium (for the globe screenshot test)"
if command -v chromium >/dev/null 2>&1; then
    echo "found $(command -v chromium)"
elif [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    if (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) >/tmp/acaps-chromium-install.log 2>&1; then
        echo "installed $(command -v chromium)"
    else
        echo "could not install chromium (see /tmp/acaps-chromium-install.log): the globe screenshot test will be skipped"
    fi
else
    echo "chromium not found and not installable here (needs root and apt-get): the globe screenshot test will be skipped"
fi

echo "== Python tests (pytest)"
ACAPS_BIN="$PWD/target/debug/acaps" python3 -m pytest tests -q -rs
