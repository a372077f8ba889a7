"""Markdown tables of docking results beside the thesis's Tables 5.3 and 5.4, column for column.

The thesis's Delta x changes sign with Delta psi in its mirrored pairs of
starts and its Delta y is positive in all 18 rows: Delta x is the lateral
error and Delta y the along-track one. Ours (components/mission/arrival.py):
lateral, vertical and the angles where the vehicle crosses the docking plane,
along-track how far past the dock the run stopped.

Each table takes, per test, a mapping of our errors in cm and deg, named as the
docking metric's columns without their ``docking.`` prefix (``lateral``,
``along``, ``at100.dpsi``, ``rms_track``, ...; NaN: not measured).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from ..controller.table import markdown
from .arrival import UPSTREAM_PLANES
from .thesis_results import TABLE_5_3, TABLE_5_3_MEAN, TABLE_5_4, TABLE_5_4_MEAN

THESIS = {"constant": (TABLE_5_3, TABLE_5_3_MEAN), "converging": (TABLE_5_4, TABLE_5_4_MEAN)}
SPEEDS = {"constant": "constant 1.3 m/s", "converging": "1.3 -> 0.5 m/s"}
TABLE_NUMBERS = {"constant": "5.3", "converging": "5.4"}

Errors = Mapping[str, float]

# ours, in the thesis's column order: Delta x lateral, Delta y along-track, Delta z, Delta psi, Delta theta
DOCK_KEYS = ("lateral", "along", "vertical", "dpsi", "dtheta")
DOCK_HEADER = ["Δx lateral (cm)", "Δy along (cm)", "Δz (cm)", "Δψ (deg)", "Δθ (deg)"]
UPSTREAM_KEYS = ("lateral", "vertical", "dpsi", "dtheta")


def _values(errors: Errors, keys: Sequence[str]) -> list[float | None]:
    values = [errors[k] for k in keys]
    return [None if math.isnan(v) else v for v in values]


def max_abs(rows: Sequence[Errors], key: str) -> float:
    """The largest |value| of ``key`` over the rows that measured it; NaN if none did (a table's "-")."""
    values = [abs(r[key]) for r in rows if not math.isnan(r[key])]
    return max(values) if values else math.nan


def _mean(rows: Sequence[Errors], key: str) -> float | None:
    values = [r[key] for r in rows if not math.isnan(r[key])]
    return sum(values) / len(values) if values else None


def docking_table(tests: Sequence[Errors], speed: str) -> str:
    """Per test: our Delta x (lateral), Delta y (along-track), Delta z (cm), Delta psi, Delta theta (deg)
    beside the thesis's, then the means and the maxima of the absolute values."""
    thesis, thesis_mean = THESIS[speed]
    header = ["test", *DOCK_HEADER, *(f"thesis {h.split(' ')[0]}" for h in DOCK_HEADER)]
    rows = [[i + 1, *_values(e, DOCK_KEYS), *thesis[i]] for i, e in enumerate(tests)]
    rows.append(["mean", *(_mean(tests, k) for k in DOCK_KEYS), *thesis_mean])
    rows.append(["max abs", *(max_abs(tests, k) for k in DOCK_KEYS),
                 *(max(abs(t[k]) for t in thesis) for k in range(5))])
    return markdown(header, rows)


def upstream_table(tests: Sequence[Errors]) -> str:
    """Per test: the lateral and vertical offsets from the dock's axis (cm) and the heading and pitch
    errors (deg) at each upstream plane, farthest first, and the RMS track error (cm)."""
    planes = sorted(UPSTREAM_PLANES, reverse=True)
    header = ["test", *(f"{h} at {d:g} m" for d in planes for h in ("lateral (cm)", "vertical (cm)", "Δψ (deg)",
                                                                     "Δθ (deg)")), "RMS track (cm)"]
    keys = [f"at{d:g}.{k}" for d in planes for k in UPSTREAM_KEYS] + ["rms_track"]
    rows = [[i + 1, *_values(e, keys)] for i, e in enumerate(tests)]
    rows.append(["max abs", *(max_abs(tests, k) for k in keys)])
    return markdown(header, rows)


def maxima_table(results: Mapping[tuple[str, str], Sequence[Errors]]) -> str:
    """Per speed profile, the thesis's maxima over its 9 tests, then ours per source (the keys of
    ``results`` are (our source as a Markdown label, e.g. "`thesis`", speed profile)): at the dock, at
    the upstream planes, and the largest RMS track error."""
    planes = sorted(UPSTREAM_PLANES, reverse=True)
    upstream = [f"at{d:g}.{k}" for d in planes for k in ("lateral", "dpsi")]
    header = ["speed", "source", *DOCK_HEADER,
              *(f"{h} at {d:g} m" for d in planes for h in ("lateral (cm)", "Δψ (deg)")), "RMS track (cm)"]
    rows = []
    for speed, label in SPEEDS.items():
        thesis = THESIS[speed][0]
        rows.append([label, f"thesis, Table {TABLE_NUMBERS[speed]}",
                     *(max(abs(t[k]) for t in thesis) for k in range(5)), *[None] * (len(upstream) + 1)])
        for (source, of_speed), tests in results.items():
            if of_speed == speed:
                rows.append([label, f"ours, {source}",
                             *(max_abs(tests, k) for k in (*DOCK_KEYS, *upstream, "rms_track"))])
    return markdown(header, rows)
