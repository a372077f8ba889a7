"""AuvGuidance FMU: homing and docking path planning with 3-D line-of-sight (thesis chapters 4-5).

The path is planned from the vehicle's first real navigation fix: during
initialization if the master sets the inputs there (re-planned while that
position changes there), else at the first evaluation after it whose inputs
are not all still 0.0 (docs/guidance.md, "Decision - the first fix"); it is
frozen afterwards. Every output depends directly on the position inputs: LOS
is algebraic in them, plus the integral-LOS state that doStep advances.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from pythonfmu import DefaultExperiment
from pythonfmu.enums import Fmi2Status

from ..fmi.ports import input_port, output_port, parameter
from ..fmi.slave import CoreSlave
from ..guidance import Guidance, GuidanceParams, PlanStatus

_D = GuidanceParams()
_POSITION = ("x", "y", "z")
_VECTORS = {"node1": "m", "node2": "m", "node3": "m", "weights_stage1": "1", "weights_stage2": "1"}
_AXES = {"m": ("x", "y", "z"), "1": ("1", "2", "3")}
# scalar parameters: name -> (unit, description); units None for Integer/String
_SCALARS = {
    "profile": (None, "tuned (default): our path and LOS; thesis: chapters 4-5 as printed (docs/guidance.md)"),
    "obstacles_json": (None, 'obstacles: [{"center": [x, y, z], "radius": r}, ...] in m, NED'),
    "waypoints_json": (None, "[[x, y, z], ...] to follow a given path (last point = dock); empty: plan one"),
    "switch_start": ("m", "Delta_0 of eq. 4.15: virtual-vehicle travel before the weights switch (thesis: from the "
                           "stage-1 minimum, default 0)"),
    "switch_length": ("m", "Delta_s of eq. 4.15: travel over which the weights switch"),
    "field_epsilon": ("m", "epsilon of eq. 4.13: end of the vector-field path"),
    "attraction_gain": ("1", "xi_a of eq. 4.3"),
    "attraction_exponent": (None, "m of eq. 4.3: 1 conic, 2 parabolic"),
    "repulsion_gain": ("1", "xi_r of eq. 4.4 (m^3 for a conic attraction)"),
    "influence_distance": ("m", "rho_0 of eq. 4.4"),
    "planning_step": ("m", "virtual-vehicle step"),
    "max_planning_steps": (None, "bound on planning iterations"),
    "waypoint_spacing": ("m", "spacing of the predefined path's waypoints"),
    "final_approach_length": ("m", "minimum straight run into the dock along its axis (tuned profile only)"),
    "turn_radius": ("m", "tightest turn of the flown path: the vehicle's kinematic limit (tuned profile only)"),
    "node_clearance": ("m", "closest allowed pass of the path to a sensor node"),
    "lookahead": ("m", "LOS look-ahead distance Delta, eq. 5.16"),
    "acceptance_radius": ("m", "waypoint acceptance radius"),
    "integral_gain": ("1", "sigma of integral LOS against cross currents; 0 = plain LOS (eq. 5.16), the thesis "
                      "profile's default"),
    "transition_distance": ("m", "half length of the optimal-waypoint transition, eqs. 5.17-5.19"),
    "field_heading": (None, "orient docking-preparation waypoints by the vector field, eq. 4.9, instead of the "
                            "bisector of eq. 5.18"),
    "waypoint_lqr_weight": ("1", "rho of eq. 5.17's LQR over the waypoint orientations; 0 = eqs. 5.18-5.19 as they are"),
    "path_speed_gain": ("1/s", "mu of the path-speed update law, eqs. 5.7-5.8; 0 = path following without it"),
    "safety_tolerance": ("m", "Definition 4.1: farther off the path, re-plan from there or fail (UNSAFE); 0 = off"),
    "max_position_jump": ("m", "a larger move between two updates is a navigation jump: re-localize, no arrival"),
    "psi_correction_min": ("rad", "lower bound of atan(-e_y/Delta)"),
    "psi_correction_max": ("rad", "upper bound of atan(-e_y/Delta)"),
    "theta_min": ("rad", "lower bound of theta_d"),
    "theta_max": ("rad", "upper bound of theta_d"),
    "cruise_speed": ("m/s", "u_d away from the dock (section 5.7)"),
    "final_speed": ("m/s", "u_d at the dock with the converging profile"),
    "speed_profile": (None, "constant or converging"),
    "slowdown_length": ("m", "remaining path over which u_d converges"),
}
_ALL_INPUTS = ("x", "y", "z", "psi")


def guidance_parameters(values: Mapping[str, Any]) -> GuidanceParams:
    """The core's parameters from this FMU's parameter values (missing ones: the FMU's defaults)."""
    vectors = {name: tuple(values.get(f"{name}_{axis}", default) for axis, default in zip(_AXES[unit], getattr(_D, name)))
               for name, unit in _VECTORS.items()}
    return GuidanceParams(**vectors, **{name: values.get(name, getattr(_D, name)) for name in _SCALARS})


class AuvGuidance(CoreSlave):
    description = ("Homing (potential field) and docking (switching weighted vector field) path with 3-D LOS "
                   "and optimal waypoints; see docs/guidance.md")
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=1000.0, step_size=0.05)
    ports = (
        input_port("x", "m", 0.0, "vehicle north position (NED)"),
        input_port("y", "m", 0.0, "vehicle east position (NED)"),
        input_port("z", "m", 0.0, "vehicle depth (NED)"),
        input_port("psi", "rad", 0.0, "vehicle heading"),
        input_port("theta", "rad", 0.0, "vehicle pitch"),
        input_port("u", "m/s", 0.0, "vehicle surge velocity"),
        output_port("psi_d", "rad", "desired heading in [-pi, pi)", depends_on=_ALL_INPUTS),
        output_port("theta_d", "rad", "desired pitch, positive nose up", depends_on=_POSITION),
        output_port("z_d", "m", "path depth at the vehicle's along-track position", depends_on=_POSITION),
        output_port("u_d", "m/s", "desired surge speed", depends_on=_POSITION),
        output_port("waypoint_index", None, "waypoint at the end of the active segment", "Integer", _POSITION),
        output_port("phase", None, "0 homing, 1 docking preparation, 2 arrived, 3 failed", "Integer", _POSITION),
        output_port("cross_track_error", "m", "horizontal path error, positive: vehicle starboard of the path",
                    depends_on=_POSITION),
        output_port("vertical_track_error", "m", "vertical path error, positive: vehicle below the path",
                    depends_on=_POSITION),
        output_port("distance_to_dock", "m", "straight-line distance to the dock N3", depends_on=_POSITION),
        output_port("done", None, "arrived at the dock or failed to plan", "Boolean", _POSITION),
        output_port("plan_status", None, "0 ok, 1 start in obstacle, 2 goal in obstacle, 3 local minimum, "
                    "4 oscillation, 5 iteration limit, 6 collision, 7 misaligned, 8 unsafe", "Integer", _POSITION),
        output_port("failed", None, "no path from the vehicle's position (plan_status says why): the mission "
                    "failed", "Boolean", _POSITION),
        *(parameter(f"{name}_{axis}", float(value), unit, f"{name}, {axis} component")
          for name, unit in _VECTORS.items() for axis, value in zip(_AXES[unit], getattr(_D, name))),
        *(parameter(name, getattr(_D, name), unit, text) for name, (unit, text) in _SCALARS.items()),
    )

    def create_core(self) -> Guidance:
        return Guidance(guidance_parameters({p.name: getattr(self, p.name) for p in self.ports
                                             if p.causality == "parameter"}))

    def update_outputs(self) -> None:
        if not self.started and self.core.planned_from not in (None, (self.x, self.y, self.z)):
            self.core = self.create_core()  # until initialization ends, the start may still move
        plans = self.core.plan_count
        out = self.core.update(self.time, self.x, self.y, self.z, self.psi, self.theta, self.u)
        if self.core.plan_count != plans and self.core.status is not PlanStatus.OK:
            self.log(f"no path: {self.core.message}", Fmi2Status.warning)
        self.psi_d, self.theta_d, self.z_d, self.u_d = out.psi_d, out.theta_d, out.z_d, out.u_d
        self.waypoint_index, self.phase, self.done = out.waypoint_index, int(out.phase), out.done
        self.cross_track_error, self.vertical_track_error = out.cross_track_error, out.vertical_track_error
        self.distance_to_dock, self.plan_status, self.failed = out.distance_to_dock, int(out.status), out.failed

    def advance(self, t: float, h: float) -> None:
        """Integrate the integral-LOS state; the path's progress (segment, phase) follows each evaluation."""
        self.core.advance(h)
