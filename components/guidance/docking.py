"""Homing and docking path, thesis section 4.6: potential field outside 2D, vector field inside.

Homing (section 4.6.1) runs the virtual vehicle down the potential field to its minimum, the
entry gate of ``DockingGeometry``; docking preparation (section 4.6.2, Algorithm 1) runs it
through the switching vector field from there. The ``tuned`` profile ends the path with a
straight final approach along the approach axis into N3 (the thesis' "final docking stage"),
starting at the stage-2 field minimum or ``final_approach_length`` before N3, whichever is
farther out, and rounds it to the vehicle's turning radius (smoothing.py). The ``thesis``
profile hands over to the vector field at the first |q - N3| <= 2D and ends the path where
Algorithm 1 ends, within epsilon of the stage-2 minimum (eq. 4.13): N3 itself on the thesis's
geometry (docs/guidance.md, "The thesis's geometry"); on a geometry where it ends short of N3 the
vehicle follows its last segment on to N3's plane.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .geometry import DockingGeometry
from .obstacles import Obstacle, first_intrusion
from .params import GuidanceParams
from .polyline import arc_lengths, midpoints, resample
from .smoothing import fly_path
from .potential_field import PotentialField, descend
from .status import PlanStatus, format_point
from .vector_field import SwitchingVectorField, field_minimum, generate_path

# a docking-preparation path that turns more than this at one waypoint reverses direction (a
# start ahead of the nodes); at the start of the final approach the limit is tighter
_MAX_TURN = math.radians(90.0)
_MAX_JUNCTION_TURN = math.radians(45.0)


def _turn_angles(points: np.ndarray) -> np.ndarray:
    """Direction change (rad) at each interior point of a polyline."""
    d = np.diff(points, axis=0)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return np.arccos(np.clip((d[1:] * d[:-1]).sum(axis=1), -1.0, 1.0))


@dataclass(frozen=True, eq=False)
class DockingPlan:
    waypoints: np.ndarray  # (n, 3), start first, dock last
    docking: np.ndarray  # (n,) bool: waypoint belongs to the docking-preparation part
    final_approach_index: int  # first waypoint of the straight run into the dock (thesis: see ``dock``)
    homing_path: np.ndarray  # raw virtual-vehicle tracks, for plots
    docking_path: np.ndarray
    status: PlanStatus
    message: str
    # arrival is the crossing of the plane through ``dock`` (N3) normal to the approach axis ``axis``
    # (from behind, on the path from final_approach_index on)
    dock: np.ndarray
    axis: np.ndarray


class _Refused(Exception):
    """A planning failure, carried out of the helpers to ``plan_docking_path``."""

    def __init__(self, status: PlanStatus, message: str, homing: np.ndarray | None = None,
                 docking: np.ndarray | None = None) -> None:
        super().__init__(message)
        self.status, self.message = status, message
        self.homing = np.empty((0, 3)) if homing is None else homing
        self.docking = np.empty((0, 3)) if docking is None else docking


def plan_docking_path(
    start: Sequence[float],
    params: GuidanceParams,
    obstacles: Sequence[Obstacle] = (),
) -> DockingPlan:
    """Predefined path from ``start`` (NED, m) into the dock N3, arriving along the approach axis.

    Never raises for an infeasible mission: the plan then holds the start only, a failure
    status and a message saying why.
    """
    geometry = DockingGeometry.from_nodes(params.node1, params.node2, params.node3)
    q0 = np.asarray(start, dtype=float)
    dock, axis = geometry.dock, geometry.axis
    try:
        _refuse_blocked_points(q0, geometry, obstacles)
        homing = _homing_leg(q0, geometry, params, obstacles)
        if params.profile == "thesis":
            waypoints, prep = _thesis_path(homing, geometry, params)
            # arrival at N3 as under `tuned` (Tables 5.3/5.4 are errors "between the AUV and the dock"): on the
            # last stretch of the path behind N3's plane; a path that ends short of it (a geometry whose stage-2
            # minimum is not N3, docs/guidance.md) is followed on along its last segment to that plane
            ahead = np.flatnonzero((waypoints[:-1] - dock) @ axis >= 0.0)
            final_index = int(ahead[-1]) + 1 if len(ahead) else len(waypoints) - 2
            # N3 is passed by, unless the path ends at it (a geometry or dock weight that makes N3 the minimum)
            n3_checked = len(waypoints) if math.dist(waypoints[-1], dock) > params.node_clearance else 0
        else:
            waypoints, final_index, prep = _tuned_path(homing, geometry, params)
            n3_checked = final_index + 1  # N3 only up to the final approach, which ends there
        _check_clearance(waypoints, n3_checked, geometry, params, obstacles, homing, prep)
    except _Refused as refusal:
        return DockingPlan(q0[None].copy(), np.zeros(1, bool), 0, refusal.homing, refusal.docking,
                           refusal.status, refusal.message, geometry.dock, geometry.axis)
    docking = np.linalg.norm(waypoints - geometry.dock, axis=1) <= geometry.region_radius + 1e-6
    return DockingPlan(waypoints, docking, final_index, homing, prep, PlanStatus.OK,
                       f"{len(waypoints)} waypoints, {arc_lengths(waypoints)[-1]:.0f} m to the dock", dock, axis)


def _tuned_path(homing: np.ndarray, geometry: DockingGeometry,
                params: GuidanceParams) -> tuple[np.ndarray, int, np.ndarray]:
    """Docking preparation up to the final approach, the straight run into N3, rounded to the
    turning radius; returns the waypoints, the index where the run-in begins and the raw prep track."""
    approach_start = _final_approach_start(geometry, params)
    prep = _docking_leg(homing, approach_start, geometry, params)
    spacing = params.waypoint_spacing
    # each leg resampled on its own keeps the gate and the start of the final approach as
    # waypoints; the last virtual-vehicle point is replaced by the exact approach start
    homing_waypoints = resample(homing, spacing)
    prep_waypoints = resample(np.vstack([prep[:1], prep[1:-1], approach_start]), spacing)
    final_waypoints = resample(np.array([approach_start, geometry.dock]), spacing)
    planned = np.vstack([homing_waypoints, prep_waypoints[1:], final_waypoints[1:]])
    gate_index = len(homing_waypoints) - 1
    final_index = gate_index + len(prep_waypoints) - 1
    _check_alignment(planned, gate_index, final_index, prep[-1] - approach_start, geometry, params, homing, prep)
    waypoints, final_index = _flyable(planned, final_index, params, homing, prep)
    return waypoints, final_index, prep


def _thesis_path(homing: np.ndarray, geometry: DockingGeometry,
                 params: GuidanceParams) -> tuple[np.ndarray, np.ndarray]:
    """Algorithm 1 from the end of homing until it is within epsilon of the stage-2 minimum
    (eq. 4.13), with no run-in and no smoothing; returns the waypoints and the raw prep track."""
    prep = _vector_field_leg(homing, geometry, params, switch_in_valley=True)
    homing_waypoints = resample(homing, params.waypoint_spacing)
    waypoints = np.vstack([homing_waypoints, resample(prep, params.waypoint_spacing)[1:]])
    if len(waypoints) < 2:
        raise _Refused(PlanStatus.MISALIGNED, f"the start {format_point(homing[0])} is the end of the "
                                              "vector-field path: nothing to follow", homing, prep)
    _check_alignment(waypoints, len(homing_waypoints) - 1, len(waypoints) - 2, None, geometry, params, homing, prep)
    return waypoints, prep


def _refuse_blocked_points(q0: np.ndarray, geometry: DockingGeometry, obstacles: Sequence[Obstacle]) -> None:
    for i, obstacle in enumerate(obstacles):
        if float(obstacle.surface_distance(q0)) <= 0.0:
            raise _Refused(PlanStatus.START_IN_OBSTACLE, f"start {format_point(q0)} lies inside obstacle {i}")
    named = (("dock N3", geometry.dock), ("sensor node N1", geometry.nodes[0]), ("sensor node N2", geometry.nodes[1]),
             ("entry gate of the docking region", geometry.entry_gate))
    for name, point in named:
        for i, obstacle in enumerate(obstacles):
            if float(obstacle.surface_distance(point)) <= 0.0:
                raise _Refused(PlanStatus.GOAL_IN_OBSTACLE,
                               f"dock unreachable: the {name} {format_point(point)} lies inside obstacle {i}")


def _homing_leg(q0: np.ndarray, geometry: DockingGeometry, params: GuidanceParams,
                obstacles: Sequence[Obstacle]) -> np.ndarray:
    """Potential-field path to the entry gate, or just the start when it is inside 2D."""
    if float(np.linalg.norm(q0 - geometry.dock)) <= geometry.region_radius:
        return q0[None].copy()
    pf = PotentialField(tuple(geometry.entry_gate), tuple(obstacles), params.attraction_gain,
                        params.attraction_exponent, params.repulsion_gain, params.influence_distance,
                        squared=params.profile == "tuned")
    # tuned: homing runs to the minimum of its potential, the gate (section 4.6.1), so the vector
    # field always starts on the approach axis; docs/guidance.md says why not at |q| = 2D
    homing = descend(pf, q0, params.planning_step, max_steps=params.max_planning_steps)
    if not homing.ok:
        raise _Refused(homing.status, f"homing: {homing.message}", homing.points)
    points = midpoints(homing.points)
    if params.profile == "thesis":
        # section 4.6: docking preparation takes over at the first |q - N3| <= 2D
        inside = np.flatnonzero(np.linalg.norm(points - geometry.dock, axis=1) <= geometry.region_radius + 1e-6)
        points = points[: inside[0] + 1] if len(inside) else points
    return points


def _final_approach_start(geometry: DockingGeometry, params: GuidanceParams) -> np.ndarray:
    minimum = field_minimum(geometry.nodes, params.weights_stage2)
    length = max(params.final_approach_length, -float((minimum - geometry.dock) @ geometry.axis))
    return geometry.dock - length * geometry.axis


def _docking_leg(homing: np.ndarray, approach_start: np.ndarray, geometry: DockingGeometry,
                 params: GuidanceParams) -> np.ndarray:
    """Algorithm 1 from the end of homing until the path crosses into the final approach."""
    dock, axis = geometry.dock, geometry.axis
    plane = float((approach_start - dock) @ axis)
    behind = float((homing[-1] - dock) @ axis) < plane

    def crossed_into_final_approach(q: np.ndarray) -> bool:
        # only a crossing from behind counts: a path entering the zone from the side must not stop there
        nonlocal behind
        was_behind, behind = behind, float((q - dock) @ axis) < plane
        return was_behind and not behind

    return _vector_field_leg(homing, geometry, params, stop_when=crossed_into_final_approach)


def _vector_field_leg(homing: np.ndarray, geometry: DockingGeometry, params: GuidanceParams,
                      **options: Any) -> np.ndarray:
    """The virtual vehicle's track through the switching vector field from the end of homing;
    ``options`` go to ``generate_path``."""
    vf = SwitchingVectorField(geometry.nodes, params.weights_stage1, params.weights_stage2,
                              params.switch_start, params.switch_length)
    prep = generate_path(vf, homing[-1], params.planning_step, params.field_epsilon,
                         max_steps=params.max_planning_steps, **options)
    if not prep.ok:
        raise _Refused(prep.status, f"docking preparation: {prep.message}", homing, prep.points)
    return prep.points


def _check_alignment(waypoints: np.ndarray, gate_index: int, final_index: int, junction_offset: np.ndarray | None,
                     geometry: DockingGeometry, params: GuidanceParams, homing: np.ndarray, prep: np.ndarray) -> None:
    """Refuse a docking-preparation path that reverses or meets the final approach off the axis
    (``junction_offset`` None: a path without a final approach, checked for reversal only)."""
    offset = np.zeros(3) if junction_offset is None else junction_offset
    lateral = float(np.linalg.norm(offset - (offset @ geometry.axis) * geometry.axis))
    # a start on the final approach itself leaves no interior waypoint to turn at
    turns = np.concatenate(([0.0], _turn_angles(waypoints[gate_index : final_index + 2])))
    worst = int(np.argmax(turns))
    junction = "" if junction_offset is None else f" and meets the final approach {lateral:.2f} m off the axis"
    if lateral > max(params.field_epsilon, params.planning_step) or turns[worst] > _MAX_TURN \
            or (junction_offset is not None and turns[-1] > _MAX_JUNCTION_TURN):
        raise _Refused(PlanStatus.MISALIGNED,
                       f"docking preparation cannot bring the vehicle onto the approach axis: it turns "
                       f"{math.degrees(turns[worst]):.0f} deg at {format_point(waypoints[gate_index + worst])}"
                       f"{junction}; start farther than "
                       f"2D = {geometry.region_radius:.1f} m from the dock or inside the region behind the "
                       "sensor nodes",
                       homing, prep)


def _flyable(planned: np.ndarray, final_index: int, params: GuidanceParams, homing: np.ndarray,
             prep: np.ndarray) -> tuple[np.ndarray, int]:
    """The planned path rounded to the vehicle's turning radius (smoothing.py), resampled;
    returns the waypoints and the index where the straight final approach begins."""
    flown = fly_path(planned, float(arc_lengths(planned[: final_index + 1])[-1]), params.turn_radius,
                     0.5 * params.turn_radius, join_tolerance=0.03)
    if flown is None:
        raise _Refused(PlanStatus.MISALIGNED,
                       f"a vehicle turning at a radius of {params.turn_radius:g} m cannot settle on the final "
                       "approach before the dock; start farther out or lower turn_radius", homing, prep)
    approach = resample(flown[:-1], params.waypoint_spacing)
    final = resample(flown[-2:], params.waypoint_spacing)
    return np.vstack([approach, final[1:]]), len(approach) - 1


def _check_clearance(waypoints: np.ndarray, n3_checked: int, geometry: DockingGeometry,
                     params: GuidanceParams, obstacles: Sequence[Obstacle], homing: np.ndarray,
                     prep: np.ndarray) -> None:
    """Refuse a path through an obstacle (the vector field ignores them) or too close to a node
    (N3: its first ``n3_checked`` waypoints)."""
    centers = np.array([o.center for o in obstacles], dtype=float).reshape(-1, 3)
    hit = first_intrusion(waypoints, centers, np.array([o.radius for o in obstacles], dtype=float))
    if hit is not None:
        inside = float(np.linalg.norm(waypoints[hit[0]] - geometry.dock)) <= geometry.region_radius
        leg = "docking-preparation path (the vector field does not avoid obstacles)" if inside else "homing path"
        raise _Refused(PlanStatus.COLLISION,
                       f"dock unreachable: the {leg} crosses obstacle {hit[1]} at {format_point(hit[2])}", homing, prep)
    if params.node_clearance <= 0.0:
        return
    for node, points in ((0, waypoints), (1, waypoints), (2, waypoints[:n3_checked])):
        hit = first_intrusion(points, geometry.nodes[node : node + 1], np.array([params.node_clearance]))
        if hit is not None:
            raise _Refused(PlanStatus.COLLISION, f"the path passes within {params.node_clearance:g} m of node "
                                                 f"N{node + 1} at {format_point(hit[2])}", homing, prep)
