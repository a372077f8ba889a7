"""The report's extras.md facts, from a run's CSV (components/mission/extras.py)."""

import math

import pandas as pd

from auv_cosim.components.mission.extras import extras_markdown, run_facts


def _frame(index, phase, failed=0, status=0):
    n = len(index)
    return pd.DataFrame({"guidance.phase": phase, "guidance.waypoint_index": index,
                         "guidance.cross_track_error": [3.0, 4.0, 0.0, 0.0, 0.0][:n],
                         "guidance.vertical_track_error": [4.0, 0.0, 1.0, 0.0, 0.0][:n],
                         "plant.u": [1.3] * n, "guidance.u_d": [1.2, 1.0, 1.3, 1.3, 0.0][:n],
                         "guidance.failed": [0] * (n - 1) + [failed], "guidance.plan_status": [0] * (n - 1) + [status]})


def test_a_replan_restarts_the_waypoint_index_and_is_counted():
    """Indices 1, 5, 1, 2 then arrival: one re-plan, 2 plans. The track error is hypot(3, 4) = 5 m at
    most; |u - u_d| over the 4 following samples is (0.1 + 0.3 + 0 + 0) / 4 = 0.1 m/s."""
    facts = run_facts(_frame([1, 5, 1, 2, 2], [0, 1, 1, 1, 2]))
    assert facts["plans"] == 2 and facts["outcome"] == "arrived"
    assert facts["max_track"] == 5.0 and math.isclose(facts["speed_error"], 0.1)


def test_an_unsafe_end_is_named_by_its_status():
    assert run_facts(_frame([1, 2, 3], [0, 1, 3], failed=1, status=8))["outcome"] == "failed, plan_status 8"


def test_the_table_names_the_part_and_gives_the_track_error_in_m():
    errors = {"time": 700.0, "lateral": 1.0, "vertical": 2.0, "dpsi": 0.1, "dtheta": 0.2, "speed": 1.3,
              "rms_track": 50.0}
    text = extras_markdown([("thesis_lqr", errors, _frame([1, 2, 2], [0, 1, 2]))])
    row = text.strip().splitlines()[-1]
    assert row.startswith("| `thesis` | eq. 5.17: waypoint_lqr_weight = 4 | 700.0000 |")
    assert "| 0.5000 |" in row  # 50 cm RMS
