"""Markdown tables of the studies, our numbers beside the thesis's.

Inputs are plain DataFrames: a metrics table with columns subsystem, law,
noise, percent, switching and the keys of ``metrics.response_metrics`` (what
``study.metrics_table`` returns; the orchestrator's runs give the same columns
through ``response_metrics``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from ..plant.coefficients import NPS_AUV_II, Coefficients
from ..plant.linear import depth_model
from .design import sliding_surface
from .parameters import ControllerParameters
from .subsystems import DEPTH, HEADING, PITCH
from .thesis_results import CASE_II_NOISE, COEFFICIENT_PERCENTS, COEFFICIENT_STUDY, DEPTH_GAINS, HEADING_GAINS

UNITS = {"heading": ("heading", "deg", "rudder"), "depth": ("depth", "m", "stern plane")}
LAW_NAMES = {"smc": "SMC", "hosmc": "HOSMC", "sdre": "SDRE", "sdre_hosmc": "SDRE-HOSMC",
             "hosmc_3_44b": "HOSMC (3.44b)", "sdre_hosmc_3_44b": "SDRE-HOSMC (3.44b)", "hosmc_3_43": "HOSMC (3.43)",
             "sdre_hosmc_3_43": "SDRE-HOSMC (3.43)", "smc_5_9": "SMC (5.9)", "smc_5_9_fin": "eq. 5.9 as fins"}

# the switching each law uses whatever the `switching` parameter says (loop.py): only SMC reads it
FIXED_SWITCHING = {"hosmc": "super-twisting", "sdre_hosmc": "super-twisting", "sdre": "none",
                   "hosmc_3_44b": "sign (3.44b)", "sdre_hosmc_3_44b": "sign (3.44b)", "hosmc_3_43": "sign (3.43)",
                   "sdre_hosmc_3_43": "sign (3.43)", "smc_5_9_fin": "sat (5.9)"}

# our law -> the thesis's law whose published numbers it stands beside: 3.44b is the thesis's HOSMC as printed
THESIS_COUNTERPART = {"hosmc_3_44b": "hosmc", "sdre_hosmc_3_44b": "sdre_hosmc"}


def markdown(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """A GitHub-flavoured Markdown table; floats with 4 significant decimals, NaN and None as "-"."""
    def cell(value: object) -> str:
        if value is None or (isinstance(value, float) and math.isnan(value)):
            return "-"
        if isinstance(value, float):
            return f"{value:.4f}" if abs(value) < 1e4 else f"{value:.4g}"
        return str(value)
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def case_table(metrics: pd.DataFrame, subsystem: str) -> str:
    """Case Studies I/II for one subsystem: per law and disturbance, RMS (ours | thesis), fin travel, chattering."""
    name, unit, fin = UNITS[subsystem]
    header = ["law", "switching", "disturbance", f"RMS {name} ({unit})", "thesis", f"RMS {fin} (deg)", "thesis",
              "total variation (deg)", "sign changes (1/s)", "overshoot (%)", "settling (s)"]
    rows = []
    selected = metrics[(metrics["subsystem"] == subsystem) & (metrics["percent"] == 0.0)]
    for _, m in selected.iterrows():
        law = THESIS_COUNTERPART.get(m["law"], m["law"])
        thesis = CASE_II_NOISE[subsystem].get(law) if m["noise"] and m["switching"] == "tanh" else None
        rows.append([LAW_NAMES[m["law"]], FIXED_SWITCHING.get(m["law"], m["switching"]), "yes" if m["noise"] else "no",
                     m["rms_output"], thesis[0] if thesis else None, m["rms_actuator"], thesis[1] if thesis else None,
                     m["total_variation"], m["sign_change_rate"], m["overshoot"], m["settling_time"]])
    return markdown(header, rows)


def coefficient_table(metrics: pd.DataFrame, subsystem: str) -> str:
    """Figures 3.15/3.16: per law and coefficient change, RMS output and fin (ours | thesis)."""
    name, unit, fin = UNITS[subsystem]
    header = ["law", "change (%)", f"RMS {name} ({unit})", "thesis", f"RMS {fin} (deg)", "thesis"]
    rows = []
    selected = metrics[(metrics["subsystem"] == subsystem) & metrics["noise"] & (metrics["switching"] == "tanh")]
    for law in COEFFICIENT_STUDY[subsystem]:
        thesis_out, thesis_fin = COEFFICIENT_STUDY[subsystem][law]
        for i, pct in enumerate(COEFFICIENT_PERCENTS):
            m = selected[(selected["law"] == law) & (selected["percent"] == pct)]
            ours = (float(m["rms_output"].iloc[0]), float(m["rms_actuator"].iloc[0])) if len(m) else (None, None)
            rows.append([LAW_NAMES[law], pct, ours[0], thesis_out[i], ours[1], thesis_fin[i]])
    return markdown(header, rows)


def gains_table(u0: float = 1.3, coefficients: Coefficients = NPS_AUV_II) -> str:
    """Our pole-placement gains k and surfaces h beside the thesis's printed gains (Case Study I)."""
    p = ControllerParameters()
    A, B = depth_model(u0, coefficients)
    designs = [
        ("heading (v, r, psi)", HEADING.linear(u0, coefficients), HEADING_GAINS[1], HEADING_GAINS[0]),
        ("depth (q, theta, z), w neglected", (A[1:, 1:], B[1:]), DEPTH_GAINS[1], DEPTH_GAINS[0]),
        ("depth (w, q, theta, z), default", DEPTH.linear(u0, coefficients), p.depth_poles, None),
        ("pitch (q, theta), default", PITCH.linear(u0, coefficients), p.pitch_poles, None),
    ]
    rows = []
    for label, (A_sub, B_sub), poles, thesis in designs:
        d = sliding_surface(A_sub, B_sub, tuple(poles))
        rows.append([label, _vector(poles), _vector(d.k), _vector(thesis) if thesis else "-", _vector(d.h), d.hB])
    return markdown(["model", "poles", "k (ours)", "k (thesis)", "h (ours)", "h^T B"], rows)


