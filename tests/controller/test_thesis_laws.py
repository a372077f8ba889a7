"""The thesis's laws as printed: eqs. (3.43), (3.44b) and (5.9) (as the SMC's heading and pitch command, and
read as fins), each against its equation on a hand-computed case."""

import math

import numpy as np
import pytest

from auv_cosim.components.controller import AuvController, ControllerInputs, ControllerParameters
from auv_cosim.components.controller.study import simulate
from auv_cosim.components.controller.thesis_laws import switching_3_43, switching_3_44b

LIMIT = math.radians(20.0)     # the fin limit, which is k_sigma of 3.44b and of 5.9 read as fins (thesis line 630)


def test_5_9_as_fins_heading_inside_the_boundary_layer():
    # psi = 0.1, psi_d = 0.3: psi_tilde / Phi_psi = -0.2 / (20 deg), inside, so -k_sigma sat(..) = +0.2 exactly
    # delta_r = 0.1 - 1 * 1.3 sin(0.1) cos(0.1) + 0.2
    c = AuvController(ControllerParameters(heading_law="smc_5_9_fin"))
    delta_r = c.outputs(ControllerInputs(u=1.3, theta=0.1, psi=0.1, psi_d=0.3))[0]
    assert delta_r == pytest.approx(0.1708649349832102, abs=1e-12)


def test_5_9_as_fins_heading_outside_the_boundary_layer_and_wound():
    # psi = 2 pi (wound once, read as 0), psi_d = 0.5: sat = -1; delta_r = 0 - 1.3 sin(0.1) + 20 deg
    c = AuvController(ControllerParameters(heading_law="smc_5_9_fin"))
    delta_r = c.outputs(ControllerInputs(u=1.3, theta=0.1, psi=2.0 * math.pi, psi_d=0.5))[0]
    assert delta_r == pytest.approx(0.2192824087579893, abs=1e-12)


def test_5_9_as_fins_pitch():
    # theta = 0.1, theta_d = -0.05: theta_tilde = 0.15 inside the layer, -k_sigma sat(..) = -0.15
    # delta_s = 0.1 - 1 * 1.3 sin(0.1) - 0.15
    c = AuvController(ControllerParameters(depth_law="smc_5_9_fin", depth_mode="pitch"))
    delta_s = c.outputs(ControllerInputs(u=1.3, theta=0.1, theta_d=-0.05))[1]
    assert delta_s == pytest.approx(-0.1797834416408766, abs=1e-12)


@pytest.mark.parametrize("law", ["smc_5_9", "smc_5_9_fin"])
def test_5_9_has_no_depth_law(law):
    with pytest.raises(ValueError, match=f"depth_law = '{law}' needs depth_mode = 'pitch'"):
        ControllerParameters(depth_law=law)


# eq. 5.9 as the command of the chapter-3 SMC: the fins are those of our SMC given psi_d = psi_c (theta_d = theta_c)
def _smc_given(reference: dict, x: ControllerInputs, **parameters) -> tuple:
    return AuvController(ControllerParameters(**parameters)).outputs(x._replace(**reference))


@pytest.mark.parametrize("x, psi_c", [
    # inside the layer (|psi - psi_d| = 0.2 < 20 deg): psi_c = 0.1 - 1.3 sin(0.1) cos(0.1) + 0.2, as above
    (ControllerInputs(u=1.3, theta=0.1, psi=0.1, psi_d=0.3, v=0.01, r=0.002), 0.1708649349832102),
    # level: psi_c = psi - (psi - psi_d) = psi_d exactly inside the layer (k_sigma = Phi)
    (ControllerInputs(u=1.3, psi=0.1, psi_d=0.3, r=0.001), 0.3),
    # outside (psi_d 1 rad ahead): psi_c = psi + Phi = 20 deg, a bounded step toward psi_d
    (ControllerInputs(u=1.3, psi=0.0, psi_d=1.0), LIMIT),
])
def test_5_9_heading_command_is_the_smc_reference(x, psi_c):
    c = AuvController(ControllerParameters(heading_law="smc_5_9"))
    assert c.outputs(x)[0] == pytest.approx(_smc_given({"psi_d": psi_c}, x)[0], abs=1e-12)


def test_5_9_pitch_command_is_the_smc_reference():
    # theta_c = 0.1 - 1 * 1.3 sin(0.1) - 0.15, the printed third line, into the pitch SMC
    x = ControllerInputs(u=1.3, theta=0.1, theta_d=-0.05, q=0.01)
    c = AuvController(ControllerParameters(depth_law="smc_5_9", depth_mode="pitch"))
    expected = _smc_given({"theta_d": -0.1797834416408766}, x, depth_mode="pitch")[1]
    assert c.outputs(x)[1] == pytest.approx(expected, abs=1e-12)


