"""Orientations of the path at its waypoints: the field's (eq. 4.9) and the LQR-optimal ones (eq. 5.17).

Eq. 4.9 (thesis line 1154) gives "the orientation" of the vector field, theta_i = atan(grad U_yi /
grad U_xi). We read it as the direction of Q = -grad U of eq. 4.10 at a point, with atan2 so that it
is the direction the virtual vehicle moves in (atan of the ratio cannot tell grad U from -grad U);
for a single node it is the bearing of that node, the per-node reading of the subscript i.

Eq. 5.17 (line 1553) minimises sum_i J_i(psi_{i-1} - psi_i) over the waypoint orientations, to
"regulate the path via orientation angle by a linear quadratic regulator" (line 1549), with eqs.
5.18-5.19 as "the choice of psi and theta for the optimisation problem". J_i is not printed, and the
changes alone are minimised by equal orientations everywhere. Our reading: a discrete LQ tracking problem along the waypoints, the state
x_i the orientation at interior waypoint i, the input u_i = x_i - x_{i-1}, the reference r_i the
eq. 5.18 (or eq. 4.9) orientation there, x_0 the first leg's angle, and the quadratic stage cost
J_i = (x_i - r_i)^2 + rho u_i^2. rho = 0 returns the references unchanged.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ..gnc import ssa


def field_orientation(q: Sequence[float], nodes: Sequence[Sequence[float]], weights: Sequence[float]) -> float:
    """Eq. 4.9: the heading (rad, from north toward east) of Q(q) = sum_i rho_i (q_i - q)/|q_i - q|, eq. 4.10.

    A node at q itself is left out, as in ``vector_field.field``. Q = 0 (the field minimum) gives 0.0.
    """
    qx, qy = float(q[0]), float(q[1])
    sx = sy = 0.0
    for node, rho in zip(nodes, weights):
        dx, dy = float(node[0]) - qx, float(node[1]) - qy
        r = math.sqrt(sum((float(a) - float(b)) ** 2 for a, b in zip(node, q)))
        if r > 0.0:
            sx += rho * dx / r
            sy += rho * dy / r
    return math.atan2(sy, sx)


def unwrap(angles: Sequence[float], start: float) -> list[float]:
    """The angles made continuous from ``start``: each differs from the previous by ssa of their difference."""
    out, last = [], start
    for angle in angles:
        last = last + ssa(angle - last)
        out.append(last)
    return out


def lqr_orientations(references: Sequence[float], start: float, rho: float) -> list[float]:
    """Eq. 5.17 by its Riccati recursion: the x_1..x_n minimising sum_i (x_i - r_i)^2 + rho (x_i - x_{i-1})^2
    with x_0 = ``start`` (all in rad, not wrapped; wrap headings with ``unwrap`` first).

    Cost to go from x_{i-1} = y: a_i y^2 - 2 b_i y + const, with a_{n+1} = b_{n+1} = 0 and, for
    g_i = 1 + rho + a_{i+1}: a_i = rho - rho^2 / g_i, b_i = rho (r_i + b_{i+1}) / g_i. The optimal
    input is the state feedback x_i = (r_i + b_{i+1} + rho x_{i-1}) / g_i (gain rho / g_i on x_{i-1}).
    """
    if rho < 0.0:
        raise ValueError(f"rho must be >= 0, got {rho!r}")
    n = len(references)
    gains, feedforward = [0.0] * n, [0.0] * n
    a_next = b_next = 0.0
    for i in range(n - 1, -1, -1):
        g = 1.0 + rho + a_next
        gains[i], feedforward[i] = rho / g, (references[i] + b_next) / g
        a_next, b_next = rho - rho * rho / g, rho * (references[i] + b_next) / g
    x, out = start, []
    for gain, ff in zip(gains, feedforward):
        x = ff + gain * x
        out.append(x)
    return out
