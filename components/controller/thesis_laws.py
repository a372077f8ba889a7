"""The thesis's laws as printed, beside the project's variants (issue 15; docs/controller.md "The thesis's laws").

* eq. (3.44b), the 2nd-order sliding-mode switching term on the chapter-3
  surface sigma = h^T x_tilde (eqs. 3.29-3.30):

      u_sw = -k_sigma sign(sigma_dot + |sigma|^(1/2) sign(sigma)),

  added to the equivalent control as eq. (3.11) asks ("determined as similar
  to section 3.2"). sigma_dot is the backward difference of sigma over the
  last communication step: it measures what the plant did, disturbance
  included, which the model's sigma_dot = h^T B u_sw + ... cannot (it would
  need the command being computed);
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

from ..gnc import ssa
from .switching import sat, sign


def switching_3_44b(sigma: float, sigma_dot: float, k_sigma: float) -> float:
    """u_sw of eq. (3.44b), with sign(0) = 0 as the thesis defines it (section 3.2.2)."""
    return -k_sigma * sign(sigma_dot + math.sqrt(abs(sigma)) * sign(sigma))


def heading_5_9(psi: float, psi_d: float, theta: float, u: float, k_psi: float, k_sigma: float,
                phi_psi: float) -> float:
    """u_psi of eq. (5.9), second line (rad); psi and psi_tilde = psi - psi_d wrapped by ssa."""
    return ssa(psi) - k_psi * u * math.sin(theta) * math.cos(psi) - k_sigma * sat(ssa(psi - psi_d) / phi_psi)


def pitch_5_9(theta: float, theta_d: float, u: float, k_theta: float, k_sigma: float, phi_theta: float) -> float:
    """u_theta of eq. (5.9), third line (rad), theta_tilde = theta - theta_d."""
    return theta - k_theta * u * math.sin(theta) - k_sigma * sat((theta - theta_d) / phi_theta)
