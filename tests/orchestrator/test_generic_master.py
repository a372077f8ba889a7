"""The master is generic: FMUs that are no AUV run with nothing of the AUV application loaded,
and the application's additions are found through the registry (orchestrator/plugins.py)."""

from __future__ import annotations

import subprocess
import sys

from auv_cosim.orchestrator import plugins
from tests.support import GAIN_LOOP, build_c_gain, write_wiring

_PROBE = """
import sys
from auv_cosim.orchestrator.commands.cli import _main
status = _main(sys.argv[1:])
loaded = sorted(m for m in sys.modules if m.startswith("auv_cosim.components"))
print("status", status)
print("loaded", ",".join(loaded) or "-")
"""


def test_a_run_of_c_fmus_imports_no_module_of_the_auv_application(tmp_path):
    build_c_gain(tmp_path, sampled=True)
    wiring = write_wiring(tmp_path / "loop.toml", GAIN_LOOP)
    done = subprocess.run([sys.executable, "-c", _PROBE, "run", str(wiring), "-o", str(tmp_path / "out"), "-q"],
                          capture_output=True, text=True, timeout=120)
    assert "status 0" in done.stdout, done.stderr
    assert "loaded -" in done.stdout
    assert (tmp_path / "out" / "results.csv").is_file()
    assert (tmp_path / "out" / "a.png").is_file()  # the master's own plots need no application


def test_the_auv_application_registers_its_commands_figures_and_metrics():
    assert plugins.names("commands") == ("build", "check", "crosscheck-export", "examples", "report")
    assert plugins.names("figures") == ("docking",)
    assert plugins.names("metrics") == ("docking",)
    assert callable(plugins.load("figures", "docking"))
    assert plugins.load("metrics", "docking").columns(True)[0] == "docking.time"
