"""Weighted vector field toward sensor nodes, thesis sections 4.5-4.7, in 2-D or 3-D.

Q(q) = sum_i rho_i (q_i - q) / |q_i - q| (eq. 4.10) is minus the gradient of the weighted
potential U(q) = sum_i rho_i |q_i - q| (eqs. 4.6-4.7). U is convex, so its only minimum is the
weighted Fermat-Weber point of the nodes, where |Q| vanishes (or, when one weight dominates
and the minimum sits on that node, is smallest) and where Algorithm 1 ends.

Switching variable Delta of eq. (4.15): the thesis calls Delta_s a "switching period" and
fig. 4.16 a "time-varying" weight. For the constant-speed virtual vehicle, time is distance,
so Delta is the virtual time of Algorithm 1 expressed in metres: iterations x step length,
counted from the start of docking preparation. While the vehicle moves this is exactly the
path length travelled; unlike a progress measure (distance to the dock, along-axis position)
it keeps growing while a vehicle rests in the stage-1 valley, so the switch cannot deadlock,
and it does not depend on where the path entered the docking region.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from .stall import ProgressMonitor
from .status import PlanResult, PlanStatus, format_point

_MINIMUM_SAMPLES = 201


def field(q: np.ndarray, nodes: np.ndarray, weights: Sequence[float]) -> np.ndarray:
    """Q(q) of eq. (4.10); eq. (4.8) with unit weights. Vectorised over the leading axes of q."""
    d = np.asarray(nodes, dtype=float) - np.asarray(q, dtype=float)[..., None, :]
    r = np.linalg.norm(d, axis=-1, keepdims=True)
    # a point on a node: that node's unit vector is undefined and left out
    units = np.divide(d, r, out=np.zeros_like(d), where=r > 0.0)
    return (np.asarray(weights, dtype=float)[:, None] * units).sum(axis=-2)


def field_norm(q: np.ndarray, nodes: np.ndarray, weights: Sequence[float]) -> np.ndarray:
    """|Q|, whose level sets are figs. 4.5, 4.6 and 4.12."""
    return np.linalg.norm(field(q, nodes, weights), axis=-1)


def potential(q: np.ndarray, nodes: np.ndarray, weights: Sequence[float]) -> np.ndarray:
    """Weighted U(q) = sum_i rho_i |q_i - q|, eq. (4.6); Q = -grad U, eq. (4.7)."""
    d = np.asarray(nodes, dtype=float) - np.asarray(q, dtype=float)[..., None, :]
    return (np.asarray(weights, dtype=float) * np.linalg.norm(d, axis=-1)).sum(axis=-1)


def field_minimum(nodes: np.ndarray, weights: Sequence[float], start: np.ndarray | None = None) -> np.ndarray:
    """q_min of eq. (4.13): the weighted Fermat-Weber point, by Weiszfeld's iteration.

    A node k is itself the minimum when its weight outweighs the pull of the others,
    |sum_{i!=k} rho_i u_ik| <= rho_k; Weiszfeld would creep toward it without arriving.
    """
    nodes = np.asarray(nodes, dtype=float)
    w = np.asarray(weights, dtype=float)
    for k in range(len(nodes)):
        others = np.arange(len(nodes)) != k
        if float(np.linalg.norm(field(nodes[k], nodes[others], w[others]))) <= w[k]:
            return nodes[k].copy()
    q = (w[:, None] * nodes).sum(axis=0) / w.sum() if start is None else np.asarray(start, dtype=float)
    scale = float(np.ptp(nodes, axis=0).max())
    return np.array(_weiszfeld(nodes.tolist(), w.tolist(), q.tolist(), scale))


def _weiszfeld(nodes: list[list[float]], w: list[float], q: list[float], scale: float) -> list[float]:
    """Weiszfeld's iteration from q, in plain floats: the sums in numpy's order (left to right), so
    each iterate is numpy's to the bit. Only the convergence test differs: numpy's norm of a vector
    is a dot product that rounds differently here, so a step within 1e-6 of the tolerance is measured
    by numpy, and the iteration stops where numpy's would."""
    tolerance, floor = 1e-12 * scale, 1e-12 * scale
    for _ in range(10_000):
        factors = [wi / max(math.sqrt(sum([(a - b) * (a - b) for a, b in zip(node, q)])), floor)
                   for node, wi in zip(nodes, w)]
        total = sum(factors)
        updated = [sum([f * node[i] for f, node in zip(factors, nodes)]) / total for i in range(len(q))]
        step = math.sqrt(sum([(a - b) * (a - b) for a, b in zip(updated, q)]))
        if abs(step - tolerance) <= 1e-6 * tolerance:
            step = float(np.linalg.norm(np.array(updated) - np.array(q)))
        if step < tolerance:
            return updated
        q = updated
    return q


def switching_fraction(delta: float, delta0: float, delta_s: float) -> float:
    """Lambda of eq. (4.15): 0 before Delta_0, a linear ramp over Delta_s, then 1."""
    if delta < delta0:
        return 0.0
    if delta_s <= 0.0 or delta > delta0 + delta_s:
        return 1.0
    return (delta - delta0) / delta_s


def switching_weights(
    delta: float, stage1: Sequence[float], stage2: Sequence[float], delta0: float, delta_s: float
) -> np.ndarray:
    """rho_i = rho_i1 (1 - Lambda) + rho_i2 Lambda, eq. (4.14)."""
    lam = switching_fraction(delta, delta0, delta_s)
    return (1.0 - lam) * np.asarray(stage1, dtype=float) + lam * np.asarray(stage2, dtype=float)


