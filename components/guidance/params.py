"""Parameters of the mission guidance, one frozen dataclass validated on construction.

Units: metres, radians, m/s; positions in NED (x north, y east, z down). Symbols in the
comments are those of the thesis. Defaults are the mission geometry of docs/guidance.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .geometry import DockingGeometry
from .obstacles import load_json, parse_obstacles, parse_point

Point = tuple[float, float, float]

SPEED_PROFILES = ("constant", "converging")
PROFILES = ("tuned", "thesis")
# values the thesis profile gives a parameter left at its tuned default (docs/guidance.md, "Profiles")
THESIS_PRESET = {
    "integral_gain": 0.0,  # plain LOS, eq. (5.16)
    "switch_start": 0.0,  # Delta_0, counted from the stage-1 valley centre: switch on arrival there (section 4.7)
}


@dataclass(frozen=True)
class GuidanceParams:
    # "tuned": our path and LOS; "thesis": chapters 4-5 as printed (docs/guidance.md, "Profiles")
    profile: str = "tuned"
    # sensor nodes N1, N2 and the dock N3 (sections 4.6-4.7)
    node1: Point = (-250.0, -80.0, 20.0)
    node2: Point = (-250.0, 80.0, 20.0)
    node3: Point = (0.0, 0.0, 20.0)
    # '[{"center": [x, y, z], "radius": r}, ...]'
    obstacles_json: str = "[]"
    # '[[x, y, z], ...]' to follow a given path instead of planning one; "" plans
    waypoints_json: str = ""

    # switching weighted vector field, eqs. (4.14)-(4.15)
    weights_stage1: Point = (0.8, 0.8, 0.5)
    weights_stage2: Point = (1.0, 1.0, 1.3)
    switch_start: float = 200.0  # Delta_0, m of virtual-vehicle travel in docking preparation
    switch_length: float = 50.0  # Delta_s, m
    field_epsilon: float = 1.0  # epsilon of eq. (4.13), m

    # artificial potential field for homing, eqs. (4.3)-(4.4)
    attraction_gain: float = 1.0  # xi_a
    attraction_exponent: int = 1  # m: 1 conic, 2 parabolic
    repulsion_gain: float = 3.0e4  # xi_r, m^3 (U in m when m = 1)
    influence_distance: float = 40.0  # rho_0, m

    # virtual vehicle and the predefined path
    planning_step: float = 1.0  # m per iteration
    max_planning_steps: int = 20_000
    waypoint_spacing: float = 5.0  # m
    final_approach_length: float = 40.0  # m, minimum straight run into the dock (tuned profile only)
    turn_radius: float = 40.0  # m, tightest turn of the flown path (smoothing.py, tuned only); the AUV turns at ~30 m
    node_clearance: float = 10.0  # m, closest allowed pass of the path to N1, N2 (and N3 before the final approach)

    # line of sight and waypoint guidance, eqs. (5.10)-(5.19)
    lookahead: float = 10.0  # Delta, m
    acceptance_radius: float = 2.0  # m
    integral_gain: float = 0.4  # sigma of integral LOS (ilos.py); 0 = plain LOS, eq. (5.16)
    transition_distance: float = 2.5  # m each side of a waypoint
    # waypoint orientations: eq. (4.9)'s field direction in docking preparation instead of eq. (5.18)'s
    # bisector, then eq. (5.17)'s LQR optimum with this weight rho on the change between waypoints
    # (orientation.py); False and 0 keep the bisectors
    field_heading: bool = False
    waypoint_lqr_weight: float = 0.0
    # mu of the path-speed update law of eqs. (5.7)-(5.8), 1/s (path_speed.py); 0 = path following
    path_speed_gain: float = 0.0
    # Definition 4.1: farther than this from the path, re-plan from there or fail (safety.py); 0 = off
    safety_tolerance: float = 0.0  # m
    # a larger move between two updates is a navigation jump (a position fix, a master's first
    # inputs), not travel: the guidance re-localizes on the path and does not count it as arrival
    max_position_jump: float = 10.0  # m
    psi_correction_min: float = math.radians(-60.0)  # bounds of atan(-e_y / Delta), rad
    psi_correction_max: float = math.radians(60.0)
    theta_min: float = math.radians(-20.0)  # bounds of theta_d, rad, positive nose up
    theta_max: float = math.radians(20.0)

    # speed profile, section 5.7
    cruise_speed: float = 1.3  # m/s
    final_speed: float = 0.5  # m/s
    speed_profile: str = "constant"  # "constant" | "converging"
    slowdown_length: float = 150.0  # m of remaining path over which the speed converges

    def __post_init__(self) -> None:
        if self.profile not in PROFILES:
            raise ValueError(f"profile must be one of {', '.join(PROFILES)}, got {self.profile!r}")
        if self.profile == "thesis":
            for name, value in THESIS_PRESET.items():
                if getattr(self, name) == _TUNED[name]:
                    object.__setattr__(self, name, value)
        for name in ("node1", "node2", "node3", "weights_stage1", "weights_stage2"):
            object.__setattr__(self, name, parse_point(list(getattr(self, name)), name))
        for name in ("weights_stage1", "weights_stage2"):
            if min(getattr(self, name)) <= 0.0:
                raise ValueError(f"{name} must all be > 0, got {getattr(self, name)}")
        positive = (
            "field_epsilon", "attraction_gain", "repulsion_gain", "influence_distance", "planning_step",
            "waypoint_spacing", "final_approach_length", "turn_radius", "lookahead", "transition_distance",
            "cruise_speed", "final_speed", "slowdown_length", "max_planning_steps", "max_position_jump",
        )
        non_negative = ("switch_start", "switch_length", "node_clearance", "acceptance_radius", "integral_gain",
                        "waypoint_lqr_weight", "path_speed_gain", "safety_tolerance")
        angles = ("psi_correction_min", "psi_correction_max", "theta_min", "theta_max")
        for name in positive + non_negative + angles:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"{name} must be a finite number, got {value!r}")
            if name in angles:
                continue
            if (value <= 0.0) if name in positive else (value < 0.0):
                raise ValueError(f"{name} must be {'> 0' if name in positive else '>= 0'}, got {value!r}")
        if not isinstance(self.field_heading, bool):
            raise ValueError(f"field_heading must be true or false, got {self.field_heading!r}")
        if self.safety_tolerance > 0.0 and parse_waypoints(self.waypoints_json):
            raise ValueError("safety_tolerance re-plans from the vehicle's position, which a given path cannot: "
                             "set waypoints_json = \"\" or safety_tolerance = 0")
        if not isinstance(self.max_planning_steps, int):
            raise ValueError(f"max_planning_steps must be an integer, got {self.max_planning_steps!r}")
        if self.attraction_exponent not in (1, 2):
            raise ValueError("attraction_exponent must be 1 (conic) or 2 (parabolic), "
                             f"got {self.attraction_exponent!r}")
        if not self.psi_correction_min < 0.0 < self.psi_correction_max <= math.pi / 2:
            raise ValueError("psi_correction_min < 0 < psi_correction_max <= pi/2 required, got "
                             f"{self.psi_correction_min!r}, {self.psi_correction_max!r}")
        if not -math.pi / 2 < self.theta_min < self.theta_max < math.pi / 2:
            raise ValueError("-pi/2 < theta_min < theta_max < pi/2 required, "
                             f"got {self.theta_min!r}, {self.theta_max!r}")
        if self.speed_profile not in SPEED_PROFILES:
            raise ValueError(f"speed_profile must be one of {SPEED_PROFILES}, got {self.speed_profile!r}")
        if self.acceptance_radius >= self.waypoint_spacing:
            raise ValueError("acceptance_radius must be smaller than waypoint_spacing, got "
                             f"{self.acceptance_radius!r} >= {self.waypoint_spacing!r}")
        DockingGeometry.from_nodes(self.node1, self.node2, self.node3)
        parse_obstacles(self.obstacles_json, "obstacles_json")
        parse_waypoints(self.waypoints_json)


_TUNED = {name: GuidanceParams.__dataclass_fields__[name].default for name in THESIS_PRESET}


def parse_waypoints(text: str, key: str = "waypoints_json") -> tuple[Point, ...]:
    """``'[[x, y, z], ...]'`` with at least two distinct consecutive points; "" means none."""
    if isinstance(text, str) and not text.strip():
        return ()
    data = load_json(text, key)
    if not isinstance(data, list) or len(data) < 2:
        raise ValueError(f"{key} must be a JSON list of at least 2 [x, y, z] points")
    points = tuple(parse_point(p, f"{key}[{i}]") for i, p in enumerate(data))
    for i in range(1, len(points)):
        if math.dist(points[i - 1], points[i]) == 0.0:
            raise ValueError(f"{key}[{i}] repeats the previous waypoint")
    return points
