"""auv_cosim.simulate and sweep: what `run` and `sweep` do, as calls returning data."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path

import pandas as pd
import pytest

import auv_cosim
from auv_cosim.orchestrator.wiring import load_wiring
from tests.support import build_c_gain, build_c_stair, run_cli, write_wiring


def test_import_auv_cosim_loads_neither_fmpy_nor_numpy_nor_pandas():
    probe = "import sys, auv_cosim; auv_cosim.WiringError; print(sorted(m for m in ('fmpy', 'numpy', 'pandas') if m in sys.modules))"
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"
    assert {"simulate", "sweep", "Result", "read_results", "WiringError", "SimulationError"} <= set(dir(auv_cosim))


def test_a_run_as_a_dataframe_indexed_by_time_with_units_and_the_sidecar(docking, tmp_path):
    result = auv_cosim.simulate(docking, stop=5.0, output=tmp_path / "out")
    assert (result.status, result.reason, result.ok) == ("completed", "", True)
    df = result.df
    assert df.index.name == "time" and df.index[0] == 0.0 and df.index[-1] == 5.0
    assert len(df) == 101  # t0 + k*h, h = 0.05 s
    assert result.units["plant.u"] == "m/s" and result.units["plant.psi"] == "rad"
    assert df.attrs["units"] is result.units
    assert set(result.meta) >= {"columns", "fmus", "wiring", "versions"}
    assert result.meta["columns"]["plant.u"]["unit"] == "m/s"
    pd.testing.assert_frame_equal(df, pd.read_csv(tmp_path / "out" / "results.csv", index_col="time"),
                                  check_like=False)
    assert result.results == tmp_path / "out" / "results.csv" and result.metadata.is_file()


def test_a_path_a_dict_and_a_wiring_give_the_same_run(docking, tmp_path):
    by_path = auv_cosim.simulate(docking, stop=2.0, output=tmp_path / "path").df
    as_dict = tomllib.loads(docking.read_text())
    by_dict = auv_cosim.simulate(as_dict, stop=2.0, output=tmp_path / "dict", base=docking.parent).df
    by_wiring = auv_cosim.simulate(load_wiring(docking), stop=2.0, output=tmp_path / "wiring").df
    pd.testing.assert_frame_equal(by_path, by_dict)
    pd.testing.assert_frame_equal(by_path, by_wiring)


def test_set_changes_a_start_value_as_the_command_line_does(docking, tmp_path):
    slow = auv_cosim.simulate(docking, stop=1.0, set={"plant.u0": 0.5}, output=tmp_path / "slow").df
    assert slow["plant.u"].iloc[0] == 0.5


def test_errors_are_the_typed_exceptions_whose_line_the_command_line_prints(docking, tmp_path):
    with pytest.raises(auv_cosim.WiringError) as caught:
        auv_cosim.simulate(docking, set={"plnat.u0": 1}, output=tmp_path / "out")
    done = run_cli("run", str(docking), "--set", "plnat.u0=1", "-o", str(tmp_path / "cli"))
    assert done.returncode == 2
    assert done.stderr == f"auv-cosim: error: {caught.value}\n"
    assert "did you mean 'plant'?" in str(caught.value)
    with pytest.raises(auv_cosim.WiringError, match=r"nowhere\.toml: no such wiring file"):
        auv_cosim.simulate(tmp_path / "nowhere.toml")
    with pytest.raises(auv_cosim.WiringError, match=r"^wiring dict: experiment\.stop: missing"):
        auv_cosim.simulate({"experiment": {"step": 0.1}, "components": {}})
    with pytest.raises(auv_cosim.UserError, match="a wiring is a path, a dict or a Wiring, not int"):
        auv_cosim.simulate(3)


def test_a_stopped_run_says_why_and_a_failed_run_holds_its_steps(tmp_path):
    stair = build_c_stair(tmp_path, stop_at=0.55)
    stopped = auv_cosim.simulate(write_wiring(tmp_path / "stair.toml", f"""
        [experiment]
        stop = 2.0
        step = 0.1
        [components.s]
        fmu = "{stair.name}"
    """), output=tmp_path / "stopped")
    assert stopped.status == "stopped" and stopped.ok
    assert stopped.reason.startswith("s requested termination")
    assert stopped.df.index[-1] < 2.0
    gain = build_c_gain(tmp_path, sampled=False)
    failed = auv_cosim.simulate(write_wiring(tmp_path / "blowup.toml", f"""
        connections = ["one.x -> a.u", "a.y -> b.u"]
        [experiment]
        stop = 1.0
        step = 0.1
        [sources.one]
        constant = {{ x = 1.0 }}
        [components.a]
        fmu = "{gain.name}"
        parameters = {{ k = 1e200 }}
        [components.b]
        fmu = "{gain.name}"
        parameters = {{ k = 1e200 }}
    """), output=tmp_path / "failed", format="mat")
    assert (failed.status, failed.ok) == ("failed", False)
    assert "b.y is not finite at t=0 s" in failed.reason
    assert failed.results.suffix == ".csv"  # a failed run keeps its CSV journal, whatever the format
    assert list(failed.df.index) == [0.0]
    with pytest.raises(auv_cosim.SimulationError, match="b.y is not finite"):
        failed.raise_for_status()
