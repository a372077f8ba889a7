"""Reference cases of the controller core, as FMI Cross-Check cases (components/crosscheck.py).

The closed loop of study.py (plant core + controller core, default
``ControllerParameters``: SMC heading and depth, surge PI) from straight, level
flight at 1.3 m/s; the inputs are the plant's outputs and the constant
references, the reference the three commands. An FMU that passes computes
the same commands from the same measurements.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from ..crosscheck import CaseResult
from .parameters import ControllerParameters
from .study import DEPTH_STEP, HEADING_STEP, STEP, U0, simulate

MODEL_NAME = "AuvController"
INPUT_NAMES = ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "z", "psi_d", "theta_d", "z_d", "u_d")
OUTPUT_NAMES = ("delta_r", "delta_s", "n")
LENGTH = 30.0  # s


class Case(NamedTuple):
    description: str
    psi_d: float = 0.0  # rad
    z_d: float = 0.0  # m


CASES = {
    "heading_step": Case(f"heading reference {math.degrees(HEADING_STEP):g} deg at t = 0", psi_d=HEADING_STEP),
    "depth_step": Case(f"depth reference {DEPTH_STEP:g} m at t = 0", z_d=DEPTH_STEP),
}


def simulate_case(name: str) -> CaseResult:
    """Run one case on the cores; raises ValueError for an unknown name."""
    if name not in CASES:
        raise ValueError(f"unknown case {name!r}; cases: {', '.join(CASES)}")
    case = CASES[name]
    data = simulate(ControllerParameters(), psi_d=case.psi_d, z_d=case.z_d, u_d=U0, T=LENGTH, h=STEP)
    inputs = list(data[["time", *INPUT_NAMES]].itertuples(index=False, name=None))
    reference = list(data[["time", *OUTPUT_NAMES]].itertuples(index=False, name=None))
    return CaseResult(INPUT_NAMES, inputs, OUTPUT_NAMES, reference, (0.0, LENGTH, STEP))
