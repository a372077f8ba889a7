"""The report's extras.md: eq. 4.9, eq. 5.17, eqs. 5.7-5.8 and Definition 4.1 on the docking mission.

Each case of examples/campaigns/guidance_extras.toml is the docking mission with one of these parts
switched on (docs/guidance.md, "Optional parts"), beside the same profile and speed profile without it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from ..controller.table import markdown

# the case-name suffix of each variant: what it switches on
VARIANTS = {
    "base": "none (the profile as shipped)",
    "field": "eq. 4.9: field_heading = true",
    "lqr": "eq. 5.17: waypoint_lqr_weight = 4",
    "speed": "eqs. 5.7-5.8: path_speed_gain = 0.05 1/s",
    "safety": "Definition 4.1: safety_tolerance = 5 m",
    "safety2": "Definition 4.1: safety_tolerance = 2 m",
    "converging": "none, converging speed 1.3 -> 0.5 m/s",
    "converging_speed": "eqs. 5.7-5.8 with the converging speed",
}
HEADER = ["profile", "part switched on", "arrival (s)", "Δx lateral (cm)", "Δz (cm)", "Δψ (deg)", "Δθ (deg)",
          "speed at dock (m/s)", "RMS track (m)", "max track error (m)", "mean abs(u - u_d) (m/s)", "plans",
          "outcome"]


def run_facts(frame: pd.DataFrame) -> dict[str, Any]:
    """From a run's CSV: the largest distance from the path while the guidance followed it, the mean
    speed-tracking error over that time, how many paths it planned (a new plan restarts the waypoint
    index at 1) and how the run ended."""
    following = frame["guidance.phase"].isin((0, 1)) & (frame["guidance.waypoint_index"] > 0)
    track = np.hypot(frame["guidance.cross_track_error"], frame["guidance.vertical_track_error"])[following]
    speed_error = (frame["plant.u"] - frame["guidance.u_d"]).abs()[following]
    index = frame["guidance.waypoint_index"].to_numpy()
    replans = int(np.count_nonzero((index[1:] == 1) & (index[:-1] > 1)))
    last = frame.iloc[-1]
    outcome = (f"failed, plan_status {int(last['guidance.plan_status'])}" if last["guidance.failed"]
               else "arrived" if last["guidance.phase"] == 2 else "stopped")
    return {"max_track": float(track.max()) if len(track) else math.nan,
            "speed_error": float(speed_error.mean()) if len(speed_error) else math.nan,
            "plans": 1 + replans, "outcome": outcome}


def extras_markdown(cases: Sequence[tuple[str, Mapping[str, float], pd.DataFrame]]) -> str:
    """extras.md from (case name ``<profile>_<variant>``, docking errors in cm and deg as the report's
    ``_docking`` gives them, results CSV) of every case."""
    rows = []
    for name, errors, frame in cases:
        profile, variant = name.split("_", 1)
        facts = run_facts(frame)
        rows.append([f"`{profile}`", VARIANTS[variant], errors["time"], errors["lateral"], errors["vertical"],
                     errors["dpsi"], errors["dtheta"], errors["speed"], errors["rms_track"] / 100.0,
                     facts["max_track"], facts["speed_error"], facts["plans"], facts["outcome"]])
    return "\n".join([
        "# Eq. 4.9, eq. 5.17, eqs. 5.7-5.8 and Definition 4.1 on the docking mission\n",
        "examples/docking.toml as it is (its start and obstacles) through the FMUs, under each guidance "
        "profile, with one part of chapters 4-5 switched on at a time (examples/campaigns/guidance_extras.toml; "
        "docs/guidance.md, \"Optional parts\", gives each reading and why these values, which are ours). "
        "Errors where the vehicle crosses the docking plane, as in the report's chapter 5 tables (the plane "
        "through N3 for `tuned`, through the end of its path for `thesis`); RMS and max track error: the "
        "guidance's distance from its path over docking preparation (RMS) and while it follows a path (max); "
        "mean abs(u - u_d): surge speed against the guidance's command while it follows a path; plans: paths "
        "planned in the run (more than 1: Definition 4.1 re-planned from a safe state off the path).\n",
        markdown(HEADER, rows),
    ]) + "\n"
