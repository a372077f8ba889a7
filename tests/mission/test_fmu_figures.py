"""Figs. 5.5/5.6 from co-simulation runs (components/mission/fmu_figures.py), here on tracks made from the
planned paths so that no FMU runs: each figure takes its own runs and says its weights."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from auv_cosim.components.guidance import thesis_geometry as tg
from auv_cosim.components.guidance.params import GuidanceParams
from auv_cosim.components.mission import fmu_figures
from auv_cosim.components.mission.figures import planned_path

PNG = b"\x89PNG\r\n\x1a\n"


def _run(name: str, weights: tuple, start: tuple) -> fmu_figures.Run:
    params = GuidanceParams(profile="thesis", node1=tg.NODES[0], node2=tg.NODES[1], switch_length=tg.SWITCH_LENGTH,
                            weights_stage1=weights[0], weights_stage2=weights[1])
    path = planned_path(params, start)
    frame = pd.DataFrame({"time": np.arange(len(path)) * 5.0, "plant.x": path[:, 0], "plant.y": path[:, 1],
                          "plant.z": path[:, 2]})
    return name, params, frame


def test_each_figure_draws_its_own_runs_and_names_its_weights(tmp_path, monkeypatch):
    titles = []
    monkeypatch.setattr(fmu_figures, "_chart", lambda ax, title: titles.append(title))
    constant, switching = ((0.8, 0.8, 0.5),) * 2, ((0.8, 0.8, 1.5), (1.0, 1.0, 1.5))
    runs = [_run("fig5_5 +15", constant, (-869.33, 232.94, 20.0)), _run("fig5_6 +15", switching, (-869.33, 232.94, 20.0))]
    paths = fmu_figures.draw_fmu_figures(runs, tmp_path)
    assert [p.name for p in paths] == ["fig5_05_auv_fmus.png", "fig5_06_auv_fmus.png"]
    assert all(p.read_bytes()[:8] == PNG for p in paths)
    assert titles[0].startswith("constant weights [0.8, 0.8, 0.5];")
    assert titles[1].startswith("switching weights [0.8, 0.8, 1.5] then [1, 1, 1.5];")
    # fig. 5.6's caption weights make N3 the minimum on this geometry: its path ends in the dock
    assert tuple(planned_path(runs[1][1], (-869.33, 232.94, 20.0))[-1]) == tg.DOCK
    with pytest.raises(ValueError, match="no run named fig5_6"):
        fmu_figures.figure(runs[:1], tmp_path, "fig5_6")
