"""`validate`: how one FMU is driven by an input table, and what a bad table is told."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from auv_cosim.orchestrator.errors import UserError
from auv_cosim.orchestrator.validation.validate import format_report, input_at, validate
from tests.support import build_c_gain, build_c_stair, build_c_types, run_cli


def test_inputs_interpolate_hold_and_take_the_later_row_at_a_repeated_time():
    times = np.array([0.0, 1.0, 1.0, 2.0])
    values = np.array([0.0, 1.0, 5.0, 7.0])
    assert input_at(times, values, 0.25, held=False) == 0.25
    assert input_at(times, values, 0.25, held=True) == 0.0
    assert input_at(times, values, 1.0, held=False) == 5.0  # a step at t = 1: the new value from t = 1 on
    assert input_at(times, values, 1.5, held=False) == 6.0
    assert input_at(times, values, 3.0, held=False) == 7.0  # past the table: its last row


def write_tables(folder: Path, inputs: str, reference: str) -> tuple[Path, Path]:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "in.csv").write_text(inputs)
    (folder / "ref.csv").write_text(reference)
    return folder / "in.csv", folder / "ref.csv"


def ramp(slope: float = 1.0) -> tuple[str, str]:
    """u = t and a reference y = slope * t over 1 s at 0.1 s."""
    rows = [k * 0.1 for k in range(11)]
    return ('"time","u"\n' + "".join(f"{t!r},{t!r}\n" for t in rows),
            '"time","y"\n' + "".join(f"{t!r},{slope * t!r}\n" for t in rows))


def test_a_feedthrough_output_is_read_with_the_input_of_the_same_time(test_fmus, tmp_path):
    """y = k u with k = 1 on a ramp u = t: y(t_k) = t_k exactly, not the input of t_k-1."""
    inputs, reference = write_tables(tmp_path, *ramp())
    report = validate(test_fmus["auvcosim_test_gain"], inputs, reference)
    assert report.passed and report.checks[0].max_error == 0.0


def test_a_signal_outside_the_band_fails_and_is_plotted(test_fmus, tmp_path):
    inputs, reference = write_tables(tmp_path, *ramp(slope=2.0))
    report = validate(test_fmus["auvcosim_test_gain"], inputs, reference, plot_dir=tmp_path / "plots")
    assert not report.passed and report.checks[0].outliers > 0 and report.checks[0].max_error == pytest.approx(1.0)
    assert [p.name for p in report.plots] == ["TestGain_y.png"]


@pytest.mark.parametrize("inputs, reference, message", [
    ('"time","uu"\n0.0,0.0\n1.0,1.0\n', '"time","y"\n0.0,0.0\n1.0,1.0\n', "column 'uu' is not an input of"),
    ('"time","u"\n0.0,0.0\n1.0,1.0\n', '"time","yy"\n0.0,0.0\n1.0,1.0\n', "has no variable 'yy'"),
    ('"t","u"\n0.0,0.0\n1.0,1.0\n', '"time","y"\n0.0,0.0\n1.0,1.0\n', 'the first column must be "time"'),
    ('"time","u"\n1.0,0.0\n0.0,1.0\n', '"time","y"\n0.0,0.0\n1.0,1.0\n', "non-decreasing time"),
])
def test_bad_tables_are_named_with_what_is_wrong(test_fmus, tmp_path, inputs, reference, message):
    files = write_tables(tmp_path, inputs, reference)
    with pytest.raises(UserError, match=message):
        validate(test_fmus["auvcosim_test_gain"], *files)


@pytest.fixture(scope="module")
def c_fmus(tmp_path_factory) -> dict[str, Path]:
    out = tmp_path_factory.mktemp("c_fmus")
    return {"types": build_c_types(out, sampled=False), "stair": build_c_stair(out, stop_at=9.5),
            "gain": build_c_gain(out, sampled=False)}


# Every type in one table, as other tools write them: Booleans as true/False/0.0/1, the Enumeration
# Mode (Off 1, Slow 5, Fast 10) by name and by value, a String with a comma, a step at t = 0.5.
TYPES_IN = ('"time","r_in","i_in","b_in","s_in","e_in"\n0,0,0,true,a,Off\n0.5,1,3,False,"b,c",5\n'
            '0.5,2,4,0.0,d,Fast\n1,3,4,1,d,10\n')
# types.c: r_out = 2 r_in, i_out = i_in + 1, b_out = !b_in, s_out = ">" + s_in, e_out = max(e_in, Off)
TYPES_REF = ('"time","r_out","i_out","b_out","s_out","e_out"\n0,0,1,false,>a,Off\n0.5,4,5,1,>d,Fast\n'
             '1,6,5,0,>d,10\n')


def test_every_fmi_type_is_driven_and_compared(c_fmus, tmp_path):
    inputs, reference = write_tables(tmp_path, TYPES_IN, TYPES_REF)
    report = validate(c_fmus["types"], inputs, reference, plot_dir=tmp_path)
    assert report.passed, format_report(report, reference)
    assert [(c.name, c.type, c.max_error) for c in report.checks] == [
        ("r_out", "Real", 0.0), ("i_out", "Integer", 0.0), ("b_out", "Boolean", 0.0), ("s_out", "String", None),
        ("e_out", "Enumeration", 0.0)]
    columns = report.result.columns
    assert list(report.result.time) == [0.0, 0.5, 1.0] and list(columns["s_out"]) == [">a", ">d", ">d"]


def test_a_non_real_signal_must_match_exactly(c_fmus, tmp_path):
    """An Integer off by one at one sample fails, though a band of 10 % of its range would hide it."""
    wrong = TYPES_REF.replace("1,6,5,0,>d,10", "1,6,6,0,>d,10")
    report = validate(c_fmus["types"], *write_tables(tmp_path, TYPES_IN, wrong))
    failed = [c for c in report.checks if not c.passed]
    assert [(c.name, c.outliers, c.max_error) for c in failed] == [("i_out", 1, 1.0)]
    assert failed[0].first_difference == "first at t=1 s: 5, reference 6"
    enum = validate(c_fmus["types"], *write_tables(tmp_path, TYPES_IN, TYPES_REF.replace(">d,Fast", ">d,Slow")))
    assert [c.first_difference for c in enum.checks if not c.passed] == ["first at t=0.5 s: Fast (10), reference Slow (5)"]


@pytest.mark.parametrize("cell, message", [
    ("maybe", "row 2, column 'b_in': 'maybe' is not a Boolean (true/false, 1/0 or 1.0/0.0)"),
    ("0.5", "row 2, column 'b_in': '0.5' is not a Boolean"),
])
def test_a_bad_boolean_cell_is_named(c_fmus, tmp_path, cell, message):
    files = write_tables(tmp_path, TYPES_IN.replace("0,0,0,true,a,Off", f"0,0,0,{cell},a,Off"), TYPES_REF)
    with pytest.raises(UserError, match=re.escape(message)):
        validate(c_fmus["types"], *files)


def test_an_enumeration_cell_is_an_item_name_or_value(c_fmus, tmp_path):
    files = write_tables(tmp_path, TYPES_IN.replace("d,Fast", "d,Medium"), TYPES_REF)
    with pytest.raises(UserError, match=re.escape("row 4, column 'e_in': 'Medium' is not an item of Mode: "
                                                  "Off (1), Slow (5), Fast (10)")):
        validate(c_fmus["types"], *files)


def test_without_an_input_table_the_inputs_keep_their_start_values(c_fmus, tmp_path):
    reference = write_tables(tmp_path, "", '"time","r_out","i_out","b_out","s_out","e_out"\n0,0,1,1,>,1\n1,0,1,1,>,1\n')[1]
    report = validate(c_fmus["types"], None, reference)
    assert report.passed, format_report(report, reference)


def test_a_one_row_input_table_holds_its_inputs(c_fmus, tmp_path):
    inputs, reference = write_tables(tmp_path, '"time","r_in","s_in"\n0.0,1.5,x\n',
                                     '"time","r_out","s_out"\n0,3,>x\n0.5,3,>x\n1,3,>x\n')
    report = validate(c_fmus["types"], inputs, reference)
    assert report.passed and list(report.result.time) == [0.0, 0.5, 1.0]  # the reference's grid


def test_an_fmu_that_asks_to_terminate_is_validated_up_to_its_last_successful_time(c_fmus, tmp_path):
    """The staircase stops at t = 9.5 s of 12 (discard, terminate): the steps up to there are compared."""
    reference = tmp_path / "Stair_ref.csv"
    reference.write_text('"time","counter"\n' + "".join(f"{k},{k}\n{k + 1},{k}\n" for k in range(12)))
    report = validate(c_fmus["stair"], None, reference)
    assert report.passed and report.stopped.time == 9.5 and report.result.time[-1] == 9.5
    assert report.result.columns["counter"][-1] == 9
    lines = format_report(report, reference)
    assert lines[1] == "  stopped at t=9.5 s: the FMU asked to terminate; compared up to there"
    done = run_cli("validate", str(c_fmus["stair"]), "--reference", str(reference))
    assert done.returncode == 0 and "stopped at t=9.5 s" in done.stdout, done.stdout + done.stderr


def fmpy_reference(fmu: Path, inputs: Path, out: Path, outputs: list[str]) -> Path:
    """The reference fmpy makes: simulate_fmu with the input table, written by write_csv."""
    from fmpy import simulate_fmu
    from fmpy.util import read_csv, write_csv

    result = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.05, input=read_csv(str(inputs)), output=outputs)
    write_csv(str(out), result)
    return out


def test_a_reference_made_by_fmpy_passes_with_the_delayed_exchange(c_fmus, tmp_path):
    """y = u through a feedthrough C gain, u = sin(2 pi t): fmpy reads y(t_k+1) before it sets
    u(t_k+1), so its reference lags a step; the default convention fails it and says which one passes."""
    inputs = tmp_path / "in.csv"
    inputs.write_text('"time","u"\n' + "".join(f"{k * 0.05!r},{math.sin(2 * math.pi * k * 0.05)!r}\n" for k in range(21)))
    reference = fmpy_reference(c_fmus["gain"], inputs, tmp_path / "ref.csv", ["y"])
    default = validate(c_fmus["gain"], inputs, reference)
    assert not default.passed and default.other_exchange_passes
    assert default.checks[0].outliers == 7 and default.checks[0].max_error == pytest.approx(0.309, abs=1e-3)
    assert format_report(default, reference)[-1] == (
        "note: with --exchange delayed every signal passes: the reference reads outputs right after each step "
        "(fmpy's simulate_fmu, FMUComplianceChecker)")
    delayed = validate(c_fmus["gain"], inputs, reference, exchange="delayed")
    assert delayed.passed and delayed.checks[0].max_error == 0.0


def test_validate_json_reports_each_signal_for_scripts(built_fmus):
    import json

    from tests.support import ROOT, run_cli

    case = ROOT / "examples" / "validation" / "AuvController" / "heading_step"
    done = run_cli("validate", str(built_fmus / "AuvController.fmu"), "--input", str(case / "AuvController_in.csv"),
                   "--reference", str(case / "AuvController_ref.csv"), "--json")
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert report["passed"] is True and report["exchange"] == "consistent"
    assert [(s["name"], s["passed"]) for s in report["signals"]] == [("delta_r", True), ("delta_s", True), ("n", True)]
    # the reference was written on another CPU: its libm may round the last bit otherwise (5.6e-16 seen)
    assert all(s["max_error"] < 1e-12 for s in report["signals"])


def test_a_step_size_of_zero_takes_fmpys_output_interval(c_fmus, tmp_path):
    """StepSize 0 means "a variable step solver" (the rules): a co-simulation needs a step, fmpy's choice."""
    inputs, reference = write_tables(tmp_path, *ramp())
    (tmp_path / "ref.opt").write_text("StartTime,0.0\nStopTime,1.0\nStepSize,0.0\nRelTol,1e-6\n")
    report = validate(c_fmus["gain"], inputs, reference, tmp_path / "ref.opt")
    assert report.passed and report.experiment["StepSize"] == 0.002 and len(report.result.time) == 501
