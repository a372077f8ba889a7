"""Case Study II like for like: the decoupled heading and depth subsystems of thesis chapter 3.

The thesis runs its Case Studies on "the simulation of subsystems" (section 3.4)
with the disturbance "0.01*rand(1) ... in each state of the channel", and
defines its SDRE "according to the nonlinear model (3.61), (3.66)" (section
3.7). This module closes the controller core around that model alone:

* plant ``"sdc"``: heading x = (v, r, psi) of (3.61), depth x = (w, q, theta, z)
  of (3.66), x_dot = A(x) x + B(x) delta + d, in the SDC forms of sdc.py (the
  printed equations corrected against the plant's, docs/controller.md), at the
  constant surge speed u0 = 1.3 m/s that section 3.3 assumes, the other
  channel at rest; plant ``"linear"``: the linearised (3.33) or (3.34);
* d: 0.01 * rand(1) on each state derivative of the channel (3 or 4 states), a
  fresh uniform [0, 1) sample per state every 0.1 s, as the 6-DOF plant's
  disturbance (components/plant/simulator.py) but on the channel only
  (``noise`` "rand"); "centred" subtracts the mean 0.005, "none" drops it;
* the fin is ideal and saturated at the controller's limit; one RK4 step per
  0.05 s communication step, the command and the disturbance sample held.

The rules of the like-for-like set-up (docs/controller.md, "Case Study II like
for like") are ``K_SIGMA_RULE`` and ``run_length``.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable

import numpy as np
import pandas as pd

from ..plant.coefficients import NPS_AUV_II
from .controller import AuvController
from .parameters import ControllerInputs, ControllerParameters
from .subsystems import DEPTH, HEADING
from .study import DEPTH_STEP, HEADING_STEP, NOISE, STEP, U0

PLANTS = ("sdc", "linear")
# the disturbance: as printed, 0.01 rand(1) (mean 0.005); the same centred on 0 (a reading of ours, to isolate
# the bias); none
DISTURBANCES = ("rand", "centred", "none")
NOISE_PERIOD = 0.1                      # s, zero-order hold of each disturbance sample, as the 6-DOF plant's
# Thesis line 632: "K_sigma is a constant, corresponding to the maximum value of the controller input": the fin limit
K_SIGMA_RULE = ControllerParameters().rudder_limit
LONGEST = 2000.0                        # s, how far run_length looks for the thesis's RMS

Vector = list[float]


def _derivative(subsystem: str, plant: str) -> Callable[[Vector, float], Vector]:
    """x_dot = f(x, delta) of the channel, disturbance excluded."""
    if plant == "linear":
        A, B = (HEADING if subsystem == "heading" else DEPTH).linear(U0, NPS_AUV_II)
        rows, column = A.tolist(), B.ravel().tolist()
        return lambda x, delta: [sum(a * xi for a, xi in zip(row, x)) + b * delta for row, b in zip(rows, column)]
    sdc = (HEADING if subsystem == "heading" else DEPTH).sdc(NPS_AUV_II)
    if subsystem == "heading":
        def inputs(x: Vector) -> ControllerInputs:
            return ControllerInputs(u=U0, v=x[0], r=x[1], psi=x[2])
    else:
        def inputs(x: Vector) -> ControllerInputs:
            return ControllerInputs(u=U0, w=x[0], q=x[1], theta=x[2], z=x[3])

    def f(x: Vector, delta: float) -> Vector:
        A, B = sdc.rows(inputs(x))
        return [sum(a * xi for a, xi in zip(row, x)) + b * delta for row, b in zip(A, B)]
    return f


def simulate(subsystem: str, parameters: ControllerParameters, T: float, noise: str = "rand", seed: int = 0,
             plant: str = "sdc", h: float = STEP) -> pd.DataFrame:
    """A 60 deg heading or 10 m depth step on the decoupled channel; one row per t_k = k h, k = 0..T/h,
    columns time, the channel's states, the reference and the fin (delta_r or delta_s), as study.simulate."""
    if subsystem not in ("heading", "depth"):
        raise ValueError(f"subsystem = {subsystem!r} is invalid; valid choices: heading, depth")
    if plant not in PLANTS:
        raise ValueError(f"plant = {plant!r} is invalid; valid choices: {', '.join(PLANTS)}")
    if noise not in DISTURBANCES:
        raise ValueError(f"noise = {noise!r} is invalid; valid choices: {', '.join(DISTURBANCES)}")
    offset = 0.5 if noise == "centred" else 0.0
    f = _derivative(subsystem, plant)
    heading = subsystem == "heading"
    states = HEADING.states if heading else DEPTH.states
    fin = "delta_r" if heading else "delta_s"
    controller = AuvController(parameters)
    rng = random.Random(seed)
    x = [0.0] * len(states)
    d = [0.0] * len(states)
    sample = -1
    steps = round(T / h)
    rows = []
    for k in range(steps + 1):
        t = k * h
        named = dict(zip(states, x))
        inputs = ControllerInputs(u=U0, u_d=U0, psi_d=HEADING_STEP if heading else 0.0,
                                  z_d=0.0 if heading else DEPTH_STEP, **named)
        delta = controller.outputs(inputs)[0 if heading else 1]
        rows.append((t, *x, delta))
        if k == steps:
            break
        controller.advance(t, h, inputs)
        if noise != "none":
            period = math.floor((t + 0.5 * h) / NOISE_PERIOD + 1e-9)
            while sample < period:
                d = [NOISE * (rng.random() - offset) for _ in states]
                sample += 1
        x = _rk4(f, x, delta, d, h)
        if not math.isfinite(sum(x)):
            raise FloatingPointError(f"decoupled {subsystem} plant diverged at t = {t + h:g} s: {x!r}")
    frame = pd.DataFrame(rows, columns=["time", *states, fin])
    frame["psi_d" if heading else "z_d"] = HEADING_STEP if heading else DEPTH_STEP
    return frame


