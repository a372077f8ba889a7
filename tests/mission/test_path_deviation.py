"""The position errors of the docking figures (components/mission/figures.py): measured against
the segments that can be nearest, they are the offsets from measuring every segment, to the bit."""

from __future__ import annotations

import numpy as np
import pytest

from auv_cosim.components.mission.figures import path_deviation


def _against_every_segment(points: np.ndarray, path: np.ndarray) -> np.ndarray:
    a, ab = path[:-1], np.diff(path, axis=0)
    length2 = np.maximum((ab * ab).sum(axis=1), 1e-12)
    w = np.clip(((points[:, None, :] - a[None]) * ab[None]).sum(axis=2) / length2, 0.0, 1.0)
    offsets = points[:, None, :] - (a[None] + w[..., None] * ab[None])
    return offsets[np.arange(len(points)), np.argmin((offsets * offsets).sum(axis=2), axis=1)]


@pytest.mark.parametrize("seed", range(3))
def test_offsets_equal_those_from_every_segment(seed):
    rng = np.random.default_rng(seed)
    # a winding path of 5 m legs that comes back near itself, and a track that wanders about it
    heading = np.cumsum(rng.normal(0.0, 0.4, 200))
    path = np.array([-800.0, -250.0, 5.0]) + np.cumsum(
        5.0 * np.stack([np.cos(heading), np.sin(heading), rng.normal(0.0, 0.05, 200)], axis=1), axis=0)
    along = rng.integers(0, len(path) - 1, 3000)
    track = path[along] + rng.uniform(0.0, 1.0, (3000, 1)) * (path[along + 1] - path[along])
    track += rng.normal(0.0, 1.0, track.shape) * rng.choice([0.0, 1e-6, 0.3, 20.0], (3000, 1))
    track[:50] = path[:50]                            # on the vertices: ties between two segments
    got, expected = path_deviation(track, path), _against_every_segment(track, path)
    assert np.array_equal(got.view(np.int64), expected.view(np.int64))
