"""components.X.unconnected: inputs meant to keep their start values are not warned of; a pattern
that names no input is an error; a run that ends on its stop condition reports itself completed."""

from __future__ import annotations

from auv_cosim.orchestrator import load_wiring, prepare
from auv_cosim.orchestrator.errors import WiringError
from tests.support import run_cli, write_wiring

SYSTEM = """
    [experiment]
    stop = 0.3
    step = 0.1
    [components.g]
    fmu = "{fmu}"
    {extra}
"""


def _system(tmp_path, fmu, extra: str = ""):
    return write_wiring(tmp_path / "w.toml", SYSTEM.format(fmu=fmu, extra=extra))


def test_an_unconnected_input_is_warned_of(test_fmus, tmp_path):
    warnings = prepare(load_wiring(_system(tmp_path, test_fmus["CGain"]))).warnings
    assert warnings == ["1 input(s) not connected, kept at their start values: g.u"]


def test_an_input_declared_unconnected_is_not(test_fmus, tmp_path):
    for pattern in ("u", "*"):
        wiring = _system(tmp_path, test_fmus["CGain"], f'unconnected = ["{pattern}"]')
        assert prepare(load_wiring(wiring)).warnings == []


def test_a_pattern_that_names_no_input_is_refused_naming_the_key(test_fmus, tmp_path):
    wiring = _system(tmp_path, test_fmus["CGain"], 'unconnected = ["current_*"]')
    try:
        prepare(load_wiring(wiring))
    except WiringError as exc:
        assert "components.g.unconnected[0]" in str(exc) and "'current_*' matches no input of g" in str(exc)
    else:
        raise AssertionError("a pattern naming no input was accepted")


def test_a_run_that_ends_without_a_stop_condition_says_completed(test_fmus, tmp_path):
    done = run_cli("run", str(_system(tmp_path, test_fmus["CGain"], 'unconnected = ["u"]')), "--no-plots",
                   "-o", str(tmp_path / "out"))
    assert done.returncode == 0 and done.stdout.startswith("completed: 3 steps to t=0.3 s in ")
    assert "warning" not in done.stderr
