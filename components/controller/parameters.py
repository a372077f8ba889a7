"""Controller inputs and parameters, with validation (docs/controller.md explains every default).

Units are SI throughout: angles in rad, rates in rad/s, depth in m, speed in
m/s, shaft speed in rpm. Every invalid value raises ValueError naming the
parameter and what is valid, so a mistyped FMU parameter fails at instantiation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

from ..plant.coefficients import NPS_AUV_II, Coefficients

LAWS = ("smc", "hosmc", "sdre", "sdre_hosmc", "hosmc_3_44b", "sdre_hosmc_3_44b", "hosmc_3_43", "sdre_hosmc_3_43",
        "smc_5_9", "smc_5_9_fin")
SLIDING_ORDERS = (2, 3, 4)   # n of eq. 3.43 with Levant's published constants (thesis_laws.LEVANT_EPSILONS)
SWITCHING = ("sign", "sat", "tanh")
DEPTH_MODES = ("depth", "pitch")
OUTPUT_NAMES = ("delta_r", "delta_s", "n")


class ControllerInputs(NamedTuple):
    """Plant outputs (body velocities, Euler angles, depth; SNAME, NED) and the guidance references."""

    u: float = 0.0          # surge, m/s
    v: float = 0.0          # sway, m/s
    w: float = 0.0          # heave, m/s
    p: float = 0.0          # roll rate, rad/s
    q: float = 0.0          # pitch rate, rad/s
    r: float = 0.0          # yaw rate, rad/s
    phi: float = 0.0        # roll, rad
    theta: float = 0.0      # pitch, rad
    psi: float = 0.0        # heading, rad (any winding; errors are wrapped)
    z: float = 0.0          # depth, m (positive down)
    psi_d: float = 0.0      # desired heading, rad
    theta_d: float = 0.0    # desired pitch, rad (used in depth_mode "pitch")
    z_d: float = 0.0        # desired depth, m (used in depth_mode "depth")
    u_d: float = 0.0        # desired surge speed, m/s
    r_d: float = 0.0        # desired yaw rate, rad/s (feed-forward)
    q_d: float = 0.0        # desired pitch rate, rad/s (feed-forward, depth_mode "pitch")
    u_d_dot: float = 0.0    # desired surge acceleration, m/s^2 (feed-forward, eq. 5.9 first line)


INPUT_NAMES: tuple[str, ...] = ControllerInputs._fields


@dataclass(frozen=True)
class ControllerParameters:
    """Parameters of one controller instance.

    Poles list the closed-loop eigenvalues of the pole-placement design, one per
    state of the subsystem: heading (v, r, psi), depth (w, q, theta, z), pitch
    (q, theta). Exactly one must be 0: its eigenvector defines the sliding
    surface (thesis eq. 3.31). K_sigma (rad) and Phi (units of sigma) are the
    switching gain and boundary layer of eqs. (3.13)-(3.15); sta_lambda and
    sta_W the super-twisting gains on s = sigma / (h^T B) (rad^0.5/s^0.5, rad/s);
    k_5_9 and Phi_5_9 the k_psi, Phi_psi (heading) and k_theta, Phi_theta
    (pitch) of eq. (5.9); sliding_order the n of eq. (3.43) (laws hosmc_3_43, sdre_hosmc_3_43);
    Q (diagonal of Q_x) and R (Q_u) the SDRE weights of eq. (3.45). The surge
    gains act on the speed error (surge_kp, 1; surge_ki, 1/s). sample_time is
    the step the super-twisting discretisation assumes until advance() has
    reported the actual communication step.
    """

    heading_law: str = "smc"
    depth_law: str = "smc"
    switching: str = "tanh"
    depth_mode: str = "depth"
    u0: float = 1.3                                          # design speed, m/s
    heading_poles: tuple[float, ...] = (-0.6, -0.34, 0.0)    # thesis section 3.4
    depth_poles: tuple[float, ...] = (0.0, -0.25, -0.26, -0.45)  # thesis's three + the heave-pitch mode
    pitch_poles: tuple[float, ...] = (-0.5, 0.0)
    heading_K_sigma: float = 0.7                             # rad
    heading_Phi: float = 0.1
    depth_K_sigma: float = 0.7                               # rad
    depth_Phi: float = 0.2
    pitch_K_sigma: float = 0.7                               # rad
    pitch_Phi: float = 0.03
    heading_sta_lambda: float = 0.3
    heading_sta_W: float = 0.01
    depth_sta_lambda: float = 0.3
    depth_sta_W: float = 0.01
    pitch_sta_lambda: float = 0.3
    pitch_sta_W: float = 0.01
    heading_Q: tuple[float, ...] = (0.5, 1.0, 1.0)           # v, r, psi
    heading_R: float = 1.0
    depth_Q: tuple[float, ...] = (0.5, 1.0, 1.0, 0.01)       # w, q, theta, z
    depth_R: float = 1.0
    pitch_Q: tuple[float, ...] = (1.0, 100.0)                # q, theta
    pitch_R: float = 1.0
    heading_k_5_9: float = 1.0                               # k_psi of eq. 5.9, s/m (rad per m/s)
    heading_Phi_5_9: float = math.radians(20.0)              # Phi_psi (= k_sigma_psi) of eq. 5.9, rad
    pitch_k_5_9: float = 1.0                                 # k_theta of eq. 5.9, s/m
    pitch_Phi_5_9: float = math.radians(20.0)                # Phi_theta (= k_sigma_theta) of eq. 5.9, rad
    sliding_order: int = 3                                   # n of eq. 3.43, the lowest order 3.44b is not
    surge_kp: float = 8.0                                    # speed correction per speed error, 1
    surge_ki: float = 0.1                                    # 1/s
    rudder_limit: float = math.radians(20.0)                 # rad, as the plant's fin limit
    stern_limit: float = math.radians(20.0)                  # rad
    n_max: float = 1500.0                                    # rpm, as the plant's shaft limit
    sample_time: float = 0.05                                # s, step assumed before the first advance()
    coefficients: Coefficients = field(default=NPS_AUV_II)   # the controller's model of the vehicle

    def __post_init__(self) -> None:
        for name, choices in (("heading_law", LAWS), ("depth_law", LAWS), ("switching", SWITCHING),
                              ("depth_mode", DEPTH_MODES)):
            value = getattr(self, name)
            if value not in choices:
                raise ValueError(f"{name} = {value!r} is invalid; valid choices: {', '.join(choices)}")
        if self.depth_law in ("smc_5_9", "smc_5_9_fin") and self.depth_mode != "pitch":
            raise ValueError(f"depth_law = {self.depth_law!r} needs depth_mode = 'pitch': eq. 5.9 has a pitch law, "
                             "no depth law")
        if isinstance(self.sliding_order, bool) or self.sliding_order not in SLIDING_ORDERS:
            raise ValueError(f"sliding_order = {self.sliding_order!r} is invalid; valid: "
                             f"{', '.join(map(str, SLIDING_ORDERS))} (n of eq. 3.43)")
        object.__setattr__(self, "sliding_order", int(self.sliding_order))
        _positive("u0", self.u0, "m/s")
        for name, order in (("heading_poles", 3), ("depth_poles", 4), ("pitch_poles", 2)):
            object.__setattr__(self, name, _poles(name, getattr(self, name), order))
        for loop in ("heading", "depth", "pitch"):
            for gain in ("K_sigma", "Phi", "sta_lambda", "sta_W", "R"):
                _positive(f"{loop}_{gain}", getattr(self, f"{loop}_{gain}"), "")
        for name in ("heading_k_5_9", "heading_Phi_5_9", "pitch_k_5_9", "pitch_Phi_5_9"):
            # k = 0 drops the u sin(theta) terms of eq. 5.9 (their bias, docs/controller.md)
            _positive(name, getattr(self, name), "", allow_zero=name.endswith("k_5_9"))
        for name, order in (("heading_Q", 3), ("depth_Q", 4), ("pitch_Q", 2)):
            object.__setattr__(self, name, _weights(name, getattr(self, name), order))
        _positive("surge_kp", self.surge_kp, "", allow_zero=True)
        _positive("surge_ki", self.surge_ki, "1/s", allow_zero=True)
        for name in ("rudder_limit", "stern_limit"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and 0.0 < value < math.pi / 2):
                raise ValueError(f"{name} = {value!r} is invalid; valid: a fin limit in rad, 0 < limit < pi/2")
        _positive("n_max", self.n_max, "rpm")
        _positive("sample_time", self.sample_time, "s")
        if not isinstance(self.coefficients, Coefficients):
            raise ValueError(f"coefficients = {self.coefficients!r} is invalid; valid: a plant Coefficients set")


def _positive(name: str, value: object, unit: str, allow_zero: bool = False) -> None:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or value < 0.0 or (value == 0.0 and not allow_zero):
        bound = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"{name} = {value!r} is invalid; valid: a finite number {bound}{' ' + unit if unit else ''}")


def _poles(name: str, poles: object, order: int) -> tuple[float, ...]:
    valid = (f"valid: {order} distinct real poles, exactly one 0 (the sliding-surface eigenvalue, "
             "thesis eq. 3.31) and the others < 0")
    try:
        values = tuple(float(p) for p in poles)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {poles!r} is invalid; {valid}") from None
    if (len(values) != order or not all(math.isfinite(p) for p in values) or values.count(0.0) != 1
            or any(p > 0.0 for p in values) or len(set(values)) != order):
        raise ValueError(f"{name} = {poles!r} is invalid; {valid}")
    return values


def _weights(name: str, weights: object, order: int) -> tuple[float, ...]:
    valid = f"valid: {order} finite weights > 0 (the diagonal of Q_x)"
    try:
        values = tuple(float(q) for q in weights)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {weights!r} is invalid; {valid}") from None
    if len(values) != order or not all(math.isfinite(q) and q > 0.0 for q in values):
        raise ValueError(f"{name} = {weights!r} is invalid; {valid}")
    return values
