"""Weighted vector field, eqs. (4.5)-(4.15), and Algorithm 1."""

import numpy as np
import pytest

from auv_cosim.components.guidance.vector_field import (
    SwitchingVectorField,
    field,
    field_minimum,
    field_norm,
    generate_path,
    potential,
    switching_fraction,
    switching_weights,
)
from auv_cosim.components.guidance.status import PlanStatus

NODES = np.array([[-150.0, -50.0], [-150.0, 50.0], [0.0, 0.0]])
STAGE1, STAGE2 = (0.8, 0.8, 0.5), (1.0, 1.0, 1.3)


def barycentric(point, triangle):
    a, b, c = triangle
    lam = np.linalg.solve(np.column_stack([b - a, c - a]), point - a)
    return np.array([1.0 - lam.sum(), lam[0], lam[1]])


def test_field_is_minus_the_gradient_of_the_weighted_potential():
    q = np.array([-60.0, 35.0])
    h = 1e-5
    grad = np.array([(potential(q + h * e, NODES, STAGE2) - potential(q - h * e, NODES, STAGE2)) / (2 * h)
                     for e in np.eye(2)])
    assert np.allclose(field(q, NODES, STAGE2), -grad, atol=1e-6)
    # eq. (4.8): with unit weights |Q| is at most the node count
    assert field_norm(q, NODES, (1, 1, 1)) <= 3.0


@pytest.mark.parametrize("weights", [STAGE1, STAGE2, (1.0, 1.0, 1.0)])
def test_minimum_lies_inside_the_convex_hull_and_the_field_vanishes_there(weights):
    minimum = field_minimum(NODES, weights)
    assert (barycentric(minimum, NODES) > 0.0).all()
    assert field_norm(minimum, NODES, weights) < 1e-8
    # it is the minimum of |Q| over a grid around it
    grid = minimum + np.stack(np.meshgrid(np.linspace(-20, 20, 41), np.linspace(-20, 20, 41)), axis=-1)
    assert field_norm(grid, NODES, weights).min() >= field_norm(minimum, NODES, weights) - 1e-12


def test_stage_two_weights_move_the_minimum_toward_the_dock():
    stage1, stage2 = field_minimum(NODES, STAGE1), field_minimum(NODES, STAGE2)
    assert np.linalg.norm(stage2 - NODES[2]) < np.linalg.norm(stage1 - NODES[2]) - 20.0
    # symmetric nodes: both minima on the line from the midpoint of N1 N2 to N3
    assert abs(stage1[1]) < 1e-9 and abs(stage2[1]) < 1e-9


def test_a_dominant_weight_puts_the_minimum_on_its_node():
    assert np.allclose(field_minimum(NODES, (1.0, 1.0, 2.5)), NODES[2])


def test_switching_weights_follow_eqs_4_14_and_4_15():
    assert switching_fraction(10.0, 20.0, 40.0) == 0.0
    assert switching_fraction(40.0, 20.0, 40.0) == pytest.approx(0.5)
    assert switching_fraction(61.0, 20.0, 40.0) == 1.0
    assert np.allclose(switching_weights(40.0, STAGE1, STAGE2, 20.0, 40.0), [0.9, 0.9, 0.9])


def test_algorithm_1_ends_at_the_stage_two_minimum():
    vf = SwitchingVectorField(NODES, STAGE1, STAGE2, 200.0, 50.0)
    result = generate_path(vf, (-300.0, 120.0), 1.0, 1.0)
    assert result.status is PlanStatus.OK
    assert np.linalg.norm(result.points[-1] - vf.final_minimum) <= 1.0
    steps = np.linalg.norm(np.diff(result.points, axis=0), axis=1)
    assert steps.max() <= 1.0 + 1e-9


def test_path_from_the_axis_stays_on_the_axis_and_rests_in_the_stage_one_valley():
    vf = SwitchingVectorField(NODES, STAGE1, STAGE2, 200.0, 50.0)
    result = generate_path(vf, (-316.0, 0.0), 1.0, 1.0)
    assert result.status is PlanStatus.OK
    assert np.abs(result.points[:, 1]).max() < 1e-9
    assert (np.diff(result.points[:, 0]) >= -1e-9).all()
    assert np.isclose(result.points[:, 0], vf.minimum(0.0)[0]).any()


def test_three_d_path_converges_into_the_plane_of_the_nodes():
    nodes = np.column_stack([NODES, np.full(3, 20.0)])
    vf = SwitchingVectorField(nodes, STAGE2, STAGE2)
    result = generate_path(vf, (-250.0, 60.0, 0.0), 1.0, 0.5)
    assert result.status is PlanStatus.OK
    assert abs(result.points[-1, 2] - 20.0) < 0.5
    depth_error = np.abs(result.points[:, 2] - 20.0)
    assert (np.diff(depth_error) <= 1e-3).all()


def _numpy_weiszfeld(nodes, w, q, scale):
    """The iteration as numpy computes it, for field_minimum's plain-float one to match."""
    for _ in range(10_000):
        r = np.maximum(np.linalg.norm(nodes - q, axis=1), 1e-12 * scale)
        updated = ((w / r)[:, None] * nodes).sum(axis=0) / (w / r).sum()
        if float(np.linalg.norm(updated - q)) < 1e-12 * scale:
            return updated
        q = updated
    return q


@pytest.mark.parametrize("dimension", [2, 3])
def test_weiszfeld_in_plain_floats_is_numpys_to_the_bit(dimension):
    rng = np.random.default_rng(dimension)
    for _ in range(40):
        nodes = rng.normal(0.0, 200.0, (3, dimension))
        w = rng.uniform(0.3, 2.0, 3)
        start = nodes.mean(axis=0) + rng.normal(0.0, 50.0, dimension)
        got = field_minimum(nodes, w, start)
        if any(np.array_equal(got, node) for node in nodes):
            continue  # the minimum at a node: no iteration
        expected = _numpy_weiszfeld(nodes, w, start, float(np.ptp(nodes, axis=0).max()))
        assert np.array_equal(got.view(np.int64), expected.view(np.int64))
