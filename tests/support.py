"""Helpers for the tests: build the small test FMUs and write wiring files."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path

# Imported before any FMU runs in this process: a pythonfmu FMU run first would otherwise make
# its own bundled copy (which has no binaries to build with) the process's pythonfmu.
from pythonfmu import FmuBuilder

ROOT = Path(__file__).resolve().parents[1]
FMPY_HEADERS = Path(__import__("fmpy").__file__).parent / "c-code"
C_SOURCES = ROOT / "tests" / "fmus" / "c"  # gain.c and the other C test FMUs
FMI2_COMMON = ROOT / "examples" / "c_controller"  # fmi2_common.h, shared by every C FMU of ours


def build_test_fmu(script: str, out: Path) -> Path:
    """Build tests/fmus/<script>.py (a CoreSlave) with the components package bundled."""
    return Path(FmuBuilder.build_FMU(ROOT / "tests" / "fmus" / f"{script}.py", dest=out,
                                     project_files=[ROOT / "components"]))


_C_MODEL_DESCRIPTION = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{{8c4e810f-3df3-4a00-8276-176fa3c9f0{n}}}"
    generationTool="gcc (auv-cosim tests)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="{id}" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions>{units}</UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0" unit="{unit}"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real unit="{unit}"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="2" causality="parameter" variability="fixed" initial="exact"><Real start="1" unit="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies="{deps}"/></Outputs>
    <InitialUnknowns><Unknown index="2" dependencies="1 3"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""


_BASE_UNITS = {"1": "<BaseUnit/>", "rad": '<BaseUnit rad="1"/>', "deg": '<BaseUnit rad="1" factor="0.017453292519943295"/>',
               "m": '<BaseUnit m="1"/>'}


def compile_c_fmu(source: Path, identifier: str, description: str, out: Path, defines: tuple[str, ...] = (),
                  platform: str = "linux64") -> Path:
    """Compile a C FMU with the system C compiler against fmpy's FMI headers and zip it with its
    modelDescription.xml into out/<identifier>.fmu (FMI 3.0 names the platform x86_64-linux)."""
    library = out / f"{identifier}.so"
    subprocess.run(["gcc", "-shared", "-fPIC", "-O2", "-Wall", "-Werror", *(f"-D{d}" for d in defines),
                    f"-I{FMPY_HEADERS}", f"-I{FMI2_COMMON}", str(source), "-o", str(library), "-lm"],
                   check=True, capture_output=True, text=True)
    fmu = out / f"{identifier}.fmu"
    with zipfile.ZipFile(fmu, "w") as zf:
        zf.writestr("modelDescription.xml", description)
        zf.write(library, f"binaries/{platform}/{identifier}.so")
    return fmu


def build_c_gain(out: Path, sampled: bool, unit: str = "1", identifier: str = "") -> Path:
    """tests/fmus/c/gain.c as an FMU whose u and y carry the given unit."""
    identifier = identifier or ("CSampledGain" if sampled else "CGain")
    units = f'<Unit name="1"/><Unit name="{unit}">{_BASE_UNITS[unit]}</Unit>' if unit != "1" else '<Unit name="1"/>'
    description = _C_MODEL_DESCRIPTION.format(id=identifier, n=f"{len(identifier):02d}", deps="" if sampled else "1",
                                              unit=unit, units=units)
    return compile_c_fmu(C_SOURCES / "gain.c", identifier, description, out, ("SAMPLED",) if sampled else ())


_C_TYPES_DESCRIPTION = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{{5d0c7f1e-9b61-4c38-a0de-7a31c2e4b1{n}}}"
    generationTool="gcc (auv-cosim tests)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="{id}" canHandleVariableCommunicationStepSize="true"/>
  <TypeDefinitions>
    <SimpleType name="Mode"><Enumeration>{items}</Enumeration></SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="r_in" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="i_in" valueReference="1" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="b_in" valueReference="2" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="s_in" valueReference="3" causality="input" variability="discrete"><String start=""/></ScalarVariable>
    <ScalarVariable name="e_in" valueReference="4" causality="input" variability="discrete"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
    <ScalarVariable name="r_out" valueReference="5" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="i_out" valueReference="6" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="b_out" valueReference="7" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <ScalarVariable name="s_out" valueReference="8" causality="output" variability="discrete"><String/></ScalarVariable>
    <ScalarVariable name="e_out" valueReference="9" causality="output" variability="discrete"><Enumeration declaredType="Mode"/></ScalarVariable>
    <ScalarVariable name="clock" valueReference="10" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="k" valueReference="11" causality="parameter" variability="fixed" initial="exact"><Real start="2"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="12" causality="parameter" variability="fixed" initial="exact"><String start="&gt;"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="13" causality="parameter" variability="fixed" initial="exact"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
    <ScalarVariable name="stop_at" valueReference="14" causality="parameter" variability="fixed" initial="exact"><Real start="1e300"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>{outputs}</Outputs>
  </ModelStructure>
</fmiModelDescription>
"""

