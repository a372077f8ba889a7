"""summary.png: cases as categories, angles in degrees, every column naming its cases."""

from __future__ import annotations

import math
from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from auv_cosim.orchestrator.campaign.summary import summary_figure  # noqa: E402


def _figure(metrics: list[str]) -> plt.Figure:
    names = ["north", "east", "south"]
    summary = pd.DataFrame({"name": names, "dpsi": [0.01, -0.02, math.pi / 180], "lateral": [0.1, 0.2, 0.3],
                            "arrival": [700.0, 710.0, 720.0], "speed": [1.3, 1.2, 1.1], "wall_time": [2.0, 2.1, 2.2],
                            "status": ["completed", "stopped", "failed"]})
    campaign = SimpleNamespace(name="test", units={"dpsi": "rad", "lateral": "m", "arrival": "s", "speed": "m/s"},
                               metrics=SimpleNamespace(main_columns=lambda: metrics))
    return summary_figure(summary, campaign)


def test_cases_are_points_not_joined_by_lines() -> None:
    fig = _figure(["dpsi", "lateral", "arrival"])
    for ax in fig.axes:
        for line in ax.get_lines():
            assert line.get_linestyle() == "None" and line.get_marker() == "o"
    plt.close(fig)


def test_an_angle_in_rad_is_shown_in_degrees() -> None:
    fig = _figure(["dpsi", "lateral", "arrival"])
    panel = next(ax for ax in fig.axes if ax.get_ylabel().startswith("dpsi"))
    assert panel.get_ylabel() == "dpsi [deg]"
    assert panel.get_lines()[0].get_ydata()[2] == 1.0  # pi/180 rad
    plt.close(fig)


def test_the_lowest_panel_of_each_column_names_the_cases() -> None:
    """Three metrics and the wall time in two columns: both bottom panels carry the names."""
    fig = _figure(["dpsi", "lateral", "arrival"])
    fig.canvas.draw()
    visible = [ax for ax in fig.axes if ax.get_visible()]
    for column in (0, 1):
        lowest = [ax for ax in visible if ax.get_subplotspec().colspan.start == column][-1]
        assert [t.get_text() for t in lowest.get_xticklabels()] == ["north", "east", "south"]
    plt.close(fig)


def test_an_odd_number_of_panels_still_names_the_cases_in_the_right_column() -> None:
    """Four metrics and the wall time: the right column's lowest panel is in the middle row."""
    fig = _figure(["dpsi", "lateral", "arrival", "speed"])
    fig.canvas.draw()
    right = [ax for ax in fig.axes if ax.get_visible() and ax.get_subplotspec().colspan.start == 1][-1]
    assert [t.get_text() for t in right.get_xticklabels()] == ["north", "east", "south"]
    plt.close(fig)
