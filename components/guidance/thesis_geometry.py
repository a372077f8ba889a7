"""The node geometry, D and Delta_s of the `thesis` guidance profile, from the thesis's own constraints.

The thesis prints no coordinates; docs/guidance.md ("The thesis's geometry") derives them, with the
thesis's line numbers, from:

* N1 and N2 both at the distance D from the dock N3 (section 4.6), symmetric about the approach axis,
  each seen from N3 at the angle alpha off the backward axis;
* the stage-2 minimum on N3 (the path ends at the dock): N3 minimises U = sum rho_i |q_i - q| when its
  weight outweighs the pull of the others, 2 rho_1 cos(alpha) <= rho_3 (``min_node_angle``);
* a stage-1 valley for the vehicle to align in (section 4.7), so the stage-1 minimum is not N3 itself:
  2 rho_1 cos(alpha) > rho_3 with the stage-1 weights (``max_node_angle``);
* the virtual vehicle keeping up with the moving minimum while the weights switch, one metre of
  Delta per metre it may step: Delta_s >= max |dq_min / dLambda| (``switch_length_for``).

D itself is picked by l. 1192's "2D should allow an AUV enough distance and time for desired position
and orientation at the dock", measured (docs/guidance.md says how).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .vector_field import SwitchingVectorField

STAGE1 = (0.8, 0.8, 0.5)  # section 4.7, figs. 4.6, 4.12, 4.16
STAGE2 = (1.0, 1.0, 1.3)
ANGLE_STEP = 5.0  # deg: alpha is the multiple of this nearest the middle of its admissible interval
LENGTH_STEP = 50.0  # m: D and Delta_s are multiples of this
# picked by the rules of docs/guidance.md ("The thesis's geometry")
NODE_ANGLE = 60.0  # deg, alpha
RADIUS = 500.0  # m, D
DOCK = (0.0, 0.0, 20.0)  # N3, as on our default geometry: 20 m deep, approach due north


def min_node_angle(stage2: Sequence[float] = STAGE2) -> float:
    """Smallest alpha (deg) at which N3 is the stage-2 minimum: cos(alpha) = rho_3 / (2 rho_1)."""
    return math.degrees(math.acos(min(1.0, stage2[2] / (2.0 * stage2[0]))))


def max_node_angle(stage1: Sequence[float] = STAGE1) -> float:
    """alpha (deg) at which the stage-1 minimum reaches N3: above it there is no stage-1 valley."""
    return math.degrees(math.acos(min(1.0, stage1[2] / (2.0 * stage1[0]))))


def node_angle(stage1: Sequence[float] = STAGE1, stage2: Sequence[float] = STAGE2) -> float:
    """The multiple of ANGLE_STEP nearest the middle of [min_node_angle, max_node_angle)."""
    middle = 0.5 * (min_node_angle(stage2) + max_node_angle(stage1))
    return ANGLE_STEP * round(middle / ANGLE_STEP)


def nodes(radius: float = RADIUS, alpha: float = NODE_ANGLE,
          dock: Sequence[float] = DOCK) -> tuple[tuple[float, float, float], ...]:
    """N1 (port), N2 (starboard), N3 for a dock approached due north: N1, N2 at ``radius`` from N3,
    ``alpha`` deg off the backward axis, at the dock's depth."""
    a = math.radians(alpha)
    back, side = -radius * math.cos(a), radius * math.sin(a)
    x, y, z = (float(v) for v in dock)
    return (round(x + back, 6), round(y - side, 6), z), (round(x + back, 6), round(y + side, 6), z), (x, y, z)


def minimum_speed(node_points: Sequence[Sequence[float]], stage1: Sequence[float] = STAGE1,
                  stage2: Sequence[float] = STAGE2) -> float:
    """max |dq_min / dLambda| (m): how far the field minimum moves per unit of Lambda, at most."""
    field = SwitchingVectorField(np.asarray(node_points, dtype=float), stage1, stage2, 0.0, 1.0)
    lambdas = np.linspace(0.0, 1.0, 201)  # Delta = Lambda with Delta_0 = 0, Delta_s = 1
    track = np.array([field.minimum(float(lam)) for lam in lambdas])
    return float(np.linalg.norm(np.diff(track, axis=0), axis=1).max() / (lambdas[1] - lambdas[0]))


def switch_length_for(node_points: Sequence[Sequence[float]], stage1: Sequence[float] = STAGE1,
                      stage2: Sequence[float] = STAGE2) -> float:
    """Delta_s (m): the smallest multiple of LENGTH_STEP >= ``minimum_speed``."""
    return LENGTH_STEP * math.ceil(minimum_speed(node_points, stage1, stage2) / LENGTH_STEP)


NODES = nodes()
SWITCH_LENGTH = switch_length_for(NODES)  # 250 m for D = 500 m
