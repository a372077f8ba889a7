"""Waypoint path: switching (Algorithm 2) and the optimal waypoint guidance law (section 5.6).

Eqs. (5.18)-(5.19) give each interior waypoint i the orientation half way between the
incoming leg (i-1 -> i) and the outgoing leg (i -> i+1): the bisector, with the heading
difference wrapped by ssa so that legs at 179 deg and -179 deg give 180 deg, not 0. Inside a
transition zone of ``transition_distance`` on either side of the waypoint, the reference
angle of the path ramps linearly from the leg angle to that bisector and on to the next
leg angle, so the LOS command has no step at a waypoint. The ramp is ours: the thesis prints
only the orientation at the waypoint. Without it (``ramp=False``, the thesis profile) the
reference holds the printed bisector throughout the zone and steps at its edges; with the zone
half a segment long or more, that is the orientation of the nearest waypoint. ``orientations``
replaces the bisectors by given ones (eq. 5.17's optimum or eq. 4.9's field, orientation.py).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ..gnc import ssa
from .los import Segment, make_segment


def waypoint_angle(angle_in: float, angle_out: float) -> float:
    """psi_i = psi_i1 + Delta psi_i / 2, Delta psi_i = ssa(psi_i2 - psi_i1), eq. (5.18); theta alike, eq. (5.19)."""
    return ssa(angle_in + 0.5 * ssa(angle_out - angle_in))


class WaypointPath:
    """Segments between consecutive waypoints, with the data the per-step guidance needs."""

    def __init__(self, waypoints: Sequence[Sequence[float]], transition_distance: float,
                 acceptance_radius: float, ramp: bool = True,
                 orientations: Sequence[tuple[float, float]] | None = None) -> None:
        """``orientations``: (psi_i, theta_i) in rad at every waypoint (only the interior ones are used);
        None: the bisectors of eqs. 5.18-5.19."""
        if len(waypoints) < 2:
            raise ValueError("a waypoint path needs at least 2 waypoints")
        self.waypoints = [tuple(float(v) for v in w) for w in waypoints]
        self.segments: list[Segment] = [make_segment(a, b) for a, b in zip(self.waypoints, self.waypoints[1:])]
        self.acceptance_radius = acceptance_radius
        self.ramp = ramp
        count = len(self.segments)
        # the orientation at the start waypoint of segment k relative to the incoming leg (enter) and to
        # segment k (leave); the first waypoint has none. Bisectors: +-half the turn.
        segs = self.segments
        if orientations is None:
            half_psi = [0.0] + [0.5 * ssa(segs[k].psi - segs[k - 1].psi) for k in range(1, count)]
            half_theta = [0.0] + [0.5 * (segs[k].theta - segs[k - 1].theta) for k in range(1, count)]
            self._enter = list(zip(half_psi, half_theta))
            self._leave = [(-a, -b) for a, b in self._enter]
        else:
            if len(orientations) != len(self.waypoints):
                raise ValueError(f"need one orientation per waypoint ({len(self.waypoints)}), got {len(orientations)}")
            self._enter = [(0.0, 0.0)] + [(ssa(orientations[k][0] - segs[k - 1].psi), orientations[k][1] - segs[k - 1].theta)
                                          for k in range(1, count)]
            self._leave = [(0.0, 0.0)] + [(ssa(orientations[k][0] - segs[k].psi), orientations[k][1] - segs[k].theta)
                                          for k in range(1, count)]
        self._zone = [min(transition_distance, 0.5 * seg.length) for seg in self.segments]
        # path length from the end of segment k to the final waypoint
        self.length_after = [0.0] * count
        for k in range(count - 2, -1, -1):
            self.length_after[k] = self.length_after[k + 1] + self.segments[k + 1].length

    def advance(self, k: int, x: float, y: float, z: float) -> int:
        """Index of the segment to track: move on while the vehicle is past the end of segment k.

        Past the end means its along-track projection exceeds the segment length (Algorithm 2,
        lines 6-8; the thesis divides by |w2 - w1| once and compares with 1, which mixes metres
        and fractions) or it is within the acceptance radius of the segment's end waypoint.
        """
        last = len(self.segments) - 1
        r2 = self.acceptance_radius * self.acceptance_radius
        while k < last:
            seg = self.segments[k]
            dx, dy, dz = x - seg.x0, y - seg.y0, z - seg.z0
            along = dx * seg.tx + dy * seg.ty + dz * seg.tz
            ex, ey, ez = x - seg.x1, y - seg.y1, z - seg.z1
            if along < seg.length and ex * ex + ey * ey + ez * ez > r2:
                break
            k += 1
        return k

    def nearest(self, x: float, y: float, z: float) -> int:
        """The segment closest to (x, y, z), for re-localizing after a jump."""
        best, best_d2 = 0, math.inf
        for k, seg in enumerate(self.segments):
            dx, dy, dz = x - seg.x0, y - seg.y0, z - seg.z0
            s = min(max(dx * seg.tx + dy * seg.ty + dz * seg.tz, 0.0), seg.length)
            ex, ey, ez = dx - s * seg.tx, dy - s * seg.ty, dz - s * seg.tz
            d2 = ex * ex + ey * ey + ez * ez
            if d2 < best_d2:
                best, best_d2 = k, d2
        return best

    def reference_angles(self, k: int, along: float) -> tuple[float, float]:
        """Path course and pitch at along-track position ``along`` (clamped) of segment k, eqs. (5.18)-(5.19)."""
        seg = self.segments[k]
        zone = self._zone[k]
        psi, theta = seg.psi, seg.theta
        if along < zone and k > 0:
            w = (zone - max(along, 0.0)) / zone if self.ramp else 1.0
            d_psi, d_theta = self._leave[k]
            return ssa(psi + d_psi * w), theta + d_theta * w
        if along > seg.length - zone and k + 1 < len(self.segments):
            w = (min(along, seg.length) - (seg.length - zone)) / zone if self.ramp else 1.0
            d_psi, d_theta = self._enter[k + 1]
            return ssa(psi + d_psi * w), theta + d_theta * w
        return psi, theta