def _pitch_rest(k_theta: float, u: float) -> float:
    """theta* with theta* + k u sin(theta*) = theta_d: where theta_c = theta_d - k u sin(theta) is tracked."""
    theta = 0.0
    for _ in range(50):
        theta -= (theta + k_theta * u * math.sin(theta) - PITCH_STEP) / (1.0 + k_theta * u * math.cos(theta))
    return theta


PITCH_STEP = math.radians(-10.0)


@pytest.mark.parametrize("k_theta", [1.0, 0.0])
def test_5_9_pitch_rests_where_the_u_sin_theta_term_puts_it(k_theta):
    # the k u sin(theta) term is part of the command: with k = 1 s/m the vehicle pitches to about -4.35 deg
    # for theta_d = -10 deg; k = 0 (docs/controller.md: the reading that removes the bias) tracks theta_d
    p = ControllerParameters(depth_law="smc_5_9", depth_mode="pitch", pitch_k_5_9=k_theta)
    frame = simulate(p, theta_d=PITCH_STEP, z_d=50.0, T=60.0)
    rest = _pitch_rest(k_theta, float(frame.u.iloc[-1]))
    assert math.degrees(abs(frame.theta.iloc[-1] - rest)) < 0.3
    assert (k_theta > 0.0) == (math.degrees(abs(rest - PITCH_STEP)) > 5.0)


def test_5_9_heading_step_settles_on_psi_d():
    frame = simulate(ControllerParameters(heading_law="smc_5_9"), psi_d=math.radians(60.0), T=100.0)
    assert math.degrees(abs(frame.psi.iloc[-1] - math.radians(60.0))) < 0.01


# The heading design at u0 = 1.3 m/s, poles (-0.6, -0.34, 0) (docs/controller.md, "Gains"): k and h of eq. (3.31)
K = (1.4188052808579983, -3.223926614355566, 0.0)
H = (-0.1995780478539291, -0.7948097286291026, -0.573102170726431)
# v = 0.01 m/s, r = 0.002 rad/s, psi = 0, psi_d = 0.02 rad: x_tilde = (0.01, 0.002, -0.02), r_d = 0 so c = 0
X = ControllerInputs(u=1.3, v=0.01, r=0.002, psi=0.0, psi_d=0.02)
SIGMA = 0.007876643478731123      # h^T x_tilde
U_EQ = -0.007740199579868851      # -k^T x_tilde


def _controller() -> AuvController:
    c = AuvController(ControllerParameters(heading_law="hosmc_3_44b"))
    assert c.heading.design.k == pytest.approx(K, abs=1e-12)
    assert c.heading.design.h == pytest.approx(H, abs=1e-12)
    return c


def _after_a_step_with_sigma(c: AuvController, sigma_before: float) -> None:
    """Advance one 0.05 s step from a state whose sigma is sigma_before (psi moved along h_psi)."""
    c.advance(0.0, 0.05, X._replace(psi=(sigma_before - SIGMA) / H[2]))


def test_3_44b_before_the_first_step_is_3_44a():
    # no sigma history: sigma_dot = 0, u_sw = -k_sigma sign(|sigma|^(1/2) sign sigma) = -k_sigma (sigma > 0)
    c = _controller()
    diagnostics = c.diagnostics(X)
    assert diagnostics["heading_sigma"] == pytest.approx(SIGMA, abs=1e-12)
    assert diagnostics["delta_r_unsat"] == pytest.approx(U_EQ - LIMIT, abs=1e-12)     # -0.3568060499787348
    assert c.outputs(X)[0] == -LIMIT


def test_3_44b_a_falling_sigma_reverses_the_switch():
    # sigma_dot = (SIGMA - (SIGMA + 0.025)) / 0.05 = -0.5, and -0.5 + SIGMA^(1/2) = -0.411 < 0: u_sw = +k_sigma
    c = _controller()
    _after_a_step_with_sigma(c, SIGMA + 0.025)
    assert c.outputs(X)[0] == pytest.approx(0.341325650818997, abs=1e-12)   # U_EQ + 20 deg, inside the limit


def test_3_44b_a_rising_sigma_keeps_it():
    # sigma_dot = +0.1: 0.1 + 0.0888 > 0, u_sw = -k_sigma
    c = _controller()
    _after_a_step_with_sigma(c, SIGMA - 0.005)
    assert c.diagnostics(X)["delta_r_unsat"] == pytest.approx(-0.3568060499787348, abs=1e-12)


