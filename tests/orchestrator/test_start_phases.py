"""Start values are set in the phase the FMI 2.0 state machine allows (section 4.2.4): a parameter
(initial = "exact") and an input in initialization mode, as docs/wiring.md says and as libcosim
does. tests/fmus/c/init_only.c, like a 20-sim FMU, takes its parameter only there."""

from __future__ import annotations

import pandas as pd
import pytest

from auv_cosim.orchestrator import load_wiring, run
from tests.support import C_SOURCES, compile_c_fmu, write_wiring

_DESCRIPTION = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{{3f1d2c6a-7e54-4b1a-9c0d-5a6b7c8d9e{n}}}"
    generationTool="gcc (auv-cosim tests)">
  <CoSimulation modelIdentifier="{id}" canHandleVariableCommunicationStepSize="{variable}"/>
  <ModelVariables>
    <ScalarVariable name="p" valueReference="0" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="discrete" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="h_min" valueReference="2" causality="output" variability="discrete" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies=""/><Unknown index="3" dependencies=""/></Outputs>
    <InitialUnknowns><Unknown index="2" dependencies="1"/><Unknown index="3" dependencies=""/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""


def build_init_only(out, variable_step: bool) -> object:
    """tests/fmus/c/init_only.c; canHandleVariableCommunicationStepSize as given."""
    identifier = "CInitOnly" if variable_step else "CFixedStep"
    description = _DESCRIPTION.format(id=identifier, n=f"{len(identifier):02d}",
                                      variable="true" if variable_step else "false")
    return compile_c_fmu(C_SOURCES / "init_only.c", identifier, description, out)


@pytest.fixture(scope="module")
def init_only(tmp_path_factory):
    return build_init_only(tmp_path_factory.mktemp("init_only"), variable_step=True)


def test_a_parameter_read_only_in_initialization_mode_takes_the_wirings_value(init_only, tmp_path):
    path = write_wiring(tmp_path / "w.toml", f"""
        [experiment]
        stop = 0.3
        step = 0.1
        [components.c]
        fmu = "{init_only}"
        parameters = {{ p = 69.0 }}
        """)
    result = run(load_wiring(path), tmp_path / "out", say=lambda _: None)
    assert result.status == "completed", result.message
    data = pd.read_csv(result.csv)
    assert data["c.y"].tolist() == [69.0] * 4  # set before fmi2EnterInitializationMode it would be 1.0


def test_the_fmus_own_start_value_without_a_wiring_value(init_only, tmp_path):
    path = write_wiring(tmp_path / "w.toml", f"""
        [experiment]
        stop = 0.3
        step = 0.1
        [components.c]
        fmu = "{init_only}"
        """)
    data = pd.read_csv(run(load_wiring(path), tmp_path / "out", say=lambda _: None).csv)
    assert data["c.y"].tolist() == [1.0] * 4


@pytest.fixture(scope="module")
def fixed_step(tmp_path_factory):
    return build_init_only(tmp_path_factory.mktemp("fixed_step"), variable_step=False)


def _fixed(tmp_path, fmu, stop: str, step: str = "0.3", multiple: int = 1):
    path = write_wiring(tmp_path / "w.toml", f"""
        [experiment]
        stop = {stop}
        step = {step}
        [components.c]
        fmu = "{fmu}"
        step_multiple = {multiple}
        """)
    said: list[str] = []
    return run(load_wiring(path), tmp_path / "out", say=said.append), said


def test_an_fmu_without_variable_steps_stops_at_its_last_full_step(fixed_step, tmp_path):
    """stop = 1, step = 0.3: fmpy stops at 0.9; a last step of 0.1 would be a shortened one."""
    result, said = _fixed(tmp_path, fixed_step, "1.0")
    assert result.status == "completed" and result.end_time == pytest.approx(0.9)
    data = pd.read_csv(result.csv)
    assert data["time"].tolist() == [0.0, 0.3, 0.6, 0.9]
    assert data["c.h_min"].iloc[-1] == 0.3
    assert said == ["warning: c cannot take a shortened step (canHandleVariableCommunicationStepSize = false): "
                    "the run stops at t=0.9 s, the last full step before experiment.stop = 1 s"]


def test_a_step_multiple_counts_as_the_fmus_step(fixed_step, tmp_path):
    """step_multiple = 2 of 0.3 s: the FMU steps 0.6 s, so of 1.5 s it runs 1.2 s."""
    result, said = _fixed(tmp_path, fixed_step, "1.5", multiple=2)
    assert result.end_time == pytest.approx(1.2) and pd.read_csv(result.csv)["c.h_min"].iloc[-1] == 0.6
    assert len(said) == 1


def test_a_stop_on_the_grid_runs_to_the_stop_without_a_word(fixed_step, tmp_path):
    result, said = _fixed(tmp_path, fixed_step, "0.9")
    assert result.end_time == 0.9 and said == []


def test_an_experiment_shorter_than_one_full_step_is_refused(fixed_step, tmp_path):
    from auv_cosim.orchestrator.errors import WiringError

    with pytest.raises(WiringError, match=r"experiment.stop: c cannot take a shortened step .* shorter than one "
                                          r"of its full steps \(0.6 s\)"):
        _fixed(tmp_path, fixed_step, "0.5", multiple=2)


def test_an_fmu_with_variable_steps_gets_the_shortened_last_step(init_only, tmp_path):
    result, said = _fixed(tmp_path, init_only, "1.0")
    assert result.end_time == 1.0 and said == []
    assert pd.read_csv(result.csv)["c.h_min"].iloc[-1] == pytest.approx(0.1)
