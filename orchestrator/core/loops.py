"""Relaxation of the fixed-point iteration that solves algebraic loops (docs/wiring.md).

The master solves a loop of direct feedthrough at a communication point by
repeating exchange passes: one pass maps the values x of the loop's torn
inputs (those set from an output read after them) to the values G(x) the
outputs then give them. Plain iteration x <- G(x) converges only where G
contracts (a loop gain of magnitude below 1); relaxation takes
x <- x + omega * (G(x) - x) instead:

* a constant omega in (0, 2): 1 is plain iteration; a loop of gain p < -1
  converges for 0 < omega < 2 / (1 - p);
* Aitken's delta-squared in the vector form of Irons and Tuck (Int. J. Numer.
  Meth. Eng. 1, 1969, 275-277), as used for partitioned fluid-structure
  coupling by Kuettler and Wall (Comput. Mech. 43, 2008, 61-72):
  omega_k = -omega_k-1 * r_k-1 . (r_k - r_k-1) / |r_k - r_k-1|^2, with the
  residual r = G(x) - x. On a linear loop it finds the fixed point in two
  passes after the first, whatever the loop gain. Each solve starts with the
  omega the previous one ended with: the loop changes little between points.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


class Relaxation:
    def __init__(self, setting: str | float) -> None:
        self.aitken = setting == "aitken"
        self.omega = 1.0 if self.aitken else float(setting)
        self.previous: list[float] | None = None

    def restart(self) -> None:
        """A new solve: Aitken's estimate needs two residuals of the same solve."""
        self.previous = None

    def next(self, x: list[float], g: list[float]) -> list[float]:
        """The relaxed next iterate from the iterate x and the values G(x) a pass gave it."""
        r = [b - a for a, b in zip(x, g)]
        if self.aitken and self.previous is not None:
            dr = [a - b for a, b in zip(r, self.previous)]
            squared = sum(d * d for d in dr)
            if squared > 0:
                omega = -self.omega * sum(p * d for p, d in zip(self.previous, dr)) / squared
                if omega != 0 and math.isfinite(omega):  # else keep the last estimate
                    self.omega = omega
        self.previous = r
        return [a + self.omega * d for a, d in zip(x, r)]


@dataclass
class LoopStatistics:
    """Passes per solve and the largest residual a converged solve left, over a run."""

    loop: str  # the cycle, or "" for the steps of iterative coupling
    solves: int = 0
    passes: int = 0
    most_passes: int = 0
    residual: float = 0.0

    def record(self, passes: int, residual: float) -> None:
        self.solves += 1
        self.passes += passes
        self.most_passes = max(self.most_passes, passes)
        self.residual = math.nan if math.isnan(residual) or math.isnan(self.residual) else max(self.residual, residual)

    def __str__(self) -> str:
        mean = self.passes / self.solves if self.solves else 0.0
        what = f"algebraic loop {self.loop}" if self.loop else "iterative coupling"
        return (f"{what}: solved at {self.solves} points, {mean:.2f} passes on average, "
                f"at most {self.most_passes}; largest residual left {self.residual:.3g}"
                + (" (a loop value was NaN)" if math.isnan(self.residual) else ""))
