"""Our FMUs as a user gets them from `auv-cosim build`: standard-compliant and self-contained."""

from __future__ import annotations

import math

import zipfile
from pathlib import Path
from xml.etree import ElementTree

import pandas as pd
import pytest
from fmpy.validation import validate_fmu

from auv_cosim.components.fmi.units import UNITS
from auv_cosim.orchestrator import load_wiring, run
from tests.support import ROOT, run_cli, write_wiring

IDENTIFIERS = ("AuvGuidance", "AuvPlant")


def description(fmu: Path) -> ElementTree.Element:
    with zipfile.ZipFile(fmu) as zf:
        return ElementTree.fromstring(zf.read("modelDescription.xml"))


@pytest.mark.parametrize("identifier", IDENTIFIERS)
def test_built_fmu_validates_with_zero_problems(built_fmus, identifier):
    assert validate_fmu(str(built_fmus / f"{identifier}.fmu")) == []


@pytest.mark.parametrize("identifier", IDENTIFIERS)
def test_units_variability_and_default_experiment(built_fmus, identifier):
    root = description(built_fmus / f"{identifier}.fmu")
    defined = {u.get("name") for u in root.find("UnitDefinitions")}
    assert defined <= set(UNITS)
    for variable in root.find("ModelVariables"):
        real = variable.find("Real")
        if real is not None:
            assert real.get("unit") in defined, variable.get("name")
        else:
            assert variable.get("variability") in ("fixed", "discrete"), variable.get("name")
    assert float(root.find("DefaultExperiment").get("stepSize")) > 0


def test_model_identifiers_and_slave_modules_are_unique(built_fmus):
    modules = {}
    for identifier in IDENTIFIERS:
        with zipfile.ZipFile(built_fmus / f"{identifier}.fmu") as zf:
            module = zf.read("resources/slavemodule.txt").decode().strip()
            assert f"binaries/linux64/{identifier}.so" in zf.namelist()
        assert module.startswith(identifier.lower() + "_")
        modules[identifier] = module
    assert len(set(modules.values())) == len(modules)
    assert description(built_fmus / "AuvPlant.fmu").find("CoSimulation").get("modelIdentifier") == "AuvPlant"


def test_building_twice_gives_identical_model_descriptions(built_fmus, tmp_path):
    done = run_cli("build", "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    for identifier in IDENTIFIERS:
        with zipfile.ZipFile(built_fmus / f"{identifier}.fmu") as a, zipfile.ZipFile(tmp_path / f"{identifier}.fmu") as b:
            assert a.read("modelDescription.xml") == b.read("modelDescription.xml")


def test_plant_instances_keep_their_own_state_over_many_instantiations(built_fmus, tmp_path):
    """Two plants in one system, run 25 times in one process: pythonfmu 0.7.0 would free the
    slave module's dict after a few instantiations without the fix in components/fmi/slave.py."""
    text = f"""
        [experiment]
        stop = 1.0
        step = 0.05
        [components.a]
        fmu = "{built_fmus / 'AuvPlant.fmu'}"
        parameters = {{ x0 = 10.0, n = 1034.5 }}
        [components.b]
        fmu = "{built_fmus / 'AuvPlant.fmu'}"
        parameters = {{ x0 = -10.0, u0 = 0.5 }}
        [output]
        log = ["a.x", "b.x", "a.u", "b.u"]
        """
    wiring = load_wiring(write_wiring(tmp_path / "two.toml", text))
    for i in range(25):
        result = run(wiring, tmp_path / f"out{i}", say=lambda _: None)
        assert result.status == "completed", result.message
    last = pd.read_csv(result.csv).iloc[-1]
    assert last["a.x"] == pytest.approx(10.0 + 1.3, abs=0.01)  # held speed at the balancing shaft speed
    assert last["b.u"] < 0.5 and last["b.x"] < -9.5  # no thrust: decelerating from 0.5 m/s


SHIPPED = ROOT / "examples" / "validation"


@pytest.mark.parametrize("model, case", sorted((m.name, c.name) for m in SHIPPED.iterdir() for c in m.iterdir()))
def test_our_fmus_reproduce_the_shipped_cross_check_references(built_fmus, tmp_path, model, case):
    from auv_cosim.orchestrator.validation.validate import validate

    folder = SHIPPED / model / case
    report = validate(built_fmus / f"{model}.fmu", folder / f"{model}_in.csv", folder / f"{model}_ref.csv",
                      folder / f"{model}_ref.opt", tmp_path)
    assert report.passed
    assert max(c.max_error for c in report.checks) < 1e-9  # the same core: agreement to round-off


def test_shipped_references_are_current(tmp_path):
    from auv_cosim.components.crosscheck import write_all

    write_all(tmp_path)
    fresh = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*") if p.is_file())
    assert fresh == sorted(p.relative_to(SHIPPED) for p in SHIPPED.rglob("*") if p.is_file())
    for file in fresh:
        assert _same_numbers((tmp_path / file).read_text(), (SHIPPED / file).read_text()), \
            f"{file}: regenerate with python -m auv_cosim.components.crosscheck examples/validation"


def _same_numbers(fresh: str, shipped: str) -> bool:
    """The same text, but for numbers that differ in their last bits: the references were written on
    another CPU, whose libm may round a last bit otherwise (a last digit of AuvController's depth step)."""
    a, b = fresh.splitlines(), shipped.splitlines()
    if len(a) != len(b):
        return False
    for line_a, line_b in zip(a, b):
        cells_a, cells_b = line_a.split(","), line_b.split(",")
        if len(cells_a) != len(cells_b):
            return False
        for x, y in zip(cells_a, cells_b):
            if x == y:
                continue
            try:
                if not math.isclose(float(x), float(y), rel_tol=1e-12, abs_tol=1e-15):
                    return False
            except ValueError:
                return False
    return True


_FMPY_REFERENCE = """
import sys
from fmpy import simulate_fmu
from fmpy.util import read_csv, read_ref_opt_file, write_csv
fmu, inputs, opt, reference, out = sys.argv[1:]
o = read_ref_opt_file(opt)
result = simulate_fmu(fmu, start_time=o["StartTime"], stop_time=o["StopTime"], output_interval=o["StepSize"],
                      input=read_csv(inputs), output=list(read_csv(reference).dtype.names[1:]))
write_csv(out, result)
"""


def test_the_controller_against_a_reference_made_by_fmpy_shows_the_one_step_lag(built_fmus, tmp_path):
    """fmpy's simulate_fmu reads the commands right after each step: reproduced by the delayed exchange
    to round-off; under the default the band hides the lag (measured: 0.0026 rad in delta_r, 1.6 rpm in n)."""
    import subprocess
    import sys

    from auv_cosim.orchestrator.validation.validate import validate

    case = SHIPPED / "AuvController" / "heading_step"
    files = [case / f"AuvController{s}" for s in ("_in.csv", "_ref.opt", "_ref.csv")]
    fmu, reference = built_fmus / "AuvController.fmu", tmp_path / "fmpy_ref.csv"
    subprocess.run([sys.executable, "-c", _FMPY_REFERENCE, str(fmu), *map(str, files), str(reference)], check=True,
                   capture_output=True)
    delayed = validate(fmu, files[0], reference, files[1], exchange="delayed")
    assert delayed.passed and max(c.max_error for c in delayed.checks) < 1e-9
    default = {c.name: c for c in validate(fmu, files[0], reference, files[1]).checks}
    assert all(c.passed for c in default.values())
    assert default["delta_r"].max_error > 1e-3 and default["n"].max_error > 1.0
