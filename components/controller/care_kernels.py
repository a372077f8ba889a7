"""The two hot operations of the warm-started Riccati solve (sdre.py), written out for 2, 3 and 4 states.

* ``RESIDUAL[n](A, b, p, Q, r)``: the upper triangle (row by row) of the CARE residual (3.54)

      Res(P) = A^T P + P A - r (P b)(P b)^T + Q_x,   r = Q_u^-1,

  for A given by its rows, the input column b, the upper triangle p of the symmetric P and the
  diagonal Q of Q_x. With F = P A and g = P b, entry (i, j) is F_ji + F_ij + Q_ij - r g_i g_j.
* ``PRODUCT[m](M, x)``: the matrix-vector product M x for an m by m M given by its rows, m = n(n+1)/2
  (the inverse Lyapunov operator applied to a residual).

Straight-line code on local floats, because CPython's cost is per operation and per call: for 4 states
the residual costs 1.6 us this way against 7.6 us with sum(map(mul, ...)) per entry, the 10 by 10
product 2.1 against 4.0 us (benchmarks/sdre.md). Every sum runs over k = 0, 1, ... from the left, as
sum(map(mul, ...)) does on Python 3.11, so the results are the same bits as those generic loops.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

Vector = tuple[float, ...]
Rows = Sequence[Sequence[float]]


def _residual2(A: Rows, b: Sequence[float], p: Vector, Q: Vector, r: float) -> Vector:
    p00, p01, p11 = p
    (a00, a01), (a10, a11) = A
    b0, b1 = b
    q0, q1 = Q
    g0 = p00 * b0 + p01 * b1
    g1 = p01 * b0 + p11 * b1
    f00 = p00 * a00 + p01 * a10
    f01 = p00 * a01 + p01 * a11
    f10 = p01 * a00 + p11 * a10
    f11 = p01 * a01 + p11 * a11
    return (f00 + f00 + q0 - r * g0 * g0, f10 + f01 - r * g0 * g1,
            f11 + f11 + q1 - r * g1 * g1)


def _residual3(A: Rows, b: Sequence[float], p: Vector, Q: Vector, r: float) -> Vector:
    p00, p01, p02, p11, p12, p22 = p
    (a00, a01, a02), (a10, a11, a12), (a20, a21, a22) = A
    b0, b1, b2 = b
    q0, q1, q2 = Q
    g0 = p00 * b0 + p01 * b1 + p02 * b2
    g1 = p01 * b0 + p11 * b1 + p12 * b2
    g2 = p02 * b0 + p12 * b1 + p22 * b2
    f00 = p00 * a00 + p01 * a10 + p02 * a20
    f01 = p00 * a01 + p01 * a11 + p02 * a21
    f02 = p00 * a02 + p01 * a12 + p02 * a22
    f10 = p01 * a00 + p11 * a10 + p12 * a20
    f11 = p01 * a01 + p11 * a11 + p12 * a21
    f12 = p01 * a02 + p11 * a12 + p12 * a22
    f20 = p02 * a00 + p12 * a10 + p22 * a20
    f21 = p02 * a01 + p12 * a11 + p22 * a21
    f22 = p02 * a02 + p12 * a12 + p22 * a22
    return (f00 + f00 + q0 - r * g0 * g0, f10 + f01 - r * g0 * g1, f20 + f02 - r * g0 * g2,
            f11 + f11 + q1 - r * g1 * g1, f21 + f12 - r * g1 * g2,
            f22 + f22 + q2 - r * g2 * g2)


def _residual4(A: Rows, b: Sequence[float], p: Vector, Q: Vector, r: float) -> Vector:
    p00, p01, p02, p03, p11, p12, p13, p22, p23, p33 = p
    (a00, a01, a02, a03), (a10, a11, a12, a13), (a20, a21, a22, a23), (a30, a31, a32, a33) = A
    b0, b1, b2, b3 = b
    q0, q1, q2, q3 = Q
    g0 = p00 * b0 + p01 * b1 + p02 * b2 + p03 * b3
    g1 = p01 * b0 + p11 * b1 + p12 * b2 + p13 * b3
    g2 = p02 * b0 + p12 * b1 + p22 * b2 + p23 * b3
    g3 = p03 * b0 + p13 * b1 + p23 * b2 + p33 * b3
    f00 = p00 * a00 + p01 * a10 + p02 * a20 + p03 * a30
    f01 = p00 * a01 + p01 * a11 + p02 * a21 + p03 * a31
    f02 = p00 * a02 + p01 * a12 + p02 * a22 + p03 * a32
    f03 = p00 * a03 + p01 * a13 + p02 * a23 + p03 * a33
    f10 = p01 * a00 + p11 * a10 + p12 * a20 + p13 * a30
    f11 = p01 * a01 + p11 * a11 + p12 * a21 + p13 * a31
    f12 = p01 * a02 + p11 * a12 + p12 * a22 + p13 * a32
    f13 = p01 * a03 + p11 * a13 + p12 * a23 + p13 * a33
    f20 = p02 * a00 + p12 * a10 + p22 * a20 + p23 * a30
    f21 = p02 * a01 + p12 * a11 + p22 * a21 + p23 * a31
    f22 = p02 * a02 + p12 * a12 + p22 * a22 + p23 * a32
    f23 = p02 * a03 + p12 * a13 + p22 * a23 + p23 * a33
    f30 = p03 * a00 + p13 * a10 + p23 * a20 + p33 * a30
    f31 = p03 * a01 + p13 * a11 + p23 * a21 + p33 * a31
    f32 = p03 * a02 + p13 * a12 + p23 * a22 + p33 * a32
    f33 = p03 * a03 + p13 * a13 + p23 * a23 + p33 * a33
    return (f00 + f00 + q0 - r * g0 * g0, f10 + f01 - r * g0 * g1, f20 + f02 - r * g0 * g2,
            f30 + f03 - r * g0 * g3,
            f11 + f11 + q1 - r * g1 * g1, f21 + f12 - r * g1 * g2, f31 + f13 - r * g1 * g3,
            f22 + f22 + q2 - r * g2 * g2, f32 + f23 - r * g2 * g3,
            f33 + f33 + q3 - r * g3 * g3)


def _product3(M: Rows, x: Sequence[float]) -> list[float]:
    x0, x1, x2 = x
    return [m0 * x0 + m1 * x1 + m2 * x2 for m0, m1, m2 in M]


def _product6(M: Rows, x: Sequence[float]) -> list[float]:
    x0, x1, x2, x3, x4, x5 = x
    return [m0 * x0 + m1 * x1 + m2 * x2 + m3 * x3 + m4 * x4 + m5 * x5 for m0, m1, m2, m3, m4, m5 in M]


def _product10(M: Rows, x: Sequence[float]) -> list[float]:
    x0, x1, x2, x3, x4, x5, x6, x7, x8, x9 = x
    return [m0 * x0 + m1 * x1 + m2 * x2 + m3 * x3 + m4 * x4 + m5 * x5 + m6 * x6 + m7 * x7 + m8 * x8 + m9 * x9
            for m0, m1, m2, m3, m4, m5, m6, m7, m8, m9 in M]


RESIDUAL: dict[int, Callable[[Rows, Sequence[float], Vector, Vector, float], Vector]] = {
    2: _residual2, 3: _residual3, 4: _residual4}
PRODUCT: dict[int, Callable[[Rows, Sequence[float]], list[float]]] = {2: _product3, 3: _product6, 4: _product10}
