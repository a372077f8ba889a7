"""Mission guidance: plans the homing and docking path once, then runs LOS every step.

This is the block the guidance FMU wraps. All state lives on the instance, so several
vehicles can be guided in one process.
"""

from __future__ import annotations

import math
from enum import IntEnum
from typing import ClassVar, NamedTuple

import numpy as np

from .docking import DockingPlan, plan_docking_path
from .geometry import DockingGeometry
from .ilos import integral_rate
from .los import los_angles, make_segment, path_errors
from .obstacles import first_intrusion, parse_obstacles
from .orientation import field_orientation, lqr_orientations, unwrap
from .params import GuidanceParams, parse_waypoints
from .path_speed import surge_command, target_rate
from .safety import Safety, safety_state
from .speed import SpeedProfile
from .status import PlanStatus
from .vector_field import SwitchingVectorField, field, generate_path
from .waypoints import WaypointPath, waypoint_angle

# eq. 4.9's direction is kept only where |Q| is at least this fraction of sum(rho): at and around
# the field minimum, where the virtual vehicle rests while the weights switch, Q ~ 0 has no direction
_FIELD_DIRECTION_FLOOR = 0.05


class Phase(IntEnum):
    HOMING = 0  # potential-field part of the path, |q - N3| > 2D (section 4.6.1)
    DOCKING_PREPARATION = 1  # vector-field part and final approach (section 4.6.2)
    ARRIVED = 2  # crossed the docking plane through N3
    FAILED = 3  # no path: see Guidance.status and Guidance.message


class GuidanceOutput(NamedTuple):
    psi_d: float  # rad, desired heading
    theta_d: float  # rad, desired pitch, positive nose up
    z_d: float  # m, path depth at the vehicle's along-track position
    u_d: float  # m/s, desired surge speed
    u_d_dot: float  # m/s^2, feed-forward of u_d for eq. (5.9)
    waypoint_index: int  # waypoint being approached (end of the active segment)
    phase: int  # Phase
    cross_track_error: float  # m, horizontal, positive = vehicle starboard of the path
    vertical_track_error: float  # m, positive = vehicle below the path
    distance_to_dock: float  # m, straight line to the dock
    done: bool  # arrived or failed
    status: int  # PlanStatus of the path
    failed: bool  # no path from a real navigation fix: see Guidance.message


def has_fix(x: float, y: float, z: float, psi: float, theta: float, u: float) -> bool:
    """Whether the navigation inputs are a real fix: not all six exactly 0.0, the start values of
    inputs that no one has set yet (or that a master hands the first step, docs/guidance.md)."""
    return x != 0.0 or y != 0.0 or z != 0.0 or psi != 0.0 or theta != 0.0 or u != 0.0


