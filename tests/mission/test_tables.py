"""The docking tables set our errors beside the thesis's in the thesis's own columns."""

from __future__ import annotations

from auv_cosim.components.mission.tables import docking_table, maxima_table, upstream_table
from auv_cosim.components.mission.thesis_results import TABLE_5_3


def errors(lateral: float, dpsi: float, rms: float = 50.0) -> dict[str, float]:
    """One test's errors in cm and deg, as the report hands them to the tables."""
    upstream = {f"at{d}.{k}": v for d in (100, 130) for k, v in
                (("lateral", lateral * d), ("vertical", 0.5), ("dpsi", dpsi * d), ("dtheta", 0.01))}
    return {"lateral": lateral, "along": 1.08, "vertical": 0.0003, "dpsi": dpsi, "dtheta": 0.0, "rms_track": rms,
            **upstream}


def cells(line: str) -> list[str]:
    return [cell.strip() for cell in line.split("|")[1:-1]]


def test_our_lateral_and_along_track_errors_stand_beside_the_thesis_delta_x_and_delta_y():
    lines = docking_table([errors(-0.16, -0.002)] + [errors(0.16, 0.002)] * 8, "constant").splitlines()
    assert cells(lines[0]) == ["test", "Δx lateral (cm)", "Δy along (cm)", "Δz (cm)", "Δψ (deg)", "Δθ (deg)",
                               "thesis Δx", "thesis Δy", "thesis Δz", "thesis Δψ", "thesis Δθ"]
    first = cells(lines[2])
    assert [float(v) for v in first[1:3]] == [-0.16, 1.08]  # ours: Δx lateral, Δy along-track
    assert (float(first[6]), float(first[7])) == TABLE_5_3[0][:2]
    assert float(first[1]) * float(first[4]) > 0.0 and TABLE_5_3[0][0] * TABLE_5_3[0][3] > 0.0  # Δx signed as Δψ
    worst = cells(lines[-1])
    assert worst[0] == "max abs" and float(worst[1]) == 0.16 and float(worst[6]) == 0.859  # thesis test 9


def test_the_upstream_table_gives_the_farther_plane_first_and_the_rms_track_error():
    lines = upstream_table([errors(0.2, 0.001, rms=148.1)] * 9).splitlines()
    header = cells(lines[0])
    assert header[1] == "lateral (cm) at 130 m" and header[5] == "lateral (cm) at 100 m"
    assert header[-1] == "RMS track (cm)"
    assert [float(v) for v in cells(lines[2])[1:2] + cells(lines[2])[5:6] + cells(lines[2])[-1:]] == [26.0, 20.0,
                                                                                                     148.1]


def test_the_maxima_put_the_thesis_first_then_each_guidance_profile_per_speed_profile():
    results = {("`thesis`", "constant"): [errors(0.9, 2.0)] * 9, ("`tuned`", "constant"): [errors(-0.16, 0.002)] * 9,
               ("`thesis`", "converging"): [errors(0.8, 3.0)] * 9}
    rows = [cells(line) for line in maxima_table(results).splitlines()[2:]]
    assert [r[:2] for r in rows] == [["constant 1.3 m/s", "thesis, Table 5.3"], ["constant 1.3 m/s", "ours, `thesis`"],
                                     ["constant 1.3 m/s", "ours, `tuned`"], ["1.3 -> 0.5 m/s", "thesis, Table 5.4"],
                                     ["1.3 -> 0.5 m/s", "ours, `thesis`"]]
    published, ours = rows[0], rows[2]
    assert [float(v) for v in published[2:7]] == [0.859, 1.729, 0.079, 2.47, 0.373]  # Table 5.3's maxima
    assert published[7:] == ["-"] * 5  # the thesis measured no upstream plane
    assert float(ours[2]) == 0.16 and float(ours[7]) == 20.8 and float(ours[-1]) == 50.0  # |Δx|, at 130 m, RMS
