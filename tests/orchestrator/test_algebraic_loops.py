"""Algebraic loops of declared direct feedthrough, solved at each communication point.

Two C gain FMUs (tests/fmus/c/gain.c, y = k*u at once) wired in a loop through connections with
offsets: g2.u = a*g1.u + b and g1.u = c*g2.u + d, so the loop's fixed point is analytic,
g1.u = (c*b + d) / (1 - a*c), and its gain is a*c. Plain iteration converges only for |a*c| < 1.
"""

from __future__ import annotations

import csv
from pathlib import Path

import pytest

from auv_cosim.orchestrator import load_wiring, prepare, run
from auv_cosim.orchestrator.errors import WiringError
from auv_cosim.orchestrator.ssp import export_ssp, load_ssp
from tests.support import write_wiring

B, D = 1.0, 2.0
LOOP = "g1.y -> g2.u -> g2.y -> g1.u -> g1.y"


def loop_wiring(fmu: Path, a: float, c: float, experiment: str = "") -> str:
    return f"""
        connections = [{{ from = "g1.y", to = "g2.u", offset = {B} }}, {{ from = "g2.y", to = "g1.u", offset = {D} }}]
        [experiment]
        stop = 0.5
        step = 0.1
        {experiment}
        [components.g1]
        fmu = "{fmu}"
        parameters = {{ k = {a} }}
        [components.g2]
        fmu = "{fmu}"
        parameters = {{ k = {c} }}
        [output]
        log = ["g1.u", "g2.u"]
        plots = false
        """


def simulate(tmp_path: Path, text: str):
    result = run(load_wiring(write_wiring(tmp_path / "loop.toml", text)), tmp_path / "out", say=lambda _: None)
    with result.csv.open(newline="") as f:
        return result, list(csv.DictReader(f))


def fixed_point(a: float, c: float) -> tuple[float, float]:
    u1 = (c * B + D) / (1 - a * c)
    return u1, a * u1 + B


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss-seidel"])
@pytest.mark.parametrize("relaxation, most_passes", [('"aitken"', 4), ("1", 27)])
def test_a_linear_loop_is_solved_to_its_tolerance_at_every_point(test_fmus, tmp_path, algorithm, relaxation,
                                                                 most_passes):
    a, c, tolerance = 0.5, 0.8, 1e-10
    result, data = simulate(tmp_path, loop_wiring(test_fmus["CGain"], a, c, f'algorithm = "{algorithm}"\n'
                                                  f"loop_relaxation = {relaxation}\nloop_tolerance = {tolerance}"))
    assert result.status == "completed", result.message
    u1, u2 = fixed_point(a, c)  # 4.667, 3.333
    assert len(data) == 6
    for row in data:
        # the last pass changed each input by at most tolerance * |u|; with the loop gain q = 0.4 the
        # distance left to the fixed point is at most q / (1 - q) of that
        assert float(row["g1.u"]) == pytest.approx(u1, abs=tolerance * u1)
        assert float(row["g2.u"]) == pytest.approx(u2, abs=tolerance * u1)
    assert result.loops.loop == LOOP
    assert result.loops.most_passes == most_passes  # the solve in initialization, from inputs at 0
    assert result.loops.residual <= tolerance * u1


def test_a_stiff_loop_converges_only_with_relaxation(test_fmus, tmp_path):
    a, c = -2.0, 1.5  # loop gain -3: plain iteration triples the error at every pass
    u1, u2 = fixed_point(a, c)  # 0.875, -0.75
    for relaxation, most_passes in (('"aitken"', 4), ("0.4", 50)):  # 0.4: the error shrinks by 1 - 0.4*4 = -0.6
        result, data = simulate(tmp_path, loop_wiring(test_fmus["CGain"], a, c, f"loop_relaxation = {relaxation}"))
        assert result.status == "completed", result.message
        assert [float(row["g1.u"]) for row in data] == pytest.approx([u1] * 6, abs=1e-9)
        assert [float(row["g2.u"]) for row in data] == pytest.approx([u2] * 6, abs=1e-9)
        assert result.loops.most_passes == most_passes
    result, data = simulate(tmp_path, loop_wiring(test_fmus["CGain"], a, c, "loop_relaxation = 1"))
    assert result.status == "failed"
    assert result.message.startswith(f"algebraic loop {LOOP} did not converge at t=0 s (initialization): residual ")


def test_non_convergence_is_one_line_naming_the_loop_the_time_and_the_residual(test_fmus, tmp_path):
    # without the initial exchange the first solve is at t = 0.1; the t = 0 row stays in the CSV
    result, data = simulate(tmp_path, loop_wiring(test_fmus["CGain"], -2.0, 1.5, 'loop_relaxation = 1\n'
                                                  'initialization = "none"\nloop_iterations = 30'))
    assert result.status == "failed"
    assert "\n" not in result.message
    head, residual = result.message.split(": residual ")
    assert head == f"algebraic loop {LOOP} did not converge at t=0.1 s (output exchange)"
    value, rest = residual.split(" ", 1)
    assert float(value) > 1e13  # 3**30 times the first change
    assert rest == ('at g1.u after 30 passes (loop_tolerance 1e-10); relax it (experiment.loop_relaxation = '
                    '"aitken" or a factor below 1) or raise experiment.loop_iterations')
    assert [row["time"] for row in data] == ["0.0"]


def test_the_delayed_exchange_runs_a_loop_with_one_step_of_delay_and_a_warning(test_fmus, tmp_path):
    system = prepare(load_wiring(write_wiring(tmp_path / "w.toml", loop_wiring(
        test_fmus["CGain"], -2.0, 1.5, 'exchange = "delayed"'))))
    assert system.loops == []
    assert system.warnings[0] == (f"algebraic loop: {LOOP}; the delayed exchange runs it, "
                                  "reading each output once per step")


