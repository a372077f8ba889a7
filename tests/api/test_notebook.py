"""examples/notebook.py, a notebook in the percent format, runs as a new user runs it: from the
folder `auv-cosim examples` lays out, the docking mission under two laws, plotted from .df."""

from __future__ import annotations

import os
import re
import subprocess
import sys

from tests.support import ROOT


def test_the_notebook_runs_the_docking_mission_and_compares_two_laws(tmp_path):
    cells = (ROOT / "examples" / "notebook.py").read_text(encoding="utf-8").count("\n# %%")
    assert cells >= 6
    env = {**os.environ, "MPLBACKEND": "Agg"}
    subprocess.run([sys.executable, "-m", "auv_cosim.orchestrator", "examples", str(tmp_path), "-q"], check=True,
                   env=env, timeout=600)
    done = subprocess.run([sys.executable, "examples/notebook.py"], cwd=tmp_path, env=env, capture_output=True,
                          text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-2000:]
    laws = dict(re.findall(r"^(smc|hosmc) +stopped: guidance\.done became true at t=[\d.]+ s; rudder RMS ([\d.]+) rad$",
                           done.stdout, re.M))
    assert set(laws) == {"smc", "hosmc"} and laws["smc"] != laws["hosmc"]
    for figure in ("path.png", "laws.png"):
        assert (tmp_path / "out" / "notebook" / figure).stat().st_size > 10_000
