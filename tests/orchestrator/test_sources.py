"""Signal sources: a CSV time series or constants as outputs, connected and checked like any FMU's."""

from __future__ import annotations

import pandas as pd
import pytest

from auv_cosim.orchestrator import load_wiring, prepare, run
from auv_cosim.orchestrator.errors import WiringError
from auv_cosim.orchestrator.ssp import export_ssp
from tests.support import ROOT, build_c_gain, with_fmus, write_wiring


@pytest.fixture(scope="module")
def gain(tmp_path_factory):
    return build_c_gain(tmp_path_factory.mktemp("sources"), sampled=False, unit="rad")


def system(tmp_path, gain, source: str, csv: str = "time,angle [rad]\n0,0\n1,1\n2,4\n", stop: float = 3.0):
    (tmp_path / "signal.csv").write_text(csv)
    return write_wiring(tmp_path / "w.toml", f"""
        connections = ["sig.angle -> g.u"]
        [experiment]
        stop = {stop}
        step = 0.25
        [components.g]
        fmu = "{gain}"
        [sources.sig]
        {source}
        """)


def run_of(path, tmp_path):
    result = run(load_wiring(path), tmp_path / "out", say=lambda _: None)
    return result, pd.read_csv(result.csv).set_index("time")


def test_linear_interpolation_between_samples_and_hold_after_the_last(gain, tmp_path):
    result, data = run_of(system(tmp_path, gain, 'csv = "signal.csv"'), tmp_path)
    assert result.status == "completed"
    assert data.loc[[0.0, 0.5, 1.0, 1.5, 2.0, 3.0], "g.y"].tolist() == [0.0, 0.5, 1.0, 2.5, 4.0, 4.0]
    assert data["sig.angle"].equals(data["g.y"])  # the source is logged like any output


def test_hold_interpolation_and_a_jump_by_repeated_time(gain, tmp_path):
    csv = "time,angle [rad]\n0,0\n1,1\n1,3\n2,4\n"
    _, data = run_of(system(tmp_path, gain, 'csv = "signal.csv"\ninterpolation = "hold"', csv), tmp_path)
    assert data.loc[[0.75, 1.0, 1.75, 2.0], "g.y"].tolist() == [0.0, 3.0, 3.0, 4.0]


def test_extrapolation_error_ends_the_run_at_the_first_time_beyond_the_data(gain, tmp_path):
    result, data = run_of(system(tmp_path, gain, 'csv = "signal.csv"\nextrapolation = "error"'), tmp_path)
    assert result.status == "failed"
    assert result.message == ('sig: t=2.25 s lies outside signal.csv (0 to 2 s); set extrapolation = "hold" to '
                              'hold its first and last values')
    assert data.index[-1] == 2.0  # every completed point is kept


def test_constants_and_units_from_a_table(gain, tmp_path):
    _, data = run_of(system(tmp_path, gain, 'constant = { angle = 0.25 }\nunits = { angle = "rad" }'), tmp_path)
    assert set(data["g.y"]) == {0.25}


def test_a_source_is_checked_like_an_fmu(gain, tmp_path):
    deg = system(tmp_path, gain, 'csv = "signal.csv"', "time,angle [deg]\n0,0\n")
    with pytest.raises(WiringError, match=r"unit mismatch: sig.angle is \[deg\], g.u is \[rad\]"):
        prepare(load_wiring(deg))
    bad = system(tmp_path, gain, 'csv = "signal.csv"', "time,angle [rad]\n0,0\n1,fast\n")
    with pytest.raises(WiringError) as caught:
        prepare(load_wiring(bad))
    assert str(caught.value) == f"{tmp_path / 'signal.csv'}: line 3: angle: 'fast' is not a finite number"
    typo = system(tmp_path, gain, 'csv = "signal.csv"').read_text().replace("sig.angle", "sig.angel")
    with pytest.raises(WiringError, match=r"sig \(signal.csv\) has no variable 'angel' \(did you mean 'angle'\?\)"):
        prepare(load_wiring(write_wiring(tmp_path / "typo.toml", typo)))
    both = system(tmp_path, gain, 'csv = "signal.csv"\nconstant = { angle = 1.0 }')
    with pytest.raises(WiringError, match=r"sources.sig: give either csv"):
        load_wiring(both)


def test_booleans_and_integers_by_the_types_table(gain, tmp_path):
    (tmp_path / "flags.csv").write_text("time,on,mode\n0,false,1\n1,true,2\n")
    path = write_wiring(tmp_path / "w.toml", f"""
        connections = []
        [experiment]
        stop = 2.0
        step = 0.5
        [components.g]
        fmu = "{gain}"
        [sources.s]
        csv = "flags.csv"
        types = {{ on = "Boolean", mode = "Integer" }}
        """)
    system = prepare(load_wiring(path))
    assert (system.infos["s"].variables["on"].type, system.infos["s"].variables["mode"].type) == ("Boolean", "Integer")
    _, data = run_of(path, tmp_path)
    assert data["s.mode"].tolist() == [1, 1, 2, 2, 2]  # held between samples, never interpolated
    assert data["s.on"].tolist() == [0, 0, 1, 1, 1]  # as the CSV writes every Boolean


def test_the_ssp_export_refuses_a_source_in_one_line(gain, tmp_path):
    with pytest.raises(WiringError) as caught:
        export_ssp(load_wiring(system(tmp_path, gain, 'csv = "signal.csv"')), tmp_path / "x.ssp")
    assert str(caught.value).endswith("sources.sig: SSP 1.0 has no element for a signal source (give the signals as "
                                      "parameters or an FMU of their own for the export)")


def test_the_currents_example_drives_the_plant_with_the_measured_profile(built_fmus, tmp_path):
    wiring = with_fmus(load_wiring(ROOT / "examples" / "currents.toml"), built_fmus)
    from dataclasses import replace

    wiring = replace(wiring, experiment=replace(wiring.experiment, stop=180.0), output=replace(wiring.output, plots=False))
    result = run(wiring, tmp_path / "out", say=lambda _: None)
    data = pd.read_csv(result.csv).set_index("time")
    assert data.loc[60.0, "current.current_east"] == pytest.approx(0.1)  # halfway between 0 (0 s) and 0.2 (120 s)
    assert data.loc[180.0, "current.current_north"] == pytest.approx(0.075)
    assert result.status == "completed"


def test_each_connection_of_a_run_into_one_input_buffer_keeps_its_own_gain_and_offset(built_fmus, tmp_path):
    """The plant's three Real inputs from one source, in consecutive slots: the master copies a run of
    plain connections at once and applies a gain or offset to its own connection only."""
    path = write_wiring(tmp_path / "w.toml", f"""
        connections = [
          {{ from = "sig.a", to = "plant.delta_r", gain = 2.0 }},
          {{ from = "sig.b", to = "plant.delta_s" }},
          {{ from = "sig.c", to = "plant.n", gain = 0.5, offset = 100.0 }},
        ]
        [experiment]
        stop = 0.2
        step = 0.1
        [components.plant]
        fmu = "{built_fmus / 'AuvPlant.fmu'}"
        [sources.sig]
        constant = {{ a = 0.125, b = -0.0625, c = 800.0 }}
        [output]
        log = ["plant.delta_r", "plant.delta_s", "plant.n", "sig.*"]
        plots = false
        """)
    _, data = run_of(path, tmp_path)
    assert data["plant.delta_r"].tolist() == [0.25] * 3
    assert data["plant.delta_s"].tolist() == [-0.0625] * 3
    assert data["plant.n"].tolist() == [500.0] * 3
