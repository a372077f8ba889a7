"""Eq. 4.9, eq. 5.17, eqs. 5.7-5.8 and Definition 4.1 (docs/guidance.md, "Parts of chapters 4-5 made
optional"), each on a case small enough to work out by hand."""

import json
import math

import numpy as np
import pytest

from auv_cosim.components.gnc import ssa
from auv_cosim.components.guidance import Guidance, GuidanceParams, PlanStatus
from auv_cosim.components.guidance.orientation import field_orientation, lqr_orientations, unwrap
from auv_cosim.components.guidance.path_speed import surge_command, target_rate
from auv_cosim.components.guidance.safety import Safety, safety_state
from auv_cosim.components.guidance.waypoints import waypoint_angle

NODES = [(-250.0, -80.0, 20.0), (-250.0, 80.0, 20.0), (0.0, 0.0, 20.0)]


def test_eq_4_9_is_the_direction_of_the_weighted_field():
    """One node due east of q: bearing pi/2. Nodes at (10, 0) and (0, -10) with weights 1 and 2:
    Q = 1 (1, 0) + 2 (0, -1) = (1, -2), heading atan2(-2, 1) = -63.435 deg.
    On the axis of the default nodes at x = -100 (stage-2 weights 1, 1, 1.3): N1, N2 are 150 m back
    and 80 m aside, |q_i - q| = 170 m, so Q_x = 1.3 - 2 * 150/170 = -7.9/17 < 0 and Q_y = 0: the field
    points back (pi), toward its minimum 181.6 m before N3; at x = -200, Q_x = 1.3 - 2 * 50/sqrt(8900)
    = 0.240 > 0: it points ahead (0)."""
    assert field_orientation((0.0, 0.0), [(0.0, 10.0)], [1.0]) == pytest.approx(math.pi / 2)
    assert math.degrees(field_orientation((0.0, 0.0), [(10.0, 0.0), (0.0, -10.0)], [1.0, 2.0])) \
        == pytest.approx(-63.43494882)
    assert abs(field_orientation((-100.0, 0.0, 20.0), NODES, (1.0, 1.0, 1.3))) == pytest.approx(math.pi)
    assert field_orientation((-200.0, 0.0, 20.0), NODES, (1.0, 1.0, 1.3)) == pytest.approx(0.0)


def test_eq_4_9_headings_follow_the_thesis_path_they_generated():
    """The thesis path is the virtual vehicle's track through the field, so the field's direction at
    its docking-preparation waypoints, with the weights recorded along the track, is the path's own
    bisector to within the 5 m resampling (measured: at most 2.5 deg from test 1's start)."""
    guidance = Guidance(GuidanceParams(profile="thesis", field_heading=True))
    assert guidance.plan(-460.45, -167.59, 10.0) is PlanStatus.OK
    waypoints = np.array(guidance.path.waypoints)
    headings = guidance._field_headings(waypoints)
    segments = guidance.path.segments
    assert len(headings) > 40
    worst = max(abs(ssa(h - waypoint_angle(segments[i - 1].psi, segments[i].psi))) for i, h in headings.items())
    assert math.degrees(worst) < 5.0
    # and the path's reference at each such waypoint is that heading
    i, heading = next(iter(headings.items()))
    assert guidance.path.reference_angles(i, 0.0)[0] == pytest.approx(ssa(heading), abs=1e-12)


def test_eq_5_17_lqr_two_waypoints_by_hand():
    """x_0 = 0, r = (1, 1), rho = 1: minimise (x1 - 1)^2 + (x2 - 1)^2 + x1^2 + (x2 - x1)^2.
    d/dx1: 3 x1 - x2 = 1; d/dx2: 2 x2 - x1 = 1; so x1 = 3/5, x2 = 4/5.
    rho = 0 leaves the references (eq. 5.18 as it is)."""
    assert lqr_orientations([1.0, 1.0], 0.0, 1.0) == pytest.approx([0.6, 0.8], abs=1e-15)
    assert lqr_orientations([0.3, -0.2, 0.5], 0.1, 0.0) == [0.3, -0.2, 0.5]
    with pytest.raises(ValueError, match="rho must be >= 0"):
        lqr_orientations([1.0], 0.0, -1.0)


def test_eq_5_17_headings_are_unwrapped_across_pi():
    """Legs at 179 deg and -179 deg are 2 deg apart, not 358."""
    assert unwrap([math.radians(-179.0)], math.radians(179.0)) == pytest.approx([math.radians(181.0)])


def test_eq_5_17_orients_a_given_path():
    """Legs of (0,0)-(10,0)-(20,10)-(30,10): courses 0, 45, 0 deg, bisectors 22.5 and 22.5 deg. With
    rho = 1, x_0 = 0: the LQR above with r = (pi/8, pi/8) gives (3/5, 4/5) pi/8 = 13.5 and 18 deg at
    waypoints 1 and 2; the reference there (ramp weight 1 at the waypoint) is that orientation."""
    path = json.dumps([[0, 0, 10], [10, 0, 10], [20, 10, 10], [30, 10, 10]])
    guidance = Guidance(GuidanceParams(waypoints_json=path, waypoint_lqr_weight=1.0))
    guidance.plan(0.0, 0.0, 10.0)
    assert math.degrees(guidance.path.reference_angles(1, 0.0)[0]) == pytest.approx(13.5)
    assert math.degrees(guidance.path.reference_angles(2, 0.0)[0]) == pytest.approx(18.0)
    assert guidance.path.reference_angles(1, 0.0)[1] == pytest.approx(0.0)  # level legs stay level
    plain = Guidance(GuidanceParams(waypoints_json=path))
    plain.plan(0.0, 0.0, 10.0)
    assert math.degrees(plain.path.reference_angles(1, 0.0)[0]) == pytest.approx(22.5)


