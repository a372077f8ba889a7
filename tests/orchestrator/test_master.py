"""The master algorithms against systems whose discrete recurrences are known exactly."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from auv_cosim.orchestrator import load_wiring, prepare, run
from auv_cosim.orchestrator.results.observers import grid_time
from tests.support import write_wiring

H = 0.1


def simulate(tmp_path: Path, text: str) -> tuple[object, pd.DataFrame]:
    wiring = load_wiring(write_wiring(tmp_path / "system.toml", text))
    result = run(wiring, tmp_path / "out", say=lambda _: None)
    return result, pd.read_csv(result.csv)


def loop(fmus: dict[str, Path], algorithm: str, gain: str = "auvcosim_test_gain", order: str = "") -> str:
    return f"""
        connections = ["int.y -> gain.u", "gain.y -> int.u"]
        [experiment]
        stop = 1.0
        step = {H}
        algorithm = "{algorithm}"
        {order}
        [components.int]
        fmu = "{fmus['auvcosim_test_integrator']}"
        parameters = {{ x0 = 1.0 }}
        [components.gain]
        fmu = "{fmus[gain]}"
        parameters = {{ k = -2.0 }}
        """


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss-seidel"])
@pytest.mark.parametrize("gain", ["auvcosim_test_gain", "CGain"])
def test_feedthrough_gain_loop_follows_x_next_equals_1_plus_hk_times_x(test_fmus, tmp_path, algorithm, gain):
    result, data = simulate(tmp_path, loop(test_fmus, algorithm, gain))
    assert result.status == "completed"
    x = [1.0]
    for _ in range(10):
        x.append(x[-1] + H * (-2.0 * x[-1]))
    assert data["int.y"].tolist() == x  # exact: the same float operations in the same order
    assert data["gain.y"].tolist() == [-2.0 * v for v in x]


def test_sampled_gain_without_feedthrough_delays_by_one_step_under_jacobi(test_fmus, tmp_path):
    """CSampledGain declares no dependency of y on u: y_k+1 = k*u_k, so
    x_k+1 = x_k + h*y_k and y_k+1 = k*x_k."""
    result, data = simulate(tmp_path, loop(test_fmus, "jacobi", "CSampledGain"))
    x, y = [1.0], [0.0]  # the C FMU's y starts at 0 until its first step
    for _ in range(10):
        x, y = x + [x[-1] + H * y[-1]], y + [-2.0 * x[-1]]
    assert data["int.y"].tolist() == x
    assert data["gain.y"].tolist() == y


def test_sampled_gain_under_gauss_seidel_sees_the_fresh_integrator_output(test_fmus, tmp_path):
    result, data = simulate(tmp_path, loop(test_fmus, "gauss-seidel", "CSampledGain", 'order = ["int", "gain"]'))
    x, y = [1.0], [0.0]
    for _ in range(10):
        x.append(x[-1] + H * y[-1])
        y.append(-2.0 * x[-1])
    assert data["int.y"].tolist() == x
    assert data["gain.y"].tolist() == y


@pytest.mark.parametrize("gain", ["auvcosim_test_gain", "CGain"])
def test_delayed_exchange_makes_a_feedthrough_gain_lag_one_step(test_fmus, tmp_path, gain):
    """exchange = "delayed" reads the gain's output right after the step, before its new input:
    y_k+1 = k*x_k, the recurrence of the sampled gain above, but with the consistent y_0 = k*x_0."""
    text = loop(test_fmus, "jacobi", gain).replace('algorithm = "jacobi"', 'algorithm = "jacobi"\nexchange = "delayed"')
    _, data = simulate(tmp_path, text)
    x, y = [1.0], [-2.0]
    for _ in range(10):
        x, y = x + [x[-1] + H * y[-1]], y + [-2.0 * x[-1]]
    assert data["int.y"].tolist() == x
    assert data["gain.y"].tolist() == y


@pytest.mark.parametrize("u_start", [0.0, 0.5])
def test_without_initial_exchange_the_first_step_sees_the_inputs_start_values(test_fmus, tmp_path, u_start):
    text = loop(test_fmus, "jacobi").replace('algorithm = "jacobi"', 'algorithm = "jacobi"\ninitialization = "none"')
    _, data = simulate(tmp_path, text.replace("x0 = 1.0", f"x0 = 1.0, u = {u_start}"))
    x = [1.0, 1.0 + H * u_start]  # int.u holds its start value for the first step; gain.u too
    for _ in range(9):
        x.append(x[-1] + H * (-2.0 * x[-1]))
    assert data["gain.y"][0] == 0.0  # k times gain.u's start value 0
    assert data["int.y"].tolist() == x


def oscillator(fmus: dict[str, Path], algorithm: str) -> str:
    """x1' = x2, x2' = -x1 from two integrators; the minus sign is a connection gain."""
    return f"""
        connections = ["a.y -> b.u", {{ from = "b.y", to = "a.u", gain = -1.0 }}]
        [experiment]
        stop = 2.0
        step = {H}
        algorithm = "{algorithm}"
        [components.b]
        fmu = "{fmus['auvcosim_test_integrator']}"
        parameters = {{ x0 = 1.0 }}
        [components.a]
        fmu = "{fmus['auvcosim_test_integrator']}"
        parameters = {{ x0 = 0.0 }}
        """


def test_jacobi_oscillator_is_explicit_euler(test_fmus, tmp_path):
    _, data = simulate(tmp_path, oscillator(test_fmus, "jacobi"))
    a, b = [0.0], [1.0]
    for _ in range(20):
        a, b = a + [a[-1] + H * (-1.0 * b[-1])], b + [b[-1] + H * a[-1]]
    assert data["a.y"].tolist() == a
    assert data["b.y"].tolist() == b
    energy = data["a.y"] ** 2 + data["b.y"] ** 2
    assert energy.iloc[-1] == pytest.approx((1 + H**2) ** 20, rel=1e-12)  # explicit Euler gains energy


def test_gauss_seidel_oscillator_is_symplectic_euler_in_declared_order(test_fmus, tmp_path):
    _, data = simulate(tmp_path, oscillator(test_fmus, "gauss-seidel"))
    a, b = [0.0], [1.0]
    for _ in range(20):  # b is declared first and steps first; a then sees b at t + h
        b.append(b[-1] + H * a[-1])
        a.append(a[-1] + H * (-1.0 * b[-1]))
    assert data["b.y"].tolist() == b
    assert data["a.y"].tolist() == a
    energy = data["a.y"] ** 2 + data["b.y"] ** 2
    assert energy.max() < 1.1  # bounded, unlike explicit Euler


def test_gauss_seidel_order_follows_the_data_flow(test_fmus, tmp_path):
    """State-only components step first, then the feedthrough blocks that read them."""
    text = f"""
        connections = ["plant.y -> sensor.u", "sensor.y -> ctrl.u", "ctrl.y -> plant.u"]
        [experiment]
        stop = 1.0
        step = 0.1
        algorithm = "gauss-seidel"
        [components.ctrl]
        fmu = "{test_fmus['auvcosim_test_gain']}"
        [components.sensor]
        fmu = "{test_fmus['CGain']}"
        [components.plant]
        fmu = "{test_fmus['auvcosim_test_integrator']}"
        """
    system = prepare(load_wiring(write_wiring(tmp_path / "gs.toml", text)))
    assert system.order == ["plant", "sensor", "ctrl"]
    assert system.exchange_order == ["plant", "sensor", "ctrl"]
    assert system.feedthrough == {"sensor", "ctrl"}


def test_time_points_are_t0_plus_k_h_never_accumulated(test_fmus, tmp_path):
    text = loop(test_fmus, "jacobi").replace("stop = 1.0", "start = 0.3\n        stop = 100.3")
    seen: list[float] = []

    class Times:  # the time points as the master computed them, before the CSV writes them
        def start(self, columns): pass
        def observe(self, t, row): seen.append(t)
        def finish(self): pass

    wiring = load_wiring(write_wiring(tmp_path / "system.toml", text))
    result = run(wiring, tmp_path / "out", say=lambda _: None, observers=[Times()])
    assert result.steps == 1000
    assert seen == [0.3 + k * H for k in range(1001)]
    assert pd.read_csv(result.csv)["time"].tolist() == [grid_time(t) for t in seen]


def test_step_multiple_steps_a_component_every_m_base_steps(test_fmus, tmp_path):
    text = f"""
        [experiment]
        stop = 1.0
        step = 0.1
        [components.slow]
        fmu = "{test_fmus['auvcosim_test_integrator']}"
        step_multiple = 4
        parameters = {{ u = 1.0 }}
        """
    _, data = simulate(tmp_path, text)
    # steps of 0.4 s at t = 0 and 0.4, then the last one cut to end at the stop time;
    # its outputs appear when the master reaches the end of each of its steps
    expected = [0.0] * 4 + [0.4] * 4 + [0.8, 0.8, 1.0]
    assert data["slow.y"].tolist() == pytest.approx(expected, abs=1e-15)


@pytest.mark.parametrize("exchange", ["consistent", "delayed"])
def test_event_sets_an_unconnected_input_at_its_time(test_fmus, tmp_path, exchange):
    text = f"""
        [experiment]
        stop = 1.0
        step = 0.1
        exchange = "{exchange}"
        [components.int]
        fmu = "{test_fmus['auvcosim_test_integrator']}"
        [[events]]
        time = 0.5
        set = {{ "int.u" = 2.0 }}
        """
    _, data = simulate(tmp_path, text)
    y = dict(zip(data["time"].round(10), data["int.y"]))
    assert y[0.5] == 0.0
    assert y[0.6] == pytest.approx(0.2)
    assert y[1.0] == pytest.approx(1.0)


def test_stop_when_ends_the_run_at_the_first_true_value(test_fmus, tmp_path):
    text = f"""
        [experiment]
        stop = 10.0
        step = 0.1
        stop_when = "int.reached"
        [components.int]
        fmu = "{test_fmus['auvcosim_test_integrator']}"
        parameters = {{ u = 1.0, limit = 0.55 }}
        """
    result, data = simulate(tmp_path, text)
    assert result.status == "stopped" and result.ok
    assert "int.reached became true at t=0.6" in result.message
    assert data["time"].iloc[-1] == pytest.approx(0.6)
    assert bool(data["int.reached"].iloc[-1]) and not data["int.reached"].iloc[:-1].any()


def test_fail_when_fails_the_run_at_the_first_true_value_and_keeps_its_rows(test_fmus, tmp_path):
    """Any Boolean output can fail a run; it wins over stop_when at the same point. The FMU logged
    nothing, so the message quotes nothing."""
    text = f"""
        [experiment]
        stop = 10.0
        step = 0.1
        stop_when = "int.reached"
        fail_when = "int.reached"
        [components.int]
        fmu = "{test_fmus['auvcosim_test_integrator']}"
        parameters = {{ u = 1.0, limit = 0.55 }}
        """
    result, data = simulate(tmp_path, text)
    assert result.status == "failed" and not result.ok
    assert result.message == "int.reached became true at t=0.6 s"
    assert result.steps == 6 and data["time"].iloc[-1] == pytest.approx(0.6) and bool(data["int.reached"].iloc[-1])
