"""The report's profiles.md: the guidance profiles `tuned` and `thesis` through the FMUs, and why the
thesis path misses from off the axis (docs/guidance.md, "Profiles").

Inputs are campaign cases as (name, settings, errors), errors being the docking metric in cm and deg
(components/app/report.py's ``_docking``), from examples/campaigns/docking_matrix.toml and
examples/campaigns/thesis_path.toml. The corner of a planned path comes from the guidance core.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np

from ..controller.table import markdown
from ..gnc import ssa
from ..guidance.docking import plan_docking_path
from ..guidance.params import GuidanceParams
from ..guidance.polyline import arc_lengths
from ..guidance.status import PlanStatus
from .tables import max_abs

Case = tuple[str, Mapping[str, Any], Mapping[str, float]]

# thesis_path.toml's variants of the thesis profile, by case-name prefix
VARIANTS = {
    "base": "as shipped: Delta_s 50 m, planning step 1 m, nodes (-250, -+80)",
    "ds400": "Delta_s 400 m",
    "step025": "planning step 0.25 m",
    "wide": "nodes (-250, -+250), Delta_s 400 m, starts 660 m out",
    "d450": "the thesis's geometry with D = 450 m: nodes (-225, -+389.7), Delta_s 200 m, starts 810 m out",
}
# thesis_path.toml's single differences changed back by a parameter (docs/guidance.md's rows 3 and 7)
DIFFERENCES = {
    "turn2": "3: `tuned`, smoothing off (`turn_radius` 2 m)",
    "ilos041": "7: `thesis`, `integral_gain` 0.41",
    "ilos0": "7: `tuned`, `integral_gain` 0",
}
SPEED_NAMES = {"constant": "1.3 m/s", "converging": "1.3 -> 0.5 m/s"}
# a heading change is measured over this much path: two 5 m waypoint legs
CORNER_SPAN = 10.0


def corner(waypoints: np.ndarray, span: float = CORNER_SPAN) -> tuple[float, float]:
    """The largest horizontal heading change (deg) between two legs of the path whose starts are at
    most ``span`` m apart, and how far before the path's end (m) its sharpest waypoint lies."""
    points = np.asarray(waypoints, dtype=float)
    legs = np.diff(points, axis=0)
    psi = np.arctan2(legs[:, 1], legs[:, 0])
    s = arc_lengths(points)
    turns = [abs(ssa(float(d))) for d in np.diff(psi)]  # at the interior waypoints 1 .. n-2
    best, where = 0.0, s[-1]
    for i in range(len(legs) - 1):
        j = i + 1
        while j + 1 < len(legs) and s[j + 1] - s[i] <= span:
            j += 1
        turn = abs(ssa(float(psi[j] - psi[i])))
        if turn > best:
            best, where = turn, float(s[i + 1 + int(np.argmax(turns[i:j]))])
    return math.degrees(best), float(s[-1] - where)


def planned_corner(params: GuidanceParams, start: Sequence[float]) -> tuple[float, float]:
    """``corner`` of the path the guidance plans from ``start``; NaN if it plans none."""
    plan = plan_docking_path(start, params)
    return corner(plan.waypoints) if plan.status is PlanStatus.OK else (math.nan, math.nan)


def _maxima(errors: Sequence[Mapping[str, float]], keys: Iterable[str]) -> list[float]:
    return [max_abs(errors, k) for k in keys]


_COLUMNS = ("time", "lateral", "vertical", "dpsi", "dtheta", "rms_track")
_HEADER = ["arrival (s)", "lateral (cm)", "vertical (cm)", "dpsi (deg)", "dtheta (deg)",
           "RMS track error in docking preparation (m)"]


def profiles_table(matrix: Sequence[Case], defaults: Sequence[Case]) -> str:
    """Both profiles from the default start (``defaults``: cases named default_<profile>) and from the
    matrix's tests 1-8 (maxima of the absolute values, the latest arrival) and test 9, per speed profile."""
    rows: list[list[object]] = []
    for name, settings, e in defaults:
        rows.append([f"default, {SPEED_NAMES[str(settings.get('guidance.speed_profile', 'constant'))]}",
                     name.split("_", 1)[1], *_maxima([e], _COLUMNS[:-1]), e["rms_track"] / 100.0])
    groups: dict[tuple[str, str, str], list[Mapping[str, float]]] = {}
    for name, settings, e in matrix:
        starts = "test 9" if name.startswith("test9") else "tests 1-8, max"
        speed = SPEED_NAMES[str(settings["guidance.speed_profile"])]
        groups.setdefault((speed, starts, str(settings.get("guidance.profile", "tuned"))), []).append(e)
    speeds = list(SPEED_NAMES.values())
    for (speed, starts, profile), errors in sorted(groups.items(),
                                                   key=lambda g: (speeds.index(g[0][0]), g[0][1] == "test 9", g[0][2] != "tuned")):
        rows.append([f"{starts}, {speed}", profile, *_maxima(errors, _COLUMNS[:-1]), _maxima(errors, _COLUMNS[-1:])[0] / 100.0])
    return markdown(["start, speed", "profile", *_HEADER], rows)


