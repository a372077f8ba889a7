"""Case Study II like for like: the decoupled subsystems, their disturbance, the run-length rule, the tables."""

import math

import numpy as np
import pandas as pd
import pytest

from auv_cosim.components.controller.decoupled import K_SIGMA_RULE, NOISE_PERIOD, rule_parameters, run_length, simulate
from auv_cosim.components.controller.parameters import ControllerParameters
from auv_cosim.components.controller.table import causes_table, like_for_like_table, printed_gains_table


def test_k_sigma_rule_is_the_fin_limit():
    # thesis line 632: K_sigma "corresponding to the maximum value of the controller input"
    assert K_SIGMA_RULE == pytest.approx(math.radians(20.0))
    assert rule_parameters("smc").heading_K_sigma == rule_parameters("smc").depth_K_sigma == K_SIGMA_RULE


@pytest.mark.parametrize("subsystem, output, target, band", [("heading", "psi", math.radians(60.0), math.radians(0.5)),
                                                              ("depth", "z", 10.0, 0.1)])
def test_the_decoupled_smc_settles_on_the_step_without_disturbance(subsystem, output, target, band):
    frame = simulate(subsystem, rule_parameters("smc"), 150.0, noise="none")
    assert abs(frame[output].iloc[-1] - target) < band
    fin = frame["delta_r" if subsystem == "heading" else "delta_s"]
    assert fin.abs().max() <= K_SIGMA_RULE + 1e-12      # the controller's fin limit, 20 deg


def test_the_disturbance_acts_on_each_state_of_the_channel_with_the_printed_mean():
    # psi_dot = r + d_psi and r_dot = d_r (+ terms in v, r of order 1e-5 here), d ~ 0.01 U[0, 1) held over the
    # first 0.1 s: psi(0.1) / 0.1 = d_psi + 0.05 d_r, mean 0.005 + 0.00025 (the mean of 0.01 rand(1) is 0.005)
    samples = []
    for seed in range(200):
        frame = simulate("heading", ControllerParameters(rudder_limit=1e-12), NOISE_PERIOD, seed=seed)
        samples.append(frame["psi"].iloc[-1] / NOISE_PERIOD)
    assert np.mean(samples) == pytest.approx(0.00525, abs=6e-4)     # 3 standard errors of 200 samples
    assert 0.0 <= min(samples) and max(samples) < 0.0106
    centred = [simulate("heading", ControllerParameters(rudder_limit=1e-12), NOISE_PERIOD, seed=seed,
                        noise="centred")["psi"].iloc[-1] / NOISE_PERIOD for seed in range(200)]
    assert np.mean(centred) == pytest.approx(0.0, abs=6e-4)
    assert min(centred) < 0.0 < max(centred)


def test_the_depth_channel_has_four_disturbed_states():
    frame = simulate("depth", ControllerParameters(stern_limit=1e-12), NOISE_PERIOD, seed=3)
    last = frame.iloc[-1]
    assert all(last[state] > 0.0 for state in ("w", "q", "theta", "z"))   # each state pushed by its own sample


def test_the_run_length_rule_on_a_hand_made_response():
    # psi = 0 at t = 0, then 60 deg: the running RMS after k + 1 samples is 60 sqrt(k / (k + 1)), >= 55.9469
    # first at k = 7 (56.12; k = 6 gives 55.55), t = 0.35 s
    t = np.arange(0, 20) * 0.05
    frame = pd.DataFrame({"time": t, "psi": np.where(t > 0, math.radians(60.0), 0.0)})
    assert run_length(frame, "heading", 55.9469) == pytest.approx(7 * 0.05)
    assert math.isnan(run_length(frame, "heading", 60.5))


def test_decoupled_and_full_plant_agree_for_smc():
    # the coupling to the other channels is weak: the decoupled rudder RMS is the 6-DOF one within 5 % (3.6 %
    # measured), the heading within 1.5 deg at every sample (1.0 deg measured, during the turn)
    decoupled = simulate("heading", rule_parameters("smc"), 60.0, noise="none")
    from auv_cosim.components.controller.study import HEADING_STEP, simulate as simulate_6dof
    full = simulate_6dof(rule_parameters("smc"), psi_d=HEADING_STEP, T=60.0)
    rms = [float(np.sqrt(np.mean(f["delta_r"] ** 2))) for f in (decoupled, full)]
    assert rms[0] == pytest.approx(rms[1], rel=0.05)
    assert decoupled["psi"].to_numpy() == pytest.approx(full["psi"].to_numpy(), abs=math.radians(1.5))


def test_linear_and_sdc_subsystems_agree_near_trim():
    small = ControllerParameters(rudder_limit=math.radians(1.0))
    sdc = simulate("heading", small, 20.0, noise="none")
    linear = simulate("heading", small, 20.0, noise="none", plant="linear")
    assert sdc["r"].to_numpy() == pytest.approx(linear["r"].to_numpy(), abs=2e-4)


@pytest.mark.parametrize("keyword, value, message", [
    ("subsystem", "roll", "subsystem = 'roll' is invalid; valid choices: heading, depth"),
    ("plant", "cfd", "plant = 'cfd' is invalid; valid choices: sdc, linear"),
    ("noise", "gauss", "noise = 'gauss' is invalid; valid choices: rand, centred, none")])
def test_bad_names_are_refused(keyword, value, message):
    arguments = {"subsystem": "heading", "parameters": ControllerParameters(), "T": 1.0, keyword: value}
    with pytest.raises(ValueError, match=message):
        simulate(**arguments)


def test_tables_put_the_thesis_beside_ours():
    results = pd.DataFrame([{"subsystem": "heading", "law": law, "T": 80.0, "rms_output": 1.0, "rms_actuator": 2.0,
                             "rms_output_short": 3.0, "rms_actuator_short": 4.0}
                            for law in ("smc", "sdre_hosmc_3_44b", "hosmc_3_43")])
    lines = like_for_like_table(results).splitlines()[2:]
    assert "55.9469" in lines[0] and "2.6042" in lines[0]
    assert "55.5446" in lines[1] and "1.4066" in lines[1]       # 3.44b with the SDRE stands beside SDRE-HOSMC
    assert "| - |" in lines[2]                                   # the thesis prints no third-order run
    changes = pd.DataFrame([{"variant": "like for like", "cause": "", "heading_T": 80.0, "heading_output": 1.0,
                             "heading_actuator": 2.0, "depth_T": 200.0, "depth_output": 3.0, "depth_actuator": 4.0}])
    first = causes_table(changes).splitlines()[2]
    assert "55.9469" in first and "3.6851" in first


def test_the_printed_heading_gains_are_unstable_on_our_model():
    # k = [-1.1485, 6.43e4, 0] on (3.33) at 1.3 m/s: A - B k^T has an eigenvalue near +5e3 1/s, not the
    # printed poles [-0.6, -0.34, 0]: the thesis's runs cannot have used these gains on this model's scaling
    heading = printed_gains_table().splitlines()[2]
    assert "4988" in heading
