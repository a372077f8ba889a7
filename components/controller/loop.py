"""One fin loop: a subsystem under one of the nine laws, with saturation and anti-windup.

Every law is u = u_eq + u_sw (eq. 3.11) with

    u_eq = -K x_tilde - h^T c / (h^T B),    c = A x_d - x_d_dot,

* SMC and HOSMC: K = k, h from the pole-placement design (eqs. 3.13, 3.31),
  A the linear model. Since h^T A = (h^T B) k^T, this u_eq equals the
  thesis's -k^T x + h^T x_d_dot / (h^T B) of eq. (3.12) with f(x) = 0;
* SDRE and SDRE-HOSMC: K = Q_u^-1 B^T P from the SDC model at the measured
  state (eq. 3.56), h = P B / |P B| (components/controller/sdre.py), A = A(x);

and the switching term

* SMC: u_sw = -K_sigma f(sigma / Phi), f = sign, sat or tanh (3.13-3.15);
* HOSMC and SDRE-HOSMC: super-twisting on s = sigma / (h^T B) (section 3.5,
  figure 3.10), discretised implicitly over the communication step
  (components/controller/supertwisting.py);
* SDRE: none;
* hosmc_3_44b: eq. (3.44b) as printed, k_sigma = the fin limit
  (components/controller/thesis_laws.py);
* sdre_hosmc_3_44b: the SDRE u_eq (3.56) with eq. (3.44b) on the surface the
  SDRE selects, h = P B / |P B| (sigma = B^T P x_tilde / |P B|, the switching
  function of the bounded-input minimum principle, docs/controller.md);
* hosmc_3_43 and sdre_hosmc_3_43: the same with eq. (3.43) of order
  ``sliding_order`` in place of (3.44b), sigma's derivatives by backward
  differences over the communication steps;

and smc_5_9 is the SMC on the reference psi_c (theta_c) of eq. (5.9), k_sigma = Phi_5_9, heading
and pitch only; smc_5_9_fin replaces u_eq + u_sw by eq. (5.9) read as a fin law, k_sigma = the fin
limit (components/controller/thesis_laws.py).

sigma = h^T x_tilde (eq. 3.5). If the Riccati solution fails, the loop uses
its last good SDRE gain, else the pole-placement design, and counts the
fallback. The last good solution is also the warm start of the next solve, so
it changes in ``advance`` only and a solve depends on the inputs and the state.
The state (super-twisting v, the step length, last good solution, counters)
lives on the instance; ``command`` reads it, ``advance`` alone changes it.
``command`` uses the length of the last step advanced (first:
``sample_time``) as the step it is held for.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from operator import mul

from ..gnc import sat
from ..plant.coefficients import Coefficients
from .design import SurfaceDesign, sliding_surface
from .parameters import ControllerInputs
from .sdre import SdreSolution, SdreSolver
from .subsystems import Subsystem
from .supertwisting import anti_windup, implicit_step
from .switching import SWITCHING_FUNCTIONS
from .thesis_laws import LEVANT_EPSILONS, LEVANT_P, heading_5_9, pitch_5_9, switching_3_43, switching_3_44b

Vector = tuple[float, ...]
Matrix = tuple[tuple[float, ...], ...]


@dataclass(frozen=True)
class LoopGains:
    """Gains of one loop; see ControllerParameters for units."""

    poles: Vector
    K_sigma: float
    Phi: float
    sta_lambda: float
    sta_W: float
    Q: Vector
    R: float
    k_5_9: float = 1.0       # k_psi or k_theta of eq. (5.9)
    Phi_5_9: float = 1.0     # Phi_psi or Phi_theta of eq. (5.9), rad
    sliding_order: int = 3   # n of eq. (3.43)


@dataclass(frozen=True)
class LoopCommand:
    """One evaluation: saturated and unsaturated command, sigma, s, super-twisting v at the step's end, SDRE outcome."""

    u: float
    u_unsat: float
    sigma: float
    s: float
    v_next: float
    sdre: SdreSolution | None


