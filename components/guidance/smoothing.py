"""A flyable predefined path: the planned path as flown by a virtual vehicle that turns like the AUV.

The vector field of Algorithm 1 flows into its minimum from whatever side the
start lies on, so a start off the approach axis reaches the valley centre at
an angle and turns onto the axis there within a few metres: a corner the NPS
AUV II (turning radius about 30 m at 10 deg rudder) cannot follow. It
overshoots by tens of metres and is still settling at the dock.

Section 4.6.2 generates the path "using a virtual AUV"; here that virtual
vehicle gets the real one's kinematic limit. It moves at a constant speed,
steers by pure pursuit toward the point ``lookahead`` ahead of its projection
on the planned path, and turns at most ``1 / turn_radius`` rad per metre.
Where the planned path bends gently the flown path lies on it; corners are
rounded to the turning radius. Once the virtual vehicle has settled on the
final approach it joins it exactly, so the path still ends along the axis.
"""

from __future__ import annotations

import math

import numpy as np

from .polyline import arc_lengths


# The projection searches this many segments ahead of the last one.
_WINDOW = 40


class _Projector:
    """Projections onto a polyline, forward from a given segment: which segment is nearest and where.

    The nearest of ``_WINDOW`` segments is screened for all of them at once (numpy over the window,
    sums in a fixed order); only the segments within a bound of the smallest screened distance are
    measured by ``_nearest``, which decides as the one-by-one search did, so the result is the same
    to the bit: the bound (1e-9 of the coordinates' scale) is far above the rounding differences of
    the two ways (about 1e-13 here) and far below the distance between any two segments that are
    not tied at a shared vertex.
    """

    def __init__(self, points: np.ndarray, s: np.ndarray) -> None:
        self.points, self.s = points, s
        self._a = points[:-1]
        self._ab = np.diff(points, axis=0)
        length2 = (self._ab * self._ab).sum(axis=1)
        self._inverse = np.divide(1.0, length2, out=np.zeros_like(length2), where=length2 > 0.0)
        self._delta = 1e-9 * (1.0 + float(np.abs(points).max()))

    def project(self, p: np.ndarray, first: int) -> tuple[int, float]:
        """Segment index and arc length of p's projection, searching forward from segment ``first``."""
        last = min(first + _WINDOW, len(self.points) - 1)
        a, ab = self._a[first:last], self._ab[first:last]
        w = np.clip(((p - a) * ab).sum(axis=1) * self._inverse[first:last], 0.0, 1.0)
        r = p - (a + w[:, None] * ab)
        d2 = (r * r).sum(axis=1)
        smallest = float(d2.min())
        bound = 2.0 * self._delta * (2.0 * math.sqrt(smallest) + self._delta)
        return _nearest(self.points, self.s, p, first, (np.flatnonzero(d2 <= smallest + bound) + first).tolist())


def _nearest(points: np.ndarray, s: np.ndarray, p: np.ndarray, first: int, segments: list[int]) -> tuple[int, float]:
    """The first of ``segments`` (ascending) nearest to p, and the arc length of p's projection on it;
    ``first`` and its start if none is (p not finite)."""
    best, best_d2, best_s = first, math.inf, s[first]
    for k in segments:
        a, b = points[k], points[k + 1]
        ab = b - a
        length2 = float(ab @ ab)
        w = 0.0 if length2 == 0.0 else min(max(float((p - a) @ ab) / length2, 0.0), 1.0)
        q = a + w * ab
        d2 = float((p - q) @ (p - q))
        if d2 < best_d2:
            best, best_d2, best_s = k, d2, s[k] + w * math.sqrt(length2)
    return best, best_s


def _point_at(points: np.ndarray, s: np.ndarray, length: float) -> np.ndarray:
    length = min(max(length, 0.0), s[-1])
    return np.array([np.interp(length, s, points[:, i]) for i in range(points.shape[1])])


def _turn_toward(d: np.ndarray, target: np.ndarray, max_angle: float) -> np.ndarray:
    """Unit vector d rotated toward unit vector target by at most max_angle (rad)."""
    angle = math.acos(min(max(float(d @ target), -1.0), 1.0))
    if angle <= max_angle:
        return target
    normal = target - float(d @ target) * d
    n = float(np.linalg.norm(normal))
    if n < 1e-12:  # target straight behind: turn in the horizontal plane, to starboard
        normal, n = np.array([-d[1], d[0], 0.0]), math.hypot(d[0], d[1]) or 1.0
    normal /= n
    return math.cos(max_angle) * d + math.sin(max_angle) * normal


def fly_path(planned: np.ndarray, approach_start_length: float, turn_radius: float, lookahead: float,
             step: float = 0.5, join_tolerance: float = 0.01) -> np.ndarray | None:
    """The planned path (n, 3) as flown with a minimum turning radius; None if the virtual
    vehicle does not settle on the final approach (the straight last leg, which starts
    ``approach_start_length`` metres along the planned path) before the dock."""
    s = arc_lengths(planned)
    end = planned[-1]
    axis = end - planned[-2]
    axis /= np.linalg.norm(axis)
    p = planned[0].astype(float)
    d = planned[1] - planned[0]
    d /= np.linalg.norm(d)
    flown = [p.copy()]
    k = 0
    max_turn = step / turn_radius
    projector = _Projector(planned, s)
    for _ in range(int(3 * s[-1] / step) + 10):
        k, along = projector.project(p, k)
        if along >= approach_start_length:
            offset = (p - end) - float((p - end) @ axis) * axis
            if float(np.linalg.norm(offset)) < join_tolerance and float(d @ axis) > math.cos(0.01):
                flown.append(end - float((end - p) @ axis) * axis)  # onto the axis, then straight in
                flown.append(end.copy())
                return np.array(flown)
        if s[-1] - along < lookahead:
            return None  # still unsettled this close to the dock
        target = _point_at(planned, s, along + lookahead) - p
        d = _turn_toward(d, target / np.linalg.norm(target), max_turn)
        d /= np.linalg.norm(d)
        p = p + step * d
        flown.append(p.copy())
    return None
