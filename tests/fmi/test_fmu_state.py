"""FMU state and reset of our built FMUs, through fmpy's FMU2Slave on the docking mission.

fmi2GetFMUstate / fmi2SetFMUstate, their serialization, and fmi2Reset carry the
whole state of each core (docs/fmi-notes.md): repeating a stretch of the mission
from a restored state, or a run after a reset, repeats it bit for bit.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from auv_cosim.components.controller import LAWS
from auv_cosim.components.slaves.controller import AuvController
from auv_cosim.orchestrator.slaves.fmi2 import Instance
from auv_cosim.orchestrator.slaves.archive import extract_fmu
from auv_cosim.orchestrator.slaves.description import read_fmu

IDENTIFIERS = {"plant": "AuvPlant", "guidance": "AuvGuidance", "controller": "AuvController"}
CONNECTIONS = (  # as in examples/docking.toml
    ("plant", "guidance", ("x", "y", "z", "psi", "theta", "u")),
    ("plant", "controller", ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "z")),
    ("guidance", "controller", ("psi_d", "theta_d", "z_d", "u_d")),
    ("controller", "plant", ("delta_r", "delta_s", "n")),
)
OBSTACLES = '[{"center": [-690, -160, 8], "radius": 20}, {"center": [-600, -75, 14], "radius": 15}]'
# every part of each core's state in play: the plant's disturbance generator and actuator lags, the
# controller's super-twisting and surge integrators, the guidance's plan, path progress and integral LOS
PARAMETERS = {
    "plant": {"x0": -800.0, "y0": -250.0, "z0": 5.0, "psi0": 0.3, "u0": 1.3, "noise_amplitude": 0.01,
              "noise_seed": 3, "fin_time_constant": 0.1, "shaft_time_constant": 0.5},
    "guidance": {"obstacles_json": OBSTACLES, "integral_gain": 0.4},
    "controller": {"heading_law": "hosmc", "depth_law": "hosmc", "depth_mode": "pitch", "surge_ki": 0.1},
}
H = 0.05
K1, K2 = 400, 800  # t1 = 20 s and t2 = 40 s into the homing leg


class Mission:
    """The docking system under a plain Jacobi loop: read every output, set every input, step every FMU."""

    def __init__(self, fmus) -> None:
        self.parts: dict[str, Instance] = {}
        for name, identifier in IDENTIFIERS.items():
            info = read_fmu(fmus / f"{identifier}.fmu")
            inputs = [info.variables[v] for _, to, names in CONNECTIONS if to == name for v in names]
            outputs = [info.variables[v] for v in info.names("output")]
            self.parts[name] = Instance(name, info, extract_fmu(info.path), lambda *_: None, inputs, outputs)
        self.routes = []
        for source, target, names in CONNECTIONS:
            out, into = self.parts[source].outputs["Real"], self.parts[target].inputs["Real"]
            self.routes += [(into.values, into.names.index(n), out.values, out.names.index(n)) for n in names]

    def start(self, parameters: dict[str, dict[str, object]]) -> None:
        for name, part in self.parts.items():
            for key, value in parameters.get(name, {}).items():
                part.set_start(part.info.variables[key], value)
            part.setup(0.0, 100.0)
            part.enter_initialization()
        self.exchange()
        for part in self.parts.values():
            part.exit_initialization()

    def exchange(self) -> None:
        for part in self.parts.values():
            part.pull_outputs()
        for into, i, out, j in self.routes:
            into[i] = out[j]
        for part in self.parts.values():
            part.push_inputs()

    def outputs(self) -> dict[str, bytes]:
        """Every output of every FMU, as raw bytes: equal means bit-identical."""
        for part in self.parts.values():
            part.pull_outputs()
        return {name: b"".join(bytes(b.values) for b in part.outputs.values()) for name, part in self.parts.items()}

    def run(self, k1: int, k2: int) -> dict[str, list[bytes]]:
        """Steps k1 .. k2 - 1; each FMU's outputs after every step."""
        trace: dict[str, list[bytes]] = {name: [] for name in self.parts}
        for k in range(k1, k2):
            self.exchange()
            for part in self.parts.values():
                part.do_step(k * H, H)
            for name, values in self.outputs().items():
                trace[name].append(values)
        return trace

    def value(self, part: str, name: str) -> object:
        variable = self.parts[part].info.variables[name]
        fmu = self.parts[part].fmu
        get = {"Real": fmu.getReal, "Integer": fmu.getInteger, "Boolean": fmu.getBoolean, "String": fmu.getString}
        value = get[variable.type]([variable.value_reference])[0]
        return value.decode() if isinstance(value, bytes) else value


@pytest.mark.parametrize("identifier", IDENTIFIERS.values())
def test_the_model_description_declares_the_state_capabilities(built_fmus, identifier):
    """Masters that roll back (CoFmuPy's iterative mode) read these flags before they accept an FMU."""
    co_simulation = read_fmu(built_fmus / f"{identifier}.fmu").model_description.coSimulation
    assert co_simulation.canGetAndSetFMUstate and co_simulation.canSerializeFMUstate