def test_eqs_5_7_5_8_update_law_by_hand():
    """Straight path of 100 m at 10 m depth, u_d = 1.3 m/s, mu = 0.5 1/s. The first update at s = 10 m
    sets chi = 10 m: u_c = 1.3. One step of h = 0.1 s: chi = 10 + 0.1 (1.3 + 0.5 * 0) = 10.13 m. At
    s = 12 m the vehicle leads by 1.87 m: u_c = 1.3 - 0.5 * 1.87 = 0.365 m/s."""
    path = json.dumps([[0, 0, 10], [100, 0, 10]])
    guidance = Guidance(GuidanceParams(waypoints_json=path, path_speed_gain=0.5))
    guidance.plan(0.0, 0.0, 10.0)
    assert guidance.update(0.0, 10.0, 0.0, 10.0, 0.0, 0.0, 1.3).u_d == pytest.approx(1.3)
    guidance.advance(0.1)
    assert guidance._chi == pytest.approx(10.13)
    assert guidance.update(0.1, 12.0, 0.0, 10.0, 0.0, 0.0, 1.3).u_d == pytest.approx(0.365)
    assert surge_command(1.3, 20.0, 10.0, 0.5) == 0.0  # 5 m ahead would command -3.7 m/s: stop instead


def test_eqs_5_7_5_8_lead_decays_at_twice_mu():
    """A vehicle that flies u_c exactly: s' = u_d - mu e, chi' = u_d + mu e, so e = s - chi shrinks by
    (1 - 2 mu h) per Euler step: from 2 m with mu = 0.5, h = 0.1, after 10 steps 2 * 0.9^10 = 0.6974 m,
    and chi' - u_d = mu e (eq. 5.8's residual) shrinks alike."""
    s, chi, mu, h = 2.0, 0.0, 0.5, 0.1
    for _ in range(10):
        s, chi = s + h * surge_command(1.3, s, chi, mu), chi + h * target_rate(1.3, s, chi, mu)
    assert s - chi == pytest.approx(2.0 * 0.9 ** 10)
    assert target_rate(1.3, s, chi, mu) - 1.3 == pytest.approx(0.5 * 2.0 * 0.9 ** 10)


def test_definition_4_1_classes():
    """Within the tolerance the state is on Q and no trajectory is asked for; beyond it, safe iff one exists."""
    asked = []

    def exists(answer):
        return lambda: asked.append(answer) or answer

    assert safety_state(1.5, 2.0, exists(True)) is Safety.ON_TRAJECTORY and asked == []
    assert safety_state(3.0, 2.0, exists(True)) is Safety.SAFE_TRAJECTORY
    assert safety_state(3.0, 2.0, exists(False)) is Safety.UNSAFE and asked == [True, False]


def test_definition_4_1_replans_from_a_safe_state_and_fails_an_unsafe_one():
    """Default nodes, no obstacles, a start on the axis at x = -400 (inside 2D): the path is the axis
    y = 0. A vehicle 25 m to starboard at x = -300 is off the path (25 > 5 m) but the field carries it
    back to the axis: safe, re-planned from there. With a sphere of radius 5 m at (-270, 20, 20), which
    the axis passes 15 m clear, the field path from (-300, 25) runs through it (it is still 22 m to
    starboard at x = -270): unsafe, the mission fails."""
    for obstacles, safe in (("[]", True), ('[{"center": [-270, 20, 20], "radius": 5}]', False)):
        guidance = Guidance(GuidanceParams(obstacles_json=obstacles, safety_tolerance=5.0))
        assert guidance.plan(-400.0, 0.0, 20.0) is PlanStatus.OK
        guidance.update(0.0, -300.0, 0.5, 20.0, 0.0, 0.0, 1.3)
        assert guidance.plan_count == 1  # 0.5 m off: on the trajectory
        guidance.update(0.05, -300.0, 25.0, 20.0, 0.0, 0.0, 1.3)  # a jump: re-localised, not checked
        out = guidance.update(0.1, -299.95, 25.0, 20.0, 0.0, 0.0, 1.3)
        assert guidance.plan_count == 2
        if safe:
            assert not out.failed and guidance.planned_from == (-299.95, 25.0, 20.0)
            assert abs(out.cross_track_error) < 1e-9
        else:
            assert out.failed and out.status == PlanStatus.UNSAFE
            assert guidance.message.startswith("not safe (Definition 4.1): ")
            assert "crosses obstacle 0" in guidance.message


def test_definition_4_1_needs_a_planned_path():
    with pytest.raises(ValueError, match="safety_tolerance re-plans"):
        GuidanceParams(waypoints_json="[[0, 0, 0], [10, 0, 0]]", safety_tolerance=1.0)


def test_the_fmu_parameters_reach_the_core_and_default_to_off():
    """The AuvGuidance FMU's four parameters, their FMI types and units, and what the core gets."""
    from auv_cosim.components.slaves.guidance import AuvGuidance, guidance_parameters

    ports = {port.name: port for port in AuvGuidance.ports}
    assert (ports["field_heading"].type, ports["field_heading"].start) == ("Boolean", False)
    assert [(ports[n].unit, ports[n].start) for n in ("waypoint_lqr_weight", "path_speed_gain", "safety_tolerance")] \
        == [("1", 0.0), ("1/s", 0.0), ("m", 0.0)]
    p = guidance_parameters({"field_heading": True, "waypoint_lqr_weight": 4.0, "path_speed_gain": 0.05,
                             "safety_tolerance": 5.0})
    assert (p.field_heading, p.waypoint_lqr_weight, p.path_speed_gain, p.safety_tolerance) == (True, 4.0, 0.05, 5.0)
