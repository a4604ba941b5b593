#!/usr/bin/env bash
# Creates the virtualenv of the peer comparison (benches/peers.py) under
# target/peers-venv: numpy/SciPy for the solve_ivp peers, matplotlib for the
# work-precision plot, AMAT 2.4.1 (installed the way the performance issue
# says: its pinned dependencies are too old for Python 3.11, so it goes in
# with --no-deps, and its guidance breaks with SciPy >= 1.15), and the acaps
# Python module when crates/acaps-py can be built here.
#
# Each step that fails is reported and skipped; benches/peers.py then says
# which peer it cannot run and why. Usage: bash benches/peers-setup.sh
set -uo pipefail
cd "$(dirname "$0")/.."

VENV=target/peers-venv
PY=${PYTHON:-python3}

if [ ! -x "$VENV/bin/python" ]; then
    echo "== creating $VENV"
    "$PY" -m venv "$VENV" || { echo "peers-setup: cannot create a virtualenv with $PY" >&2; exit 1; }
fi
PIP="$VENV/bin/python -m pip --disable-pip-version-check"

echo "== numpy, SciPy, matplotlib and AMAT's dependencies"
if ! $PIP install 'numpy<2.3' 'scipy<1.15' matplotlib pandas astropy jplephem; then
    echo "peers-setup: SKIPPED numpy/SciPy/matplotlib: pip failed (no network?); the SciPy and AMAT peers and the plot will be skipped" >&2
fi

echo "== AMAT 2.4.1 (--no-deps --ignore-requires-python)"
if ! $PIP install --no-deps --ignore-requires-python amat==2.4.1; then
    echo "peers-setup: SKIPPED AMAT 2.4.1: pip failed (no network?); the AMAT peer will be skipped" >&2
fi

echo "== acaps Python module (crates/acaps-py)"
if [ -f crates/acaps-py/pyproject.toml ] && grep -q 'maturin' crates/acaps-py/pyproject.toml; then
    if ! $PIP install ./crates/acaps-py; then
        echo "peers-setup: SKIPPED the acaps Python module: building crates/acaps-py failed; peers.py will time acaps through the CLI instead" >&2
    fi
else
    echo "peers-setup: the acaps Python module is not on this branch yet (crates/acaps-py has no maturin project); peers.py will time acaps through the CLI instead" >&2
fi

echo "== done: run $VENV/bin/python benches/peers.py"