class Guidance:
    """Homing and docking guidance of thesis chapters 4 and 5.

    ``plan(x, y, z)`` builds the predefined path from a start position; ``update`` plans
    from its first real navigation fix (``has_fix``) if ``plan`` was not called, and holds
    the vehicle until then. With ``waypoints_json`` set, that path is followed as given
    and its last waypoint is the dock.
    """

    # objects replaced but never changed in place: an FMU state keeps them by reference (components/fmi/state.py)
    IMMUTABLE_ATTRIBUTES: ClassVar[tuple[str, ...]] = ("params", "obstacles", "geometry", "speed_profile",
                                                       "plan_result", "path")

    def __init__(self, params: GuidanceParams | None = None) -> None:
        self.params = params if params is not None else GuidanceParams()
        p = self.params
        self.obstacles = parse_obstacles(p.obstacles_json)
        self.geometry = DockingGeometry.from_nodes(p.node1, p.node2, p.node3)
        self.speed_profile = SpeedProfile(p.cruise_speed, p.final_speed, p.speed_profile == "converging",
                                          p.slowdown_length)
        self.plan_result: DockingPlan | None = None
        self.path: WaypointPath | None = None
        self.status: PlanStatus | None = None
        self.message = "not planned yet"
        self.arrival_time: float | None = None
        self.planned_from: tuple[float, float, float] | None = None  # start of the last plan
        self.plan_count = 0  # plans made, so a wrapper can tell a new plan's outcome
        self._segment = 0
        self._phase = Phase.HOMING
        self._final_index = 0
        self._docking: list[bool] = []
        self._dock = tuple(float(v) for v in self.geometry.dock)
        self._axis = tuple(float(v) for v in self.geometry.axis)
        self._y_int = 0.0  # integral LOS state, m (ilos.py)
        self._e_y = 0.0  # cross-track error of the last update, m
        self._last: tuple[float, float, float] | None = None  # position of the last update
        self._chi: float | None = None  # path variable of eqs. 5.7-5.8, m of arc length (path_speed.py)
        self._arc = 0.0  # the vehicle's arc length along the path at the last update, m

    @property
    def waypoints(self) -> np.ndarray:
        return np.array(self.path.waypoints) if self.path is not None else np.empty((0, 3))

    def plan(self, x: float, y: float, z: float) -> PlanStatus:
        """Plan (or load) the path for a vehicle starting at (x, y, z) m NED."""
        p = self.params
        start = np.array([x, y, z], dtype=float)
        explicit = parse_waypoints(p.waypoints_json)
        if explicit:
            self._dock = explicit[-1]
            waypoints, docking, final_index = self._load(start, np.array(explicit))
        else:
            planned = plan_docking_path(start, p, self.obstacles)
            self.plan_result, self.status, self.message = planned, planned.status, planned.message
            self._dock = tuple(float(v) for v in planned.dock)
            self._axis = tuple(float(v) for v in planned.axis)
            waypoints, docking, final_index = planned.waypoints, planned.docking, planned.final_approach_index
        self._segment = 0
        self._phase = Phase.HOMING
        self.arrival_time = None
        self._chi = None
        self._last = self.planned_from = (x, y, z)
        self.plan_count += 1
        if self.status is not PlanStatus.OK:
            self.path = None
            self._phase = Phase.FAILED
            return self.status
        self._docking = [bool(v) for v in docking]
        self._final_index = int(final_index)
        orientations = self._orientations(waypoints) if p.field_heading or p.waypoint_lqr_weight else None
        self.path = WaypointPath(waypoints, p.transition_distance, p.acceptance_radius, ramp=p.profile == "tuned",
                                 orientations=orientations)
        if explicit:
            last = self.path.segments[-1]
            self._axis = (last.tx, last.ty, last.tz)
        return self.status

    def _orientations(self, waypoints: np.ndarray) -> list[tuple[float, float]]:
        """(psi_i, theta_i) at every waypoint: eq. 5.18-5.19's bisectors, eq. 4.9's field direction in
        place of psi_i on docking preparation before the final approach (``field_heading``), then
        eq. 5.17's LQR optimum over all interior waypoints (``waypoint_lqr_weight``; orientation.py)."""
        p = self.params
        legs = [make_segment(a, b) for a, b in zip(waypoints[:-1], waypoints[1:])]
        psi = [legs[0].psi] + [waypoint_angle(a.psi, b.psi) for a, b in zip(legs, legs[1:])]
        theta = [legs[0].theta] + [a.theta + 0.5 * (b.theta - a.theta) for a, b in zip(legs, legs[1:])]
        if p.field_heading and self.plan_result is not None and len(self.plan_result.docking_path):
            for i, heading in self._field_headings(waypoints).items():
                psi[i] = heading
        if p.waypoint_lqr_weight:
            psi = [psi[0]] + lqr_orientations(unwrap(psi[1:], psi[0]), psi[0], p.waypoint_lqr_weight)
            theta = [theta[0]] + lqr_orientations(theta[1:], theta[0], p.waypoint_lqr_weight)
        return list(zip(psi, theta)) + [(legs[-1].psi, legs[-1].theta)]

    def _field_headings(self, waypoints: np.ndarray) -> dict[int, float]:
        """Eq. 4.9 at each interior docking-preparation waypoint whose nearest point of the virtual
        vehicle's track is not the track's end (beyond it lies the tuned run-in, not the field's path),
        with the switching weights (eq. 4.14) the virtual vehicle had at that point."""
        p, nodes = self.params, self.geometry.nodes
        prep = self.plan_result.docking_path
        vf = SwitchingVectorField(nodes, p.weights_stage1, p.weights_stage2, p.switch_start, p.switch_length)
        fractions: list[float] = []
        # the same run as the plan's (docking.py), recorded: a stop condition only cuts it short
        generate_path(vf, prep[0], p.planning_step, p.field_epsilon, max_steps=p.max_planning_steps,
                      switch_in_valley=p.profile == "thesis", fractions=fractions)
        lambdas = np.array(fractions[: len(prep)])
        stage1, stage2 = np.array(p.weights_stage1), np.array(p.weights_stage2)
        headings = {}
        end = self._final_index if p.profile == "tuned" else len(waypoints) - 1
        for i in range(1, min(end, len(waypoints) - 1)):
            nearest = int(np.argmin(np.linalg.norm(prep - waypoints[i], axis=1)))
            if not self._docking[i] or nearest == len(prep) - 1:
                continue
            lam = float(lambdas[nearest])
            weights = (1.0 - lam) * stage1 + lam * stage2
            if float(np.linalg.norm(field(waypoints[i], nodes, weights))) >= _FIELD_DIRECTION_FLOOR * weights.sum():
                headings[i] = field_orientation(waypoints[i], nodes, weights)
        return headings

    def _load(self, start: np.ndarray, waypoints: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
        """Checks for a given path; its last segment is the final approach into the dock."""
        self.plan_result = None
        centers = np.array([o.center for o in self.obstacles], dtype=float).reshape(-1, 3)
        radii = np.array([o.radius for o in self.obstacles], dtype=float)
        inside = np.flatnonzero(np.linalg.norm(centers - start, axis=1) <= radii)
        hit = first_intrusion(waypoints, centers, radii)
        if len(inside):
            self.status, self.message = PlanStatus.START_IN_OBSTACLE, f"start lies inside obstacle {inside[0]}"
        elif hit is not None:
            self.status = PlanStatus.COLLISION
            self.message = f"waypoints_json segment {hit[0]} crosses obstacle {hit[1]}"
        else:
            self.status, self.message = PlanStatus.OK, f"{len(waypoints)} waypoints from waypoints_json"
        docking = np.linalg.norm(waypoints - waypoints[-1], axis=1) <= self.geometry.region_radius
        return waypoints, docking, len(waypoints) - 2

    def _relocate(self, x: float, y: float, z: float) -> None:
        """After a navigation jump: go on from the segment nearest to (x, y, z), or plan from
        there if there is no path (the last plan failed)."""
        if self._phase is Phase.ARRIVED:
            return
        if self.path is None:
            self.plan(x, y, z)
        else:
            self._segment = self.path.nearest(x, y, z)
            self._phase = Phase.DOCKING_PREPARATION if self._docking[self._segment] else Phase.HOMING
        self._y_int = 0.0  # it integrated the error along another part of the path
        self._chi = None  # and the path variable starts again where the vehicle is

    def _behind_dock(self, x: float, y: float, z: float) -> bool:
        dock, axis = self._dock, self._axis
        return (x - dock[0]) * axis[0] + (y - dock[1]) * axis[1] + (z - dock[2]) * axis[2] < 0.0

    def advance(self, h: float) -> None:
        """Integrate the integral-LOS state over a step of h seconds with the last update's error held."""
        if self.path is None or self._phase is Phase.ARRIVED:
            return
        p = self.params
        if p.integral_gain:
            self._y_int += h * integral_rate(self._e_y, self._y_int, p.integral_gain, p.lookahead)
        if p.path_speed_gain and self._chi is not None:
            u_target = self.speed_profile.speed(self._path_length() - self._chi)
            self._chi += h * target_rate(u_target, self._arc, self._chi, p.path_speed_gain)

    def _path_length(self) -> float:
        return self.path.segments[0].length + self.path.length_after[0]

    def update(self, t: float, x: float, y: float, z: float, psi: float, theta: float, u: float) -> GuidanceOutput:
        """One guidance step at time t (s) for position (x, y, z) m NED, attitude (psi, theta) rad, surge u m/s."""
        return self._step(t, x, y, z, psi, theta, u, check_safety=self.params.safety_tolerance > 0.0)

    def _step(self, t: float, x: float, y: float, z: float, psi: float, theta: float, u: float,
              check_safety: bool) -> GuidanceOutput:
        if self.status is None:
            if not has_fix(x, y, z, psi, theta, u):
                # no fix yet: hold, as without a path, but this is no failure
                return GuidanceOutput(psi, 0.0, z, 0.0, 0.0, 0, Phase.HOMING, 0.0, 0.0,
                                      math.dist((x, y, z), self._dock), False, PlanStatus.OK, False)
            self.plan(x, y, z)
        previous, self._last = self._last, (x, y, z)
        jumped = previous is not None and math.dist(previous, self._last) > self.params.max_position_jump
        if jumped:
            self._relocate(x, y, z)
        path = self.path
        if path is None:
            # no path: hold heading and depth, level, stopped, rather than drive anywhere
            return GuidanceOutput(psi, 0.0, z, 0.0, 0.0, 0, Phase.FAILED, 0.0, 0.0,
                                  math.dist((x, y, z), self._dock), True, self.status, True)
        p = self.params
        k = self._segment if jumped else path.advance(self._segment, x, y, z)
        self._segment = k
        seg = path.segments[k]
        along, e_y, e_z = path_errors(seg, x, y, z)
        s = min(max(along, 0.0), seg.length)
        psi_ref, theta_ref = path.reference_angles(k, s)
        psi_d, theta_d = los_angles(psi_ref, theta_ref, e_y, e_z, p.lookahead, p.psi_correction_min,
                                    p.psi_correction_max, p.theta_min, p.theta_max,
                                    p.integral_gain * self._y_int)
        self._e_y = e_y
        if check_safety and not jumped and self._phase is not Phase.ARRIVED:
            # past the last segment's end the vehicle flies on along it to the dock's plane: on the path
            ahead = 0.0 if k == len(path.segments) - 1 and along > seg.length else along - s
            off = math.sqrt(ahead * ahead + e_y * e_y + e_z * e_z)
            state = safety_state(off, p.safety_tolerance, lambda: self.plan(x, y, z) is PlanStatus.OK)
            if state is Safety.UNSAFE:
                reason = self.message
                self.status = PlanStatus.UNSAFE
                self.message = (f"not safe (Definition 4.1): {off:.2f} m off the path at t = {t:g} s and no "
                                f"trajectory from there to the dock: {reason}")
                return self._step(t, x, y, z, psi, theta, u, check_safety=False)
            if state is Safety.SAFE_TRAJECTORY:  # the new plan starts here: follow it
                return self._step(t, x, y, z, psi, theta, u, check_safety=False)
        z_d = seg.z0 + (s / seg.length) * (seg.z1 - seg.z0)
        remaining = seg.length - s + path.length_after[k]
        if p.path_speed_gain:
            u_d, u_d_dot = self._path_speed(remaining)
        else:
            u_d = self.speed_profile.speed(remaining)
            u_d_dot = -self.speed_profile.slope(remaining) * u
        dock = self._dock
        distance = math.dist((x, y, z), dock)

        if self._phase is Phase.HOMING and self._docking[k]:
            self._phase = Phase.DOCKING_PREPARATION
        # arrival: travel (not a jump) across the docking plane on the final approach
        if (self._phase is not Phase.ARRIVED and k >= self._final_index and not jumped and previous is not None
                and self._behind_dock(*previous) and not self._behind_dock(x, y, z)):
            self._phase = Phase.ARRIVED
            self.arrival_time = t
        if self._phase is Phase.ARRIVED:
            # at the dock: hold the dock's attitude and depth, stop
            last = path.segments[-1]
            return GuidanceOutput(last.psi, last.theta, dock[2], 0.0, 0.0, k + 1, Phase.ARRIVED, e_y, e_z,
                                  distance, True, PlanStatus.OK, False)
        return GuidanceOutput(psi_d, theta_d, z_d, u_d, u_d_dot, k + 1, self._phase, e_y, e_z, distance, False,
                              PlanStatus.OK, False)

    def _path_speed(self, remaining: float) -> tuple[float, float]:
        """u_c and its feed-forward derivative under the update law of eqs. 5.7-5.8 (path_speed.py); the
        path variable chi starts at the vehicle's arc length and moves on in ``advance``."""
        mu, length = self.params.path_speed_gain, self._path_length()
        self._arc = length - remaining
        if self._chi is None:
            self._chi = self._arc
        target_remaining = length - self._chi
        u_target = self.speed_profile.speed(target_remaining)
        rate = target_rate(u_target, self._arc, self._chi, mu)
        return surge_command(u_target, self._arc, self._chi, mu), -self.speed_profile.slope(target_remaining) * rate
