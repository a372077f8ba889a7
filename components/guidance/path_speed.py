"""Path-speed update law of the manoeuvring problem, thesis Definition 5.1, eqs. 5.7-5.8 (lines 1423-1431).

The thesis states the two tasks (y -> y_d(chi), eq. 5.7; chi_dot -> u_d(chi, t), eq. 5.8) after
Skjetne [133] but prints no update law. We use Skjetne's gradient update law (Skjetne, Fossen and
Kokotovic, "Robust output maneuvering for a class of nonlinear systems", Automatica 40(3), 2004):

    chi_dot = u_d(chi) - mu V_chi,    V = (s - chi)^2 / 2,  so  chi_dot = u_d(chi) + mu (s - chi),

with chi the arc length of the path's target point and s the vehicle's arc length along the path (its
along-track projection). V keeps only the along-path part of |y - y_d(chi)|^2 / 2: LOS already drives
the cross- and vertical-track parts to zero (eq. 5.16). The along-path part needs the speed, so the
surge command is u_c = max(u_d(chi) - mu (s - chi), 0): ahead of the target the vehicle slows down,
behind it speeds up. With the surge loop tracking u_c, e = s - chi obeys e_dot = -2 mu e, so e -> 0
(eq. 5.7 along the path) and chi_dot - u_d(chi) = mu e -> 0 (eq. 5.8). Splitting mu equally between
the update law and the surge command is ours.
"""

from __future__ import annotations


def target_rate(u_d: float, s: float, chi: float, mu: float) -> float:
    """chi_dot of the gradient update law, in m/s."""
    return u_d + mu * (s - chi)


def surge_command(u_d: float, s: float, chi: float, mu: float) -> float:
    """u_c in m/s: u_d at the target corrected by the vehicle's lead on it, never negative."""
    return max(u_d - mu * (s - chi), 0.0)