def variants_table(cases: Sequence[Case], corners: Mapping[str, tuple[float, float]]) -> str:
    """The thesis profile's variants over their tests: maxima of the miss and heading error at N3 and
    100 m before it, the RMS track error, and test 1's corner (``corners``, by variant)."""
    groups: dict[str, list[Mapping[str, float]]] = {}
    for name, _, e in cases:
        prefix = name.split("_", 1)[0]
        if prefix in VARIANTS:
            groups.setdefault(prefix, []).append(e)
    keys = ("lateral", "dpsi", "at100.lateral", "at100.dpsi", "rms_track")
    rows = []
    for variant, errors in groups.items():
        m = dict(zip(keys, _maxima(errors, keys)))
        rows.append([variant, VARIANTS[variant], m["lateral"] / 100.0, m["dpsi"], m["at100.lateral"] / 100.0,
                     m["at100.dpsi"], m["rms_track"] / 100.0, *corners.get(variant, (math.nan, math.nan))])
    return markdown(["variant", "thesis profile with", "lateral at N3 (m)", "dpsi at N3 (deg)",
                     "lateral 100 m before N3 (m)", "dpsi 100 m before N3 (deg)", "RMS track error (m)",
                     f"test 1: corner (deg per {CORNER_SPAN:g} m)", "test 1: corner before the end (m)"], rows)


def differences_table(matrix: Sequence[Case], path_cases: Sequence[Case]) -> str:
    """Tests 1 and 2 at 1.3 m/s and the default start, for each profile and each difference of
    ``DIFFERENCES``; NaN where a run is missing."""
    runs: dict[str, dict[str, Mapping[str, float]]] = {"`tuned`": {}, "`thesis`": {}}
    for name, settings, e in matrix:
        test = name.split()[0]
        if test in ("test1", "test2") and settings["guidance.speed_profile"] == "constant":
            runs[f"`{settings.get('guidance.profile', 'tuned')}`"][test] = e
    for name, _, e in path_cases:
        prefix, _, start = name.partition("_")
        if prefix == "default":
            runs.setdefault(f"`{start}`", {})["default"] = e
        elif prefix in DIFFERENCES:
            runs.setdefault(DIFFERENCES[prefix], {})[start] = e
    cells = (("test1", "lateral"), ("test1", "dpsi"), ("test2", "lateral"), ("test2", "dpsi"), ("default", "time"))
    rows = [[run, *(starts[s][k] if s in starts else math.nan for s, k in cells),
             starts["default"]["rms_track"] / 100.0 if "default" in starts else math.nan]
            for run, starts in runs.items()]
    return markdown(["row: run", "test 1: lateral (cm)", "test 1: dpsi (deg)", "test 2: lateral (cm)",
                     "test 2: dpsi (deg)", "default: arrival (s)", "default: RMS track error (m)"], rows)


def thesis_base(matrix: Sequence[Case]) -> list[Case]:
    """The matrix's `thesis` runs from tests 1-8 at constant speed, renamed base_test1 ... base_test8: the
    variant "base" of thesis_path.toml, which does not run them again."""
    return [(f"base_{name.split()[0]}", settings, errors) for name, settings, errors in matrix
            if settings.get("guidance.profile") == "thesis" and settings["guidance.speed_profile"] == "constant"
            and not name.startswith("test9")]


def profiles_markdown(matrix: Sequence[Case], path_cases: Sequence[Case],
                      corners: Mapping[str, tuple[float, float]]) -> str:
    """The whole of profiles.md, from the cases of docking_matrix.toml and thesis_path.toml."""
    defaults = [case for case in path_cases if case[0].startswith("default_")]
    return "\n".join([
        "# Guidance profiles `tuned` and `thesis` through the FMUs\n",
        "Regenerated by `auv-cosim report` (components/mission/profiles.py); docs/guidance.md, \"Profiles\", says "
        "what each profile does. SMC, pitch mode, Jacobi 0.05 s. Errors where the vehicle crosses the docking "
        "plane through N3 normal to the approach axis (components/mission/arrival.py); a `thesis` path that ends "
        "short of N3 (on our nodes) is flown on along its last segment to that plane. The default start is examples/docking.toml as it is (its obstacles); "
        "tests 1-9 are examples/campaigns/docking_matrix.toml (no obstacles, heading north).\n",
        "## Both profiles\n",
        profiles_table(matrix, defaults),
        "## Why the thesis path misses from off the axis\n",
        "The thesis profile from tests 1-8 at 1.3 m/s (examples/campaigns/thesis_path.toml), one reading "
        "changed at a time: the maxima of the absolute values over the 8 tests (d450: over tests 1 and 2 of "
        "thesis_matrix.toml, scaled). The corner is the largest "
        f"heading change of test 1's planned path between two legs that start at most {CORNER_SPAN:g} m apart, and how far "
        "before the path's end it is.\n",
        variants_table(thesis_base(matrix) + list(path_cases), corners),
        "## Single differences changed back by a parameter\n",
        "Rows 3 and 7 of docs/guidance.md's \"effect of each difference alone\": each profile, then one "
        "parameter changed (examples/campaigns/thesis_path.toml), from tests 1 and 2 at 1.3 m/s and from the "
        "default start. Signed errors, at that profile's docking plane.\n",
        differences_table(matrix, path_cases),
    ])
