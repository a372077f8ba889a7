"""Validation manoeuvres of the plant core, as FMI Cross-Check cases (components/crosscheck.py).

Each case starts in straight, level flight at 1.3 m/s with the default
``PlantParameters`` (the FMU must use the same defaults), holds its inputs over
each communication step, and records the 12 outputs at every communication
point.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from ..crosscheck import CaseResult
from .coefficients import NPS_AUV_II
from .dynamics import balancing_shaft_speed
from .simulator import OUTPUT_NAMES, AuvPlant, PlantParameters

INPUT_NAMES = ("delta_r", "delta_s", "delta_b", "n", "current_north", "current_east", "current_down")
MODEL_NAME = "AuvPlant"
U0 = 1.3
N0 = balancing_shaft_speed(U0, NPS_AUV_II)

Inputs = tuple[float, float, float, float, float, float, float]


@dataclass(frozen=True)
class Case:
    """One manoeuvre: inputs as a function of the communication time, and the experiment."""

    name: str
    description: str
    inputs: Callable[[float], Inputs]
    start: float = 0.0
    stop: float = 100.0
    step: float = 0.1


def _after(t: float, t_step: float) -> bool:
    # Steps fall on communication points; the tolerance absorbs t0 + k*h rounding.
    return t >= t_step - 1e-9


CASES: dict[str, Case] = {
    c.name: c for c in (
        Case("rudder_step", "rudder +10 deg at t = 5 s: steady turn to port",
             lambda t: (math.radians(10.0) if _after(t, 5.0) else 0.0, 0.0, 0.0, N0, 0.0, 0.0, 0.0)),
        Case("stern_plane_step", "stern planes +5 deg at t = 5 s: nose down, dive",
             lambda t: (0.0, math.radians(5.0) if _after(t, 5.0) else 0.0, 0.0, N0, 0.0, 0.0, 0.0)),
        Case("combined_step", "rudder +10 deg at t = 5 s, then stern planes -5 deg at t = 20 s: climbing turn",
             lambda t: (math.radians(10.0) if _after(t, 5.0) else 0.0,
                        math.radians(-5.0) if _after(t, 20.0) else 0.0, 0.0, N0, 0.0, 0.0, 0.0)),
        Case("coast_down", "shaft stopped at t = 5 s: quadratic-drag deceleration",
             lambda t: (0.0, 0.0, 0.0, 0.0 if _after(t, 5.0) else N0, 0.0, 0.0, 0.0)),
        Case("cross_current", "0.3 m/s current towards east from t = 0: crabbing in straight flight",
             lambda t: (0.0, 0.0, 0.0, N0, 0.0, 0.3, 0.0)),
    )
}


def simulate_case(name: str) -> CaseResult:
    """Step the core over one case at its fixed communication step; raises ValueError for an unknown name."""
    if name not in CASES:
        raise ValueError(f"unknown case {name!r}; cases: {', '.join(CASES)}")
    case = CASES[name]
    plant = AuvPlant(PlantParameters())
    steps = round((case.stop - case.start) / case.step)
    inputs, reference = [], []
    for k in range(steps + 1):
        t = case.start + k * case.step
        if k:
            plant.step(case.start + (k - 1) * case.step, case.step, *inputs[-1][1:])
        inputs.append((t, *case.inputs(t)))
        reference.append((t, *plant.outputs()))
    return CaseResult(INPUT_NAMES, inputs, OUTPUT_NAMES, reference, (case.start, case.stop, case.step))
