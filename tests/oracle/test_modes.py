"""Hand-written systems that pin each mode: the reference against values worked out by hand (with
the FMUs' own arithmetic: Euler's x += h*u), and our master against the reference."""

from __future__ import annotations

import textwrap
import tomllib
from pathlib import Path

import pytest

from tests.oracle import systems
from tests.oracle.compare import differences
from tests.oracle.reference import simulate


def _run(text: str, oracle_fmus: dict[str, Path], unpacked: Path, folder: Path, tolerance: float = 0.0
         ) -> tuple[dict[str, list], list[str]]:
    """The reference's columns (as numbers where they are) and what differs in our master's run."""
    for path in oracle_fmus.values():
        (folder / path.name).symlink_to(path)
    wiring = folder / "system.toml"
    wiring.write_text(textwrap.dedent(text))
    rows = simulate(wiring, unpacked)
    names = ["time", *tomllib.loads(wiring.read_text())["output"]["log"]]
    columns = {name: [_number(row[i]) for row in rows] for i, name in enumerate(names)}
    return columns, differences(wiring, unpacked, folder, tolerance)


def _known_bug(fixed: bool, found: list[str]) -> None:
    """A bug of issue 23 being fixed: the master agrees with the reference once the fix is on main
    and the constant says so; until then it still disagrees (flip the constant when it does not)."""
    if fixed:
        assert not found
    else:
        assert found, "the master now agrees with the reference: set the constant in tests/oracle/systems.py"


def _number(text: str):
    try:
        return float(text)
    except ValueError:
        return text


def _euler(u: list[float], h: list[float], x: float = 0.0) -> list[float]:
    """An integrator's outputs at the points: x += h*u, as OIntegrator computes it."""
    out = [x]
    for ui, hi in zip(u, h):
        x += hi * ui
        out.append(x)
    return out


CHAIN = """
    connections = ["src.one -> i.u", {{ from = "i.y", to = "g.u", gain = 2.0, offset = 1.0 }}]
    [experiment]
    stop = 0.3
    step = 0.1
    exchange = "{exchange}"
    [sources.src]
    constant = {{ one = 1.0 }}
    [components.i]
    fmu = "OIntegrator.fmu"
    [components.g]
    fmu = "OGain.fmu"
    parameters = {{ k = 3.0 }}
    [output]
    log = ["i.y", "g.u", "g.y"]
"""


def test_consistent_exchange_adds_no_delay_through_feedthrough(oracle_fmus, unpacked, tmp_path):
    columns, found = _run(CHAIN.format(exchange="consistent"), oracle_fmus, unpacked, tmp_path)
    x = _euler([1.0] * 3, [0.1] * 3)
    assert columns["time"] == [0.0, 0.1, 0.2, 0.3]
    assert columns["i.y"] == x
    assert columns["g.y"] == [3.0 * (2.0 * v + 1.0) for v in x]  # the gain at t_k sees i at t_k
    assert not found