def _rk4(f: Callable[[Vector, float], Vector], x: Vector, delta: float, d: Vector, h: float) -> Vector:
    def g(y: Vector) -> Vector:
        return [a + b for a, b in zip(f(y, delta), d)]
    k1 = g(x)
    k2 = g([xi + 0.5 * h * ki for xi, ki in zip(x, k1)])
    k3 = g([xi + 0.5 * h * ki for xi, ki in zip(x, k2)])
    k4 = g([xi + h * ki for xi, ki in zip(x, k3)])
    return [xi + h / 6.0 * (a + 2.0 * (b + c) + e) for xi, a, b, c, e in zip(x, k1, k2, k3, k4)]


def output_of(frame: pd.DataFrame, subsystem: str) -> pd.Series:
    """The output whose RMS the thesis prints: heading in deg, or depth in m."""
    return np.degrees(frame["psi"]) if subsystem == "heading" else frame["z"]


def run_length(frame: pd.DataFrame, subsystem: str, target: float) -> float:
    """The rule: the first t_k at which the output's RMS over [0, t_k] reaches the thesis's ``target``
    (NaN if it never does within the frame). Applied to our SMC under the disturbance, it fits one
    number per subsystem, the thesis's SMC output RMS; every other number is then a prediction."""
    y = output_of(frame, subsystem).to_numpy()
    running = np.sqrt(np.cumsum(y * y) / np.arange(1, len(y) + 1))
    reached = np.nonzero(running >= target)[0]
    return float(frame["time"].iloc[reached[0]]) if len(reached) else math.nan


# every law of Case Study II: the thesis's three (ours and as printed), SDRE, and eq. 3.43 of order 3
LAWS_II = ("smc", "hosmc", "sdre", "sdre_hosmc", "hosmc_3_44b", "sdre_hosmc_3_44b", "hosmc_3_43", "sdre_hosmc_3_43")
SHORT = 100.0                            # s, the run length of our 6-DOF Case Study II, for comparison


def rule_parameters(law: str, K_sigma: float = K_SIGMA_RULE) -> ControllerParameters:
    """Both fin loops on ``law`` with the K_sigma rule; everything else our defaults (eq. 3.43: n = 3)."""
    return ControllerParameters(heading_law=law, depth_law=law, heading_K_sigma=K_sigma, depth_K_sigma=K_sigma)


def six_dof(subsystem: str, parameters: ControllerParameters, T: float, seed: int = 0) -> pd.DataFrame:
    """The same step on the full 6-DOF plant core, its disturbance on all 12 state derivatives (study.py)."""
    from ..plant.simulator import PlantParameters
    from .study import simulate as simulate_6dof

    plant = PlantParameters(noise_amplitude=NOISE, noise_seed=seed)
    if subsystem == "heading":
        return simulate_6dof(parameters, psi_d=HEADING_STEP, plant=plant, T=T)
    return simulate_6dof(parameters, z_d=DEPTH_STEP, plant=plant, T=T)


