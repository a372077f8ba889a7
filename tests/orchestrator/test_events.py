"""Several [[events]] on one input: the FMU receives each value at its time, and the CSV logs what the
FMU received (two events on one input were once given two buffer slots, and both were lost)."""

from __future__ import annotations

import pandas as pd
import pytest

from auv_cosim.orchestrator import load_wiring, prepare, run
from tests.support import build_c_types, write_wiring


@pytest.fixture(scope="module")
def types_fmu(tmp_path_factory):
    return build_c_types(tmp_path_factory.mktemp("events_fmu"), sampled=False)


def _run(tmp_path, fmu, events: str, algorithm: str = "jacobi"):
    path = write_wiring(tmp_path / "w.toml", f"""
        [experiment]
        stop = 0.6
        step = 0.1
        algorithm = "{algorithm}"
        [components.c]
        fmu = "{fmu}"
        {events}
        [output]
        log = ["c.r_in", "c.r_out", "c.i_in", "c.i_out", "c.s_in", "c.s_out"]
        """)
    result = run(load_wiring(path), tmp_path / "out", say=lambda _: None)
    assert result.status == "completed", result.message
    return pd.read_csv(result.csv, keep_default_na=False).set_index("time")


# written out of time order, with two events at 0.4 on r_in: at one time the later one wins
EVENTS = """
        [[events]]
        time = 0.4
        set = { "c.r_in" = 5.0, "c.i_in" = 7, "c.s_in" = "b" }
        [[events]]
        time = 0.2
        set = { "c.r_in" = 1.5, "c.i_in" = 3, "c.s_in" = "a" }
        [[events]]
        time = 0.4
        set = { "c.r_in" = -1.0 }
        """


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss-seidel"])
def test_every_event_on_one_input_reaches_the_fmu_at_its_time(types_fmu, tmp_path, algorithm):
    data = _run(tmp_path, types_fmu, EVENTS, algorithm)
    # r_out = 2 r_in, i_out = i_in + 1, s_out = ">" + s_in, all computed by the FMU from what it got
    assert data["c.r_in"].tolist() == [0.0, 0.0, 1.5, 1.5, -1.0, -1.0, -1.0]
    assert data["c.r_out"].tolist() == [0.0, 0.0, 3.0, 3.0, -2.0, -2.0, -2.0]
    assert data["c.i_out"].tolist() == [1, 1, 4, 4, 8, 8, 8]
    assert data["c.s_out"].tolist() == [">", ">", ">a", ">a", ">b", ">b", ">b"]


def test_an_input_set_by_several_events_is_one_exchanged_variable(types_fmu, tmp_path):
    path = write_wiring(tmp_path / "w.toml", f"""
        [experiment]
        stop = 0.6
        step = 0.1
        [components.c]
        fmu = "{types_fmu}"
        {EVENTS}
        [output]
        log = ["c.r_in", "c.r_out"]
        """)
    system = prepare(load_wiring(path))
    assert [v.name for v in system.ports["c"].inputs] == ["r_in", "i_in", "s_in"]
    assert [v.name for v in system.ports["c"].logged] == ["r_in", "r_out"]
    assert [(e.time, e.variable.name, e.value) for e in system.ports["c"].events] == [
        (0.2, "r_in", 1.5), (0.2, "i_in", 3), (0.2, "s_in", "a"), (0.4, "r_in", 5.0), (0.4, "i_in", 7),
        (0.4, "s_in", "b"), (0.4, "r_in", -1.0)]


def test_two_heading_commands_reach_the_controller(built_fmus, tmp_path):
    """The issue's case: AuvController alone, psi_d stepped to 0.2 and back to -0.2 rad."""
    path = write_wiring(tmp_path / "w.toml", f"""
        [experiment]
        stop = 1.0
        step = 0.1
        [components.c]
        fmu = "{built_fmus / 'AuvController.fmu'}"
        [[events]]
        time = 0.2
        set = {{ "c.psi_d" = 0.2 }}
        [[events]]
        time = 0.4
        set = {{ "c.psi_d" = -0.2 }}
        [output]
        log = ["c.psi_d", "c.delta_r"]
        """)
    result = run(load_wiring(path), tmp_path / "out", say=lambda _: None)
    data = pd.read_csv(result.csv).set_index("time")
    assert data.loc[0.2, "c.psi_d"] == 0.2 and data.loc[0.4, "c.psi_d"] == -0.2
    # a heading error of 0.2 rad saturates the rudder (0.349 rad); the sign follows the command
    assert data.loc[0.0, "c.delta_r"] == 0.0
    assert data.loc[0.3, "c.delta_r"] == pytest.approx(-0.349, abs=1e-3)
    assert data.loc[0.5, "c.delta_r"] == pytest.approx(0.349, abs=1e-3)
