"""The safety check of Definition 4.1 (thesis line 1273).

"The virtual vehicle is in a safe state at time t if that state lies on the trajectory Q or if from
that state there exists an obstacle free trajectory of all length Q ending at a destination point."
Our reading: the vehicle "lies on the trajectory" when its distance from the predefined path is at
most a tolerance (the thesis gives none; a point never lies exactly on a path it is steered to), and
"there exists an obstacle free trajectory ... ending at a destination point" when our planner, run from
the vehicle's position, returns a path to the dock (status OK: obstacle free, ending at the dock). The
check is evaluated only off the path, since planning costs far more than a control step.
"""

from __future__ import annotations

from collections.abc import Callable
from enum import IntEnum


class Safety(IntEnum):
    ON_TRAJECTORY = 0  # within the tolerance of the predefined path
    SAFE_TRAJECTORY = 1  # off it, but a trajectory from here reaches the destination
    UNSAFE = 2  # off it, and no such trajectory


def safety_state(distance_to_path: float, tolerance: float, trajectory_exists: Callable[[], bool]) -> Safety:
    """Definition 4.1 for a vehicle ``distance_to_path`` m from the path; ``trajectory_exists`` is asked
    only when that exceeds ``tolerance`` m."""
    if distance_to_path <= tolerance:
        return Safety.ON_TRAJECTORY
    return Safety.SAFE_TRAJECTORY if trajectory_exists() else Safety.UNSAFE