@pytest.fixture(scope="module")
def recorded(built_fmus):
    """The mission at t1 with each FMU's state saved there, and what every FMU output from t1 to t2."""
    mission = Mission(built_fmus)
    mission.start(PARAMETERS)
    mission.run(0, K1)
    states = {name: part.fmu.getFMUstate() for name, part in mission.parts.items()}
    at_t1 = mission.outputs()
    segment_t1 = mission.value("guidance", "waypoint_index")
    trace = mission.run(K1, K2)
    assert mission.value("guidance", "waypoint_index") > segment_t1, "the path progress must change from t1 to t2"
    assert mission.value("guidance", "phase") == 0 and not mission.value("guidance", "done")
    return mission, states, at_t1, trace


@pytest.mark.parametrize("into", ["the same instance", "the same instance, serialized",
                                  "a second instance, serialized"])
def test_stepping_again_from_a_restored_state_repeats_every_output_bit_for_bit(recorded, built_fmus, into):
    mission, states, at_t1, trace = recorded
    target = mission
    if into.startswith("a second"):
        target = Mission(built_fmus)
        target.start({})  # default parameters, another start position: the state must bring all of it
    for name, part in target.parts.items():
        state = states[name]
        if "serialized" in into:
            state = part.fmu.deSerializeFMUstate(mission.parts[name].fmu.serializeFMUstate(state))
        part.fmu.setFMUstate(state)
    assert target.outputs() == at_t1
    again = target.run(K1, K2)
    for name in IDENTIFIERS:
        assert again[name] == trace[name], f"{name}: outputs from t1 to t2 differ after setting the state"
    assert at_t1["plant"] != trace["plant"][-1]  # the stretch repeated did move the vehicle
    assert target.value("plant", "noise_amplitude") == PARAMETERS["plant"]["noise_amplitude"]
    assert target.value("guidance", "obstacles_json") == OBSTACLES


def test_a_state_of_another_fmu_is_refused_with_a_logged_error(recorded):
    mission, states, at_t1, _ = recorded
    mission.parts["plant"].fmu.setFMUstate(states["plant"])
    controller = mission.parts["controller"]
    foreign = controller.fmu.deSerializeFMUstate(mission.parts["plant"].fmu.serializeFMUstate(states["plant"]))
    before = mission.outputs()
    controller.fmu.setFMUstate(foreign)
    errors = [text for status, text in controller.messages if status == 3]
    assert errors and "FMU state not set: it is a state of 'auvplant_" in errors[-1]
    assert "not of this FMU build (auvcontroller_" in errors[-1]
    assert mission.outputs() == before


def _start_value(variable) -> object:
    convert = {"Real": float, "Integer": int, "Boolean": lambda s: s == "true", "String": str}
    return convert[variable.type](variable.start)


def test_reset_returns_every_fmu_to_its_state_after_instantiation(built_fmus):
    fresh = Mission(built_fmus)
    fresh.start(PARAMETERS)
    expected = fresh.run(0, K1)

    used = Mission(built_fmus)
    used.start({**PARAMETERS, "plant": {**PARAMETERS["plant"], "noise_seed": 11},
                "controller": {"heading_law": "smc", "surge_ki": 0.3}})
    used.run(0, K1)
    for part in used.parts.values():
        part.fmu.reset()
    for name, part in used.parts.items():
        for variable in part.info.variables.values():
            if variable.causality == "parameter":
                assert used.value(name, variable.name) == _start_value(variable), f"{name}.{variable.name}"
    used.start(PARAMETERS)
    again = used.run(0, K1)
    for name in IDENTIFIERS:
        assert again[name] == expected[name], f"{name}: a run after fmi2Reset differs from a fresh instance's"



# a fresh process: the plant with its default parameters, then the saved state
_RESTORE_ELSEWHERE = """
import sys
from pathlib import Path
from auv_cosim.components.controller import LAWS
from auv_cosim.components.slaves.controller import AuvController
from auv_cosim.orchestrator.slaves.archive import extract_fmu
from auv_cosim.orchestrator.slaves.description import read_fmu
from auv_cosim.orchestrator.slaves.fmi2 import Instance
info = read_fmu(Path(sys.argv[1]))
plant = Instance("plant", info, extract_fmu(info.path), lambda *_: None, [], [])
plant.setup(0.0, 100.0)
plant.enter_initialization()
plant.exit_initialization()
fmu = plant.fmu
fmu.setFMUstate(fmu.deSerializeFMUstate(Path(sys.argv[2]).read_bytes()))
for k in range(int(sys.argv[3]), int(sys.argv[4])):
    fmu.doStep(k * float(sys.argv[5]), float(sys.argv[5]))
print(" ".join(v.hex() for v in fmu.getReal([info.variables[n].value_reference for n in info.names("output")])))
"""


