"""Online solution of the state-dependent Riccati equation (3.54) and the SDRE gain (3.56).

At each state the SDC pair (A(x), B(x)) gives the algebraic Riccati equation

    Res(P) = A^T P + P A - P B Q_u^-1 B^T P + Q_x = 0,

and the gain is K = Q_u^-1 B^T P. It is solved in plain floats by Newton's method on Res (Kleinman
1968), started from the previous step's solution plus its last change (P drifts smoothly along a
run: the median start error is 10 to 300 times smaller than from the last P alone). A correction X
solves the Lyapunov equation A_c^T X + X A_c = -Res(P) of a closed loop A_c = A - B K, a linear
system in the n(n+1)/2 entries of the symmetric X. The operator's inverse (Gauss-Jordan with partial
pivoting) is kept with the solution and reused while the corrections shrink at least 100-fold each
(a chord iteration); a slower contraction, or a correction above _FAR of P, inverts it again at the
current P (a Newton step). The solve has converged when a correction is below _TOLERANCE of P. Any
other outcome (no warm start, a singular operator, a non-finite value, no convergence within
_MAX_CORRECTIONS, or a P that fails the health check) falls back to scipy's solve_continuous_are.
Since Q_x > 0, a P > 0 that solves the CARE makes A_c^T P + P A_c = -(Q_x + K^T Q_u K) < 0, so
A - B K is Hurwitz and P is the unique stabilizing solution, the one scipy computes
(docs/controller.md).

A solution counts only if P is finite and positive definite (and P B != 0): otherwise the caller
falls back (docs/controller.md). The sliding direction of the SDRE-HOSMC is h = P B / |P B|: the
SDRE closed loop A_c = A - B K is Hurwitz, so it has no zero eigenvalue to take h from (eq. 3.31);
along P B the switching term decreases the Riccati Lyapunov function x^T P x at the fastest rate,
and h^T B = B^T P B / |P B| > 0 gives the switching term the right sign.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cached_property
from operator import add, itemgetter, mul, sub
from types import ModuleType
from typing import NamedTuple

import numpy as np

from .care_kernels import PRODUCT, RESIDUAL

Vector = tuple[float, ...]
Matrix = tuple[Vector, ...]
# The inverse of a Lyapunov operator X -> A_c^T X + X A_c, acting on the upper triangle of X (row by
# row), as the rows of an n(n+1)/2 square matrix.
Inverse = Matrix

# P counts as positive definite when its smallest eigenvalue exceeds this fraction of its largest.
_PD_TOLERANCE = 1e-10
# Converged when a correction is below this fraction of P (1-norms of the upper triangles): the error left
# is then about the contraction ratio (<= _REFRESH) times that (docs/controller.md).
_TOLERANCE = 1e-10
_MAX_CORRECTIONS = 8
# A correction larger than this fraction of the previous one inverts the operator again at the current P.
_REFRESH = 0.01
# A correction larger than this fraction of P inverts the operator again as well.
_FAR = 0.01
# A pivot below this fraction of the operator's largest entry counts as singular.
_SINGULAR = 1e-13


class SdreSolution(NamedTuple):
    """Outcome of one solve: the gain K and surface h (empty if not ok), h^T B, and the smallest eigenvalue of P.

    ``min_eig`` is NaN when no P was found at all. The warm start of the next solve: ``P`` (upper triangle,
    row by row), ``trend`` (P minus the warm start it came from, empty after scipy) and ``inverse`` (of the
    Lyapunov operator last used, None after scipy). ``scipy`` tells whether the fallback solver was needed.
    """

    ok: bool
    K: Vector
    h: Vector
    hB: float
    min_eig: float
    P: Vector = ()
    trend: Vector = ()
    inverse: Inverse | None = None
    scipy: bool = False


_FAILED = SdreSolution(False, (), (), math.nan, math.nan, scipy=True)


class _Scipy:
    """scipy.linalg, imported on first use: 0.2 s of imports that a controller with sliding-mode laws
    only never needs. A new SdreSolver asks for it at once, so that an FMU imports it while building
    its core (after which components/fmi/slave.py orders the exit handlers again)."""

    @cached_property
    def linalg(self) -> ModuleType:
        import scipy.linalg
        import scipy.linalg.lapack

        return scipy.linalg


_scipy = _Scipy()


class SdreSolver:
    """CARE solver for one subsystem with fixed weights Q_x = diag(Q), Q_u = R; holds no state."""

    def __init__(self, Q: Vector, R: float) -> None:
        self._Q = tuple(float(q) for q in Q)
        self._R_inv = 1.0 / float(R)
        n = len(Q)
        if n not in RESIDUAL:
            raise ValueError(f"SdreSolver solves for 2 to 4 states, got Q = {Q!r}")
        self._n = n
        self._residual = RESIDUAL[n]   # Res(P), upper triangle (care_kernels.py)
        self._product = PRODUCT[n]     # the inverse Lyapunov operator times a residual
        self._pairs = [(i, j) for i in range(n) for j in range(i, n)]   # the upper triangle, row by row
        index = {}
        for e, (i, j) in enumerate(self._pairs):
            index[i, j] = index[j, i] = e
        self._rows = [itemgetter(*(index[i, j] for j in range(n))) for i in range(n)]   # P's rows from p
        # equation (i, j) of A_c^T X + X A_c: A_c[k][i] multiplies X[k][j], A_c[k][j] multiplies X[i][k]
        self._terms = [tuple((k, index[k, j], index[i, k]) for k in range(n)) for i, j in self._pairs]
        # the argument that a converged P > 0 is scipy's stabilizing solution needs Q_x > 0
        self._fast = all(q > 0.0 for q in self._Q)
        self._scipy_Q = np.diag(np.asarray(Q, dtype=float))
        self._scipy_R = np.array([[float(R)]])
        _scipy.linalg  # imported now, not at the first solve: see _Scipy

    def solve(self, A: Sequence[Sequence[float]], B: Sequence[float],
              warm: SdreSolution | None = None) -> SdreSolution:
        """Solve (3.54) for the pair (A, B), A as rows and B the input column; ``warm`` a previous good solution."""
        if warm is not None and warm.ok and self._fast:
            # predicted by the last change: in a mission P drifts smoothly from step to step
            start = tuple(map(add, warm.P, warm.trend)) if warm.trend else warm.P
            found = self._newton(A, B, start, warm.inverse)
            if found is not None:
                p, inverse = found
                solution = self._checked(p, B, tuple(map(sub, p, warm.P)), inverse, False)
                if solution.ok:
                    return solution
        return self._scipy(A, B)

    def _newton(self, A: Sequence[Sequence[float]], b: Sequence[float], p: Vector,
                inverse: Inverse | None) -> tuple[Vector, Inverse] | None:
        """Corrections from the start p until one is below _TOLERANCE of P: (P, inverse used), or None."""
        previous = math.inf   # the last correction's size with the same inverse
        Q, r = self._Q, self._R_inv
        scale = sum(map(abs, p))   # sizes in the 1-norm of P's upper triangle; it drifts little within a solve
        for _ in range(_MAX_CORRECTIONS):
            if inverse is None:
                inverse = self._lyapunov_inverse(A, b, p)
                if inverse is None:
                    return None
                previous = math.inf
            correction = self._product(inverse, self._residual(A, b, p, Q, r))
            p = tuple(map(sub, p, correction))
            size = sum(map(abs, correction))
            if not size < math.inf:   # NaN or inf
                return None
            if size <= _TOLERANCE * scale:
                return p, inverse
            # contracting slowly, or still far away, where reusing the inverse gains little: a Newton step
            if size > _REFRESH * previous or size > _FAR * scale:
                inverse = None
            previous = size
        return None

    def _full(self, p: Vector) -> list[Vector]:
        return [row(p) for row in self._rows]

    def _gain_vector(self, P: list[Vector], b: Sequence[float]) -> list[float]:
        return [sum(map(mul, row, b)) for row in P]

    def _lyapunov_inverse(self, A: Sequence[Sequence[float]], b: Sequence[float], p: Vector) -> Inverse | None:
        """The inverse of the Lyapunov operator X -> A_c^T X + X A_c at A_c = A - B K(P)."""
        r = self._R_inv
        K = [r * g for g in self._gain_vector(self._full(p), b)]
        Ac = [[a - bk * k for a, k in zip(row, K)] for row, bk in zip(A, b)]
        m = len(self._pairs)
        rows = []
        for (i, j), terms in zip(self._pairs, self._terms):
            row = [0.0] * m
            for k, first, second in terms:
                row[first] += Ac[k][i]
                row[second] += Ac[k][j]
            rows.append(row)
        return _inverse(rows)

    def _scipy(self, A: Sequence[Sequence[float]], B: Sequence[float]) -> SdreSolution:
        try:
            P = _scipy.linalg.solve_continuous_are(np.asarray(A, dtype=float),
                                                   np.asarray(B, dtype=float).reshape(-1, 1),
                                                   self._scipy_Q, self._scipy_R)
        except (_scipy.linalg.LinAlgError, ValueError):
            return _FAILED
        if not np.isfinite(P).all():
            return _FAILED
        P = 0.5 * (P + P.T)
        return self._checked(tuple(float(P[i, j]) for i, j in self._pairs), B, (), None, True)

    def _checked(self, p: Vector, b: Sequence[float], trend: Vector, inverse: Inverse | None,
                 scipy: bool) -> SdreSolution:
        """The health check (P > 0, P B != 0) and the gain and surface of a solution P."""
        P = self._full(p)
        eigenvalues, _, info = _scipy.linalg.lapack.dsyev(P, compute_v=0)   # LAPACK directly: numpy's eigvalsh costs 3x as much here
        min_eig = float(eigenvalues[0]) if info == 0 else math.nan
        if not min_eig > _PD_TOLERANCE * float(eigenvalues[-1]):
            return SdreSolution(False, (), (), math.nan, min_eig, scipy=scipy)
        PB = self._gain_vector(P, b)
        norm = math.sqrt(sum(map(mul, PB, PB)))
        if not norm > 0.0:
            return SdreSolution(False, (), (), math.nan, min_eig, scipy=scipy)
        h = tuple(g / norm for g in PB)
        r = self._R_inv
        return SdreSolution(True, tuple(r * g for g in PB), h, sum(map(mul, h, b)), min_eig, p, trend, inverse, scipy)


def _inverse(rows: list[list[float]]) -> Matrix | None:
    """The inverse of a square matrix (rows, changed in place) by Gauss-Jordan elimination with partial
    pivoting; None if a pivot is below _SINGULAR of the largest entry."""
    m = len(rows)
    tiny = _SINGULAR * max(max(map(abs, row)) for row in rows)
    for i, row in enumerate(rows):
        row.extend(1.0 if j == i else 0.0 for j in range(m))
    for c in range(m):
        pivot_row = max(range(c, m), key=lambda r: abs(rows[r][c]))
        pivot = rows[pivot_row][c]
        if not abs(pivot) > tiny:
            return None
        rows[c], rows[pivot_row] = rows[pivot_row], rows[c]
        top = [a / pivot for a in rows[c]]
        rows[c] = top
        for i, row in enumerate(rows):
            f = row[c]
            if i != c and f:
                rows[i] = [a - f * t for a, t in zip(row, top)]
    return tuple(tuple(row[m:]) for row in rows)