def _rms_over(frame: pd.DataFrame, T: float, subsystem: str) -> tuple[float, float]:
    """RMS of the output (deg or m) and of the fin (deg) over [0, T]."""
    window = frame[frame["time"] <= T + 1e-9]
    y = output_of(window, subsystem).to_numpy()
    fin = window["delta_r" if subsystem == "heading" else "delta_s"].to_numpy()
    return float(np.sqrt(np.mean(y * y))), math.degrees(float(np.sqrt(np.mean(fin * fin))))


def like_for_like(plant: str = "sdc", seed: int = 0) -> pd.DataFrame:
    """Every law on both steps with the stated rules: per subsystem the run length T that the rule fits
    on SMC, then RMS output and fin over T and over SHORT s. ``plant`` "6dof" runs the full plant instead."""
    from .thesis_results import CASE_II_NOISE

    run: Callable[..., pd.DataFrame] = (six_dof if plant == "6dof"
                                         else lambda sub, p, T, **kw: simulate(sub, p, T, plant=plant, **kw))
    rows = []
    for subsystem in ("heading", "depth"):
        T = run_length(run(subsystem, rule_parameters("smc"), LONGEST, seed=seed), subsystem,
                       CASE_II_NOISE[subsystem]["smc"][0])
        for law in LAWS_II:
            frame = run(subsystem, rule_parameters(law), max(T, SHORT) if math.isfinite(T) else SHORT, seed=seed)
            (out, fin), (out_short, fin_short) = _rms_over(frame, T, subsystem), _rms_over(frame, SHORT, subsystem)
            rows.append({"subsystem": subsystem, "law": law, "T": T, "rms_output": out, "rms_actuator": fin,
                         "rms_output_short": out_short, "rms_actuator_short": fin_short})
    return pd.DataFrame(rows)


# one change at a time from the like-for-like SMC run: (label, cause, keyword changes)
VARIANTS: tuple[tuple[str, str, dict[str, object]], ...] = (
    ("like for like", "", {}),
    (f"run length {SHORT:g} s", "run length", {"T": SHORT}),
    ("K_sigma = 0.7 rad (ours in 6-DOF)", "K_sigma", {"K_sigma": 0.7}),
    ("no disturbance", "disturbance", {"noise": "none"}),
    ("disturbance centred, 0.01 (rand(1) - 0.5)", "disturbance", {"noise": "centred"}),
    ("disturbance centred, T by the rule", "disturbance and run length", {"noise": "centred", "T": "rule"}),
    ("linear subsystems (3.33)/(3.34)", "plant", {"plant": "linear"}),
    ("full 6-DOF, disturbance on all 12 states", "plant and disturbance", {"plant": "6dof"}),
)


def causes(lengths: dict[str, float], seed: int = 0) -> pd.DataFrame:
    """SMC, both steps, under each VARIANT (one change from the like-for-like set-up, run length fixed
    at ``lengths``, the rule's T per subsystem, unless the variant changes it; "rule" fits it again)."""
    from .thesis_results import CASE_II_NOISE

    rows = []
    for label, cause, change in VARIANTS:
        row: dict[str, object] = {"variant": label, "cause": cause}
        for subsystem in ("heading", "depth"):
            p = rule_parameters("smc", float(change.get("K_sigma", K_SIGMA_RULE)))  # type: ignore[arg-type]
            noise = str(change.get("noise", "rand"))
            plant = str(change.get("plant", "sdc"))
            T = change.get("T", lengths[subsystem])
            if plant == "6dof":
                frame = six_dof(subsystem, p, float(T), seed=seed)  # type: ignore[arg-type]
            elif T == "rule":
                frame = simulate(subsystem, p, LONGEST, noise=noise, seed=seed, plant=plant)
                T = run_length(frame, subsystem, CASE_II_NOISE[subsystem]["smc"][0])
            else:
                frame = simulate(subsystem, p, float(T), noise=noise, seed=seed, plant=plant)  # type: ignore[arg-type]
            row[f"{subsystem}_T"] = T
            row[f"{subsystem}_output"], row[f"{subsystem}_actuator"] = _rms_over(frame, T, subsystem)
        rows.append(row)
    return pd.DataFrame(rows)
