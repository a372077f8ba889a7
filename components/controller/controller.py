"""The AUV autopilot core that the controller FMU wraps: heading, depth (or pitch) and surge loops.

Decoupled as in thesis section 3.3 (figure 3.5) and extended by the speed loop
of section 5.5.1 (figure 5.2): the rudder steers the heading subsystem, the
stern planes the depth subsystem (depth_mode "depth", eqs. 3.34 and 3.62) or
its pitch part (depth_mode "pitch", the theta_d of the LOS guidance, eq. 5.9),
the shaft speed the surge speed.

FMI call pattern: ``outputs(inputs)`` may be called any number of times at a
time point and depends only on the inputs and the state; ``advance(t, h,
inputs)`` integrates the state over [t, t + h] with the inputs held.
"""

from __future__ import annotations

import math
from typing import Any, ClassVar

from .loop import LoopGains, SlidingLoop
from .parameters import ControllerInputs, ControllerParameters
from .subsystems import DEPTH, HEADING, PITCH
from .surge import SurgeLoop


def _gains(p: ControllerParameters, loop: str) -> LoopGains:
    names = ("poles", "K_sigma", "Phi", "sta_lambda", "sta_W", "Q", "R") + (("k_5_9", "Phi_5_9") if loop != "depth"
                                                                          else ())
    return LoopGains(*(getattr(p, f"{loop}_{name}") for name in names), sliding_order=p.sliding_order)


def default_designs() -> list[tuple[Any, Any, tuple[float, ...]]]:
    """(A, B, poles) of each loop's linear design under the default parameters: the gains that
    the controller FMU's build places once (components/controller/design.py)."""
    p = ControllerParameters()
    return [(*s.linear(p.u0, p.coefficients), getattr(p, f"{s.name}_poles")) for s in (HEADING, DEPTH, PITCH)]


class AuvController:
    """Controller core; all state is on the instance (several FMU instances may share a process)."""

    # objects replaced but never changed in place: an FMU state keeps them by reference (components/fmi/state.py)
    IMMUTABLE_ATTRIBUTES: ClassVar[tuple[str, ...]] = ("parameters",)

    def __init__(self, parameters: ControllerParameters = ControllerParameters()) -> None:
        p = parameters
        self.parameters = p
        c = p.coefficients
        self.heading = SlidingLoop(HEADING, p.heading_law, p.switching, _gains(p, "heading"), p.rudder_limit,
                                   p.u0, c, p.sample_time)
        depth = DEPTH if p.depth_mode == "depth" else PITCH
        self.depth = SlidingLoop(depth, p.depth_law, p.switching, _gains(p, depth.name), p.stern_limit, p.u0, c,
                                 p.sample_time)
        self.surge = SurgeLoop(p.surge_kp, p.surge_ki, p.n_max, c)
        self.time: float | None = None

    def outputs(self, inputs: ControllerInputs) -> tuple[float, float, float]:
        """(delta_r [rad], delta_s [rad], n [rpm]) for the current inputs; does not change the state."""
        return self.heading.command(inputs).u, self.depth.command(inputs).u, self.surge.command(inputs)[0]

    def advance(self, t: float, h: float, inputs: ControllerInputs) -> None:
        """Integrate the internal states (super-twisting v, speed integral) over [t, t + h], inputs held."""
        if not (math.isfinite(t) and math.isfinite(h) and h > 0.0):
            raise ValueError(f"advance(t={t!r}, h={h!r}): t must be finite and h finite and > 0")
        self.heading.advance(h, inputs)
        self.depth.advance(h, inputs)
        self.surge.advance(h, inputs)
        self.time = t + h

    def state(self) -> tuple[float, ...]:
        """Everything that evolves: v and step per fin loop, speed integral, SDRE fallbacks and last min eig per loop,
        the last sigma per loop (NaN before the first step) and, for eq. 3.43, its derivatives estimated there."""
        last = tuple(math.nan if loop.sigma_last is None else loop.sigma_last for loop in (self.heading, self.depth))
        last += self.heading.rates_last + self.depth.rates_last
        return (self.heading.v, self.depth.v, self.heading.h, self.depth.h, self.surge.integral,
                float(self.heading.fallbacks),
                float(self.depth.fallbacks), self.heading.min_eig, self.depth.min_eig, *last)

    def diagnostics(self, inputs: ControllerInputs) -> dict[str, float]:
        """Sliding variables, unsaturated commands and SDRE health, for logging (does not change the state)."""
        heading, depth = self.heading.command(inputs), self.depth.command(inputs)
        return {
            "heading_sigma": heading.sigma, "depth_sigma": depth.sigma,
            "delta_r_unsat": heading.u_unsat, "delta_s_unsat": depth.u_unsat,
            "n_unsat": self.surge.command(inputs)[1],
            "heading_v": self.heading.v, "depth_v": self.depth.v,
            "heading_sdre_fallbacks": float(self.heading.fallbacks), "depth_sdre_fallbacks": float(self.depth.fallbacks),
            "heading_sdre_min_eig": self.heading.min_eig, "depth_sdre_min_eig": self.depth.min_eig,
        }