def test_sdre_hosmc_3_44b_slides_on_the_surface_the_sdre_selects():
    # sigma = B^T P x_tilde / |P B| with P the stabilizing CARE solution at the measured state (scipy here,
    # independently of the controller's warm-started solver); then the SDRE command is -|P B| sigma / R
    # (eq. 3.56), and 3.44b adds u_sw = -k_sigma sign(sigma) on the first step (no sigma history)
    from scipy.linalg import solve_continuous_are
    from auv_cosim.components.controller.sdc import HeadingSdc

    p = ControllerParameters(heading_law="sdre_hosmc_3_44b")
    A, B = (np.array(m) for m in HeadingSdc(p.coefficients).rows(X))
    P = solve_continuous_are(A, B[:, None], np.diag(p.heading_Q), np.array([[p.heading_R]]))
    PB = P @ B
    sigma = PB @ np.array([X.v, X.r, X.psi - X.psi_d]) / np.linalg.norm(PB)
    sdre = AuvController(ControllerParameters(heading_law="sdre")).diagnostics(X)["delta_r_unsat"]
    literal = AuvController(p).diagnostics(X)
    assert literal["heading_sigma"] == pytest.approx(sigma, rel=1e-9)
    assert sdre == pytest.approx(-np.linalg.norm(PB) * sigma / p.heading_R, rel=1e-9)
    assert literal["delta_r_unsat"] - sdre == pytest.approx(-LIMIT * np.sign(sigma), abs=1e-12)


def test_3_43_third_order_by_hand():
    # sigma = 0.008, sigma_dot = -0.1: varpi_1 = -0.1 + 0.008^(2/3) = -0.06 < 0;
    # O_2 = (0.008^2 + 0.1^3)^(1/6) = 0.31951, so varpi_2 = sigma_ddot - 2 O_2 = sigma_ddot - 0.63903
    assert switching_3_43((0.008, -0.1, 0.5), LIMIT, (1.0, 2.0), 6) == LIMIT       # varpi_2 = -0.139
    assert switching_3_43((0.008, -0.1, 0.7), LIMIT, (1.0, 2.0), 6) == -LIMIT      # varpi_2 = +0.061
    assert switching_3_43((0.008, -0.1, 0.0), LIMIT, (1.0, 2.0), 6) == LIMIT       # sign(sigma) alone would say -


def test_3_43_second_order_is_3_44b():
    for sigma, sigma_dot in ((0.04, -0.1), (0.04, -0.3), (-0.09, 0.2), (-0.09, 0.4), (0.0, 0.0), (1e-6, -1e-4)):
        assert switching_3_43((sigma, sigma_dot), LIMIT, (1.0,), 2) == switching_3_44b(sigma, sigma_dot, LIMIT)


def test_3_43_of_order_2_runs_as_3_44b():
    # the same closed loop to the bit: 3.44b is eq. 3.43 for n = 2 with Levant's eps_1 = 1
    printed = simulate(ControllerParameters(heading_law="hosmc_3_44b", depth_law="hosmc_3_44b"), psi_d=0.5, T=20.0)
    general = simulate(ControllerParameters(heading_law="hosmc_3_43", depth_law="hosmc_3_43", sliding_order=2),
                       psi_d=0.5, T=20.0)
    assert (printed[["psi", "delta_r", "delta_s"]].to_numpy() == general[["psi", "delta_r", "delta_s"]].to_numpy()).all()


@pytest.mark.parametrize("sigma_ddot, u_sw", [(0.5, LIMIT), (0.7, -LIMIT)])
def test_3_43_loop_takes_backward_differences(sigma_ddot, u_sw):
    # sigma at the last three points: sigma_dot = -0.1 now and sigma_dot - sigma_ddot h one step before, so the
    # second backward difference is sigma_ddot; with SIGMA: varpi_1 = -0.1 + SIGMA^(2/3) = -0.0604 and
    # 2 O_2 = 2 (SIGMA^2 + 0.1^3)^(1/6) = 0.63883
    c = AuvController(ControllerParameters(heading_law="hosmc_3_43", sliding_order=3))
    sigma_1 = SIGMA + 0.1 * 0.05
    sigma_0 = sigma_1 + (0.1 + sigma_ddot * 0.05) * 0.05
    for t, sigma in ((0.0, sigma_0), (0.05, sigma_1)):
        c.advance(t, 0.05, X._replace(psi=(sigma - SIGMA) / H[2]))
    assert c.heading.rates_last == pytest.approx(((sigma_1 - sigma_0) / 0.05,), abs=1e-12)
    assert c.diagnostics(X)["delta_r_unsat"] == pytest.approx(U_EQ + u_sw, abs=1e-12)


@pytest.mark.parametrize("order", [1, 5, True, 2.5, "3"])
def test_sliding_order_is_checked(order):
    with pytest.raises(ValueError, match=r"sliding_order = .* is invalid; valid: 2, 3, 4 \(n of eq. 3.43\)"):
        ControllerParameters(sliding_order=order)
