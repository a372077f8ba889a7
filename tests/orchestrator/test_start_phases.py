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
