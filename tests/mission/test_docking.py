"""The docking mission end to end: guidance -> controller -> plant as three FMUs."""

from __future__ import annotations

import json
import math

import pandas as pd
import pytest

from auv_cosim.components.guidance.geometry import DockingGeometry
from auv_cosim.components.mission.figures import arrival_of, docking_target
from auv_cosim.components.slaves.guidance import guidance_parameters
from auv_cosim.orchestrator import load_wiring, run, with_overrides
from tests.support import ROOT, run_cli, with_fmus

_DEFAULTS = guidance_parameters({})
GEOMETRY = DockingGeometry.from_nodes(_DEFAULTS.node1, _DEFAULTS.node2, _DEFAULTS.node3)
LATERAL, VERTICAL, ANGLE = 0.02, 0.02, math.radians(1.0)  # issue targets: 2 cm, 1 deg


def dock(built_fmus, tmp_path, settings=(), say=lambda _: None):
    wiring = with_overrides(with_fmus(load_wiring(ROOT / "examples" / "docking.toml"), built_fmus), settings=list(settings))
    result = run(wiring, tmp_path / "out", say=say)
    data = pd.read_csv(result.csv)
    return result, data, arrival_of(data, GEOMETRY)


def test_the_example_mission_homes_around_the_obstacles_and_docks(built_fmus, tmp_path):
    result, data, arrival = dock(built_fmus, tmp_path)
    assert result.status == "stopped" and "guidance.done became true" in result.message
    assert not data["guidance.failed"].any() and data["guidance.done"].sum() == 1  # done only at the dock
    assert data["guidance.phase"].iloc[0] == 0 and data["guidance.phase"].iloc[-1] == 2  # homing ... arrived
    assert (data["guidance.phase"] == 1).any()  # docking preparation in between
    assert arrival is not None and arrival.time < 900.0
    assert abs(arrival.lateral) < LATERAL and abs(arrival.vertical) < VERTICAL
    assert abs(arrival.dpsi) < ANGLE and abs(arrival.dtheta) < ANGLE
    obstacles = json.loads(load_wiring(ROOT / "examples" / "docking.toml").components["guidance"].parameters["obstacles_json"])
    track = data[["plant.x", "plant.y", "plant.z"]].to_numpy()
    for obstacle in obstacles:
        clearance = ((track - obstacle["center"]) ** 2).sum(axis=1).min() ** 0.5 - obstacle["radius"]
        assert clearance > 5.0  # the vehicle, not only the path, keeps clear


def test_the_thesis_profile_on_our_nodes_flies_its_last_segment_on_to_n3(built_fmus, tmp_path):
    """guidance.profile = thesis on our default nodes: the path ends at the vector field's stage-2 minimum,
    182 m short of N3; the vehicle follows its last segment on and the run stops at N3's plane, where
    Tables 5.3/5.4 measure (docs/guidance.md, "Profiles", row 2)."""
    result, data, _ = dock(built_fmus, tmp_path, ["guidance.profile=thesis"])
    assert result.status == "stopped" and "guidance.done became true" in result.message
    assert data["guidance.phase"].iloc[-1] == 2 and not data["guidance.failed"].any()
    start = tuple(data[f"plant.{v}"].iloc[0] for v in "xyz")
    target = docking_target(guidance_parameters({"profile": "thesis", "obstacles_json": load_wiring(
        ROOT / "examples" / "docking.toml").components["guidance"].parameters["obstacles_json"]}), start)
    assert math.dist(target.dock, GEOMETRY.dock) == 0.0
    assert math.dist(target.waypoints[-1], GEOMETRY.dock) == pytest.approx(182.0, abs=1.5)
    arrival = arrival_of(data, target)
    assert arrival is not None and result.end_time - arrival.time <= 0.05  # stopped at that plane
    # homing brings the vehicle to the gate on the axis, and from there the field runs along it
    assert abs(arrival.lateral) < LATERAL and abs(arrival.vertical) < VERTICAL and abs(arrival.dpsi) < ANGLE


def test_the_thesis_profile_ends_an_off_axis_start_at_its_path_end(built_fmus, tmp_path):
    """Test 1 of the matrix: the run still stops at the end plane, whatever the miss there
    (docs/guidance.md measures 11 m and 52 deg: the thesis path does not dock from off the axis)."""
    start = ["plant.x0=-460.45", "plant.y0=-167.59", "plant.z0=10", "plant.psi0=0", "guidance.obstacles_json=[]"]
    result, data, _ = dock(built_fmus, tmp_path, [*start, "guidance.profile=thesis"])
    assert result.status == "stopped" and data["guidance.phase"].iloc[-1] == 2
    target = docking_target(guidance_parameters({"profile": "thesis"}), (-460.45, -167.59, 10.0))
    arrival = arrival_of(data, target)
    assert arrival is not None and result.end_time - arrival.time <= 0.05


