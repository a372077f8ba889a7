"""The `thesis` profile on the thesis's geometry, through the three FMUs: the path ends at N3 and the vehicle
docks there within the thesis's Tables 5.3/5.4 maxima (docs/guidance.md, "The thesis's geometry"); one start
with our chapter-3 SMC at 1.3 m/s, one with eq. 5.9 (smc_5_9) converging to 0.5 m/s."""

from __future__ import annotations

import math
import tomllib

import pandas as pd
import pytest

from auv_cosim.components.guidance import thesis_geometry
from auv_cosim.components.mission.figures import arrival_of, docking_target
from auv_cosim.components.mission.tables import THESIS
from auv_cosim.components.slaves.guidance import guidance_parameters
from auv_cosim.orchestrator import load_wiring, run, with_overrides
from tests.support import ROOT, with_fmus

WIRING = ROOT / "examples" / "docking_thesis.toml"
STARTS = {case["name"]: case["set"] for case in
          tomllib.loads((ROOT / "examples" / "campaigns" / "thesis_matrix.toml").read_text())["cases"]}


def _thesis_maximum(speed: str, column: int) -> float:
    return max(abs(row[column]) for row in THESIS[speed][0])


@pytest.mark.parametrize("test, law, speed", [("test1", "smc", "constant"), ("test9", "smc_5_9", "converging")])
def test_the_thesis_profile_docks_at_n3_within_the_thesis_tables(built_fmus, tmp_path, test, law, speed):
    settings = [f"{k}={v}" for k, v in STARTS[test].items()] + [
        f"controller.heading_law={law}", f"controller.depth_law={law}", f"guidance.speed_profile={speed}"]
    wiring = with_overrides(with_fmus(load_wiring(WIRING), built_fmus), settings=settings)
    result = run(wiring, tmp_path / "out", say=lambda _: None)
    data = pd.read_csv(result.csv)
    assert result.status == "stopped" and "guidance.done became true" in result.message
    values = {**load_wiring(WIRING).components["guidance"].parameters, "speed_profile": speed}
    start = tuple(float(data[f"plant.{k}"].iloc[0]) for k in "xyz")
    target = docking_target(guidance_parameters(values), start)
    assert tuple(target.dock) == tuple(target.waypoints[-1]) == thesis_geometry.DOCK  # the path ends at N3
    arrival = arrival_of(data, target)
    assert arrival is not None and result.end_time - arrival.time <= 0.05
    assert abs(arrival.lateral) * 100.0 < _thesis_maximum(speed, 0)  # Delta x, cm
    assert math.degrees(abs(arrival.dpsi)) < _thesis_maximum(speed, 3)  # Delta psi, deg
    assert abs(arrival.vertical) < 0.01 and math.degrees(abs(arrival.dtheta)) < 0.5