MODE_ITEMS = (("Off", 1), ("Slow", 5), ("Fast", 10))  # the Enumeration Mode of tests/fmus/c/types.c


def build_c_types(out: Path, sampled: bool, identifier: str = "", items: tuple[tuple[str, int], ...] = MODE_ITEMS
                  ) -> Path:
    """tests/fmus/c/types.c: all five FMI 2.0 types, outputs without declared dependencies."""
    identifier = identifier or ("CSampledTypes" if sampled else "CTypes")
    description = _C_TYPES_DESCRIPTION.format(
        id=identifier, n=f"{len(identifier):02d}",
        items="".join(f'<Item name="{name}" value="{value}"/>' for name, value in items),
        outputs="".join(f'<Unknown index="{i}"/>' for i in range(6, 12)))
    return compile_c_fmu(C_SOURCES / "types.c", identifier, description, out, ("SAMPLED",) if sampled else ())


_C_STAIR_DESCRIPTION = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="{id}" guid="{{0b7e53a2-6c1d-4f0e-9d35-2f8a1c6e74{n}}}"
    generationTool="gcc (auv-cosim tests)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="{id}" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="12" stepSize="0.5"/>
  <ModelVariables>
    <ScalarVariable name="counter" valueReference="0" causality="output" variability="discrete" initial="exact"><Integer start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
</fmiModelDescription>
"""


def build_c_stair(out: Path, stop_at: float, identifier: str = "Stair", crash_at: float | None = None,
                  hang_at: float | None = None) -> Path:
    """tests/fmus/c/stair.c: an Integer staircase that asks to terminate at stop_at (aborts the
    process at crash_at, never returns from the step at hang_at)."""
    description = _C_STAIR_DESCRIPTION.format(id=identifier, n=f"{len(identifier):02d}")
    defines = (f"STOP_AT={stop_at!r}",) + tuple(f"{name}={value!r}" for name, value in
                                                 (("CRASH_AT", crash_at), ("HANG_AT", hang_at)) if value is not None)
    return compile_c_fmu(C_SOURCES / "stair.c", identifier, description, out, defines)


_FAULT_MODEL_DESCRIPTION = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CFault" guid="{8c4e810f-3df3-4a00-8276-176fa3c9f0fa}"
    generationTool="gcc (auv-cosim tests)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="CFault" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="fault" valueReference="2" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="at" valueReference="3" causality="parameter" variability="fixed" initial="exact"><Real start="-1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies=""/></Outputs>
  </ModelStructure>
</fmiModelDescription>
"""

FAULTS = {"segfault": 1, "abort": 2, "exit": 3, "hang": 4, "slow": 5}  # tests/fmus/c/fault.c


def build_c_fault(out: Path) -> Path:
    """tests/fmus/c/fault.c: y = t, and from t >= at on its doStep does one of FAULTS."""
    return compile_c_fmu(C_SOURCES / "fault.c", "CFault", _FAULT_MODEL_DESCRIPTION, out)


# Two sampled C gains (build_c_gain(..., sampled=True)) in a loop: a second of a system with no AUV in it.
GAIN_LOOP = """
    connections = ["a.y -> b.u", "b.y -> a.u"]
    [experiment]
    stop = 1.0
    step = 0.1
    [components.a]
    fmu = "CSampledGain.fmu"
    [components.b]
    fmu = "CSampledGain.fmu"
    [components.a.parameters]
    k = 0.5
"""