def test_delayed_exchange_adds_one_step_through_feedthrough(oracle_fmus, unpacked, tmp_path):
    columns, found = _run(CHAIN.format(exchange="delayed"), oracle_fmus, unpacked, tmp_path)
    x = _euler([1.0] * 3, [0.1] * 3)
    assert columns["i.y"] == x
    # the gain's input at t_k is i's output at t_k, but it reaches the FMU for the step from t_k:
    # its output shows it at t_k+1; at the start the initial exchange made it consistent
    assert columns["g.u"] == [2.0 * v + 1.0 for v in x]
    assert columns["g.y"] == [3.0] + [3.0 * (2.0 * v + 1.0) for v in x[:-1]]
    assert not found


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss-seidel"])
def test_gauss_seidel_steps_from_the_outputs_of_those_stepped_before(algorithm, oracle_fmus, unpacked, tmp_path):
    text = f"""
        connections = ["first.y -> second.u"]
        [experiment]
        stop = 0.4
        step = 0.1
        algorithm = "{algorithm}"
        [components.first]
        fmu = "OIntegrator.fmu"
        parameters = {{ u = 1.0 }}
        [components.second]
        fmu = "OIntegrator.fmu"
        [output]
        log = ["first.y", "second.y"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    first = _euler([1.0] * 4, [0.1] * 4)
    driving = first[1:] if algorithm == "gauss-seidel" else first[:-1]
    assert columns["second.y"] == _euler(driving, [0.1] * 4)
    assert not found


@pytest.mark.parametrize("initialization, at_start", [("exchange", 1.5), ("none", 0.25)])
def test_initialization_none_keeps_connected_inputs_at_their_start(initialization, at_start, oracle_fmus,
                                                                   unpacked, tmp_path):
    text = f"""
        connections = ["src.level -> g.u"]
        [experiment]
        stop = 0.2
        step = 0.1
        initialization = "{initialization}"
        [sources.src]
        constant = {{ level = 1.5 }}
        [components.g]
        fmu = "OGain.fmu"
        parameters = {{ u = 0.25 }}
        [output]
        log = ["g.u", "g.y"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    assert columns["g.y"] == [at_start, 1.5, 1.5]
    assert not found


def test_step_multiple_and_a_last_step_cut_at_stop(oracle_fmus, unpacked, tmp_path):
    text = """
        [experiment]
        stop = 0.5
        step = 0.1
        [components.slow]
        fmu = "OIntegrator.fmu"
        step_multiple = 2
        parameters = { u = 1.0 }
        [components.fast]
        fmu = "OIntegrator.fmu"
        parameters = { u = 1.0 }
        [output]
        log = ["slow.y", "fast.y"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    assert columns["time"] == [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
    # steps of 0.2 s from 0 and 0.2, the third cut to 0.1 s; outputs held between its points
    x = _euler([1.0] * 3, [0.2, 0.2, 0.1])
    assert columns["slow.y"] == [x[0], x[0], x[1], x[1], x[2], x[3]]
    assert columns["fast.y"] == _euler([1.0] * 5, [0.1] * 5)
    assert not found


def test_a_stop_off_the_grid_shortens_the_last_step(oracle_fmus, unpacked, tmp_path):
    text = """
        [experiment]
        stop = 0.25
        step = 0.1
        [components.i]
        fmu = "OIntegrator.fmu"
        parameters = { u = 1.0 }
        [output]
        log = ["i.y"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    assert columns["time"] == [0.0, 0.1, 0.2, 0.25]
    assert columns["i.y"] == _euler([1.0] * 3, [0.1, 0.1, 0.25 - 0.2])
    assert not found


def test_output_interval_logs_every_nth_point_and_the_stop(oracle_fmus, unpacked, tmp_path):
    text = """
        [experiment]
        stop = 0.5
        step = 0.1
        [components.i]
        fmu = "OIntegrator.fmu"
        parameters = { u = 1.0 }
        [output]
        log = ["i.y"]
        interval = 0.2
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    x = _euler([1.0] * 5, [0.1] * 5)
    assert columns["time"] == [0.0, 0.2, 0.4, 0.5]
    assert columns["i.y"] == [x[0], x[2], x[4], x[5]]
    assert not found


def test_events_act_at_the_first_point_at_or_after_their_time(oracle_fmus, unpacked, tmp_path):
    text = """
        [experiment]
        stop = 0.4
        step = 0.1
        [components.g]
        fmu = "OGain.fmu"
        [components.h]
        fmu = "OGain.fmu"
        [[events]]
        time = 0.25
        set = { "g.u" = 3.0 }
        [[events]]
        time = 0.1
        set = { "h.u" = 5.0 }
        [output]
        log = ["g.y", "h.y"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    assert columns["g.y"] == [0.0, 0.0, 0.0, 3.0, 3.0]
    assert columns["h.y"] == [0.0, 5.0, 5.0, 5.0, 5.0]
    assert not found


def test_several_events_on_one_input_in_any_order(oracle_fmus, unpacked, tmp_path):
    text = """
        [experiment]
        stop = 0.4
        step = 0.1
        [components.g]
        fmu = "OGain.fmu"
        [[events]]
        time = 0.2
        set = { "g.u" = 1.0 }
        [[events]]
        time = 0.1
        set = { "g.u" = 5.0 }
        [[events]]
        time = 0.2
        set = { "g.u" = 2.0 }
        [[events]]
        time = 0.25
        set = { "g.u" = 3.0 }
        [output]
        log = ["g.u", "g.y"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    # out of order in the file is sorted by time; at one time the later in the file wins
    assert columns["g.y"] == [0.0, 5.0, 2.0, 3.0, 3.0]
    _known_bug(systems.SEVERAL_EVENTS_ON_ONE_INPUT, found)


def test_start_values_are_set_in_initialization_mode(oracle_fmus, unpacked, tmp_path):
    text = """
        [experiment]
        stop = 0.2
        step = 0.1
        [components.i]
        fmu = "OIntegrator.fmu"
        parameters = { x0 = 2.0, u = 1.0 }
        [output]
        log = ["i.y"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    assert columns["i.y"] == _euler([1.0, 1.0], [0.1, 0.1], 2.0)  # OIntegrator drops an x0 set before setup
    _known_bug(systems.START_VALUES_IN_INITIALIZATION_MODE, found)


def test_an_fmu_that_cannot_vary_its_step_gets_no_shortened_step(oracle_fmus, unpacked, tmp_path):
    text = """
        [experiment]
        stop = 0.25
        step = 0.1
        [components.g]
        fmu = "OFixedGain.fmu"
        parameters = { u = 1.0 }
        [output]
        log = ["g.y"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    assert columns["time"] == [0.0, 0.1, 0.2]  # the reference's decision: end at the last full step
    _known_bug(systems.FIXED_STEP_FMU_AT_AN_OFF_GRID_STOP, found)


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss-seidel"])
def test_an_algebraic_loop_is_solved_at_every_point(algorithm, oracle_fmus, unpacked, tmp_path):
    """g.y = 0.5 g.u and f.y = x + 0.8 f.u in a loop, f.u = g.y + 1 and g.u = f.y + 2 (loop gain 0.4):
    at each point g.u = (x + 2.8) / 0.6, with f's state x += h * f.u. Both masters iterate it, so
    they agree to 1e-12, not to the bit."""
    text = f"""
        connections = [{{ from = "g.y", to = "f.u", offset = 1.0 }}, {{ from = "f.y", to = "g.u", offset = 2.0 }}]
        [experiment]
        stop = 0.3
        step = 0.1
        algorithm = "{algorithm}"
        loop_tolerance = 1e-14
        [components.g]
        fmu = "OGain.fmu"
        parameters = {{ k = 0.5 }}
        [components.f]
        fmu = "OFtState.fmu"
        parameters = {{ k = 0.8 }}
        [output]
        log = ["g.u", "f.u"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path, tolerance=1e-12)
    x, expected = 0.0, []
    for _ in range(4):
        expected.append((x + 2.8) / 0.6)
        x += 0.1 * (0.5 * expected[-1] + 1.0)
    assert columns["g.u"] == pytest.approx(expected, rel=1e-13)
    assert not found


def test_all_five_types_are_exchanged_and_set_by_events(oracle_fmus, unpacked, tmp_path):
    text = """
        connections = ["a.r_out -> b.r_in", "a.i_out -> b.i_in", "a.b_out -> b.b_in", "a.s_out -> b.s_in",
                       "a.e_out -> b.e_in"]
        [experiment]
        stop = 0.3
        step = 0.1
        [components.a]
        fmu = "OTypes.fmu"
        parameters = { label = "a", mode = "Slow" }
        [components.b]
        fmu = "OTypes.fmu"
        parameters = { k = 0.5 }
        [[events]]
        time = 0.1
        set = { "a.r_in" = 1.5, "a.i_in" = 7, "a.b_in" = true, "a.s_in" = "x,y", "a.e_in" = "Fast" }
        [output]
        log = ["b.r_out", "b.i_out", "b.b_out", "b.s_out", "b.e_out"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    assert columns["b.r_out"] == [0.0, 1.5, 1.5, 1.5]  # 0.5 * 2 * r_in, at once
    assert columns["b.b_out"] == [0.0, 1.0, 1.0, 1.0]  # b_in = !a.b_in: false, then true, at once
    assert columns["b.s_out"] == [">a", ">ax,y", ">ax,y", ">ax,y"]
    assert columns["b.i_out"] == [0.0, 1.0, 2.0, 9.0]  # i_in + 1 at each step, through two FMUs: one step late
    # e_out is mode until the first step, then the e_in of each step's start: a's Slow, a's Off, the event's Fast
    assert columns["b.e_out"] == [1.0, 5.0, 1.0, 10.0]
    assert not found


# The findings (tests/oracle/README.md): each case as small as it gets, the reference pinned, and
# our master still disagreeing until the decision or fix lands and its constant is set.

def test_f1_an_event_inside_a_slow_step_reads_no_output_ahead(oracle_fmus, unpacked, tmp_path):
    text = """
        [experiment]
        stop = 0.4
        step = 0.1
        [components.i]
        fmu = "OIntegrator.fmu"
        step_multiple = 4
        parameters = { u = 1.0 }
        [components.g]
        fmu = "OGain.fmu"
        [[events]]
        time = 0.2
        set = { "g.u" = 1.0 }
        [output]
        log = ["i.y", "g.y"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    assert columns["i.y"] == [0.0, 0.0, 0.0, 0.0, 0.4]  # the master logs 0.4 from t = 0.2 on
    _known_bug(systems.EVENTS_INSIDE_A_SLOW_STEP, found)


def test_f2_feedthrough_components_feeding_each_other_at_several_rates(oracle_fmus, unpacked, tmp_path):
    text = """
        connections = ["a.s_out -> b.s_in", "b.i_out -> a.i_in", "b.r_out -> a.r_in"]
        [experiment]
        stop = 0.3
        step = 0.1
        [components.a]
        fmu = "OTypes.fmu"
        [components.b]
        fmu = "OTypes.fmu"
        [components.slow]
        fmu = "OIntegrator.fmu"
        step_multiple = 2
        [output]
        log = ["a.i_in", "a.i_out"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    # a steps from 0.1 with the i_in = 1 it logs there; the master's FMU gets 0 (a.i_out = 1 at 0.2)
    assert columns["a.i_in"] == [0.0, 1.0, 1.0, 1.0]
    assert columns["a.i_out"] == [0.0, 1.0, 2.0, 2.0]
    _known_bug(systems.MULTI_RATE_FEEDTHROUGH_CYCLES, found)


def test_f3_gauss_seidel_post_sweep_reaches_what_it_feeds(oracle_fmus, unpacked, tmp_path):
    text = """
        connections = ["i.y -> g1.u", "g1.y -> g2.u"]
        [experiment]
        stop = 0.2
        step = 0.1
        algorithm = "gauss-seidel"
        order = ["g1", "g2", "i"]
        [components.i]
        fmu = "OIntegrator.fmu"
        parameters = { u = 1.0 }
        [components.g1]
        fmu = "OGain.fmu"
        [components.g2]
        fmu = "OGain.fmu"
        [output]
        log = ["g2.u", "g2.y"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    assert columns["g2.y"] == columns["g2.u"] == [0.0, 0.1, 0.2]  # the master's g2.y lags: 0, 0, 0.1
    _known_bug(systems.GAUSS_SEIDEL_BEYOND_THE_POST_SWEEP, found)


def test_f4_a_slow_feedthrough_component_is_read_at_its_own_points(oracle_fmus, unpacked, tmp_path):
    text = """
        connections = ["i.y -> g.u"]
        [experiment]
        stop = 0.4
        step = 0.1
        [components.i]
        fmu = "OIntegrator.fmu"
        parameters = { u = 1.0 }
        [components.g]
        fmu = "OGain.fmu"
        step_multiple = 2
        [output]
        log = ["g.y"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    x = _euler([1.0] * 4, [0.1] * 4)
    assert columns["g.y"] == [x[0], x[0], x[2], x[2], x[4]]  # the master follows i at every point
    _known_bug(systems.SLOW_FEEDTHROUGH, found)


@pytest.mark.parametrize("exchange", ["consistent", "delayed"])
def test_f5_an_event_at_the_start_acts_in_initialization(exchange, oracle_fmus, unpacked, tmp_path):
    text = f"""
        [experiment]
        stop = 0.1
        step = 0.1
        initialization = "none"
        exchange = "{exchange}"
        [components.g]
        fmu = "OGain.fmu"
        [[events]]
        time = 0.0
        set = {{ "g.u" = 2.0 }}
        [output]
        log = ["g.u", "g.y"]
    """
    columns, found = _run(text, oracle_fmus, unpacked, tmp_path)
    assert columns["g.u"] == columns["g.y"] == [2.0, 2.0]  # the master logs g.y = 0 beside g.u = 2 at t = 0
    _known_bug(systems.EVENTS_AT_START_WITHOUT_INITIAL_EXCHANGE, found)
