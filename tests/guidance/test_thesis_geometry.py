"""The thesis's geometry of the `thesis` profile (docs/guidance.md, "The thesis's geometry"): the bounds on
the node angle, the rules that pick alpha and Delta_s, and the path that ends at N3."""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest

from auv_cosim.components.guidance import thesis_geometry as tg
from auv_cosim.components.guidance.docking import plan_docking_path
from auv_cosim.components.guidance.geometry import DockingGeometry
from auv_cosim.components.guidance.params import GuidanceParams
from auv_cosim.components.guidance.status import PlanStatus
from auv_cosim.components.guidance.vector_field import field_minimum
from tests.support import ROOT


def test_the_bounds_on_alpha_are_the_weight_ratios():
    # stage 2: cos(alpha) <= 1.3 / 2 -> 49.46 deg; stage 1: cos(alpha) > 0.5 / 1.6 -> 71.79 deg
    assert tg.min_node_angle() == pytest.approx(math.degrees(math.acos(0.65)), abs=1e-12)
    assert tg.min_node_angle() == pytest.approx(49.4584, abs=1e-4)
    assert tg.max_node_angle() == pytest.approx(math.degrees(math.acos(0.3125)), abs=1e-12)
    assert tg.max_node_angle() == pytest.approx(71.7900, abs=1e-4)
    # the middle, 60.62 deg, rounds to 60
    assert tg.node_angle() == tg.NODE_ANGLE == 60.0


@pytest.mark.parametrize("alpha, stage2_at_n3, stage1_at_n3", [
    (49.0, False, False), (50.0, True, False), (60.0, True, False), (71.5, True, False), (72.0, True, True)])
def test_n3_is_the_minimum_exactly_where_the_bounds_say(alpha, stage2_at_n3, stage1_at_n3):
    nodes = np.array(tg.nodes(tg.RADIUS, alpha))
    assert (math.dist(field_minimum(nodes, tg.STAGE2), tg.DOCK) == 0.0) is stage2_at_n3
    assert (math.dist(field_minimum(nodes, tg.STAGE1), tg.DOCK) == 0.0) is stage1_at_n3


def test_the_nodes_lie_at_d_from_the_dock_and_the_stage1_valley_before_it():
    geometry = DockingGeometry.from_nodes(*tg.NODES)
    assert tg.NODES[:2] == ((-250.0, -433.012702, 20.0), (-250.0, 433.012702, 20.0))
    assert geometry.radius == pytest.approx(tg.RADIUS, abs=1e-5) and geometry.region_radius == pytest.approx(1000.0, abs=1e-5)
    assert geometry.heading == 0.0 and geometry.pitch == 0.0  # approach due north, level
    # stage 1: N1, N2 seen at acos(0.5 / 1.6) = 71.79 deg off the backward axis: x = -D (cos a - sin a / tan b)
    beta = math.acos(0.3125)
    expected = -tg.RADIUS * (0.5 - math.sin(math.radians(60.0)) / math.tan(beta))
    assert field_minimum(np.array(tg.NODES), tg.STAGE1) == pytest.approx([expected, 0.0, 20.0], abs=1e-6)
    assert expected == pytest.approx(-107.55, abs=0.01)


def test_delta_s_is_the_smallest_multiple_of_50_m_that_keeps_up_with_the_minimum():
    # the minimum moves fastest, about 0.444 D per unit of Lambda (201 samples of its track)
    assert tg.minimum_speed(tg.NODES) == pytest.approx(222.0, abs=0.5)
    assert tg.SWITCH_LENGTH == 250.0


START = (-845.72, 307.82, 15.0)  # test 1 of thesis_matrix.toml


def test_the_thesis_path_ends_exactly_at_n3():
    params = GuidanceParams(profile="thesis", node1=tg.NODES[0], node2=tg.NODES[1], switch_length=tg.SWITCH_LENGTH)
    plan = plan_docking_path(START, params)
    assert plan.status is PlanStatus.OK
    assert tuple(plan.waypoints[-1]) == tg.DOCK and tuple(plan.dock) == tg.DOCK


def test_a_switch_faster_than_the_minimum_loses_it():
    # Delta_s = 150 m < 222 m: the minimum outruns the virtual vehicle, and Algorithm 1 stalls
    params = GuidanceParams(profile="thesis", node1=tg.NODES[0], node2=tg.NODES[1], switch_length=150.0)
    assert plan_docking_path(START, params).status is PlanStatus.OSCILLATION


def test_the_examples_fly_this_geometry_from_starts_inside_2d():
    wiring = tomllib.loads((ROOT / "examples" / "docking_thesis.toml").read_text())
    guidance = wiring["components"]["guidance"]["parameters"]
    assert guidance["profile"] == "thesis" and guidance["switch_length"] == tg.SWITCH_LENGTH
    assert ((guidance["node1_x"], guidance["node1_y"], 20.0), (guidance["node2_x"], guidance["node2_y"], 20.0)) \
        == tg.NODES[:2]
    campaign = tomllib.loads((ROOT / "examples" / "campaigns" / "thesis_matrix.toml").read_text())
    starts = [case["set"] for case in campaign["cases"]]
    assert len(starts) == 9
    for start in starts:
        assert math.hypot(start["plant.x0"], start["plant.y0"]) == pytest.approx(900.0, abs=0.01)  # 2D = 1000 m
    # mirrored pairs 1/4, 2/3, 5/8, 6/7; test 9 off the axis on test 1's side
    for a, b in ((0, 3), (1, 2), (4, 7), (5, 6)):
        assert starts[a]["plant.y0"] == -starts[b]["plant.y0"] > 0.0 and starts[a]["plant.x0"] == starts[b]["plant.x0"]
    assert starts[8]["plant.y0"] > 0.0