def test_another_control_law_still_docks(built_fmus, tmp_path):
    start = ["plant.x0=-460.45", "plant.y0=-167.59", "plant.z0=10", "plant.psi0=0", "guidance.obstacles_json=[]"]
    result, _, arrival = dock(built_fmus, tmp_path, [*start, "controller.heading_law=hosmc",
                                                     "controller.depth_law=hosmc"])
    assert result.status == "stopped" and arrival is not None
    assert abs(arrival.lateral) < LATERAL and abs(arrival.dpsi) < ANGLE


def test_converging_speed_profile_arrives_slowly(built_fmus, tmp_path):
    start = ["plant.x0=-490", "plant.y0=0", "plant.z0=20", "plant.psi0=0", "guidance.obstacles_json=[]",
             "guidance.speed_profile=converging"]
    _, _, arrival = dock(built_fmus, tmp_path, start)
    assert arrival.speed == pytest.approx(0.5, abs=0.05)
    assert abs(arrival.lateral) < LATERAL and abs(arrival.dpsi) < ANGLE


def test_cross_current_is_held_within_ten_centimetres(built_fmus, tmp_path):
    start = ["plant.x0=-460.45", "plant.y0=-167.59", "plant.z0=10", "plant.psi0=0", "guidance.obstacles_json=[]",
             "plant.current_east=-0.2"]
    _, _, arrival = dock(built_fmus, tmp_path, start)
    assert abs(arrival.lateral) < 0.10
    assert math.degrees(abs(arrival.dpsi)) == pytest.approx(math.degrees(math.asin(0.2 / 1.3)), abs=0.5)  # crab


@pytest.mark.parametrize("obstacle, status, why", [
    ({"center": [-800, -250, 5], "radius": 10}, 1, "lies inside obstacle 0"),
    ({"center": [0, 0, 20], "radius": 15}, 2, "dock unreachable"),
])
def test_impossible_missions_fail_at_once_with_the_guidance_reason(built_fmus, tmp_path, obstacle, status, why):
    """experiment.fail_when = "guidance.failed": the plan from the initial position fails in
    initialization, so the run fails at its first row, quoting the guidance's warning."""
    said = []
    result, data, arrival = dock(built_fmus, tmp_path, [f"guidance.obstacles_json={json.dumps([obstacle])}"],
                                 say=said.append)
    assert result.status == "failed" and result.end_time == 0.0 and len(data) == 1
    assert result.message.startswith("guidance.failed became true at t=0 s -- guidance says: no path: ")
    assert why in result.message and "\n" not in result.message
    assert data["guidance.phase"].iloc[-1] == 3 and data["guidance.plan_status"].iloc[-1] == status
    assert data["guidance.u_d"].iloc[-1] == 0.0 and data["guidance.failed"].iloc[-1] and arrival is None
    assert any("no path: " in line and why in line for line in said)


def test_a_failed_mission_exits_1_with_one_line_and_a_valid_csv(built_fmus, tmp_path):
    wiring = tmp_path / "docking.toml"
    wiring.write_text((ROOT / "examples" / "docking.toml").read_text().replace("../fmus/", f"{built_fmus}/"))
    done = run_cli("run", str(wiring), "-o", str(tmp_path / "out"), "--no-plots", "--set", "plant.x0=-690",
                   "--set", "plant.y0=-160", "--set", "plant.z0=8")  # the centre of the first obstacle
    assert done.returncode == 1
    failures = [line for line in done.stderr.splitlines() if "failed" in line]
    assert failures == ["auv-cosim: failed: guidance.failed became true at t=0 s -- guidance says: no path: "
                        "start (-690.00, -160.00, 8.00) lies inside obstacle 0; results up to t=0 s in "
                        f"{tmp_path / 'out' / 'results.csv'}"]
    data = pd.read_csv(tmp_path / "out" / "results.csv")
    assert data["time"].tolist() == [0.0] and data["plant.x"].iloc[0] == -690.0


def _matrix_starts() -> list[tuple[str, dict[str, float]]]:
    """The nine starts of examples/campaigns/docking_matrix.toml (our test matrix for thesis Table 5.3)."""
    import tomllib

    campaign = tomllib.loads((ROOT / "examples" / "campaigns" / "docking_matrix.toml").read_text())
    return [(case["name"], case["set"]) for case in campaign["cases"]]


@pytest.mark.parametrize("name, start", _matrix_starts(), ids=[n for n, _ in _matrix_starts()])
def test_every_start_of_the_test_matrix_docks_within_the_targets(built_fmus, tmp_path, name, start):
    settings = [f"{key}={value}" for key, value in start.items()]
    result, data, arrival = dock(built_fmus, tmp_path, [*settings, "plant.psi0=0", "guidance.obstacles_json=[]"])
    assert result.status == "stopped" and bool(data["guidance.done"].iloc[-1])
    assert arrival is not None and arrival.time < 500.0  # 490 m out at 1.3 m/s: about 380 s
    assert abs(arrival.lateral) < LATERAL and abs(arrival.vertical) < VERTICAL
    assert abs(arrival.dpsi) < ANGLE and abs(arrival.dtheta) < ANGLE
