"""Shared fixtures of the Python tests (the installed package `acaps` and
the CLI binary `ACAPS_BIN`, built by tests/run.sh)."""

import os
import tempfile
from pathlib import Path

import pytest

from _helpers import MISSIONS


@pytest.fixture(scope="session")
def mars2007():
    import acaps

    return acaps.Mission.from_toml(MISSIONS / "mars2007.toml")


@pytest.fixture(scope="session")
def mars2001():
    import acaps

    return acaps.Mission.from_toml(MISSIONS / "mars2001.toml")


@pytest.fixture(scope="session")
def traj2007(mars2007):
    import acaps

    return acaps.simulate(mars2007)


@pytest.fixture(scope="session")
def artifacts():
    """Where rendered figures go: $ACAPS_TEST_ARTIFACTS if set (to look at
    them), else a temporary directory."""
    where = os.environ.get("ACAPS_TEST_ARTIFACTS")
    if where:
        p = Path(where)
        p.mkdir(parents=True, exist_ok=True)
        return p
    return Path(tempfile.mkdtemp(prefix="acaps-artifacts-"))
