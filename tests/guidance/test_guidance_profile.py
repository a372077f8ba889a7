"""The guidance profiles: ``tuned`` (ours, the default) and ``thesis`` (chapters 4-5 as printed)."""

import functools
import math

import numpy as np
import pytest

from auv_cosim.components.guidance import Guidance, GuidanceParams
from auv_cosim.components.guidance.docking import plan_docking_path
from auv_cosim.components.guidance.geometry import DockingGeometry
from auv_cosim.components.guidance.obstacles import parse_obstacles
from auv_cosim.components.guidance.potential_field import PotentialField
from auv_cosim.components.guidance.vector_field import field_minimum
from auv_cosim.components.guidance.waypoints import WaypointPath, waypoint_angle
from auv_cosim.components.mission.figures import path_deviation

GEOMETRY = DockingGeometry.from_nodes(GuidanceParams().node1, GuidanceParams().node2, GuidanceParams().node3)
STAGE1 = field_minimum(GEOMETRY.nodes, GuidanceParams().weights_stage1)
STAGE2 = field_minimum(GEOMETRY.nodes, GuidanceParams().weights_stage2)
OFF_AXIS = (-460.45, -167.59, 10.0)  # test 1 of examples/campaigns/docking_matrix.toml


@functools.cache
def plan(profile, start=OFF_AXIS):
    return plan_docking_path(start, GuidanceParams(profile=profile))


def test_an_unknown_profile_is_refused_naming_the_parameter_and_its_values():
    with pytest.raises(ValueError) as error:
        GuidanceParams(profile="literal")
    assert str(error.value) == "profile must be one of tuned, thesis, got 'literal'"


def test_the_thesis_preset_gives_plain_los_unless_the_gain_is_set():
    assert GuidanceParams().integral_gain == 0.4 and GuidanceParams().switch_start == 200.0
    thesis = GuidanceParams(profile="thesis")
    assert thesis.integral_gain == 0.0 and thesis.switch_start == 0.0
    assert GuidanceParams(profile="thesis", integral_gain=0.2).integral_gain == 0.2  # explicit values win


def test_the_thesis_path_ends_at_the_stage_2_minimum_without_a_run_in():
    """Algorithm 1 ends within epsilon of q_min (eq. 4.13); tuned adds the straight run into N3."""
    tuned, thesis = plan("tuned"), plan("thesis")
    assert np.allclose(tuned.waypoints[-1], GEOMETRY.dock) and np.allclose(tuned.dock, GEOMETRY.dock)
    run_in = tuned.waypoints[tuned.final_approach_index:]
    assert np.linalg.norm(run_in[-1] - run_in[0]) > 80.0 and np.abs(run_in[:, 1:] - GEOMETRY.dock[1:]).max() < 1e-9
    assert np.linalg.norm(thesis.waypoints[-1] - STAGE2) <= GuidanceParams().field_epsilon
    # it arrives at N3 all the same (Tables 5.3/5.4 measure at the dock), flying its last segment on
    assert np.array_equal(thesis.dock, GEOMETRY.dock) and np.allclose(thesis.axis, GEOMETRY.axis)
    # nothing of the thesis path lies between its end and N3
    assert ((thesis.waypoints - thesis.waypoints[-1]) @ GEOMETRY.axis).max() == pytest.approx(0.0, abs=1e-9)


def test_the_thesis_path_is_the_virtual_vehicle_track_without_smoothing():
    tuned, thesis = plan("tuned"), plan("thesis")
    raw = np.vstack([thesis.homing_path, thesis.docking_path])
    assert np.abs(path_deviation(thesis.waypoints, raw)).max() < 1e-9
    # the tuned path rounds the corner into the valley: metres off the virtual vehicle's track
    assert np.linalg.norm(path_deviation(tuned.waypoints, np.vstack([tuned.homing_path, tuned.docking_path])),
                          axis=1).max() > 1.0


def test_the_thesis_weights_switch_once_the_path_is_in_the_stage_1_valley():
    """Section 4.7: the second set applies "once the vehicle is aligned at the centre of the valley"."""
    track = plan("thesis").docking_path
    reached = np.flatnonzero(np.linalg.norm(track - STAGE1, axis=1) <= GuidanceParams().field_epsilon)
    assert len(reached)
    after = track[reached[0]:]
    lateral = after - STAGE1 - np.outer((after - STAGE1) @ GEOMETRY.axis, GEOMETRY.axis)
    assert np.linalg.norm(lateral, axis=1).max() <= GuidanceParams().field_epsilon  # then along the axis
    tuned_track = plan("tuned").docking_path  # Delta_0 = 200 m of travel: it never gets there
    assert np.linalg.norm(tuned_track - STAGE1, axis=1).min() > GuidanceParams().field_epsilon


def test_thesis_homing_hands_over_at_the_first_point_inside_2d():
    """Section 4.6: docking preparation when |q| <= 2D; tuned homing runs on to the gate H."""
    start = (-300.0, -700.0, 20.0)  # beside the region: the line to H clips the 2D sphere
    tuned, thesis = plan("tuned", start), plan("thesis", start)
    assert np.allclose(tuned.homing_path[-1], GEOMETRY.entry_gate)
    distances = np.linalg.norm(thesis.homing_path - GEOMETRY.dock, axis=1)
    assert distances[-1] <= GEOMETRY.region_radius + 1e-6 < distances[-2]
    assert np.linalg.norm(thesis.homing_path[-1] - GEOMETRY.entry_gate) > 10.0