class SlidingLoop:
    """Subsystem + law + actuator limit (rad)."""

    def __init__(self, subsystem: Subsystem, law: str, switching: str, gains: LoopGains, limit: float,
                 u0: float, coefficients: Coefficients, sample_time: float) -> None:
        self.subsystem = subsystem
        self.law = law
        self.gains = gains
        self.limit = limit
        try:
            self.design: SurfaceDesign = sliding_surface(*subsystem.linear(u0, coefficients), gains.poles)
        except ValueError as error:
            raise ValueError(f"{subsystem.name}_poles = {gains.poles!r}: {error}") from None
        self._f = SWITCHING_FUNCTIONS[switching]
        self._sdre = law in ("sdre", "sdre_hosmc", "sdre_hosmc_3_44b", "sdre_hosmc_3_43")
        self._3_44b = law in ("hosmc_3_44b", "sdre_hosmc_3_44b")
        self._3_43 = law in ("hosmc_3_43", "sdre_hosmc_3_43")
        self._order = gains.sliding_order     # eq. (3.43) needs sigma and its first n - 1 derivatives
        self._twisting = law in ("hosmc", "sdre_hosmc")
        self._sdc = subsystem.sdc(coefficients) if self._sdre else None
        self._solver = SdreSolver(gains.Q, gains.R) if self._sdre else None
        self.v = 0.0                                   # super-twisting integrator, rad
        self.h = sample_time                           # s, length of the last step advanced
        self.sigma_last: float | None = None           # sigma at the last step advanced (eq. 3.44b's sigma_dot)
        self.rates_last: tuple[float, ...] = ()        # sigma_dot ... sigma^(n-2) there, as estimated (eq. 3.43)
        self.fallbacks = 0                             # steps without a valid Riccati solution
        self.min_eig = math.nan                        # smallest eigenvalue of the last P
        # the last good Riccati solution: the fallback gain, and the warm start of the next solve
        self._last_good: SdreSolution | None = None
        # Cache of the last solve: outputs() and advance() at one time point see the same inputs and warm start.
        self._memo: tuple[ControllerInputs, SdreSolution | None, SdreSolution, Matrix] | None = None
        # ... and of the last command, which the FMU asks for at every read after an input changed
        self._last: tuple[ControllerInputs, float, float, float | None, LoopCommand, tuple[float, ...]] | None = None
        d = self.design
        self._hA = tuple(sum(map(mul, d.h, column)) for column in zip(*d.A))  # h^T A of the linear design

    def command(self, x: ControllerInputs, step: float | None = None) -> LoopCommand:
        """The fin command for inputs x, held for ``step`` s (default: the last step); does not change the state."""
        h_step = self.h if step is None else step
        last = self._last
        if (last is not None and last[1] == h_step and last[2] == self.v and last[3] == self.sigma_last
                and last[5] == self.rates_last and last[0] == x):
            return last[4]
        c = self._command(x, h_step)
        self._last = (x, h_step, self.v, self.sigma_last, c, self.rates_last)
        return c

    def _command(self, x: ControllerInputs, h_step: float) -> LoopCommand:
        g = self.gains
        if self.law == "smc_5_9":
            # eq. (5.9) as the heading or pitch command of the chapter-3 SMC below
            x = (x._replace(psi_d=heading_5_9(x.psi, x.psi_d, x.theta, x.u, g.k_5_9, g.Phi_5_9, g.Phi_5_9))
                 if self.subsystem.name == "heading"
                 else x._replace(theta_d=pitch_5_9(x.theta, x.theta_d, x.u, g.k_5_9, g.Phi_5_9, g.Phi_5_9)))
        x_tilde, x_d, x_d_dot = self.subsystem.reference(x)
        solution = None
        if self._sdre:
            solution, A = self._solve(x)
            good = solution if solution.ok else self._last_good
            if good is not None:
                K, h, hB = good.K, good.h, good.hB
            else:
                K, h, hB = self.design.k, self.design.h, self.design.hB
            hA = [sum(map(mul, h, column)) for column in zip(*A)]
        else:
            d = self.design
            K, h, hB, hA = d.k, d.h, d.hB, self._hA
        # h^T (A x_d - x_d_dot): the equivalent control's reference feed-forward
        hc = sum(map(mul, hA, x_d)) - sum(map(mul, h, x_d_dot))
        u_eq = -sum(map(mul, K, x_tilde)) - hc / hB
        sigma = sum(map(mul, h, x_tilde))
        s = sigma / hB
        limit = self.limit
        v_next = self.v
        if self._twisting:
            twist, v_next = implicit_step(s, self.v, g.sta_lambda, g.sta_W, h_step)
            u_other = u_eq + twist
            v_next = anti_windup(self.v, v_next, u_other, limit)
            u_unsat = u_other + v_next
        elif self.law == "sdre":
            u_unsat = u_eq
        elif self._3_44b:
            # backward difference over the last step; none before the first step, where (3.44b) is (3.44a)
            sigma_dot = 0.0 if self.sigma_last is None else (sigma - self.sigma_last) / self.h
            u_unsat = u_eq + switching_3_44b(sigma, sigma_dot, limit)
        elif self._3_43:
            n = self._order
            u_unsat = u_eq + switching_3_43(self._derivatives(sigma, n), limit, LEVANT_EPSILONS[n], LEVANT_P[n])
        elif self.law == "smc_5_9_fin":
            u_unsat = (heading_5_9(x.psi, x.psi_d, x.theta, x.u, g.k_5_9, limit, g.Phi_5_9)
                       if self.subsystem.name == "heading"
                       else pitch_5_9(x.theta, x.theta_d, x.u, g.k_5_9, limit, g.Phi_5_9))
        else:
            u_unsat = u_eq - g.K_sigma * self._f(sigma / g.Phi)
        return LoopCommand(sat(u_unsat, limit), u_unsat, sigma, s, v_next, solution)

    def _derivatives(self, sigma: float, count: int) -> list[float]:
        """(sigma, sigma_dot, ..., sigma^(count-1)): each a backward difference of the one before over the
        last step; those without enough history (the first steps) are 0, so the law starts as (3.44a)."""
        estimates = self._estimates(sigma, count)
        return estimates + [0.0] * (count - len(estimates))

    def _estimates(self, sigma: float, count: int) -> list[float]:
        """sigma and the derivatives its history gives, at most count in all."""
        estimates = [sigma]
        if self.sigma_last is not None:
            for previous in (self.sigma_last, *self.rates_last)[:count - 1]:
                estimates.append((estimates[-1] - previous) / self.h)
        return estimates

    def advance(self, h: float, x: ControllerInputs) -> None:
        """Integrate the state over a step h with the inputs x held."""
        c = self.command(x, h)
        if self._3_43:  # sigma_dot ... sigma^(n-2) as estimated for this step (not the zeros of too short a history)
            self.rates_last = tuple(self._estimates(c.sigma, self._order)[1:self._order - 1])
        self.v = c.v_next
        self.h = h
        self.sigma_last = c.sigma
        if c.sdre is not None:
            self.min_eig = c.sdre.min_eig
            if c.sdre.ok:
                self._last_good = c.sdre
            else:
                self.fallbacks += 1

    def _solve(self, x: ControllerInputs) -> tuple[SdreSolution, Matrix]:
        memo, warm = self._memo, self._last_good
        if memo is not None and memo[1] is warm and memo[0] == x:
            return memo[2], memo[3]
        A, B = self._sdc.rows(x)
        solution = self._solver.solve(A, B, warm)
        A_used = A if solution.ok else self.design.A
        self._memo = (x, warm, solution, A_used)
        return solution, A_used
