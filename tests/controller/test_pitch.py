"""depth_mode "pitch": the stern planes track the pitch theta_d that the LOS guidance commands (eq. 5.9)."""

import math

import numpy as np
import pytest

from auv_cosim.components.controller import LAWS, AuvController, ControllerInputs, ControllerParameters
from auv_cosim.components.controller.study import simulate

# every law but eq. 5.9 (read as fins it turns away from the reference, read as the SMC's command its
# k u sin(theta) term biases the pitch) and eq. 3.43 as printed on the pole-placement surface, which holds
# theta 3.4 deg off at -10 deg (docs/controller.md; tests/controller/test_thesis_laws.py)
TRACKING_LAWS = [law for law in LAWS if not law.startswith("smc_5_9") and law != "hosmc_3_43"]


@pytest.mark.parametrize("law", TRACKING_LAWS)
@pytest.mark.parametrize("theta_d", [math.radians(-10.0), math.radians(8.0)])
def test_pitch_mode_tracks_theta_d(law, theta_d):
    p = ControllerParameters(depth_mode="pitch", depth_law=law)
    frame = simulate(p, theta_d=theta_d, z_d=50.0, T=30.0)
    last = frame[frame.time >= 20.0]
    # 0.5 deg, the same accuracy as the heading loop: SMC and SDRE keep a small boundary-layer / LQR
    # offset against the heave-pitch coupling the (q, theta) model leaves out
    assert np.degrees(np.abs(last.theta - theta_d)).max() < 0.5
    # pitch mode ignores z_d: the vehicle keeps diving or climbing along theta_d
    assert math.copysign(1.0, frame.z.iloc[-1]) == -math.copysign(1.0, theta_d)


def test_pitch_rate_feed_forward_leads_the_command():
    controller = AuvController(ControllerParameters(depth_mode="pitch"))
    still = controller.outputs(ControllerInputs(u=1.3, theta=0.1, theta_d=0.1))[1]
    # a nose-up pitch-rate reference asks for more nose-up (negative) stern plane
    rising = controller.outputs(ControllerInputs(u=1.3, theta=0.1, theta_d=0.1, q=0.02, q_d=0.02))[1]
    assert rising < still
