"""The thesis's laws as printed, beside the project's variants (issue 15; docs/controller.md "The thesis's laws").

* eq. (3.44b), the 2nd-order sliding-mode switching term on the chapter-3
  surface sigma = h^T x_tilde (eqs. 3.29-3.30):

      u_sw = -k_sigma sign(sigma_dot + |sigma|^(1/2) sign(sigma)),

  added to the equivalent control as eq. (3.11) asks ("determined as similar
  to section 3.2"). sigma_dot is the backward difference of sigma over the
  last communication step: it measures what the plant did, disturbance
  included, which the model's sigma_dot = h^T B u_sw + ... cannot (it would
  need the command being computed);
* eq. (3.43), the n-th order sliding mode of Levant (2003) that (3.44b) is
  the n = 2 case of, on the same surface:

      O_i = (|sigma|^(p/n) + |sigma_dot|^(p/(n-1)) + ... + |sigma^(i-1)|^(p/(n-i+1)))^((n-i)/p),
      varpi_0 = sigma,  varpi_i = sigma^(i) + eps_i O_i sign(varpi_(i-1)),
      u_sw = -k_sigma sign(varpi_(n-1)),

  O_1 = |sigma|^((n-1)/n) (3.43a, first line). The printed last line
  O_(n-1) = (|sigma_dot|^(p/n) + ...)^(1/p) starts one derivative late; the
  general line (and Levant's N_(r-1,r)) starts at |sigma|^(p/n), which we use;
* eq. (5.9), the chapter-5 heading and pitch laws, as the thesis uses them (section 5.5.1: "the
  sliding mode controller (see chapter 3) is chosen"): the heading and pitch commands of the
  chapter-3 SMC,

      psi_c   = psi - k_psi u sin(theta) cos(psi) - k_sigma_psi sat(psi_tilde / Phi_psi),
      theta_c = theta - k_theta u sin(theta) - k_sigma_theta sat(theta_tilde / Phi_theta),

  with k_sigma = Phi, so that psi_c = psi_d inside the boundary layer (the k u sin(theta) terms aside)
  and psi_c lies Phi from psi outside it; and, as a documented variant, read as fin angles
  (delta_r = psi_c, delta_s = theta_c with k_sigma = the fin limit), which cannot track
  (docs/controller.md).

Pure functions of floats: the loop (loop.py) supplies the state and saturates.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from ..gnc import ssa
from .switching import sat, sign


def switching_3_44b(sigma: float, sigma_dot: float, k_sigma: float) -> float:
    """u_sw of eq. (3.44b), with sign(0) = 0 as the thesis defines it (section 3.2.2)."""
    return -k_sigma * sign(sigma_dot + math.sqrt(abs(sigma)) * sign(sigma))


# Levant (2003, Int. J. Control 76(9-10), section 4): eps_1..eps_(n-1) of his tested controllers, p = lcm(1..n)
LEVANT_EPSILONS: dict[int, tuple[float, ...]] = {2: (1.0,), 3: (1.0, 2.0), 4: (0.5, 1.0, 3.0)}
LEVANT_P: dict[int, int] = {2: 2, 3: 6, 4: 12}
SLIDING_ORDERS = tuple(LEVANT_EPSILONS)


def switching_3_43(derivatives: Sequence[float], k_sigma: float, epsilons: Sequence[float], p: float) -> float:
    """u_sw of eq. (3.43), derivatives = (sigma, sigma_dot, ..., sigma^(n-1)), n = len(derivatives) >= 2,
    epsilons = (eps_1, ..., eps_(n-1)); n = 2 with eps_1 = 1 is eq. (3.44b)."""
    n = len(derivatives)
    varpi = derivatives[0]
    for i in range(1, n):
        # O_(i,n) of (3.43a): the first i derivatives, sigma^(j) weighted to the power p/(n-j)
        o = sum(abs(derivatives[j]) ** (p / (n - j)) for j in range(i)) ** ((n - i) / p)
        varpi = derivatives[i] + epsilons[i - 1] * o * sign(varpi)
    return -k_sigma * sign(varpi)


def heading_5_9(psi: float, psi_d: float, theta: float, u: float, k_psi: float, k_sigma: float,
                phi_psi: float) -> float:
    """u_psi of eq. (5.9), second line (rad); psi and psi_tilde = psi - psi_d wrapped by ssa."""
    return ssa(psi) - k_psi * u * math.sin(theta) * math.cos(psi) - k_sigma * sat(ssa(psi - psi_d) / phi_psi)


def pitch_5_9(theta: float, theta_d: float, u: float, k_theta: float, k_sigma: float, phi_theta: float) -> float:
    """u_theta of eq. (5.9), third line (rad), theta_tilde = theta - theta_d."""
    return theta - k_theta * u * math.sin(theta) - k_sigma * sat((theta - theta_d) / phi_theta)
