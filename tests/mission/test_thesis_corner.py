"""Why the `thesis` path misses from off the axis (docs/guidance.md, "Why the thesis path misses"):
the stage-1 valley's floor runs across the approach axis on our node geometry, so the path turns
onto the axis at a corner at the stage-1 minimum, whatever the switching period or planning step."""

import math

import numpy as np
import pytest

from auv_cosim.components.guidance.docking import plan_docking_path
from auv_cosim.components.guidance.params import GuidanceParams
from auv_cosim.components.guidance.vector_field import field_minimum, potential
from auv_cosim.components.mission.profiles import corner

TEST1 = (-460.45, -167.59, 10.0)  # examples/campaigns/docking_matrix.toml


def _curvatures(nodes, weights):
    """U's second derivatives along (x) and across (y) the axis at its minimum, by central differences."""
    m, h = field_minimum(nodes, weights), 1e-2
    second = []
    for axis in (0, 1):
        e = np.zeros(3)
        e[axis] = h
        second.append(float(potential(m + e, nodes, weights) - 2 * potential(m, nodes, weights)
                            + potential(m - e, nodes, weights)) / h**2)
    return m, second


@pytest.mark.parametrize("behind", [250.0, 150.0, 60.0, 40.0])
def test_the_stage_1_valley_runs_across_the_axis_when_the_dock_is_far_from_its_minimum(behind):
    rho1, rho3 = 0.8, 0.5
    nodes = np.array([(-behind, -80.0, 20.0), (-behind, 80.0, 20.0), (0.0, 0.0, 20.0)])
    m, (along, across) = _curvatures(nodes, (rho1, rho1, rho3))
    r1, r3 = float(np.linalg.norm(nodes[0] - m)), float(np.linalg.norm(nodes[2] - m))
    cos2 = (rho3 / (2 * rho1)) ** 2
    threshold = rho3 / (2 * rho1 * (1 - 2 * cos2))  # 0.39, the doc's formula
    assert math.isclose(along, 2 * rho1 / r1 * (1 - cos2), rel_tol=1e-4)
    assert math.isclose(across, 2 * rho1 / r1 * cos2 + rho3 / r3, rel_tol=1e-4)
    assert (along > across) == (r3 / r1 > threshold)


@pytest.mark.parametrize("change", [{}, {"switch_length": 400.0}, {"planning_step": 0.25}])
def test_the_thesis_path_turns_onto_the_axis_at_the_stage_1_minimum_whatever_the_switch_length_or_step(change):
    plan = plan_docking_path(TEST1, GuidanceParams(profile="thesis", **change))
    turn, before_end = corner(plan.waypoints)
    stage1 = field_minimum(np.array([(-250.0, -80.0, 20.0), (-250.0, 80.0, 20.0), (0.0, 0.0, 20.0)]), (0.8, 0.8, 0.5))
    assert turn > 80.0
    # the corner is at the stage-1 minimum, about 41 m along the axis before the path's end (within a waypoint)
    assert abs(before_end - float(plan.waypoints[-1][0] - stage1[0])) < GuidanceParams().waypoint_spacing


def test_wider_nodes_put_the_corner_far_enough_before_the_end():
    params = GuidanceParams(profile="thesis", node1=(-250.0, -250.0, 20.0), node2=(-250.0, 250.0, 20.0),
                            switch_length=400.0)
    assert corner(plan_docking_path((-620.2, -225.73, 10.0), params).waypoints)[1] > 120.0
    # with the 50 m switch the minimum outruns the virtual vehicle
    short = plan_docking_path((-620.2, -225.73, 10.0), GuidanceParams(profile="thesis", node1=params.node1,
                                                                        node2=params.node2))
    assert short.status.name == "OSCILLATION"
