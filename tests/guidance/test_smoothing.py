"""The flown path's projection (components/guidance/smoothing.py): screening a window of segments
at once picks the segment and arc length that measuring each of them in turn picks, to the bit."""

from __future__ import annotations

import numpy as np
import pytest

from auv_cosim.components.guidance.polyline import arc_lengths
from auv_cosim.components.guidance.smoothing import _WINDOW, _nearest, _Projector


def _exhaustive(points: np.ndarray, s: np.ndarray, p: np.ndarray, first: int) -> tuple[int, float]:
    return _nearest(points, s, p, first, list(range(first, min(first + _WINDOW, len(points) - 1))))


def _wandering_path(rng: np.random.Generator, n: int) -> np.ndarray:
    """A path like a planned one: 0.5 to 3 m steps that turn a little, hundreds of metres from the origin,
    with a repeated point (a zero-length segment) and a straight stretch (collinear segments)."""
    heading = np.cumsum(rng.normal(0.0, 0.2, n))
    steps = rng.uniform(0.5, 3.0, n)[:, None] * np.stack([np.cos(heading), np.sin(heading),
                                                          rng.normal(0.0, 0.05, n)], axis=1)
    steps[n // 3] = 0.0
    steps[n // 2: n // 2 + 10] = steps[n // 2]
    return np.array([-800.0, -250.0, 5.0]) + np.cumsum(steps, axis=0)


@pytest.mark.parametrize("seed", range(4))
def test_screened_projection_equals_the_one_by_one_search(seed):
    rng = np.random.default_rng(seed)
    points = _wandering_path(rng, 300)
    s = arc_lengths(points)
    projector = _Projector(points, s)
    for k in range(len(points) - 2):
        first = max(k - int(rng.integers(0, 5)), 0)
        legs = [points[k] - points[k + 1], points[k + 2] - points[k + 1]]
        bisector = sum(leg / max(np.linalg.norm(leg), 1e-300) for leg in legs)
        queries = [points[k], points[k + 1],                       # on a vertex: a tie between two segments
                   0.5 * (points[k] + points[k + 1]),              # on a segment
                   points[k] + rng.normal(0.0, 0.01, 3),           # just off the path
                   points[k] + rng.normal(0.0, 5.0, 3),            # well off it
                   # inside a corner, nanometres from its vertex: as near to both legs as rounding can tell
                   *(points[k + 1] + offset * bisector for offset in (1e-9, 1e-8, 1e-7))]
        for p in queries:
            assert projector.project(p, first) == _exhaustive(points, s, p, first)
    nowhere = np.full(3, np.nan)
    assert projector.project(nowhere, 5) == _exhaustive(points, s, nowhere, 5) == (5, s[5])
