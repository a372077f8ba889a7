"""Every law on the nonlinear plant core: settling, overshoot, saturation, Riccati health, chattering.

Runs are cached per (subsystem, law, switching) so each closed loop is simulated once.
"""

import functools
import math

import numpy as np
import pytest

from auv_cosim.components.controller import LAWS, ControllerParameters
from auv_cosim.components.controller.metrics import overshoot, sign_change_rate, total_variation
from auv_cosim.components.controller.study import DEPTH_STEP, HEADING_STEP, simulate
from auv_cosim.components.plant.simulator import PlantParameters

# Heading settles in about 30 s and depth in about 56 s with every law (docs/controller.md).
T = {"heading": 60.0, "depth": 80.0}
# Overshoot bounds. Heading: 5 % (3 deg), the usual limit for a well-damped step response (damping
# ratio >= 0.69); the ideal sliding motion (real poles -0.6, -0.34) has none, so what a law adds
# comes from the saturated reaching phase and, for the super-twisting laws, from v integrating
# during it. Depth: 1 % (0.1 m, the settling band), so the response never leaves the band once in
# it; a depth overshoot is also what a vehicle near the seabed cannot afford.
OVERSHOOT_BOUND = {"heading": 5.0, "depth": 1.0}

# every law but eq. 5.9 read as fins, which turns away from the reference, and eq. 3.43 as printed (n = 3),
# which on the pole-placement surface settles 2 deg and 1.3 m beyond the step and on the SDRE's overshoots
# the depth by 1.5 % (docs/controller.md; tests/controller/test_thesis_laws.py tests it against its equation);
# the depth loop has no eq. 5.9 law (5.9 commands pitch)
TRACKING_LAWS = [law for law in LAWS if law not in ("smc_5_9_fin", "hosmc_3_43", "sdre_hosmc_3_43")]
DEPTH_LAWS = [law for law in TRACKING_LAWS if law != "smc_5_9"]


@functools.cache
def run(subsystem, law, switching="tanh"):
    # The other fin loop holds its zero reference with the default SMC: the law under test acts alone.
    other = "depth_law" if subsystem == "heading" else "heading_law"
    p = ControllerParameters(**{f"{subsystem}_law": law, other: "smc", "switching": switching})
    if subsystem == "heading":
        return simulate(p, psi_d=HEADING_STEP, T=T[subsystem])
    return simulate(p, z_d=DEPTH_STEP, T=T[subsystem])


@pytest.mark.parametrize("law", TRACKING_LAWS)
def test_heading_settles_within_half_a_degree_of_60_deg(law):
    frame = run("heading", law)
    last = frame[frame.time >= T["heading"] - 15.0]
    error = np.degrees(np.abs(last.psi - HEADING_STEP))
    assert error.max() < 0.5
    assert overshoot(np.degrees(frame.psi), 60.0) < OVERSHOOT_BOUND["heading"]


@pytest.mark.parametrize("law", DEPTH_LAWS)
def test_depth_settles_within_a_decimetre_of_10_m(law):
    frame = run("depth", law)
    last = frame[frame.time >= T["depth"] - 15.0]
    assert np.abs(last.z - DEPTH_STEP).max() < 0.1
    assert overshoot(frame.z, DEPTH_STEP) < OVERSHOOT_BOUND["depth"]


@pytest.mark.parametrize("subsystem, law", [("heading", law) for law in TRACKING_LAWS] +
                         [("depth", law) for law in DEPTH_LAWS])
def test_fins_and_shaft_stay_within_their_limits(subsystem, law):
    frame = run(subsystem, law)
    p = ControllerParameters()
    assert frame.delta_r.abs().max() <= p.rudder_limit
    assert frame.delta_s.abs().max() <= p.stern_limit
    assert frame.n.between(0.0, p.n_max).all()
    # the step saturates the fin at first: the limit is active, not just unreached
    fin, limit = (frame.delta_r, p.rudder_limit) if subsystem == "heading" else (frame.delta_s, p.stern_limit)
    assert fin.abs().max() == pytest.approx(limit)


@pytest.mark.parametrize("subsystem", ["heading", "depth"])
@pytest.mark.parametrize("law", ["sdre", "sdre_hosmc"])
def test_riccati_solution_is_positive_definite_at_every_step(subsystem, law):
    frame = run(subsystem, law)
    min_eig = frame[f"{subsystem}_sdre_min_eig"].iloc[:-1]   # the last row is not advanced
    assert min_eig.notna().all()
    assert (min_eig > 0.0).all()
    assert frame[f"{subsystem}_sdre_fallbacks"].iloc[-2] == 0.0


@pytest.mark.parametrize("subsystem", ["heading", "depth"])
def test_super_twisting_and_tanh_move_the_fin_far_less_than_sign(subsystem):
    fin = "delta_r" if subsystem == "heading" else "delta_s"
    sign = run(subsystem, "smc", "sign")
    tv_sign = total_variation(np.degrees(sign[fin]))
    rate_sign = sign_change_rate(sign.time, np.degrees(sign[fin]))
    for law, switching in (("hosmc", "tanh"), ("sdre_hosmc", "tanh"), ("smc", "tanh")):
        frame = run(subsystem, law, switching)
        assert total_variation(np.degrees(frame[fin])) < 0.01 * tv_sign
        # sign-SMC reverses the fin at the sampling rate; the continuous laws a handful of times
        assert sign_change_rate(frame.time, np.degrees(frame[fin])) < 0.05 * rate_sign
    assert rate_sign > 5.0


def test_heading_turns_the_short_way_across_north():
    p = ControllerParameters()
    start = math.radians(170.0)
    frame = simulate(p, psi_d=math.radians(-170.0), plant=PlantParameters(eta0=(0, 0, 0, 0, 0, start)), T=40.0)
    # 20 deg to starboard through 180 deg, not 340 deg to port
    assert np.degrees(frame.psi - start).min() > -1.0
    assert np.degrees(frame.psi.iloc[-1] - start) == pytest.approx(20.0, abs=0.5)
