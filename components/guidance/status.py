"""Outcome of a planning run, shared by the potential-field, vector-field and docking planners."""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np


class PlanStatus(IntEnum):
    """Why a planner stopped. ``OK`` is the only success; the integer goes out on the FMU port."""

    OK = 0
    START_IN_OBSTACLE = 1
    GOAL_IN_OBSTACLE = 2
    LOCAL_MINIMUM = 3
    OSCILLATION = 4
    ITERATION_LIMIT = 5
    COLLISION = 6
    MISALIGNED = 7
    UNSAFE = 8  # off the path with no trajectory from there to the dock (Definition 4.1, safety.py)


@dataclass(frozen=True, eq=False)
class PlanResult:
    """Positions of the virtual vehicle (start first, one row per step) and why it stopped."""

    points: np.ndarray
    status: PlanStatus
    message: str

    @property
    def ok(self) -> bool:
        return self.status is PlanStatus.OK


def format_point(q: np.ndarray) -> str:
    """Position for a status message, in m."""
    return "(" + ", ".join(f"{v:.2f}" for v in q) + ")"
