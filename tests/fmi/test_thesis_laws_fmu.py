"""The thesis's printed laws (eqs. 3.43, 3.44b and 5.9) through the controller FMU under the master, beside the cores."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from auv_cosim.components.controller import ControllerParameters
from auv_cosim.components.controller.study import HEADING_STEP, simulate
from auv_cosim.orchestrator import load_wiring, run, with_overrides
from tests.support import ROOT, with_fmus

T = 30.0  # s: the heading turn and the reaching phase of both laws


@pytest.mark.parametrize("law, mode, order", [("hosmc_3_44b", "depth", 3), ("smc_5_9_fin", "pitch", 3),
                                              ("hosmc_3_43", "depth", 4), ("sdre_hosmc_3_43", "depth", 3)])
def test_the_printed_laws_run_through_the_fmu_as_on_the_core(built_fmus, tmp_path, law, mode, order):
    wiring = with_fmus(load_wiring(ROOT / "examples" / "controller" / "heading_step.toml"), built_fmus)
    wiring = with_overrides(wiring, settings=[f"controller.heading_law={law}", f"controller.depth_law={law}",
                                              f"controller.depth_mode={mode}", f"controller.sliding_order={order}"],
                            stop=T)
    fmu = pd.read_csv(run(wiring, tmp_path, say=lambda _: None).csv)
    core = simulate(ControllerParameters(heading_law=law, depth_law=law, depth_mode=mode, sliding_order=order),
                    psi_d=HEADING_STEP, T=T)
    for name in ("psi", "theta", "z", "u"):
        assert np.array_equal(fmu[f"plant.{name}"].to_numpy(), core[name].to_numpy()), name
    for command in ("delta_r", "delta_s", "n"):
        assert np.array_equal(fmu[f"controller.{command}"].to_numpy(), core[command].to_numpy()), command
    # at t = 0 every law commands the full rudder: 3.43's and 3.44b's -k_sigma sign(sigma) (no sigma history yet)
    # with u_eq = 0 (k_psi = 0 of the pole placement) or the SDRE's u_eq, which pushes the same way;
    # 5.9's -k_sigma sat(-60 deg / 20 deg) = +20 deg
    assert abs(fmu["controller.delta_r"].iloc[0]) == pytest.approx(math.radians(20.0))
