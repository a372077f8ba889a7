"""Artificial potential field, thesis section 4.4, eqs. (4.1)-(4.4), in 2-D or 3-D.

All field functions are vectorised over the leading axes of ``q`` (shape (..., dim)), so the
same code draws contour plots and steps the virtual vehicle.

The repulsive term uses Khatib's squared form ``1/2 xi_r (1/rho - 1/rho0)^2`` [69]. The thesis
prints eq. (4.4) without the square, which makes the repulsive force jump from
``xi_r / (2 rho0^2)`` to zero at the influence distance; the squared form, the one of the
cited source, fades out continuously. ``squared=False`` is eq. (4.4) as printed.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .obstacles import Obstacle
from .stall import ProgressMonitor
from .status import PlanResult, PlanStatus, format_point

# |grad U| below this, away from the goal, is a stationary point of the field
_FLAT_GRADIENT = 1e-12
# at a stall, |grad U_total| / |grad U_att| below this means the forces balance (local minimum)
_BALANCE_RATIO = 0.5


@dataclass(frozen=True)
class PotentialField:
    """U_total = U_att + U_rep around a goal and a set of obstacles, eq. (4.1).

    xi_a, m: attraction gain and exponent of eq. (4.3); m = 1 conic, m = 2 parabolic.
    xi_r, rho0: repulsion gain and influence distance (m) of eq. (4.4).
    squared: Khatib's squared repulsion; False: eq. (4.4) as the thesis prints it.
    """

    goal: tuple[float, ...]
    obstacles: tuple[Obstacle, ...] = ()
    xi_a: float = 1.0
    m: int = 2
    xi_r: float = 1.0
    rho0: float = 1.2
    squared: bool = True

    def __post_init__(self) -> None:
        if self.m not in (1, 2):
            raise ValueError(f"m must be 1 (conic) or 2 (parabolic), got {self.m!r}")
        for name in ("xi_a", "xi_r", "rho0"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)!r}")

    def attractive_potential(self, q: np.ndarray) -> np.ndarray:
        """Eq. (4.3): 1/2 xi_a |q - q_target|^m."""
        return 0.5 * self.xi_a * np.linalg.norm(q - np.asarray(self.goal), axis=-1) ** self.m

    def attractive_gradient(self, q: np.ndarray) -> np.ndarray:
        d = q - np.asarray(self.goal)
        if self.m == 2:
            return self.xi_a * d
        r = np.linalg.norm(d, axis=-1, keepdims=True)
        # conic: constant magnitude xi_a / 2, direction undefined at the goal itself
        return 0.5 * self.xi_a * np.divide(d, r, out=np.zeros_like(d), where=r > 0.0)

    def repulsive_potential(self, q: np.ndarray) -> np.ndarray:
        """Eq. (4.4), summed over obstacles; +inf on and inside an obstacle."""
        total = np.zeros(np.shape(q)[:-1])
        for obstacle in self.obstacles:
            rho = obstacle.surface_distance(q)
            with np.errstate(divide="ignore"):
                term = 0.5 * self.xi_r * (1.0 / rho - 1.0 / self.rho0) ** (2 if self.squared else 1)
            total = total + np.where(rho <= 0.0, np.inf, np.where(rho <= self.rho0, term, 0.0))
        return total

    def repulsive_gradient(self, q: np.ndarray) -> np.ndarray:
        total = np.zeros(np.shape(q))
        for obstacle in self.obstacles:
            d = q - np.asarray(obstacle.center)
            r = np.linalg.norm(d, axis=-1, keepdims=True)
            rho = r - obstacle.radius
            active = (rho > 0.0) & (rho <= self.rho0)
            safe_rho = np.where(active, rho, 1.0)
            # d rho / d q = (q - c) / |q - c|: the force points straight away from the centre
            strength = 2.0 * (1.0 / safe_rho - 1.0 / self.rho0) if self.squared else 1.0
            magnitude = -0.5 * self.xi_r * strength / safe_rho**2
            total = total + np.where(active, magnitude * d / np.where(r > 0.0, r, 1.0), 0.0)
        return total

    def potential(self, q: np.ndarray) -> np.ndarray:
        """Eq. (4.1)."""
        return self.attractive_potential(q) + self.repulsive_potential(q)

    def gradient(self, q: np.ndarray) -> np.ndarray:
        """grad U_total; the artificial force of eq. (4.2) is its negative."""
        return self.attractive_gradient(q) + self.repulsive_gradient(q)

    def obstacle_containing(self, q: np.ndarray) -> int | None:
        for i, obstacle in enumerate(self.obstacles):
            if float(obstacle.surface_distance(q)) <= 0.0:
                return i
        return None


def descend(
    field: PotentialField,
    start: Sequence[float],
    step: float,
    goal_tolerance: float | None = None,
    max_steps: int = 10_000,
) -> PlanResult:
    """Move a virtual vehicle a fixed ``step`` (m) along -grad U per iteration (sections 4.4.3, 4.6.1).

    Stops with OK at the goal (within ``goal_tolerance``, default one step; the goal is then
    appended). Failures: start or goal inside an
    obstacle; a stationary point or a stall away from the goal, reported as LOCAL_MINIMUM
    where the attractive and repulsive forces cancel and as OSCILLATION where the vehicle
    keeps moving without descending; a step into an obstacle; ``max_steps``.
    """
    if not step > 0.0:
        raise ValueError(f"step must be > 0, got {step!r}")
    tolerance = step if goal_tolerance is None else goal_tolerance
    goal = np.asarray(field.goal, dtype=float)
    q = np.asarray(start, dtype=float).copy()
    points = [q.copy()]

    def result(status: PlanStatus, message: str) -> PlanResult:
        return PlanResult(np.array(points), status, message)

    inside = field.obstacle_containing(q)
    if inside is not None:
        return result(PlanStatus.START_IN_OBSTACLE, f"start {format_point(q)} lies inside obstacle {inside}")
    inside = field.obstacle_containing(goal)
    if inside is not None:
        return result(PlanStatus.GOAL_IN_OBSTACLE, f"target {format_point(goal)} lies inside obstacle {inside}")

    monitor = ProgressMonitor(tolerance=1e-9 * step)
    for _ in range(max_steps):
        if float(np.linalg.norm(q - goal)) <= tolerance:
            points.append(goal.copy())
            return result(PlanStatus.OK, f"reached the target in {len(points) - 1} steps")
        gradient = field.gradient(q)
        norm = float(np.linalg.norm(gradient))
        if norm < _FLAT_GRADIENT:
            return result(
                PlanStatus.LOCAL_MINIMUM,
                f"local minimum at {format_point(q)}, {np.linalg.norm(q - goal):.2f} m from the target: "
                "the field gradient vanishes",
            )
        q = q - (step / norm) * gradient
        points.append(q.copy())
        inside = field.obstacle_containing(q)
        if inside is not None:
            return result(PlanStatus.COLLISION, f"virtual vehicle stepped into obstacle {inside} at {format_point(q)}")
        if monitor.stalled(float(field.potential(q))):
            return _classify_stall(field, np.array(points[-monitor.window:]), result)
    return result(PlanStatus.ITERATION_LIMIT, f"target not reached within {max_steps} steps")


def _classify_stall(field: PotentialField, recent: np.ndarray,
                    result: Callable[[PlanStatus, str], PlanResult]) -> PlanResult:
    """Name the stall: a trap away from the target, or an oscillation that never settles on it."""
    goal = np.asarray(field.goal)
    center = recent.mean(axis=0)
    distance = float(np.linalg.norm(center - goal))
    spread = float(np.linalg.norm(recent - center, axis=1).max())
    near_goal = [i for i, o in enumerate(field.obstacles) if float(o.surface_distance(goal)) < field.rho0]
    if near_goal and distance < field.rho0:
        # fig. 4.4 (b): an obstacle whose influence covers the target moves the minimum off it
        return result(
            PlanStatus.OSCILLATION,
            f"oscillation around the target: the path keeps revisiting a {spread:.2f} m neighbourhood "
            f"{distance:.2f} m from it; obstacle {near_goal[0]} lies within the influence distance of the target",
        )
    attraction = float(np.linalg.norm(field.attractive_gradient(center)))
    if float(np.linalg.norm(field.gradient(center))) < _BALANCE_RATIO * attraction:
        return result(
            PlanStatus.LOCAL_MINIMUM,
            f"local minimum at {format_point(center)}, {distance:.2f} m from the target: "
            "attractive and repulsive forces cancel",
        )
    return result(
        PlanStatus.OSCILLATION,
        f"oscillation: the path keeps revisiting a {spread:.2f} m neighbourhood of {format_point(center)}, "
        f"{distance:.2f} m from the target, without descending",
    )
