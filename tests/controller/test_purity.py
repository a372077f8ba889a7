"""FMI call pattern: outputs() is pure, advance() alone changes the state, and all state is per instance."""

import math

import pytest

from auv_cosim.components.controller import LAWS, AuvController, ControllerInputs, ControllerParameters

INPUTS = [ControllerInputs(u=1.3 - 0.01 * k, v=0.02, w=0.01, q=0.005 * k, r=0.01, theta=-0.02 * k,
                           psi=0.1 * k, z=0.3 * k, psi_d=1.0, z_d=10.0, u_d=1.3) for k in range(8)]


def same(a, b):
    return all(x == y or (math.isnan(x) and math.isnan(y)) for x, y in zip(a, b))


@pytest.mark.parametrize("law, mode", [(law, mode) for law in LAWS for mode in ("depth", "pitch")
                                       if not (law.startswith("smc_5_9") and mode == "depth")])
def test_outputs_is_pure(law, mode):
    controller = AuvController(ControllerParameters(heading_law=law, depth_law=law, depth_mode=mode))
    for k, x in enumerate(INPUTS):
        before = controller.state()
        first = controller.outputs(x)
        second = controller.outputs(x)
        controller.outputs(INPUTS[0])          # another input in between changes nothing either
        third = controller.outputs(x)
        assert first == second == third
        assert same(controller.state(), before)
        controller.advance(0.05 * k, 0.05, x)


def test_advance_changes_the_state_of_the_integrating_laws():
    controller = AuvController(ControllerParameters(heading_law="hosmc", depth_law="hosmc"))
    before = controller.state()
    controller.advance(0.0, 0.05, INPUTS[3])
    assert not same(controller.state(), before)


def test_instances_share_nothing():
    p = ControllerParameters(heading_law="sdre_hosmc", depth_law="hosmc")
    alone = AuvController(p)
    expected = []
    for k, x in enumerate(INPUTS):
        expected.append(alone.outputs(x))
        alone.advance(0.05 * k, 0.05, x)
    first, second = AuvController(p), AuvController(p)
    for k, x in enumerate(INPUTS):
        assert first.outputs(x) == expected[k]
        first.advance(0.05 * k, 0.05, x)
        second.outputs(INPUTS[-1 - k])        # the other instance sees other inputs in between
        second.advance(0.05 * k, 0.05, INPUTS[-1 - k])
