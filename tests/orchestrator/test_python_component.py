"""Users' own Python components: a CoreSlave class run in process (python = "file.py:Class") and the
FMU `auv-cosim build file.py:Class` makes of it give the same interface and the same results."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pandas as pd
import pytest

from auv_cosim.components.app.contracts import check_fmu
from auv_cosim.orchestrator import load_wiring, prepare, run
from auv_cosim.orchestrator.errors import UserError, WiringError
from auv_cosim.orchestrator.slaves.description import read_fmu
from auv_cosim.orchestrator.slaves.python_component import describe
from auv_cosim.orchestrator.ssp import export_ssp
from tests.support import ROOT, run_cli, write_wiring

EXAMPLE = ROOT / "examples" / "my_controller.py"


@pytest.fixture(scope="module")
def controller_fmu(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("user_fmu")
    done = run_cli("build", f"{EXAMPLE}:PdController", "--out", str(out))
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == f"{out / 'PdController.fmu'}  (valid)"  # fmpy's validate_fmu: no problem
    return out / "PdController.fmu"


def docking(built_fmus: Path, controller: dict[str, object], stop: float = 120.0):
    """examples/my_controller.toml cut at `stop`, our FMUs from built_fmus, the controller as given."""
    wiring = load_wiring(ROOT / "examples" / "my_controller.toml")
    components = {name: c if name == "controller" else replace(c, fmu=built_fmus / c.fmu.name)
                  for name, c in wiring.components.items()}
    components["controller"] = replace(components["controller"], **controller)
    return replace(wiring, components=components, experiment=replace(wiring.experiment, stop=stop),
                   output=replace(wiring.output, figures="", plots=False))


def test_the_python_component_and_its_fmu_give_the_same_csv_bit_for_bit(built_fmus, controller_fmu, tmp_path):
    in_process = run(docking(built_fmus, {}), tmp_path / "python", say=lambda _: None)
    as_fmu = run(docking(built_fmus, {"fmu": controller_fmu, "python_class": None}), tmp_path / "fmu",
                 say=lambda _: None)
    assert in_process.status == as_fmu.status == "completed"
    python_csv, fmu_csv = in_process.csv.read_bytes(), as_fmu.csv.read_bytes()
    assert len(python_csv.splitlines()) == 2402  # header and t = 0, 0.05, ..., 120 s
    assert python_csv == fmu_csv
    last = python_csv.splitlines()[-1].decode()
    assert last.startswith("120,") or last.startswith("120.0,")


def test_the_in_process_interface_is_the_built_fmus(controller_fmu):
    python, fmu = describe(EXAMPLE, "PdController"), read_fmu(controller_fmu)
    assert python.variables == fmu.variables  # names, value references, causality, variability, units, starts
    assert python.feedthrough == fmu.feedthrough
    assert python.feedthrough["n"] == ()  # the shaft speed follows its state only
    assert set(python.feedthrough["delta_r"]) == {"psi", "r", "psi_d", "r_d"}
    assert python.units == fmu.units and python.variables["n"].unit == "rpm"


def test_the_built_fmu_conforms_to_the_controller_role(controller_fmu):
    report = check_fmu(controller_fmu, "controller")
    assert report.conforms and report.validation == [] and report.errors == []


def test_a_wrong_unit_is_refused_as_for_an_fmu(built_fmus, tmp_path):
    (tmp_path / "slow.py").write_text(EXAMPLE.read_text().replace('"u_d": "m/s"', '"u_d": "rad/s"'))
    wiring = docking(built_fmus, {"fmu": tmp_path / "slow.py"})
    with pytest.raises(WiringError, match=r"unit mismatch: guidance.u_d is \[m/s\], controller.u_d is \[rad/s\]"):
        run(wiring, tmp_path / "out", say=lambda _: None)


@pytest.mark.parametrize("spec, message", [
    ('python = "my_controller.py:PdControler"',
     "my_controller.py: no class PdControler; did you mean 'PdController'?"),
    ('python = "my_controller.py"', "'my_controller.py' is not FILE.py:ClassName"),
    ('python = "nowhere.py:PdController"', "nowhere.py: no such Python file"),
    ('python = "my_controller.py:PdAutopilot"', "PdAutopilot is not a component class: it has no to_xml"),
    ('python = "my_controller.py:PdController"\nfmu = "x.fmu"', "components.c: give fmu or python, not both"),
    ('python = "my_controller.py:PdController"\nisolate = true', "a Python component runs in the master's process"),
])
def test_bad_references_are_one_line_errors(tmp_path, spec, message):
    (tmp_path / "my_controller.py").write_text(EXAMPLE.read_text())
    path = write_wiring(tmp_path / "w.toml", f"[experiment]\nstop = 1.0\nstep = 0.5\n[components.c]\n{spec}\n")
    with pytest.raises(UserError) as error:
        prepare(load_wiring(path))
    assert message in str(error.value) and "\n" not in str(error.value)


def test_an_exception_while_importing_names_the_file_and_line(tmp_path):
    (tmp_path / "broken.py").write_text("import math\n\nraise RuntimeError('no gains yet')\n")
    with pytest.raises(UserError, match=r"broken.py:3: importing it raised RuntimeError: no gains yet"):
        describe(tmp_path / "broken.py", "Broken")


def test_an_exception_in_a_step_fails_the_run_in_one_line(built_fmus, tmp_path):
    source = EXAMPLE.read_text().replace("self.core.advance(h, self.u, self.u_d)",
                                         "self.core.advance(h, self.u, self.u_d)\n        if t > 1.0:\n"
                                         "            raise ValueError('shaft seized')")
    (tmp_path / "seized.py").write_text(source)
    result = run(docking(built_fmus, {"fmu": tmp_path / "seized.py"}, stop=5.0), tmp_path / "out",
                 say=lambda _: None)
    assert result.status == "failed"
    assert result.message == "controller: do_step at t=1.05 s failed -- it says: ValueError at t=1.05: shaft seized"


def test_the_ssp_export_refuses_a_python_component(built_fmus, tmp_path):
    with pytest.raises(WiringError, match="SSP 1.0 references FMUs only .build it with `auv-cosim build "
                                          "my_controller.py:PdController`"):
        export_ssp(docking(built_fmus, {}), tmp_path / "x.ssp")


def test_build_refuses_an_import_the_bundle_cannot_serve(tmp_path):
    source = EXAMPLE.read_text().replace("from auv_cosim.components.fmi.slave import CoreSlave",
                                         "import auv_cosim.components.fmi.slave\nCoreSlave = "
                                         "auv_cosim.components.fmi.slave.CoreSlave")
    (tmp_path / "plain_import.py").write_text(source)
    done = run_cli("build", f"{tmp_path / 'plain_import.py'}:PdController", "--out", str(tmp_path))
    assert done.returncode == 2
    assert "plain_import.py:24: write `import auv_cosim.components.fmi.slave as NAME`" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_two_builds_of_one_class_run_their_own_code_in_one_process(tmp_path):
    """Each build bundles its code under a name of its own: an edited class, built again, runs beside
    the first build in one process, and each runs its own law."""
    mirrored = EXAMPLE.read_text().replace("return _clamp(-self.kp_psi * error", "return _clamp(self.kp_psi * error")
    assert mirrored != EXAMPLE.read_text()
    (tmp_path / "mirrored").mkdir()
    (tmp_path / "mirrored" / "my_controller.py").write_text(mirrored)
    for source, out in ((EXAMPLE, "first"), (tmp_path / "mirrored" / "my_controller.py", "second")):
        done = run_cli("build", f"{source}:PdController", "--out", str(tmp_path / out))
        assert done.returncode == 0, done.stderr
    path = write_wiring(tmp_path / "two.toml", """
        connections = ["set.psi_d -> first.psi_d", "set.psi_d -> second.psi_d"]
        [experiment]
        stop = 0.1
        step = 0.05
        [components.first]
        fmu = "first/PdController.fmu"
        [components.second]
        fmu = "second/PdController.fmu"
        [sources.set]
        constant = { psi_d = 0.1 }
        units = { psi_d = "rad" }
        """)
    result = run(load_wiring(path), tmp_path / "out", say=lambda _: None)
    rows = pd.read_csv(result.csv)
    assert rows["first.delta_r"].tolist() == [-0.1] * 3  # -kp_psi e_psi, kp_psi = 1
    assert rows["second.delta_r"].tolist() == [0.1] * 3


def test_the_built_fmu_restores_its_state_through_fmi(controller_fmu, tmp_path):
    """fmi2GetFMUstate/SetFMUstate and their serialization carry the core's state (the shaft speed
    command, ramping at n_rate): a stretch repeated from a restored state repeats it bit for bit."""
    from fmpy.fmi2 import FMU2Slave

    from auv_cosim.orchestrator.slaves.archive import extract_fmu

    info = read_fmu(controller_fmu)
    ref = {name: v.value_reference for name, v in info.variables.items()}

    def started() -> FMU2Slave:
        fmu = FMU2Slave(guid=info.guid, unzipDirectory=str(extract_fmu(controller_fmu)),
                        modelIdentifier=info.identifier, instanceName="c")
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.setReal([ref["u_d"], ref["u"]], [2.0, 1.3])
        fmu.exitInitializationMode()
        return fmu

    def ramp(fmu: FMU2Slave, k0: int, steps: int) -> list[float]:
        values = []
        for k in range(k0, k0 + steps):
            fmu.doStep(k * 0.05, 0.05)
            values.append(fmu.getReal([ref["n"]])[0])
        return values

    first = started()
    ramp(first, 0, 20)
    saved = first.getFMUState()
    data = first.serializeFMUstate(saved)
    ahead = ramp(first, 20, 100)
    assert ahead[0] == pytest.approx(1034.5 + 21 * 5.0) and ahead[-1] == 1500.0  # 100 rpm/s, then n_max
    first.setFMUState(saved)
    assert ramp(first, 20, 100) == ahead
    second = started()
    second.setFMUState(second.deSerializeFMUstate(data))
    assert ramp(second, 20, 100) == ahead
    for fmu in (first, second):
        fmu.terminate()
        fmu.freeInstance()
