"""A run imports only what it uses: the docking mission without figures loads neither scipy
(the controller's default designs ship with its FMU, components/controller/design.py) nor
matplotlib, pandas, the SSP reader and writer or the campaign runner; a design the build did
not place still gets scipy's gain."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
from scipy.signal import place_poles

from auv_cosim.components.controller import design
from auv_cosim.components.controller.controller import default_designs
from auv_cosim.components.controller.parameters import ControllerParameters
from auv_cosim.components.plant.linear import heading_model
from tests.support import ROOT

_PROBE = """
import os
import sys
os.environ["AUVCOSIM_SUPERVISE"] = "0"  # the run in this process, whose modules are probed (supervisor.py)
from auv_cosim.orchestrator.commands.cli import _main
status = _main(sys.argv[1:])
heavy = ("scipy", "scipy.signal", "scipy.linalg", "matplotlib", "pandas", "auv_cosim.orchestrator.ssp.reader",
         "auv_cosim.orchestrator.ssp.writer", "auv_cosim.orchestrator.campaign.runner")
print("status", status)
print("loaded", ",".join(m for m in heavy if m in sys.modules) or "-")
"""


def _docking_wiring(tmp_path: Path, fmus: Path) -> Path:
    text = (ROOT / "examples" / "docking.toml").read_text().replace('"../fmus/', f'"{fmus.as_posix()}/')
    wiring = tmp_path / "docking.toml"
    wiring.write_text(text)
    return wiring


def _probe(*args: str) -> str:
    done = subprocess.run([sys.executable, "-c", _PROBE, *args], capture_output=True, text=True, timeout=300)
    assert "status 0" in done.stdout, done.stdout + done.stderr
    return done.stdout


def test_the_docking_mission_without_figures_imports_no_scipy_matplotlib_pandas_ssp_or_campaign(built_fmus, tmp_path):
    out = _probe("run", str(_docking_wiring(tmp_path, built_fmus)), "-o", str(tmp_path / "out"), "--no-plots",
                 "--stop", "5", "-q")
    assert "loaded -" in out


def test_poles_the_build_did_not_place_are_placed_by_scipy(built_fmus, tmp_path):
    out = _probe("run", str(_docking_wiring(tmp_path, built_fmus)), "-o", str(tmp_path / "out"), "--no-plots",
                 "--stop", "5", "-q", "--set", "controller.heading_pole1=-0.7")
    assert "scipy.signal" in out.split("loaded ")[1]


def test_shipped_gains_are_scipys_bit_for_bit(tmp_path, monkeypatch):
    computed = [design.sliding_surface(A, B, poles) for A, B, poles in default_designs()]
    shipped = tmp_path / design.PLACED_GAINS.name
    shipped.write_text(design.placed_gains_json(default_designs()))
    monkeypatch.setattr(design, "PLACED_GAINS", shipped)
    design._shipped_gains.cache_clear()
    try:
        assert [design.sliding_surface(A, B, poles) for A, B, poles in default_designs()] == computed
        assert len(design._shipped_gains()) == 3      # heading, depth and pitch, all found by their key
        A, B = heading_model(ControllerParameters().u0)
        other = (-0.7, -0.34, 0.0)
        assert design.placed_gain(A, B, other).tolist() == place_poles(A, B, np.array(other)).gain_matrix[0].tolist()
    finally:
        design._shipped_gains.cache_clear()
