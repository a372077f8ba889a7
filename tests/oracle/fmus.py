"""The oracle's small C FMUs (tests/oracle/c): what each one is, and how to build it."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from tests.support import compile_c_fmu

C_SOURCES = Path(__file__).parent / "c"
MODE_ITEMS = {"Off": 1, "Slow": 5, "Fast": 10}  # the Enumeration of OTypes


@dataclass(frozen=True)
class Kind:
    """An FMU of ours: its ports by type and which outputs depend directly on which inputs."""
    identifier: str
    inputs: dict[str, str]  # name -> FMI type
    outputs: dict[str, str]
    feedthrough: dict[str, str]  # output -> the input it depends on directly
    parameters: tuple[str, ...] = ()


_REAL_BLOCK = dict(inputs={"u": "Real"}, outputs={"y": "Real"})
KINDS = {
    "gain": Kind("OGain", **_REAL_BLOCK, feedthrough={"y": "u"}, parameters=("k",)),
    "integrator": Kind("OIntegrator", **_REAL_BLOCK, feedthrough={}, parameters=("x0",)),
    "delay": Kind("ODelay", **_REAL_BLOCK, feedthrough={}, parameters=("x0",)),
    "ftstate": Kind("OFtState", **_REAL_BLOCK, feedthrough={"y": "u"}, parameters=("k", "x0")),
    "fixedgain": Kind("OFixedGain", **_REAL_BLOCK, feedthrough={"y": "u"}, parameters=("k",)),
    "types": Kind("OTypes", inputs={"r_in": "Real", "i_in": "Integer", "b_in": "Boolean", "s_in": "String",
                                    "e_in": "Enumeration"},
                  outputs={"r_out": "Real", "i_out": "Integer", "b_out": "Boolean", "s_out": "String",
                           "e_out": "Enumeration"},
                  feedthrough={"r_out": "r_in", "b_out": "b_in", "s_out": "s_in"}, parameters=("k", "label")),
}

_BLOCK_DESCRIPTION = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{{6a1f0c3e-0a7c-4d1b-9e2f-5c0d8b7a31{n:02d}}}"
    generationTool="gcc (auv-cosim oracle tests)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="{id}" canHandleVariableCommunicationStepSize="{variable}"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="x0" valueReference="3" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="{deps}"/></Outputs>
    <InitialUnknowns><Unknown index="2" dependencies="{initial}"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""

_TYPES_DESCRIPTION = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="OTypes" guid="{6a1f0c3e-0a7c-4d1b-9e2f-5c0d8b7a3199}"
    generationTool="gcc (auv-cosim oracle tests)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="OTypes" canHandleVariableCommunicationStepSize="true"/>
  <TypeDefinitions>
    <SimpleType name="Mode"><Enumeration>ITEMS</Enumeration></SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="r_in" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="i_in" valueReference="1" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="b_in" valueReference="2" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="s_in" valueReference="3" causality="input" variability="discrete"><String start=""/></ScalarVariable>
    <ScalarVariable name="e_in" valueReference="4" causality="input" variability="discrete"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
    <ScalarVariable name="r_out" valueReference="5" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="i_out" valueReference="6" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <ScalarVariable name="b_out" valueReference="7" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <ScalarVariable name="s_out" valueReference="8" causality="output" variability="discrete" initial="calculated"><String/></ScalarVariable>
    <ScalarVariable name="e_out" valueReference="9" causality="output" variability="discrete" initial="calculated"><Enumeration declaredType="Mode"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="10" causality="parameter" variability="fixed" initial="exact"><Real start="2"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="11" causality="parameter" variability="fixed" initial="exact"><String start="&gt;"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="12" causality="parameter" variability="fixed" initial="exact"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies="1"/><Unknown index="7" dependencies=""/><Unknown index="8" dependencies="3"/>
      <Unknown index="9" dependencies="4"/><Unknown index="10" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="6" dependencies="1 11"/><Unknown index="7" dependencies=""/><Unknown index="8" dependencies="3"/>
      <Unknown index="9" dependencies="4 12"/><Unknown index="10" dependencies="13"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
""".replace("ITEMS", "".join(f'<Item name="{name}" value="{value}"/>' for name, value in MODE_ITEMS.items()))

_BLOCK_DEFINES = {"gain": ("GAIN",), "integrator": ("INTEGRATOR",), "delay": ("DELAY",), "ftstate": ("FTSTATE",),
                  "fixedgain": ("GAIN", "FIXED_STEP")}


def build_all(out: Path) -> dict[str, Path]:
    """Every kind's FMU in out, by kind."""
    fmus = {}
    for n, (kind, defines) in enumerate(_BLOCK_DEFINES.items()):
        ft = bool(KINDS[kind].feedthrough)
        description = _BLOCK_DESCRIPTION.format(
            id=KINDS[kind].identifier, n=n, variable="false" if "FIXED_STEP" in defines else "true",
            deps="1" if ft else "", initial=("1 3" if ft else "") + ("" if kind == "gain" or kind == "fixedgain" else " 4"))
        fmus[kind] = compile_c_fmu(C_SOURCES / "blocks.c", KINDS[kind].identifier, description, out, defines)
    fmus["types"] = compile_c_fmu(C_SOURCES / "types5.c", "OTypes", _TYPES_DESCRIPTION, out)
    return fmus