def like_for_like_table(results: pd.DataFrame) -> str:
    """Case Study II under the stated rules (decoupled.like_for_like): per subsystem and law, RMS over the
    rule's run length T beside the thesis's (figures 3.12/3.14), and over 100 s."""
    header = ["step", "law", "T (s)", "RMS output", "thesis", "RMS fin (deg)", "thesis", "RMS output, 100 s",
              "RMS fin, 100 s (deg)"]
    rows = []
    for _, m in results.iterrows():
        thesis = CASE_II_NOISE[m["subsystem"]].get(THESIS_COUNTERPART.get(m["law"], m["law"]))
        name, unit, _ = UNITS[m["subsystem"]]
        rows.append([f"{name} ({unit})", LAW_NAMES[m["law"]], m["T"], m["rms_output"], thesis[0] if thesis else None,
                     m["rms_actuator"], thesis[1] if thesis else None, m["rms_output_short"],
                     m["rms_actuator_short"]])
    return markdown(header, rows)


def causes_table(results: pd.DataFrame) -> str:
    """SMC under one change at a time from the like-for-like set-up (decoupled.causes), the thesis's first."""
    header = ["variant", "cause tested", "T heading (s)", "RMS heading (deg)", "RMS rudder (deg)", "T depth (s)",
              "RMS depth (m)", "RMS stern plane (deg)"]
    heading, depth = CASE_II_NOISE["heading"]["smc"], CASE_II_NOISE["depth"]["smc"]
    rows: list[list[object]] = [["thesis (figures 3.12, 3.14)", "-", None, heading[0], heading[1], None, depth[0],
                                 depth[1]]]
    rows += [[m["variant"], m["cause"] or "-", m["heading_T"], m["heading_output"], m["heading_actuator"],
              m["depth_T"], m["depth_output"], m["depth_actuator"]] for _, m in results.iterrows()]
    return markdown(header, rows)


def printed_gains_table(u0: float = 1.3, coefficients: Coefficients = NPS_AUV_II) -> str:
    """Closed-loop eigenvalues A - B k^T of the thesis's printed gains on our linear models, beside the poles
    it says they place (captions of figures 3.6-3.9): whether its runs can have used this model's scaling."""
    from ..plant.linear import heading_model

    A, B = depth_model(u0, coefficients)
    models = [("heading (v, r, psi)", heading_model(u0, coefficients), HEADING_GAINS),
              ("depth (q, theta, z)", (A[1:, 1:], B[1:]), DEPTH_GAINS)]
    rows = []
    for label, (A_sub, B_sub), (gains, poles) in models:
        closed = np.linalg.eigvals(A_sub - np.outer(B_sub, gains))
        rows.append([label, _vector(gains), _vector(poles), _vector(sorted(closed.real))])
    return markdown(["model", "k (thesis)", "poles (thesis)", "eigenvalues of A - B k^T on ours (real parts)"], rows)


def cost_table(costs: Mapping[str, float]) -> str:
    """Per-step cost of the controller (outputs + advance, both fin loops on the law), microseconds."""
    return markdown(["law", "per step (us)"], [[LAW_NAMES[law], f"{us:.0f}"] for law, us in costs.items()])


def _vector(values: Sequence[float]) -> str:
    # round-off from the zero pole (e.g. k_psi ~ 1e-16) printed as the exact 0 it stands for
    scale = max(abs(v) for v in values)
    return "[" + ", ".join(f"{v if abs(v) > 1e-12 * scale else 0.0:.4g}" for v in values) + "]"
