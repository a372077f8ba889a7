"""Reference cases of the guidance core, as FMI Cross-Check cases (components/crosscheck.py).

The vehicle flies a mission as the three cores in a loop (plant, controller
in pitch mode, guidance with the default ``GuidanceParams``: no obstacles,
dock N3 at (0, 0, 20)); the inputs are the plant's outputs the guidance
reads, the reference every guidance output. The guidance plans from the
first row's position, so a case always starts where its mission starts.
"""

from __future__ import annotations

from typing import NamedTuple

from ..controller import AuvController, ControllerInputs, ControllerParameters
from ..crosscheck import CaseResult
from ..plant.simulator import OUTPUT_NAMES as PLANT_OUTPUTS
from ..plant.simulator import AuvPlant, PlantParameters
from .mission import Guidance

MODEL_NAME = "AuvGuidance"
INPUT_NAMES = ("x", "y", "z", "psi", "theta", "u")
OUTPUT_NAMES = ("psi_d", "theta_d", "z_d", "u_d", "waypoint_index", "phase", "cross_track_error",
                "vertical_track_error", "distance_to_dock", "done", "plan_status")
STEP = 0.1  # s


class Case(NamedTuple):
    description: str
    start: tuple[float, float, float, float]  # x, y, z (m, NED), psi (rad)
    length: float  # s


CASES = {
    "homing": Case("the first 120 s from 838 m out, 45 deg off the approach axis", (-800.0, -250.0, 5.0, 0.3), 120.0),
    "docking": Case("from behind the sensor nodes, 20 m off the axis, into the dock (arrival after about 206 s)",
                    (-260.0, 20.0, 17.0, 0.0), 210.0),
}


def simulate_case(name: str) -> CaseResult:
    """Fly one case on the cores; raises ValueError for an unknown name."""
    if name not in CASES:
        raise ValueError(f"unknown case {name!r}; cases: {', '.join(CASES)}")
    case = CASES[name]
    x, y, z, psi = case.start
    plant = AuvPlant(PlantParameters(eta0=(x, y, z, 0.0, 0.0, psi), nu0=(1.3, 0.0, 0.0, 0.0, 0.0, 0.0)))
    controller = AuvController(ControllerParameters(depth_mode="pitch"))
    guidance = Guidance()
    steps = round(case.length / STEP)
    inputs, reference = [], []
    for k in range(steps + 1):
        t = k * STEP
        measured = dict(zip(PLANT_OUTPUTS, plant.outputs()))
        seen = tuple(measured[n] for n in INPUT_NAMES)
        out = guidance.update(t, *seen)
        inputs.append((t, *seen))
        values = out._replace(done=int(out.done), phase=int(out.phase), status=int(out.status))._asdict()
        reference.append((t, *(values["status" if n == "plan_status" else n] for n in OUTPUT_NAMES)))
        if k == steps:
            break
        state = {n: measured[n] for n in ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "z")}
        commands = ControllerInputs(**state, psi_d=out.psi_d, theta_d=out.theta_d, z_d=out.z_d, u_d=out.u_d)
        delta_r, delta_s, n = controller.outputs(commands)
        guidance.advance(STEP)
        controller.advance(t, STEP, commands)
        plant.step(t, STEP, delta_r, delta_s, 0.0, n)
    return CaseResult(INPUT_NAMES, inputs, OUTPUT_NAMES, reference, (0.0, case.length, STEP))
