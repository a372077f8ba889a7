"""The report's profiles.md from hand-made campaign cases (components/mission/profiles.py)."""

import math

import numpy as np

from auv_cosim.components.mission.profiles import (corner, differences_table, profiles_table, thesis_base,
                                                 variants_table)


def _errors(lateral, dpsi, time=100.0, rms=50.0):
    return {"time": time, "lateral": lateral, "vertical": 0.5, "dpsi": dpsi, "dtheta": 0.1, "rms_track": rms,
            "at100.lateral": 10 * lateral, "at100.dpsi": 2 * dpsi}


def _row(table, *first_cells):
    rows = [line.split(" | ") for line in table.splitlines()]
    return next(r for r in rows if all(cell.strip("| ") == want for cell, want in zip(r, first_cells)))


def test_corner_of_a_right_angle_is_90_deg_where_it_turns():
    legs = [(5.0 * k, 0.0, 0.0) for k in range(11)] + [(50.0, 5.0 * k, 0.0) for k in range(1, 5)]
    turn, before_end = corner(np.array(legs))
    assert math.isclose(turn, 90.0) and math.isclose(before_end, 20.0)


def test_corner_of_an_arc_counts_the_turn_within_the_span():
    # 1 deg per 5 m leg: two legs 10 m apart differ by 2 deg, three would be 3
    psi = np.radians(np.arange(40))
    points = np.vstack([[0.0, 0.0, 0.0], np.cumsum(5.0 * np.column_stack([np.cos(psi), np.sin(psi), 0 * psi]), axis=0)])
    assert math.isclose(corner(points)[0], 2.0, rel_tol=1e-9)


def test_profiles_table_takes_maxima_of_tests_1_to_8_and_keeps_test_9_and_the_default_apart():
    constant = {"guidance.speed_profile": "constant"}
    thesis = {**constant, "guidance.profile": "thesis"}
    matrix = [("test1 thesis constant", thesis, _errors(1132.0, -52.5, time=283.0)),
              ("test4 thesis constant", thesis, _errors(-2692.0, 39.4, time=268.0)),
              ("test9 thesis constant", thesis, _errors(0.0, 0.0, time=236.0)),
              ("test1 tuned constant", constant, _errors(-0.156, 0.002, time=394.0, rms=148.0))]
    table = profiles_table(matrix, [("default_thesis", {}, _errors(0.0, 0.0, time=596.0, rms=33.0))])
    assert _row(table, "default, 1.3 m/s", "thesis")[2:4] == ["596.0000", "0.0000"]
    assert _row(table, "tests 1-8, max, 1.3 m/s", "thesis")[2:6] == ["283.0000", "2692.0000", "0.5000", "52.5000"]
    assert _row(table, "test 9, 1.3 m/s", "thesis")[2] == "236.0000"
    # the RMS track error in m, the tuned row first
    assert _row(table, "tests 1-8, max, 1.3 m/s", "tuned")[-1].rstrip(" |") == "1.4800"
    lines = table.splitlines()
    assert lines.index(next(x for x in lines if "tests 1-8" in x and "tuned" in x)) < \
        lines.index(next(x for x in lines if "tests 1-8" in x and "thesis" in x))


def test_variants_table_groups_by_case_prefix_in_metres():
    cases = [("base_test1", {}, _errors(1132.0, -52.5)), ("base_test2", {}, _errors(-2692.0, 39.4)),
             ("wide_test1", {}, _errors(0.13, 0.12)), ("default_thesis", {}, _errors(5.0, 5.0))]
    table = variants_table(cases, {"base": (85.4, 39.6)})
    base = _row(table, "base")
    assert base[2:5] == ["26.9200", "52.5000", "269.2000"] and base[-2:] == ["85.4000", "39.6000 |"]
    assert _row(table, "wide")[-2:] == ["-", "- |"]
    assert "default" not in table


def test_the_base_variant_is_the_matrix_thesis_runs_at_constant_speed_without_test_9():
    thesis = {"guidance.profile": "thesis", "guidance.speed_profile": "constant"}
    matrix = [("test1 thesis constant", thesis, _errors(11.0, 52.0)),
              ("test9 thesis constant", thesis, _errors(0.0, 0.0)),
              ("test1 thesis converging", {**thesis, "guidance.speed_profile": "converging"}, _errors(7.0, 44.0)),
              ("test1 tuned constant", {"guidance.speed_profile": "constant"}, _errors(0.1, 0.0))]
    assert [name for name, _, _ in thesis_base(matrix)] == ["base_test1"]


def test_differences_table_sets_each_parameter_run_beside_its_profile():
    constant = {"guidance.speed_profile": "constant"}
    matrix = [("test1 tuned constant", constant, _errors(-0.156, -0.001)),
              ("test2 tuned converging", {"guidance.speed_profile": "converging"}, _errors(9.0, 9.0))]
    cases = [("default_tuned", {}, _errors(0.0, 0.0, time=712.3, rms=11.26)),
             ("ilos0_test1", {}, _errors(-0.005, 0.0)), ("ilos0_default", {}, _errors(0.0, 0.0, time=711.1))]
    table = differences_table(matrix, cases)
    tuned = _row(table, "`tuned`")
    # test 2 ran only at the converging speed: missing, not taken from it
    assert tuned[1:4] == ["-0.1560", "-0.0010", "-"] and tuned[-2:] == ["712.3000", "0.1126 |"]
    assert _row(table, "7: `tuned`, `integral_gain` 0")[1] == "-0.0050"
    assert _row(table, "`thesis`")[1:3] == ["-", "-"]
