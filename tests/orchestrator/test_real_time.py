"""Real-time pacing: the steps keep step with the wall clock, and the summary says how late they were."""

from __future__ import annotations

import pytest

from auv_cosim.orchestrator import load_wiring, run
from auv_cosim.orchestrator.errors import WiringError
from auv_cosim.orchestrator.core.realtime import Pacer
from tests.support import build_c_gain, run_cli, write_wiring


@pytest.fixture(scope="module")
def gain(tmp_path_factory):
    return build_c_gain(tmp_path_factory.mktemp("rt"), sampled=True)


def loop(gain, tmp_path, real_time: str):
    return write_wiring(tmp_path / "w.toml", f"""
        connections = ["a.y -> b.u", "b.y -> a.u"]
        [experiment]
        stop = 1.0
        step = 0.05
        real_time = {real_time}
        [components.a]
        fmu = "{gain}"
        [components.b]
        fmu = "{gain}"
        """)


def test_a_paced_run_takes_the_simulated_time_over_the_factor(gain, tmp_path):
    result = run(load_wiring(loop(gain, tmp_path, "4.0")), tmp_path / "out", say=lambda _: None)
    assert result.status == "completed" and result.lateness.steps == 20
    assert 0.25 - 1e-3 <= result.step_time < 0.25 + 1.0  # never ahead of the clock; late only by the machine
    assert result.lateness.factor == 4.0


def test_a_factor_beyond_the_machine_misses_deadlines_and_says_by_how_much(gain, tmp_path):
    result = run(load_wiring(loop(gain, tmp_path, "1e7")), tmp_path / "out", say=lambda _: None)
    late = result.lateness
    assert late.missed > 0 and late.worst >= late.p99 >= 0 and late.worst > 0  # 5 ns a step cannot be met
    assert late.mean <= late.worst


def test_the_lateness_statistics():
    pacer = Pacer(0.0, 1.0)
    pacer.late = [0.0] * 98 + [0.01, 0.03]
    late = pacer.lateness()
    assert (late.steps, late.missed, late.worst, late.p99) == (100, 2, 0.03, 0.01)
    assert late.mean == pytest.approx(0.0004)


def test_the_command_line_flag_and_a_bad_factor(gain, tmp_path):
    path = loop(gain, tmp_path, "false")
    done = run_cli("run", str(path), "-o", str(tmp_path / "out"), "--real-time", "8", "--no-plots")
    assert done.returncode == 0, done.stderr
    assert "real time x8: " in done.stdout and " of 20 steps missed their deadline" in done.stdout
    with pytest.raises(WiringError, match=r"experiment.real_time: must be > 0 .*\(1 is real time\)"):
        load_wiring(loop(gain, tmp_path, "-2"))