def test_a_serialized_state_restores_in_another_process(built_fmus, tmp_path):
    """A checkpoint: the plant's state written to a file at t1, set in a new process, repeats t1 .. t2."""
    info = read_fmu(built_fmus / "AuvPlant.fmu")
    plant = Instance("plant", info, extract_fmu(info.path), lambda *_: None, [], [])
    for key, value in {**PARAMETERS["plant"], "n": 1200.0, "delta_r": 0.1}.items():
        plant.set_start(info.variables[key], value)
    plant.setup(0.0, 100.0)
    plant.enter_initialization()
    plant.exit_initialization()
    fmu = plant.fmu
    for k in range(K1):
        fmu.doStep(k * H, H)
    saved = tmp_path / "plant.state"
    saved.write_bytes(fmu.serializeFMUstate(fmu.getFMUstate()))
    for k in range(K1, K2):
        fmu.doStep(k * H, H)
    expected = " ".join(v.hex() for v in fmu.getReal([info.variables[n].value_reference for n in info.names("output")]))
    done = subprocess.run([sys.executable, "-c", _RESTORE_ELSEWHERE, str(info.path), str(saved), str(K1), str(K2),
                           repr(H)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == expected


@pytest.mark.parametrize("law", LAWS)
def test_the_controller_state_round_trips_under_every_law(law):
    """The slave class in Python, without FMI: every law's memory (SDRE included) is in the state."""
    slave = AuvController(instance_name="controller")
    slave.heading_law = slave.depth_law = law
    slave.depth_mode = "pitch" if law.startswith("smc_5_9") else "depth"   # eq. 5.9 has no depth law
    slave.exit_initialization_mode()

    vr = {port.name: i for i, port in enumerate(slave.ports)}  # CoreSlave registers the ports in order
    inputs = [vr[n] for n in ("u", "r", "psi", "z", "psi_d", "theta_d", "u_d")]
    outputs = [vr[n] for n in ("delta_r", "delta_s", "n")]

    def run(k1: int, k2: int) -> list[list[float]]:
        trace = []
        for k in range(k1, k2):
            slave.set_real(inputs, [1.2 + 0.01 * k, 0.01 * k, 0.1 * k, 0.5 * k, 1.0, -0.1, 1.5])
            trace.append(slave.get_real(outputs))
            slave.do_step(k * H, H)
        return trace

    run(0, 20)
    saved = slave._fmu_state_to_bytes(slave._get_fmu_state())
    expected = run(20, 40)
    slave._set_fmu_state(slave._fmu_state_from_bytes(saved))
    assert run(20, 40) == expected


class _Planted:
    """A pickle that creates a file when loaded, as a hostile state could."""

    def __init__(self, marker: str) -> None:
        self.marker = marker

    def __reduce__(self):
        return (open, (self.marker, "w"))


@pytest.fixture()
def controller():
    slave = AuvController(instance_name="controller")
    slave.exit_initialization_mode()
    slave.do_step(0.0, H)
    return slave


def _set(slave, data: bytes) -> tuple[str, dict]:
    """Set serialized bytes into the slave: the error it logged ("" if none) and its fields after."""
    logged = []
    slave.log = lambda text, *args, **kwargs: logged.append(text)  # the slave's own logging, captured
    before = {k: v for k, v in slave.__dict__.items() if k != "log"}
    slave._set_fmu_state(slave._fmu_state_from_bytes(data))
    del slave.log
    return (logged[-1] if logged else ""), before


@pytest.mark.parametrize("damage, message", [
    (lambda b: b[:-10], "the serialized state holds"),
    (lambda b: b[:30], "cut short"),
    (lambda b: b[:-1] + bytes([b[-1] ^ 1]), "corrupt: its SHA-256 does not match"),
    (lambda b: b + b"x", "its header says"),
    (lambda b: bytes(100), "not an FMU state serialized by an auv-cosim FMU"),
    (lambda b: b"", "not an FMU state serialized by an auv-cosim FMU"),
])
def test_a_corrupt_serialized_state_is_refused_before_it_is_unpickled(controller, damage, message):
    saved = controller._fmu_state_to_bytes(controller._get_fmu_state())
    error, before = _set(controller, damage(saved))
    assert error.startswith("FMU state not set: ") and message in error
    assert controller.time == before["time"] and controller.core is before["core"]  # the instance kept its state


def test_a_state_whose_pickle_was_replaced_runs_none_of_its_code(controller, tmp_path):
    import pickle

    from auv_cosim.components.fmi import state

    saved = controller._fmu_state_to_bytes(controller._get_fmu_state())
    marker = tmp_path / "planted"
    hostile = saved[:saved.index(b"\0", len(state._MAGIC)) + 1 + state._LENGTH.size + state._DIGEST]
    hostile += pickle.dumps(_Planted(str(marker)))  # the header's length and digest are the original's
    error, _ = _set(controller, hostile)
    assert "FMU state not set: " in error and not marker.exists()


def test_a_state_of_another_build_is_refused_by_its_owner_though_intact(controller):
    from auv_cosim.components.fmi import state

    other = state.FmuState(b"auvcontroller_0000000000000000.AuvController", None, None,
                           state.to_bytes(controller._get_fmu_state())[-100:])
    error, _ = _set(controller, state.to_bytes(other))
    assert "it is a state of 'auvcontroller_0000000000000000.AuvController', not of this FMU build" in error
