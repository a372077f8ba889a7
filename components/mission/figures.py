"""Figures of a docking run, after thesis section 5.7 (figs. 5.5-5.12).

``draw_docking`` takes a run's results (columns named ``plant.x``,
``guidance.psi_d``, ...) and, for our guidance, its parameters, so that the
predefined path is planned again from the run's first position exactly as
the FMU planned it. Charts show east to the right and north up.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from ..guidance.docking import DockingPlan, plan_docking_path  # noqa: E402
from ..guidance.figures import _DPI, _plot_nodes, _plot_obstacles, _save  # noqa: E402
from ..guidance.geometry import DockingGeometry  # noqa: E402
from ..guidance.obstacles import parse_obstacles  # noqa: E402
from ..guidance.params import GuidanceParams, parse_waypoints  # noqa: E402
from ..guidance.vector_field import field_norm  # noqa: E402
from .arrival import Arrival, docking_plane_crossing  # noqa: E402


def planned_path(params: GuidanceParams, start: tuple[float, float, float]) -> np.ndarray:
    """The predefined path the guidance follows from ``start``: given waypoints, or the plan."""
    explicit = parse_waypoints(params.waypoints_json)
    if explicit:
        return np.array([start, *explicit])
    return plan_docking_path(start, params, parse_obstacles(params.obstacles_json)).waypoints


_POINTS_PER_BLOCK = 256  # consecutive track points measured together: they are near the same segments
_SEGMENTS_PER_GROUP = 4  # segments bounded by one sphere, to rule them out at once


def path_deviation(points: np.ndarray, path: np.ndarray) -> np.ndarray:
    """For each point (n, 3), its offset (x, y, z) from the nearest point of the polyline path.

    Each block of points is measured against the segments that can be nearest to one of them: a
    group of segments whose bounding sphere is farther from a point than the far side of another
    group's sphere is not (with a margin for rounding). The nearest segment, its first one on a tie,
    and the offset are those of measuring every segment, to the bit."""
    a, b = path[:-1], path[1:]
    ab = b - a
    length2 = np.maximum((ab * ab).sum(axis=1), 1e-12)
    groups = [slice(start, start + _SEGMENTS_PER_GROUP) for start in range(0, len(a), _SEGMENTS_PER_GROUP)]
    centres = np.array([0.5 * (path[g.start:g.stop + 1].max(axis=0) + path[g.start:g.stop + 1].min(axis=0))
                        for g in groups])
    radii = np.array([np.linalg.norm(path[g.start:g.stop + 1] - c, axis=1).max() for g, c in zip(groups, centres)])
    margin = 1e-9 * (1.0 + float(np.abs(path).max()) + float(np.abs(points).max()))
    deviation = np.empty_like(points, dtype=float)
    for start in range(0, len(points), _POINTS_PER_BLOCK):
        block = points[start:start + _POINTS_PER_BLOCK]
        to_centres = np.linalg.norm(block[:, None, :] - centres[None], axis=2)
        farthest_nearest = (to_centres + radii).min(axis=1, keepdims=True)  # some path point is this near
        near = ((to_centres - radii) <= farthest_nearest + margin).any(axis=0)
        segments = np.concatenate([np.arange(len(a))[g] for g, keep in zip(groups, near) if keep])
        sa, sab = a[segments], ab[segments]
        w = np.clip(((block[:, None, :] - sa[None]) * sab[None]).sum(axis=2) / length2[segments], 0.0, 1.0)
        offsets = block[:, None, :] - (sa[None] + w[..., None] * sab[None])
        best = np.argmin((offsets * offsets).sum(axis=2), axis=1)
        deviation[start:start + len(block)] = offsets[np.arange(len(block)), best]
    return deviation


def docking_target(params: GuidanceParams, start: tuple[float, float, float]) -> DockingGeometry | DockingPlan:
    """Where the guidance docks (``.dock``, ``.axis``): N3 on the approach axis, or under the thesis
    profile the end of the path it plans from ``start`` (docs/guidance.md, "Profiles")."""
    geometry = DockingGeometry.from_nodes(params.node1, params.node2, params.node3)
    if params.profile == "tuned" or parse_waypoints(params.waypoints_json):
        return geometry
    return plan_docking_path(start, params, parse_obstacles(params.obstacles_json))


def arrival_of(data: pd.DataFrame, target: DockingGeometry | DockingPlan, plant: str = "plant",
               before: float = 0.0) -> Arrival | None:
    """The errors of a run's results at the docking plane, through ``target.dock`` normal to
    ``target.axis``, or at the plane ``before`` m short of it."""
    # plain floats: indexing a numpy array element by element costs several times more
    return docking_plane_crossing(*(data[f"{plant}.{v}" if v != "time" else "time"].tolist()
                                    for v in ("time", "x", "y", "z", "psi", "theta", "u")),
                                  tuple(target.dock), tuple(target.axis), before)


# the columns the docking figures read, by role (the guidance's phase, if logged, splits the errors)
DOCKING_COLUMNS = {"plant": ("x", "y", "z", "psi", "theta", "u"), "guidance": ("psi_d", "theta_d", "u_d")}


def draw_docking(data: pd.DataFrame, params: GuidanceParams, out_dir: Path, plant: str = "plant",
                 guidance: str = "guidance", title: str = "") -> list[Path]:
    """The path, attitude/speed-error and position-error figures of one run; returns the PNGs."""
    out_dir.mkdir(parents=True, exist_ok=True)
    geometry = DockingGeometry.from_nodes(params.node1, params.node2, params.node3)
    track = data[[f"{plant}.x", f"{plant}.y", f"{plant}.z"]].to_numpy()
    target = docking_target(params, tuple(track[0]))
    # under the thesis profile the target is the plan itself: not planned a second time
    path = target.waypoints if isinstance(target, DockingPlan) else planned_path(params, tuple(track[0]))
    arrival = arrival_of(data, target, plant)
    summary = title or _arrival_text(arrival)
    phase = data.get(f"{guidance}.phase")
    # after arrival the guidance holds the dock's attitude with u_d = 0: not a tracking error
    tracking = data if phase is None else data[phase.to_numpy() < 2]
    return [
        _top_view(track, path, params, geometry, out_dir, summary),
        _three_d(track, path, geometry, out_dir, summary),
        _attitude_speed_errors(tracking, plant, guidance, out_dir, summary),
        _position_errors(tracking, track[: len(tracking)], path, out_dir, summary),
    ]


def _arrival_text(arrival: Arrival | None) -> str:
    if arrival is None:
        return "did not reach the docking plane"
    return (f"at the dock (t = {arrival.time:.1f} s): lateral {_fixed(arrival.lateral * 100, 3)} cm, vertical "
            f"{_fixed(arrival.vertical * 100, 3)} cm, heading {_fixed(math.degrees(arrival.dpsi), 3)} deg, pitch "
            f"{_fixed(math.degrees(arrival.dtheta), 3)} deg, u = {arrival.speed:.2f} m/s")


def _two_lines(text: str) -> str:
    """A long title line broken at the comma nearest its middle."""
    commas = [i for i, c in enumerate(text) if c == ","]
    if len(text) < 60 or not commas:
        return text
    cut = min(commas, key=lambda i: abs(i - len(text) / 2))
    return text[:cut + 1] + "\n" + text[cut + 2:]


def _fixed(value: float, digits: int) -> str:
    """The value with this many decimals; one that rounds to zero prints as 0, never as -0.000."""
    text = f"{value:.{digits}f}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def _top_view(track: np.ndarray, path: np.ndarray, params: GuidanceParams, geometry: DockingGeometry,
              out_dir: Path, summary: str) -> Path:
    fig = top_view_figure(track, path, params, geometry, summary)
    path_png = out_dir / "docking_path.png"
    fig.savefig(path_png, dpi=_DPI)
    plt.close(fig)
    return path_png


def top_view_figure(track: np.ndarray, path: np.ndarray, params: GuidanceParams, geometry: DockingGeometry,
                    summary: str) -> plt.Figure:
    """Figs. 5.5/5.6: the vehicle's path beside the predefined path, on |Q| of the stage-2 field.

    North is up and both axes have one scale, so the data decide the chart's width; the
    figure is cut to it, with the field's colour scale and the legend beside the chart,
    where they cover none of it."""
    pad = 60.0
    east = (min(track[:, 1].min(), path[:, 1].min(), geometry.nodes[:, 1].min()) - pad,
            max(track[:, 1].max(), path[:, 1].max(), geometry.nodes[:, 1].max()) + pad)
    north = (min(track[:, 0].min(), path[:, 0].min()) - pad, max(track[:, 0].max(), path[:, 0].max()) + pad)
    chart_h = 6.0  # inches
    chart_w = min(max(chart_h * (east[1] - east[0]) / (north[1] - north[0]), 2.5), 11.0)
    left, gap, bar, legend_w, right, top, bottom = 0.9, 0.15, 0.18, 1.6, 0.15, 0.95, 0.6
    width = max(left + chart_w + gap + bar + 0.8 + legend_w + right, 5.8)  # the title's widest line
    height = chart_h + top + bottom
    fig = plt.figure(figsize=(width, height))
    ax = fig.add_axes((left / width, bottom / height, chart_w / width, chart_h / height))
    scale = fig.add_axes(((left + chart_w + gap) / width, bottom / height, bar / width, chart_h / height))
    e, n = np.meshgrid(np.linspace(*east, 200), np.linspace(*north, 200))
    q = np.stack([n, e], axis=-1)
    level = field_norm(q, geometry.nodes[:, :2], params.weights_stage2)
    shading = ax.contourf(e, n, level, levels=30, cmap="Blues_r", alpha=0.6)
    fig.colorbar(shading, cax=scale).set_label("|Q|, stage-2 vector field", fontsize=8)
    ax.add_patch(plt.Circle((geometry.dock[1], geometry.dock[0]), geometry.region_radius, fill=False, ls=":",
                            color="0.3", label="docking region, 2D"))
    _plot_obstacles(ax, parse_obstacles(params.obstacles_json))
    ax.plot(path[:, 1], path[:, 0], "-", color="black", lw=1.2, label="predefined path")
    ax.plot(track[:, 1], track[:, 0], "-", color="tab:red", lw=1.0, label="AUV")
    ax.plot(track[0, 1], track[0, 0], "o", mfc="white", mec="black", ms=7, label="start")
    _plot_nodes(ax, geometry.nodes)
    ax.set_xlabel("y, east [m]")
    ax.set_ylabel("x, north [m]")
    ax.set_aspect("equal", adjustable="datalim" if chart_w in (2.5, 11.0) else "box")
    ax.set_xlim(*east)
    ax.set_ylim(*north)
    fig.suptitle(f"Path following with LOS guidance (cf. thesis figs. 5.5-5.6)\n{_two_lines(summary)}", fontsize=10,
                 y=1.0 - 0.08 / height, va="top")
    fig.legend(*ax.get_legend_handles_labels(), loc="upper left", fontsize=8, frameon=False,
               bbox_to_anchor=((left + chart_w + gap + bar + 0.75) / width, 1.0 - top / height))
    return fig


def _three_d(track: np.ndarray, path: np.ndarray, geometry: DockingGeometry, out_dir: Path, summary: str) -> Path:
    """Figs. 5.7/5.10: the 3-D path with the nodes and the dock; depth grows downward."""
    fig = plt.figure(figsize=(10, 7))
    ax = fig.add_subplot(projection="3d")
    ax.plot(path[:, 1], path[:, 0], path[:, 2], color="black", lw=1.2, label="predefined path")
    ax.plot(track[:, 1], track[:, 0], track[:, 2], color="tab:red", lw=1.0, label="AUV")
    nodes = geometry.nodes
    ax.scatter(nodes[:2, 1], nodes[:2, 0], nodes[:2, 2], marker="*", s=80, color="black", label="sensor nodes")
    ax.scatter([geometry.dock[1]], [geometry.dock[0]], [geometry.dock[2]], marker="o", s=60, facecolors="none",
               edgecolors="tab:blue", label="dock N3")
    ax.set_xlabel("y, east [m]")
    ax.set_ylabel("x, north [m]")
    ax.set_zlabel("z, depth [m]")
    ax.invert_zaxis()
    ax.set_title(f"3-D path following (cf. thesis figs. 5.7, 5.10)\n{summary}", fontsize=9)
    ax.legend(fontsize=8)
    return _save(fig, out_dir, "docking_path_3d.png", margins=(0.3, 0.3, 0.5, 0.3))


def _attitude_speed_errors(data: pd.DataFrame, plant: str, guidance: str, out_dir: Path, summary: str) -> Path:
    """Figs. 5.8/5.11: yaw, pitch and surge errors over time."""
    t = data["time"]
    psi_error = np.degrees(np.angle(np.exp(1j * (data[f"{plant}.psi"] - data[f"{guidance}.psi_d"]))))
    series = (
        (psi_error, "yaw error psi - psi_d [deg]"),
        (np.degrees(data[f"{plant}.theta"] - data[f"{guidance}.theta_d"]), "pitch error theta - theta_d [deg]"),
        (data[f"{plant}.u"] - data[f"{guidance}.u_d"], "surge error u - u_d [m/s]"),
    )
    return _panels(t, series, data.get(f"{guidance}.phase"), out_dir, "docking_errors_attitude.png",
                   f"Tracking errors (cf. thesis figs. 5.8, 5.11)\n{summary}")


def _position_errors(data: pd.DataFrame, track: np.ndarray, path: np.ndarray, out_dir: Path,
                     summary: str) -> Path:
    """Figs. 5.9/5.12: position errors along x, y and z from the nearest point of the path."""
    offset = path_deviation(track, path)
    series = tuple((offset[:, i], f"error along {axis} [m]") for i, axis in enumerate(("x, north", "y, east", "z, down")))
    return _panels(data["time"], series, None, out_dir, "docking_errors_position.png",
                   f"Position errors from the predefined path (cf. thesis figs. 5.9, 5.12)\n{summary}")


def _panels(t: pd.Series, series: tuple, phase: pd.Series | None, out_dir: Path, name: str, title: str) -> Path:
    fig, axes = plt.subplots(len(series), 1, figsize=(10, 2.3 * len(series) + 0.8), sharex=True)
    for ax, (values, label) in zip(axes, series):
        ax.plot(t, values, lw=1.0)
        ax.set_ylabel(label, fontsize=9)
        ax.tick_params(labelsize=8)
        ax.grid(alpha=0.3)
        if phase is not None:
            docking = t[phase.to_numpy() >= 1]
            if len(docking):
                ax.axvspan(docking.iloc[0], t.iloc[-1], color="tab:green", alpha=0.08)
    axes[0].set_title(title + ("\n(shaded: docking preparation)" if phase is not None else ""), fontsize=9)
    axes[-1].set_xlabel("time [s]", fontsize=9)
    return _save(fig, out_dir, name, margins=(0.9, 0.2, 0.75, 0.55), row_gap=0.15)
