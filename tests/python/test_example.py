"""The Mars 2007 study script runs end to end and writes every figure."""

import subprocess
import sys

import pytest

from _helpers import ROOT

pytest.importorskip("matplotlib")
pytest.importorskip("plotly")


def test_mars2007_study_writes_its_figures(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "mars2007_study.py"), str(tmp_path)],
                       capture_output=True, text=True, timeout=300, check=False)
    assert r.returncode == 0, r.stderr[-3000:]
    for name in ["state.png", "heating.png", "g_load.png", "controls.png", "corridor.png", "sweep_state.png",
                 "compare.png", "globe.html"]:
        assert (tmp_path / name).stat().st_size > 10_000, name
    import acaps

    c = acaps.corridor(acaps.Mission.from_toml(ROOT / "missions" / "mars2007.toml"))
    assert f"width {c.corridor['width_deg']:.4f}°" in r.stdout and "orbit after exit: elliptic" in r.stdout