class SwitchingVectorField:
    """The vector field of section 4.7 whose weights move from ``stage1`` to ``stage2``.

    The minimum depends only on Lambda, so its track is computed once for a grid of Lambda
    and interpolated; planning then needs no Weiszfeld iteration per step.
    """

    def __init__(
        self,
        nodes: np.ndarray,
        stage1: Sequence[float],
        stage2: Sequence[float],
        delta0: float = 0.0,
        delta_s: float = 0.0,
    ) -> None:
        self.nodes = np.asarray(nodes, dtype=float)
        self.stage1 = np.asarray(stage1, dtype=float)
        self.stage2 = np.asarray(stage2, dtype=float)
        if self.stage1.shape != (len(self.nodes),) or self.stage2.shape != (len(self.nodes),):
            raise ValueError(f"need one weight per node ({len(self.nodes)}), got {stage1!r} and {stage2!r}")
        if (self.stage1 <= 0.0).any() or (self.stage2 <= 0.0).any():
            raise ValueError(f"weights must be > 0, got {stage1!r} and {stage2!r}")
        if delta0 < 0.0 or delta_s < 0.0:
            raise ValueError(f"Delta_0 and Delta_s must be >= 0, got {delta0!r} and {delta_s!r}")
        self.delta0 = delta0
        self.delta_s = delta_s
        self._lambdas = np.linspace(0.0, 1.0, _MINIMUM_SAMPLES)
        track = []
        guess = None
        for lam in self._lambdas:
            guess = field_minimum(self.nodes, (1.0 - lam) * self.stage1 + lam * self.stage2, guess)
            track.append(guess)
        self._minima = np.array(track)

    def fraction(self, delta: float) -> float:
        return switching_fraction(delta, self.delta0, self.delta_s)

    def weights(self, delta: float) -> np.ndarray:
        lam = self.fraction(delta)
        return (1.0 - lam) * self.stage1 + lam * self.stage2

    def vector(self, q: np.ndarray, delta: float) -> np.ndarray:
        return field(q, self.nodes, self.weights(delta))

    def minimum(self, delta: float) -> np.ndarray:
        lam = self.fraction(delta)
        return np.array([np.interp(lam, self._lambdas, self._minima[:, k]) for k in range(self.nodes.shape[1])])

    @property
    def final_minimum(self) -> np.ndarray:
        return self._minima[-1].copy()


def generate_path(
    vf: SwitchingVectorField,
    start: Sequence[float],
    step: float,
    epsilon: float,
    max_steps: int = 10_000,
    stop_when: Callable[[np.ndarray], bool] | None = None,
    switch_in_valley: bool = False,
    fractions: list[float] | None = None,
) -> PlanResult:
    """Algorithm 1: step the virtual vehicle ``step`` m along Q until it is within epsilon of q_min.

    q_min is the stage-2 minimum (eq. 4.13), so the run ends only once Lambda = 1. The vehicle
    never steps past the current minimum: a fixed step across it would zig-zag, so the last
    step is shortened and the vehicle rests there, following the minimum as the switching
    weights move it on. ``stop_when(q)`` ends the run early with OK. Delta counts from the start,
    or with ``switch_in_valley`` from the first step within epsilon of the stage-1 minimum:
    section 4.7 applies the second set "once the vehicle is aligned at the centre of the valley".
    ``fractions``, if given, receives the Lambda in force at each point of the track.
    """
    if not step > 0.0:
        raise ValueError(f"step must be > 0, got {step!r}")
    if not epsilon > 0.0:
        raise ValueError(f"epsilon must be > 0, got {epsilon!r}")
    q = np.asarray(start, dtype=float).copy()
    points = [q.copy()]
    record = fractions.append if fractions is not None else (lambda lam: None)
    record(vf.fraction(0.0))

    def result(status: PlanStatus, message: str) -> PlanResult:
        return PlanResult(np.array(points), status, message)

    monitor = ProgressMonitor(tolerance=1e-9 * step)
    delta = 0.0
    counting = not switch_in_valley
    for _ in range(max_steps):
        target = vf.minimum(delta)
        distance = float(np.linalg.norm(q - target))
        if vf.fraction(delta) >= 1.0 and distance <= epsilon:
            return result(PlanStatus.OK, f"within {epsilon:g} m of the field minimum after {len(points) - 1} steps")
        if stop_when is not None and stop_when(q):
            return result(PlanStatus.OK, f"stop condition met after {len(points) - 1} steps")
        counting = counting or distance <= epsilon
        if counting:
            delta += step
        if distance <= epsilon:
            # resting in the valley while the weights switch is progress, not a stall
            monitor.reset()
            if distance > 0.0:
                q = target.copy()
                points.append(q.copy())
                record(vf.fraction(delta))
            continue
        direction = vf.vector(q, delta)
        q = q + (min(step, distance) / float(np.linalg.norm(direction))) * direction
        points.append(q.copy())
        record(vf.fraction(delta))
        # U is convex, so descent never moves away from its minimiser: distance is the progress
        if monitor.stalled(float(np.linalg.norm(q - vf.minimum(delta)))):
            recent = np.array(points[-monitor.window:])
            return result(
                PlanStatus.OSCILLATION,
                f"the path circles around {format_point(recent.mean(axis=0))} without approaching the field "
                f"minimum {format_point(vf.minimum(delta))}",
            )
    return result(PlanStatus.ITERATION_LIMIT, f"field minimum not reached within {max_steps} steps")