def test_the_thesis_waypoint_law_holds_the_printed_bisector_without_a_ramp():
    """Eq. 5.18 gives the orientation at the waypoint; the ramp to it is ours."""
    waypoints = [(0.0, 0.0, 0.0), (10.0, 0.0, 0.0), (20.0, 10.0, 0.0)]
    bisector = waypoint_angle(0.0, math.pi / 4)
    ramped, held = WaypointPath(waypoints, 2.5, 1.0), WaypointPath(waypoints, 2.5, 1.0, ramp=False)
    for along in (7.6, 9.0, 10.0):
        assert held.reference_angles(0, along)[0] == pytest.approx(bisector)
    assert held.reference_angles(1, 1.0)[0] == pytest.approx(bisector)
    assert ramped.reference_angles(0, 7.6)[0] == pytest.approx(0.04 * bisector)  # 0.1 m into the 2.5 m zone
    assert ramped.reference_angles(0, 10.0)[0] == pytest.approx(bisector)
    assert held.reference_angles(0, 5.0)[0] == ramped.reference_angles(0, 5.0)[0] == 0.0  # outside the zone


def test_the_thesis_profile_steers_by_plain_los_without_integral_action():
    """Off the path in steady state: plain LOS keeps its correction, integral LOS grows it."""
    commands = {}
    for profile in ("tuned", "thesis"):
        guidance = Guidance(GuidanceParams(profile=profile))
        guidance.plan(-490.0, 0.0, 20.0)  # on the axis: a straight path north
        first = guidance.update(0.0, -480.0, 2.0, 20.0, 0.0, 0.0, 1.3)
        for _ in range(200):
            guidance.advance(0.05)
        later = guidance.update(10.0, -480.0, 2.0, 20.0, 0.0, 0.0, 1.3)
        commands[profile] = first.psi_d, later.psi_d
    assert commands["thesis"][0] == commands["thesis"][1] == pytest.approx(math.atan(-2.0 / 10.0))
    assert commands["tuned"][1] < commands["tuned"][0] - 0.01


def test_the_thesis_guidance_flies_past_the_end_of_its_path_to_n3():
    # on our default nodes the path ends 182.55 m short of N3: past its end the vehicle is steered along
    # the last segment (here the axis) at cruise speed, and arrives only at N3's plane
    guidance = Guidance(GuidanceParams(profile="thesis"))
    guidance.plan(-490.0, 0.0, 20.0)
    end = guidance.plan_result.waypoints[-1]
    assert end[0] == pytest.approx(-182.55, abs=0.5)
    past = guidance.update(0.0, end[0] + 1.0, 0.0, 20.0, 0.0, 0.0, 1.3)
    assert not past.done and past.phase == 1 and past.u_d == 1.3
    beside = guidance.update(0.05, -100.0, 2.0, 20.0, 0.0, 0.0, 1.3)
    assert beside.psi_d == pytest.approx(math.atan(-2.0 / 10.0)) and not beside.done
    before = guidance.update(0.1, -0.05, 0.0, 20.0, 0.0, 0.0, 1.3)
    after = guidance.update(0.15, 0.015, 0.0, 20.0, 0.0, 0.0, 1.3)
    assert not before.done and after.done and after.phase == 2 and after.u_d == 0.0
    assert after.distance_to_dock == pytest.approx(0.015)


def test_the_printed_eq_4_4_repulsion_jumps_at_the_influence_distance():
    """Without Khatib's square the force is xi_r / (2 rho^2) up to rho0 and 0 beyond."""
    obstacle = parse_obstacles('[{"center": [0, 0, 0], "radius": 1}]')
    printed = PotentialField((10.0, 0.0, 0.0), obstacle, xi_r=2.0, rho0=1.5, squared=False)
    squared = PotentialField((10.0, 0.0, 0.0), obstacle, xi_r=2.0, rho0=1.5)
    inside, outside = np.array([2.499, 0.0, 0.0]), np.array([2.501, 0.0, 0.0])
    assert printed.repulsive_gradient(inside)[0] == pytest.approx(-2.0 / (2 * 1.499**2))
    assert squared.repulsive_gradient(inside)[0] == pytest.approx(-2.0 * (1 / 1.499 - 1 / 1.5) / 1.499**2)
    assert printed.repulsive_gradient(outside)[0] == squared.repulsive_gradient(outside)[0] == 0.0


def test_thesis_homing_rides_the_influence_sphere_of_the_obstacles():
    """With the printed eq. 4.4 the repulsion at rho0 (3e4 / 3200 = 9.4) outweighs the conic pull
    (0.5), so the homing path stays outside every obstacle's influence distance, less one step."""
    text = '[{"center": [-690, -160, 8], "radius": 20}, {"center": [-600, -75, 14], "radius": 15}]'
    obstacles = parse_obstacles(text)

    def clearance(profile: str) -> float:
        params = GuidanceParams(profile=profile, obstacles_json=text)
        homing = plan_docking_path((-800.0, -250.0, 5.0), params, obstacles).homing_path
        return min(float(o.surface_distance(homing).min()) for o in obstacles)

    bound = GuidanceParams().influence_distance - GuidanceParams().planning_step
    assert clearance("thesis") >= bound > clearance("tuned")  # Khatib's fading force lets the path in


def test_thesis_arrival_counts_only_on_the_last_stretch_behind_the_dock_plane():
    """A start beside the dock: the path begins on or ahead of N3's plane and comes back behind it;
    only a crossing after that counts as arrival (final_approach_index)."""
    result = plan("thesis", (0.0, -600.0, 20.0))
    along = (result.waypoints - result.dock) @ GEOMETRY.axis
    k = result.final_approach_index
    assert along[:k].max() >= 0.0 and (along[k:] < 0.0).all()
