"""The docking figures' layout: what a reader looks at is not covered, and no number prints as -0."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from auv_cosim.components.guidance.geometry import DockingGeometry  # noqa: E402
from auv_cosim.components.guidance.params import GuidanceParams  # noqa: E402
from auv_cosim.components.mission.figures import _fixed, _two_lines, top_view_figure  # noqa: E402


def test_a_value_that_rounds_to_zero_prints_without_its_sign() -> None:
    assert [_fixed(v, 3) for v in (-1e-9, -0.0, 0.0, 4e-4)] == ["0.000"] * 4
    assert _fixed(-0.0012, 3) == "-0.001" and _fixed(2.4567, 2) == "2.46"


def test_a_long_title_line_breaks_at_a_comma_near_its_middle() -> None:
    text = "at the dock (t = 712.3 s): lateral 0.000 cm, vertical 0.000 cm, heading 0.000 deg, pitch 0.000 deg"
    first, second = _two_lines(text).split("\n")
    assert first.endswith(",") and not second.startswith(" ") and abs(len(first) - len(second)) < 25
    assert _two_lines("short, title") == "short, title"


def _figure() -> plt.Figure:
    params = GuidanceParams()
    geometry = DockingGeometry.from_nodes(params.node1, params.node2, params.node3)
    north = np.linspace(-800.0, 0.0, 50)
    track = np.stack([north, np.linspace(-250.0, 0.0, 50), np.full(50, 20.0)], axis=1)
    return top_view_figure(track, track.copy(), params, geometry, "at the dock (t = 1.0 s): lateral 0.000 cm")


def test_the_top_view_has_a_labelled_colour_scale_and_a_legend_beside_the_chart() -> None:
    fig = _figure()
    fig.canvas.draw()
    chart, scale = fig.axes
    assert scale.get_ylabel() == "|Q|, stage-2 vector field"
    legend = fig.legends[0].get_window_extent()
    assert not legend.overlaps(chart.get_window_extent()) and not legend.overlaps(scale.get_window_extent())
    plt.close(fig)


def test_the_top_view_is_cut_to_its_chart() -> None:
    """A tall mission gets a narrow figure: the chart is no small part of the canvas' width."""
    fig = _figure()
    fig.canvas.draw()
    chart = fig.axes[0].get_window_extent()
    assert chart.width / fig.bbox.width > 0.35
    plt.close(fig)