def write_wiring(path: Path, text: str) -> Path:
    path.write_text(textwrap.dedent(text))
    return path


def run_cli(*args: str, cwd: Path | None = None, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "auv_cosim.orchestrator", *args], capture_output=True, text=True,
                          cwd=cwd or ROOT, timeout=timeout)


def with_fmus(wiring, fmu_dir: Path):
    """The wiring with every component's FMU taken from fmu_dir (same file name)."""
    from dataclasses import replace

    components = {name: replace(c, fmu=fmu_dir / c.fmu.name) for name, c in wiring.components.items()}
    return replace(wiring, components=components)


_C_TYPES3_DESCRIPTION = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="{id}" instantiationToken="{{3e1a9f0c-52d4-4b7e-9c11-0a6f3b2d7e{n}}}"
    generationTool="gcc (auv-cosim tests)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="{id}" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions><Unit name="m"><BaseUnit m="1"/></Unit><Unit name="1"/></UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="Mode"><Item name="Off" value="1"/><Item name="Slow" value="5"/><Item name="Fast" value="10"/></EnumerationType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="u" valueReference="0" causality="input" variability="continuous" start="0" unit="m"/>
    <Float64 name="y" valueReference="1" causality="output" variability="continuous" unit="m"/>
    <Float64 name="k" valueReference="2" causality="parameter" variability="fixed" start="1" unit="1"/>
    <Float32 name="f32_in" valueReference="3" causality="input" variability="continuous" start="0"/>
    <Float32 name="f32_out" valueReference="4" causality="output" variability="continuous"/>
    <Int8 name="i8_in" valueReference="5" causality="input" variability="discrete" start="0"/>
    <Int8 name="i8_out" valueReference="6" causality="output" variability="discrete"/>
    <UInt16 name="u16_in" valueReference="7" causality="input" variability="discrete" start="0"/>
    <UInt16 name="u16_out" valueReference="8" causality="output" variability="discrete"/>
    <Int64 name="i64_in" valueReference="9" causality="input" variability="discrete" start="0"/>
    <Int64 name="i64_out" valueReference="10" causality="output" variability="discrete"/>
    <Boolean name="b_in" valueReference="11" causality="input" variability="discrete" start="false"/>
    <Boolean name="b_out" valueReference="12" causality="output" variability="discrete"/>
    <String name="s_in" valueReference="13" causality="input" variability="discrete"><Start value=""/></String>
    <String name="s_out" valueReference="14" causality="output" variability="discrete"/>
    <Enumeration name="e_in" valueReference="15" declaredType="Mode" causality="input" variability="discrete" start="1"/>
    <Enumeration name="e_out" valueReference="16" declaredType="Mode" causality="output" variability="discrete"/>
    <Float64 name="stop_at" valueReference="17" causality="parameter" variability="fixed" start="0"/>
    <Float64 name="time" valueReference="18" causality="independent" variability="continuous"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies="0"/>
    <Output valueReference="4" dependencies="3"/>
    <Output valueReference="6" dependencies="5"/>
    <Output valueReference="8" dependencies="7"/>
    <Output valueReference="10" dependencies="9"/>
    <Output valueReference="12" dependencies="11"/>
    <Output valueReference="14" dependencies="13"/>
    <Output valueReference="16" dependencies="15"/>
    {initial}
  </ModelStructure>
</fmiModelDescription>
"""


def build_c_types3(out: Path, identifier: str = "CTypes3") -> Path:
    """tests/fmus/c/types3.c: an FMI 3.0 co-simulation FMU with each scalar type the master maps."""
    initial = "".join(f'<InitialUnknown valueReference="{vr}" dependencies="{vr - 1}"/>' for vr in (1, 4, 6, 8, 10, 12, 14, 16))
    description = _C_TYPES3_DESCRIPTION.format(id=identifier, n=f"{len(identifier):02d}", initial=initial)
    return compile_c_fmu(C_SOURCES / "types3.c", identifier, description, out, platform="x86_64-linux")
