"""Docking errors, as in thesis Tables 5.3 and 5.4, and upstream of the dock (docs/docking.md).

The thesis gives its errors "between the AUV and the dock ... during the
docking preparation stage" and does not say at which instant. Ours:

* the **lateral and vertical miss, heading and pitch errors** where the vehicle
  crosses the docking plane (through the dock, normal to the dock's approach
  axis; the dock is N3, or under the thesis profile the end of the path:
  ``docking_target`` in figures.py), interpolated linearly between the two
  communication points that bracket it: where a dock's entrance would catch
  the vehicle. A fixed time or the last sample would mix in the travel of
  one step (6.5 cm at 1.3 m/s and 0.05 s);
* the **along-track error**: how far past the dock along the axis the vehicle
  is at the last logged sample, where the run stopped (the guidance's
  ``done``, the first communication point past the plane). It is what an
  interpolation to the plane removes, so it is measured where the run ends;
* the same miss and angles at **upstream planes**, parallel to the docking
  plane ``before`` m ahead of it, from the dock's axis (its line through the
  dock): what the docking error would be if the dock stood there;
* the **RMS track error** over the docking-preparation stage: the RMS of the
  guidance's own distance from its predefined path, hypot(cross-track,
  vertical-track), over the samples it reports in that phase.

Delta x, Delta y, Delta z of an ``Arrival`` are the NED components of the miss
from the plane's point on the axis; lateral is positive to starboard of the
axis, vertical positive below it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from ..gnc import ssa

Point = tuple[float, float, float]

# m before the dock: both lie ahead of the straight run-in our `tuned` path adds (83-86 m for the
# starts of examples/campaigns/docking_matrix.toml), on the vector-field part of every path
UPSTREAM_PLANES = (100.0, 130.0)


@dataclass(frozen=True)
class Arrival:
    time: float  # s
    dx: float  # m, NED components of the miss
    dy: float
    dz: float
    lateral: float  # m, horizontal miss, positive to starboard of the axis
    vertical: float  # m, positive below the axis
    dpsi: float  # rad, heading minus the axis heading, wrapped
    dtheta: float  # rad, pitch minus the axis pitch
    speed: float  # m/s, surge speed at the crossing


def approach_angles(axis: Point) -> tuple[float, float]:
    """Heading and pitch (positive nose up) of a vehicle moving along the axis, NED."""
    return math.atan2(axis[1], axis[0]), math.atan2(-axis[2], math.hypot(axis[0], axis[1]))


def _unit(axis: Point) -> Point:
    norm = math.sqrt(sum(a * a for a in axis))
    return axis[0] / norm, axis[1] / norm, axis[2] / norm


def along_axis(x: float, y: float, z: float, dock: Point, axis: Point) -> float:
    """Signed distance (m) of (x, y, z) past the docking plane, along the axis: negative short of N3."""
    ax, ay, az = _unit(axis)
    return (x - dock[0]) * ax + (y - dock[1]) * ay + (z - dock[2]) * az


def docking_plane_crossing(t: Sequence[float], x: Sequence[float], y: Sequence[float], z: Sequence[float],
                           psi: Sequence[float], theta: Sequence[float], u: Sequence[float],
                           dock: Point, axis: Point, before: float = 0.0) -> Arrival | None:
    """The first crossing from behind of the plane normal to the axis ``before`` m short of the dock
    (0: the docking plane), or None if the vehicle never gets there."""
    ax, ay, az = (float(a) for a in _unit(axis))  # plain floats, whatever the geometry's type
    point = (float(dock[0]) - before * ax, float(dock[1]) - before * ay, float(dock[2]) - before * az)
    psi_axis, theta_axis = approach_angles((ax, ay, az))

    px, py, pz = point
    # along_axis for every sample, written out: a run has some 14,000 of them and a sweep measures 3 planes
    along = [(xi - px) * ax + (yi - py) * ay + (zi - pz) * az for xi, yi, zi in zip(x, y, z)]
    for i in range(1, len(t)):
        previous, current = along[i - 1], along[i]
        if previous < 0.0 <= current:
            w = -previous / (current - previous)

            def at(series: Sequence[float]) -> float:
                return series[i - 1] + w * (series[i] - series[i - 1])

            dx, dy, dz = at(x) - point[0], at(y) - point[1], at(z) - point[2]
            # lateral: horizontal, perpendicular to the axis, positive to starboard
            lx, ly = -ay, ax
            lateral_norm = math.hypot(lx, ly) or 1.0
            return Arrival(at(t), dx, dy, dz, (dx * lx + dy * ly) / lateral_norm, dz,
                           ssa(at(psi) - psi_axis), at(theta) - theta_axis, at(u))
    return None


def rms_track_error(phase: Sequence[float], cross_track: Sequence[float], vertical_track: Sequence[float],
                    stage: int) -> float:
    """RMS (m) of the distance from the path, hypot(cross-track, vertical-track), over the samples whose
    phase is ``stage``; NaN if there are none. The samples are equally spaced in time (t0 + k*h)."""
    squares = [e * e + v * v for p, e, v in zip(phase, cross_track, vertical_track) if p == stage]
    return math.sqrt(sum(squares) / len(squares)) if squares else math.nan
