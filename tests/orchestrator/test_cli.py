"""The command line: helpful --help, one-line errors, --debug tracebacks, info and run."""

from __future__ import annotations

import shutil
from pathlib import Path

from tests.support import run_cli, write_wiring


def test_help_lists_the_commands_and_run_options():
    done = run_cli("--help")
    assert done.returncode == 0
    for command in ("run", "build", "info"):
        assert command in done.stdout
    done = run_cli("run", "--help")
    for option in ("--stop T", "--step H", "--set COMP.NAME=VALUE", "--quiet", "-o OUT, --out OUT"):
        assert option in done.stdout


def test_console_script_is_installed():
    assert shutil.which("auv-cosim") or (Path(__import__("sys").executable).parent / "auv-cosim").exists()


def test_user_error_is_one_line_without_traceback_and_debug_shows_it(tmp_path):
    wiring = write_wiring(tmp_path / "bad.toml", "[experiment]\nstop = 1\nstep = 0\n[components.a]\nfmu = 'a.fmu'\n")
    done = run_cli("run", str(wiring))
    assert done.returncode == 2
    assert done.stderr == f"auv-cosim: error: {wiring}: experiment: step must be > 0, got 0\n"
    debug = run_cli("run", str(wiring), "--debug")
    assert debug.returncode == 2 and "Traceback (most recent call last)" in debug.stderr


def test_missing_wiring_file(tmp_path):
    done = run_cli("run", str(tmp_path / "nope.toml"))
    assert done.returncode == 2
    assert done.stderr.strip() == (f"auv-cosim: error: {tmp_path / 'nope.toml'}: no such wiring file "
                                   "(`auv-cosim examples DIR` copies the examples into DIR)")


def test_info_lists_variables_with_causality_units_and_dependencies(test_fmus):
    done = run_cli("info", str(test_fmus["CGainDeg"]))
    assert done.returncode == 0
    lines = done.stdout.splitlines()
    assert lines[0].startswith("CGainDeg  (identifier CGainDeg")
    row = next(line for line in lines if line.startswith("y "))
    assert row.split()[:5] == ["y", "output", "Real", "deg", "u"]
    assert run_cli("info", "missing.fmu").stderr.strip() == "auv-cosim: error: missing.fmu: no such FMU file"


def _system(test_fmus, tmp_path):
    return write_wiring(tmp_path / "w.toml", f"""
        connections = ["int.y -> gain.u", "gain.y -> int.u"]
        [experiment]
        stop = 1.0
        step = 0.1
        [components.int]
        fmu = "{test_fmus['auvcosim_test_integrator']}"
        parameters = {{ x0 = 1.0 }}
        [components.gain]
        fmu = "{test_fmus['CGain']}"
        parameters = {{ k = -1 }}
        """)


def test_run_prints_where_results_and_plots_are(test_fmus, tmp_path):
    wiring = _system(test_fmus, tmp_path)
    done = run_cli("run", str(wiring), "-o", str(tmp_path / "out"), "--set", "gain.k=-0.5", "--stop", "2")
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("completed: 20 steps to t=2 s in ")
    assert f"results: {tmp_path / 'out' / 'results.csv'}" in done.stdout
    assert (tmp_path / "out" / "int.png").stat().st_size > 10_000
    last = (tmp_path / "out" / "results.csv").read_text().splitlines()[-1].split(",")
    assert float(last[0]) == 2.0 and abs(float(last[1]) - 0.95**20) < 1e-12


def test_global_options_work_before_or_after_the_command(test_fmus, tmp_path):
    wiring = write_wiring(tmp_path / "bad.toml", "[experiment]\nstop = 1\nstep = 0\n[components.a]\nfmu = 'a.fmu'\n")
    for args in (("--debug", "run", str(wiring)), ("run", str(wiring), "--debug")):
        done = run_cli(*args)
        assert done.returncode == 2 and "Traceback (most recent call last)" in done.stderr
    good = _system(test_fmus, tmp_path)
    for args in (("-q", "run", str(good), "-o", str(tmp_path / "q1")), ("run", str(good), "-q", "-o", str(tmp_path / "q2"))):
        quiet = run_cli(*args)
        assert quiet.returncode == 0 and quiet.stdout == "" and quiet.stderr == ""
    both = run_cli("run", str(good), "-q", "-v")
    assert both.returncode == 2 and "not allowed with argument" in both.stderr


def test_verbose_shows_the_fmus_informational_messages():
    from auv_cosim.orchestrator.core.execution import _logger

    said: list[str] = []
    _logger(said.append, verbose=False)("plant", "ok", 0, "stepping")
    _logger(said.append, verbose=False)("plant", "warning", 1, "slow")
    _logger(said.append, verbose=True)("plant", "ok", 0, "stepping")
    assert said == ["warning: plant: slow", "ok: plant: stepping"]


def test_json_summaries_of_run_and_info(test_fmus, tmp_path):
    import json

    done = run_cli("run", str(_system(test_fmus, tmp_path)), "-o", str(tmp_path / "out"), "--json", "--no-plots")
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["status"] == "completed" and summary["steps"] == 10 and summary["end_time"] == 1.0
    assert summary["results"] == str(tmp_path / "out" / "results.csv")
    assert summary["metadata"] == str(tmp_path / "out" / "results.meta.json")
    info = json.loads(run_cli("info", str(test_fmus["CGainDeg"]), "--json").stdout)
    y = next(v for v in info["variables"] if v["name"] == "y")
    assert (y["causality"], y["type"], y["unit"], y["depends_on"]) == ("output", "Real", "deg", ["u"])


def test_shell_completion_offers_the_commands(tmp_path):
    import os
    import subprocess
    import sys

    line, out = "auv-cosim ru", tmp_path / "completions"
    env = {**os.environ, "_ARGCOMPLETE": "1", "COMP_LINE": line, "COMP_POINT": str(len(line)),
           "_ARGCOMPLETE_IFS": "\n", "_ARGCOMPLETE_STDOUT_FILENAME": str(out)}
    done = subprocess.run([sys.executable, "-m", "auv_cosim.orchestrator"], env=env, capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr
    assert out.read_text().split() == ["run"]
