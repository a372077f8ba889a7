"""The docking errors on hand-made trajectories: where they are taken, and their signs."""

from __future__ import annotations

import math

import pytest

from auv_cosim.components.mission.arrival import along_axis, docking_plane_crossing, rms_track_error

DOCK, NORTH = (0.0, 0.0, 20.0), (1.0, 0.0, 0.0)
# a vehicle 3 cm to starboard of the axis and 1 cm below it, 0.8 m per sample, turning to starboard
T = [0.0, 1.0, 2.0]
X, Y, Z = [-1.0, -0.2, 0.6], [0.03] * 3, [20.01] * 3
PSI, THETA, U = [0.1, 0.2, 0.3], [0.02, 0.04, 0.06], [0.8, 0.9, 1.0]


def test_the_docking_plane_crossing_is_interpolated_between_the_samples_that_bracket_it():
    a = docking_plane_crossing(T, X, Y, Z, PSI, THETA, U, DOCK, NORTH)
    # x = -0.2 + 0.8 w = 0 at w = 1/4 of the second step
    assert a.time == pytest.approx(1.25) and a.dx == pytest.approx(0.0, abs=1e-15)
    assert (a.lateral, a.vertical) == (pytest.approx(0.03), pytest.approx(0.01))
    assert (a.dpsi, a.dtheta, a.speed) == (pytest.approx(0.225), pytest.approx(0.045), pytest.approx(0.925))


def test_an_upstream_plane_is_parallel_to_the_docking_plane_and_measured_from_the_axis():
    a = docking_plane_crossing(T, X, Y, Z, PSI, THETA, U, DOCK, NORTH, before=0.5)
    # x = -1 + 0.8 w = -0.5 at w = 5/8 of the first step
    assert a.time == pytest.approx(0.625) and a.dpsi == pytest.approx(0.1625)
    assert (a.dx, a.lateral, a.vertical) == (pytest.approx(0.0, abs=1e-15), pytest.approx(0.03), pytest.approx(0.01))
    assert docking_plane_crossing(T, X, Y, Z, PSI, THETA, U, DOCK, NORTH, before=2.0) is None  # started past it


def test_the_along_track_error_is_the_distance_past_the_dock_along_its_axis():
    assert along_axis(X[-1], Y[-1], Z[-1], DOCK, NORTH) == pytest.approx(0.6)  # where this run stopped
    assert along_axis(-3.0, 4.0, 20.0, DOCK, (3.0, -4.0, 0.0)) == pytest.approx(-5.0)  # short of it, any axis


def test_a_mirrored_run_flips_the_lateral_error_and_the_heading_error_only():
    a = docking_plane_crossing(T, X, Y, Z, PSI, THETA, U, DOCK, NORTH)
    m = docking_plane_crossing(T, X, [-y for y in Y], Z, [-p for p in PSI], THETA, U, DOCK, NORTH)
    assert (m.lateral, m.dpsi) == (pytest.approx(-a.lateral), pytest.approx(-a.dpsi))
    assert (m.time, m.vertical, m.dtheta) == (a.time, a.vertical, a.dtheta)
    assert a.lateral > 0.0 and a.dpsi > 0.0  # to starboard of a north axis is east, turning east is +psi


def test_the_rms_track_error_is_taken_over_the_samples_of_the_stage_only():
    phase = [0, 1, 1, 1, 2]
    assert rms_track_error(phase, [5.0, 3.0, 0.0, -4.0, 9.0], [0.0, 4.0, 0.0, 3.0, 9.0], 1) == \
        pytest.approx(math.sqrt(50.0 / 3.0))  # hypot 5, 0, 5 over the three samples of stage 1
    assert math.isnan(rms_track_error([0, 0], [1.0, 1.0], [1.0, 1.0], 1))
