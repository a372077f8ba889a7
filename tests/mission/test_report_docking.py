"""The report's docking section: the like-for-like tables per guidance profile and speed profile."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pandas as pd

from auv_cosim.components.app.docking import DOCKING_METRIC
from auv_cosim.components.app.report import _docking, docking_sections


def test_the_summary_metrics_come_in_cm_and_deg_named_as_the_tables_name_them():
    columns = DOCKING_METRIC.columns(True)
    row = {c: 0.01 for c in columns} | {"docking.time": 394.4, "docking.at130.dpsi": math.radians(2.0)}
    result = SimpleNamespace(campaign=SimpleNamespace(cases=[SimpleNamespace(settings={"a": 1})]),
                             summary=pd.DataFrame([row]))
    [(settings, errors)] = _docking(result)
    assert settings == {"a": 1} and set(errors) == {c.removeprefix("docking.") for c in columns}
    assert errors["along"] == 1.0 and errors["rms_track"] == 1.0 and errors["at100.lateral"] == 1.0  # m -> cm
    assert errors["at130.dpsi"] == 2.0 and errors["time"] == 394.4  # rad -> deg, s as it is


def test_the_section_has_the_maxima_first_then_per_profile_the_dock_and_upstream_tables():
    def case(profile: str | None, speed: str, lateral: float) -> tuple[dict, dict]:
        settings = {"guidance.speed_profile": speed} | ({"guidance.profile": profile} if profile else {})
        errors = {c.removeprefix("docking."): lateral for c in DOCKING_METRIC.columns(True)}
        return settings, errors

    # no guidance.profile setting: the case ran the FMU's default, `tuned`
    matrix = [case(None, speed, 0.1) for speed in ("constant", "converging") for _ in range(9)]
    matrix += [case("thesis", speed, 0.7) for speed in ("constant", "converging") for _ in range(9)]
    parts = docking_sections([(matrix, "")])
    headings = [p for p in parts if p.startswith("###")]
    assert headings == ["### Maxima over the 9 tests, beside the thesis's\n"] + [
        f"### Guidance profile `{profile}`, {speed}: {where}\n"
        for profile in ("thesis", "tuned") for speed in ("constant 1.3 m/s", "1.3 -> 0.5 m/s")
        for where in (f"at the dock (thesis Table {'5.3' if speed.startswith('constant') else '5.4'})",
                      "upstream and along the path")]
    maxima = parts[1].splitlines()
    assert [line.split("|")[2].strip() for line in maxima[2:]] == [
        "thesis, Table 5.3", "ours, `thesis`", "ours, `tuned`", "thesis, Table 5.4", "ours, `thesis`", "ours, `tuned`"]
    assert maxima[3].split("|")[3].strip() == "0.7000" and maxima[4].split("|")[3].strip() == "0.1000"


def test_our_geometries_are_rows_of_their_own_labelled_as_ours_after_the_thesis_geometry():
    def case(profile: str, speed: str, lateral: float, law: str = "smc") -> tuple[dict, dict]:
        errors = {c.removeprefix("docking."): lateral for c in DOCKING_METRIC.columns(True)}
        return {"guidance.speed_profile": speed, "guidance.profile": profile, "controller.heading_law": law}, errors

    speeds = ("constant", "converging")
    # the thesis's geometry with both laws, eq. 5.9 listed first to check the order: chapter-3 SMC, then 5.9
    thesis = [case("thesis", s, x, law) for law, x in (("smc_5_9", 0.3), ("smc", 0.4)) for s in speeds for _ in range(9)]
    matrix = [case(p, s, x) for p, x in (("tuned", 0.1), ("thesis", 2692.0)) for s in speeds for _ in range(9)]
    wide = [case("thesis", s, 0.2) for s in speeds for _ in range(9)]
    parts = docking_sections([(thesis, ""), (matrix, ", default nodes (ours)"), (wide, ", wide nodes (ours)")])
    maxima = [line.split("|") for line in parts[1].splitlines()[2:]]
    rows = [("ours, `thesis`", "0.4000"), ("ours, `thesis`, eq. 5.9", "0.3000"),
            ("ours, `thesis`, default nodes (ours)", "2692.0000"), ("ours, `tuned`, default nodes (ours)", "0.1000"),
            ("ours, `thesis`, wide nodes (ours)", "0.2000")]
    assert [(row[2].strip(), row[3].strip()) for row in maxima] == [
        ("thesis, Table 5.3", "0.8590"), *rows, ("thesis, Table 5.4", "0.8090"), *rows]
    assert "### Guidance profile `thesis`, wide nodes (ours), 1.3 -> 0.5 m/s: at the dock (thesis Table 5.4)\n" in parts
    assert "### Guidance profile `thesis`, eq. 5.9, constant 1.3 m/s: at the dock (thesis Table 5.3)\n" in parts