@pytest.mark.parametrize("setting, message", [
    ("loop_relaxation = 2.5", "experiment.loop_relaxation: a constant relaxation must be > 0 and < 2, got 2.5"),
    ('loop_relaxation = "steffensen"', "experiment.loop_relaxation: 'steffensen' is not one of aitken"),
    ("loop_tolerance = 0.0", "experiment.loop_tolerance: must be > 0 and < 1, got 0"),
    ("loop_iterations = 0", "experiment.loop_iterations: expected an integer from 1 to"),
])
def test_bad_loop_settings_are_refused_naming_the_key(test_fmus, tmp_path, setting, message):
    with pytest.raises(WiringError) as caught:
        load_wiring(write_wiring(tmp_path / "w.toml", loop_wiring(test_fmus["CGain"], 0.5, 0.8, setting)))
    assert message in str(caught.value)


@pytest.mark.parametrize("relaxation", ["0.4", '"aitken"'])
def test_the_loop_settings_travel_through_ssp_and_solve_the_loop_the_same(test_fmus, tmp_path, relaxation):
    text = loop_wiring(test_fmus["CGain"], -2.0, 1.5, f"loop_relaxation = {relaxation}\nloop_tolerance = 1e-12\n"
                                                      "loop_iterations = 80")
    original = load_wiring(write_wiring(tmp_path / "loop.toml", text))
    loaded = load_ssp(export_ssp(original, tmp_path / "loop.ssp"), tmp_path / "unpacked")
    assert loaded.experiment == original.experiment
    result = run(loaded, tmp_path / "out", say=lambda _: None)
    assert result.status == "completed", result.message
    assert result.loops.residual <= 1e-12  # every |value| is below 1: the tolerance is absolute here


def feedback_wiring(fmus: dict[str, Path], experiment: str) -> str:
    """x' = u with u held over the step (x_k+1 = x_k + h*u), closed by u = -30*x: h = 0.1 gives a
    loop gain of -3 over a step."""
    return f"""
        connections = ["int.y -> gain.u", "gain.y -> int.u"]
        [experiment]
        stop = 0.5
        step = 0.1
        {experiment}
        [components.int]
        fmu = "{fmus['auvcosim_test_integrator']}"
        parameters = {{ x0 = 1.0 }}
        [components.gain]
        fmu = "{fmus['auvcosim_test_gain']}"
        parameters = {{ k = -30.0 }}
        [output]
        log = ["int.y"]
        plots = false
        """


def test_iterative_coupling_repeats_each_step_from_its_saved_state_until_its_inputs_converge(test_fmus, tmp_path):
    result, data = simulate(tmp_path, feedback_wiring(test_fmus, ""))
    assert [float(row["int.y"]) for row in data] == [(1 - 3) ** k for k in range(6)]  # explicit: x_k+1 = -2 x_k
    result, data = simulate(tmp_path, feedback_wiring(test_fmus, 'coupling = "iterative"'))
    assert result.status == "completed", result.message
    # the input held over each step is the one at its end: x_k+1 = x_k / (1 + 3), backward Euler
    assert [float(row["int.y"]) for row in data] == pytest.approx([0.25 ** k for k in range(6)], rel=1e-9)
    assert result.coupling.solves == 5 and result.coupling.most_passes == 3
    result, data = simulate(tmp_path, feedback_wiring(test_fmus, 'coupling = "iterative"\nloop_relaxation = 1\n'
                                                                 "loop_iterations = 40"))
    assert result.status == "failed"
    assert result.message.startswith("iterative coupling did not converge in the step from t=0 s: residual ")
    assert result.message.endswith("at int.u after 40 repetitions (loop_tolerance 1e-10); relax it "
                                   '(experiment.loop_relaxation = "aitken" or a factor below 1) or raise '
                                   "experiment.loop_iterations")


def test_iterative_coupling_needs_fmus_that_can_get_and_set_their_state(test_fmus, tmp_path):
    text = loop_wiring(test_fmus["CGain"], 0.5, 0.8, 'coupling = "iterative"')
    with pytest.raises(WiringError) as caught:
        prepare(load_wiring(write_wiring(tmp_path / "w.toml", text)))
    assert str(caught.value).endswith("experiment.coupling: iterative coupling repeats each step from a saved "
                                      "state, and g1 (CGain.fmu) cannot get and set its FMU state (use \"explicit\")")


def test_a_stop_signal_ends_a_loop_solve_between_two_passes(test_fmus, tmp_path, monkeypatch):
    """A solve of many passes answers a stop signal at once, as the run it belongs to: before, a
    long solve ran on until the watchdog said that "an FMU call did not return"."""
    import signal

    from auv_cosim.orchestrator.core import stopping

    passes = iter(range(1000))
    monkeypatch.setattr(stopping, "requested", lambda: signal.SIGTERM if next(passes) >= 8 else 0)
    result, data = simulate(tmp_path, loop_wiring(test_fmus["CGain"], 0.5, 0.8))
    assert result.status == "interrupted" and result.signal == signal.SIGTERM
    assert result.message.startswith("stopped by SIGTERM after t=")
    assert data  # the rows of the points before


def test_a_loop_settled_on_nan_leaves_no_residual_of_zero():
    from auv_cosim.orchestrator.core.loops import LoopStatistics

    statistics = LoopStatistics("a.y -> b.u -> b.y -> a.u -> a.y")
    statistics.record(3, 1e-12)
    statistics.record(2, float("nan"))
    statistics.record(4, 1e-11)
    assert str(statistics).endswith("at most 4; largest residual left nan (a loop value was NaN)")
