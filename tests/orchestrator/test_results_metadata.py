"""Results carry their units: the results.meta.json sidecar, display units, plots and clean time stamps."""

from __future__ import annotations

import hashlib
import json
import math
import random

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from auv_cosim.orchestrator import load_wiring, run  # noqa: E402
from auv_cosim.orchestrator.slaves.description import read_fmu  # noqa: E402
from auv_cosim.orchestrator.results.metadata import display_unit  # noqa: E402
from auv_cosim.orchestrator.results.observers import grid_text, grid_time  # noqa: E402
from auv_cosim.orchestrator.results.plots import draw_signal  # noqa: E402
from tests.support import build_c_gain, write_wiring  # noqa: E402


def test_sidecar_names_each_column_and_the_run_provenance(tmp_path):
    fmu = build_c_gain(tmp_path, sampled=True, unit="rad")
    wiring = write_wiring(tmp_path / "w.toml", f"""
        connections = ["a.y -> b.u"]
        [experiment]
        stop = 0.3
        step = 0.1
        [components.a]
        fmu = "{fmu}"
        [components.b]
        fmu = "{fmu}"
        [output]
        log = ["a.y", "b.u"]
        """)
    result = run(load_wiring(wiring), tmp_path / "out", say=lambda _: None)
    meta = json.loads((tmp_path / "out" / "results.meta.json").read_text())
    assert list(meta["columns"]) == ["time", "a.y", "b.u"]  # the CSV's header, in order
    assert pd.read_csv(result.csv).columns.tolist() == ["time", "a.y", "b.u"]
    assert meta["columns"]["time"]["unit"] == "s"
    assert meta["columns"]["a.y"] == {"unit": "rad", "display_unit": None, "type": "Real", "causality": "output",
                                      "description": ""}
    assert meta["columns"]["b.u"]["causality"] == "input"
    assert meta["fmus"]["a"]["sha256"] == hashlib.sha256(fmu.read_bytes()).hexdigest()
    assert meta["fmus"]["a"]["guid"] == read_fmu(fmu).guid
    assert meta["wiring"]["experiment"]["stop"] == 0.3
    assert meta["versions"]["auv-cosim"] and meta["versions"]["fmpy"] and meta["versions"]["pythonfmu"]
    assert meta["started"].endswith("+00:00") and isinstance(meta["command"], list)


def test_our_angles_declare_degrees_as_their_display_unit(built_fmus):
    info = read_fmu(built_fmus / "AuvPlant.fmu")
    shown = display_unit(info, info.variables["psi"])
    assert shown.name == "deg" and math.isclose(shown.factor, 180 / math.pi) and shown.offset == 0.0
    assert display_unit(info, info.variables["r"]).name == "deg/s"
    assert display_unit(info, info.variables["x"]) is None  # metres are shown as metres


def test_plots_label_units_show_display_units_and_draw_discrete_signals_as_steps():
    time = pd.Series([0.0, 0.1, 0.2])
    fig, (real, integer, boolean, constant) = plt.subplots(4)
    draw_signal(real, time, pd.Series([0.0, math.pi / 2, math.pi]), "psi",
                {"type": "Real", "unit": "rad", "display_unit": {"name": "deg", "factor": 180 / math.pi, "offset": 0}})
    draw_signal(integer, time, pd.Series([0, 1, 1]), "phase", {"type": "Integer"})
    draw_signal(boolean, time, pd.Series([False, False, True]), "done", {"type": "Boolean"})
    draw_signal(constant, time, pd.Series([0, 0, 0]), "plan_status", {"type": "Integer"})
    assert real.get_ylabel() == "psi [deg]"
    assert [round(y, 9) for y in real.lines[0].get_ydata()] == [0.0, 90.0, 180.0]
    assert integer.get_ylabel() == "phase" and integer.lines[0].get_drawstyle() == "steps-post"
    assert all(tick == int(tick) for tick in integer.get_yticks())
    assert all(tick == int(tick) for tick in constant.get_yticks())  # one integer in view: not 0.1 steps
    assert [t.get_text() for t in boolean.get_yticklabels()] == ["false", "true"]
    plt.close(fig)


def test_time_stamps_are_written_as_on_the_step_grid():
    assert repr(grid_time(0.0 + 3 * 0.05)) == "0.15"
    assert repr(grid_time(0.0)) == "0.0"
    assert grid_time(712.4500000000001) == 712.45
    assert grid_time(1 / 3) == float("%.15g" % (1 / 3))  # no more digits than a double carries


def test_the_csv_writes_a_time_as_repr_of_its_grid_time_in_one_formatting():
    rng = random.Random(16)
    steps = [0.05, 0.1, 1e-3, 1e-5, 0.3, 1 / 3, 7.0, 1e14 / 3]
    grid = [t0 + k * h for h in steps for t0 in (0.0, -2.5, 1e3) for k in range(0, 3000, 7)]
    edges = [0.0, -0.0, 5.0, 1e-4, 9.99999999999999e-05, 1e14, 999999999999999.9, 1e15, 1e16 - 2, 1e16, 1e17,
             123456789012345.6, -1e-300, 5e-324, 1.7976931348623157e308, math.inf, -math.inf, math.nan]
    spread = [rng.uniform(-1, 1) * 10.0 ** rng.randint(-20, 20) for _ in range(20000)]
    for t in grid + edges + spread:
        assert grid_text(t) == repr(grid_time(t)), t
