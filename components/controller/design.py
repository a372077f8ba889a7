"""Pole placement and the sliding surface of the linear SMC design, thesis section 3.2.2 and appendix C.3.

k places the eigenvalues of A_c = A - B k^T (scipy's place_poles, the
counterpart of MATLAB's PLACE that the thesis used). One pole is 0; h is the
eigenvector of A_c^T for it (eq. 3.31), so h^T A_c = 0 and the sliding
variable sigma = h^T x_tilde obeys sigma_dot = h^T B u_sw: the switching term
alone drives it (eq. 3.32). h is scaled to unit length with h^T B > 0, so a
positive sigma always calls for a negative switching command.

Importing scipy.signal for place_poles costs about 0.65 s, a quarter of the
whole docking run. So the controller FMU's build places the default designs'
gains once and ships them as ``PLACED_GAINS`` in its copy of this package (the
source tree has none); a design whose A, B and poles equal a shipped one bit
for bit takes its gain from there, the very numbers scipy gave at build time,
and any other design imports scipy.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

Vector = tuple[float, ...]
Matrix = tuple[tuple[float, ...], ...]


@dataclass(frozen=True)
class SurfaceDesign:
    """A linear design as plain floats for the hot path: model (A, B), gain k, surface h, h^T B."""

    A: Matrix
    B: Vector
    k: Vector
    h: Vector
    hB: float


def sliding_surface(A: np.ndarray, B: np.ndarray, poles: Vector) -> SurfaceDesign:
    """Gain k (eigenvalues of A - B k^T at ``poles``) and unit surface vector h with h^T A_c = 0, h^T B > 0.

    Raises ValueError if (A, B) is not controllable or h^T B vanishes (the surface would be unreachable).
    """
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float).reshape(-1, 1)
    n = A.shape[0]
    controllability = np.hstack([np.linalg.matrix_power(A, i) @ B for i in range(n)])
    if np.linalg.matrix_rank(controllability) < n:
        raise ValueError("the linear model is not controllable: no pole placement exists")
    k = placed_gain(A, B, poles)
    Ac = A - B @ k[None, :]
    # The right singular vector of A_c^T for its smallest singular value is its null vector.
    h = np.linalg.svd(Ac.T)[2][-1]
    hB = float(h @ B[:, 0])
    if abs(hB) < 1e-9 * np.linalg.norm(B):
        raise ValueError("h^T B = 0: the sliding surface cannot be reached with this input")
    if hB < 0.0:
        h, hB = -h, -hB
    return SurfaceDesign(
        A=tuple(tuple(float(a) for a in row) for row in A),
        B=tuple(float(b) for b in B[:, 0]),
        k=tuple(float(g) for g in k),
        h=tuple(float(s) for s in h),
        hB=hB,
    )


# Beside this module in an FMU's bundle, written by its build (components/fmi/build.py).
PLACED_GAINS = Path(__file__).with_name("placed_gains.json")


def placed_gain(A: np.ndarray, B: np.ndarray, poles: Vector) -> np.ndarray:
    """scipy's place_poles gain for (A, B) (B one column) at ``poles``, from ``PLACED_GAINS`` if it has it."""
    known = _shipped_gains().get(_design_key(A, B, poles))
    if known is not None:
        return np.array(known, dtype=float)
    from scipy.signal import place_poles  # only here: see the module docstring

    return place_poles(A, B, np.asarray(poles, dtype=float)).gain_matrix[0]


def placed_gains_json(designs: Iterable[tuple[np.ndarray, np.ndarray, Vector]]) -> str:
    """The contents of ``PLACED_GAINS`` for these (A, B, poles), placed by scipy now."""
    from scipy.signal import place_poles

    gains = {}
    for A, B, poles in designs:
        A, B = np.asarray(A, dtype=float), np.asarray(B, dtype=float).reshape(-1, 1)
        k = place_poles(A, B, np.asarray(poles, dtype=float)).gain_matrix[0]
        gains[_design_key(A, B, poles)] = [float(g) for g in k]
    return json.dumps(gains, indent=1)  # floats as repr: they read back bit for bit


def _design_key(A: np.ndarray, B: np.ndarray, poles: Vector) -> str:
    return repr((A.tolist(), B.tolist(), [float(p) for p in poles]))


@cache
def _shipped_gains() -> dict[str, list[float]]:
    try:
        return json.loads(PLACED_GAINS.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return {}
