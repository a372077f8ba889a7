"""The docking metric of a short docking mission: the Arrival at the docking plane, from the run's own geometry."""

from __future__ import annotations

import pandas as pd
import pytest

from auv_cosim.components.guidance.geometry import DockingGeometry
from auv_cosim.components.mission.figures import arrival_of
from tests.support import ROOT, run_cli


def test_docking_metrics_are_the_arrival_at_the_docking_plane_and_a_failed_mission_fails(built_fmus, tmp_path):
    """Two cases: a clear start, and the same start inside an obstacle, which the wiring's
    fail_when = "guidance.failed" makes a failed case with the guidance's reason."""
    wiring = (ROOT / "examples" / "docking.toml").read_text().replace("../fmus/", f"{built_fmus}/")
    (tmp_path / "docking.toml").write_text(wiring)
    (tmp_path / "near.toml").write_text("""
        wiring = "docking.toml"
        [set]
        "plant.psi0" = 0.0
        "plant.y0" = 10.0
        "plant.z0" = 18.0
        [grid]
        "plant.x0" = [-300.0]
        [metrics]
        docking = true
        final = ["guidance.phase"]
        [[cases]]
        name = "clear"
        set = { "guidance.obstacles_json" = "[]" }
        [[cases]]
        name = "blocked"
        set = { "guidance.obstacles_json" = '[{"center": [-300, 10, 18], "radius": 5}]' }
        """.replace("\n        ", "\n"))
    # in a process of its own: running pythonfmu FMUs here would leave their bundled pythonfmu imported,
    # without the binaries that later in-process builds of test FMUs copy from it
    done = run_cli("sweep", str(tmp_path / "near.toml"), "-o", str(tmp_path / "out"), "--serial")
    assert done.returncode == 1, done.stderr  # one case failed
    assert done.stdout.startswith("2 cases (2 run, 0 from an earlier sweep) in ")
    case, blocked = pd.read_csv(tmp_path / "out" / "summary.csv").to_dict("records")
    assert blocked["status"] == "failed" and blocked["error"] == blocked["message"] == (
        "guidance.failed became true at t=0 s -- guidance says: no path: start (-300.00, 10.00, 18.00) lies "
        "inside obstacle 0")
    assert case["status"] == "stopped" and case["final.guidance.phase"] == 2  # arrived
    data = pd.read_csv(tmp_path / "out" / "cases" / case["case_id"] / "results.csv")
    arrival = arrival_of(data, DockingGeometry.from_nodes((-250, -80, 20), (-250, 80, 20), (0, 0, 20)))
    assert [case[f"docking.{name}"] for name in ("time", "lateral", "vertical", "dpsi", "dtheta", "speed")] == \
        [arrival.time, arrival.lateral, arrival.vertical, arrival.dpsi, arrival.dtheta, arrival.speed]
    assert case["docking.time"] <= case["end_time"]
    assert abs(case["docking.lateral"]) < 0.05 and abs(case["docking.vertical"]) < 0.05
    assert case["docking.speed"] == pytest.approx(1.3, abs=0.05)
    # where the run stopped: at the first communication point past the docking plane
    assert 0.0 <= case["docking.along"] < 1.35 * 0.05
    at100 = arrival_of(data, DockingGeometry.from_nodes((-250, -80, 20), (-250, 80, 20), (0, 0, 20)), before=100.0)
    assert case["docking.at100.lateral"] == at100.lateral and at100.time < case["docking.time"]
    docking = data[data["guidance.phase"] == 1]
    assert case["docking.rms_track"] == pytest.approx(
        (docking["guidance.cross_track_error"] ** 2 + docking["guidance.vertical_track_error"] ** 2).mean() ** 0.5)
