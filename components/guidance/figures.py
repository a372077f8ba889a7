"""Reproductions of the thesis' chapter 4 figures as PNG files.

``python -m auv_cosim.components.guidance.figures OUTDIR`` writes them all. Plots are drawn as a chart:
east (y) to the right, north (x) up. The potential-field figures use the thesis' unit-scale
workspace and the gains of figs. 4.1-4.2 (xi_a = 1, m = 2, xi_r = 1, rho0 = 1.2); the
vector-field figures use the default mission geometry of ``GuidanceParams`` in 2-D.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

from .docking import plan_docking_path  # noqa: E402
from .geometry import DockingGeometry  # noqa: E402
from .obstacles import Obstacle, parse_obstacles  # noqa: E402
from .params import GuidanceParams  # noqa: E402
from .polyline import arc_lengths  # noqa: E402
from .potential_field import PotentialField, descend  # noqa: E402
from .status import PlanStatus  # noqa: E402
from .vector_field import SwitchingVectorField, field_minimum, field_norm, generate_path  # noqa: E402

_DPI = 110
_STATUS_STYLE = {
    PlanStatus.OK: ("tab:green", "reached the target"),
    PlanStatus.LOCAL_MINIMUM: ("tab:red", "trapped in a local minimum"),
    PlanStatus.OSCILLATION: ("tab:orange", "oscillates, never settles"),
    PlanStatus.ITERATION_LIMIT: ("tab:purple", "iteration limit"),
    PlanStatus.COLLISION: ("black", "collision"),
}

# unit-scale workspace of the potential-field figures
_APF_GAINS = {"xi_a": 1.0, "m": 2, "xi_r": 1.0, "rho0": 1.2}
_APF_STEP = 0.05
_APF_LIMITS = (0.0, 10.0)


def _mission_nodes_2d() -> np.ndarray:
    p = GuidanceParams()
    return np.array([p.node1[:2], p.node2[:2], p.node3[:2]])


def _grid(east: tuple[float, float], north: tuple[float, float],
          n: int = 241) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Chart axes (east, north) and the NED points q = (north, east) of a regular grid."""
    e, nn = np.meshgrid(np.linspace(*east, n), np.linspace(*north, n))
    return e, nn, np.stack([nn, e], axis=-1)


def _chart(ax: plt.Axes, title: str) -> None:
    ax.set_xlabel("y, east [m]")
    ax.set_ylabel("x, north [m]")
    ax.set_title(title, fontsize=10)
    ax.set_aspect("equal")


def _plot_nodes(ax: plt.Axes, nodes: np.ndarray, labels: bool = True) -> None:
    ax.plot(nodes[:, 1], nodes[:, 0], "o", color="black", ms=6, label="sensor nodes" if labels else None)
    if labels and len(nodes) == 3:
        for i, node in enumerate(nodes):
            ax.annotate(f"N{i + 1}", (node[1], node[0]), textcoords="offset points", xytext=(6, 6))


def _plot_obstacles(ax: plt.Axes, obstacles: tuple[Obstacle, ...]) -> None:
    # a sphere is drawn as its horizontal cross-section through the centre
    for obstacle in obstacles:
        ax.add_patch(plt.Circle((obstacle.center[1], obstacle.center[0]), obstacle.radius, color="0.35", zorder=3))


def _save(fig: plt.Figure, outdir: Path, name: str, margins: tuple[float, float, float, float] | None = None,
          row_gap: float = 0.0) -> Path:
    """Write the figure as a PNG; ``margins`` (left, right, top, bottom) and ``row_gap`` in inches place
    its panels where fig.tight_layout() (the default) would have to lay out every text once more to find."""
    path = outdir / name
    if margins is None:
        fig.tight_layout()
    else:
        width, height = fig.get_size_inches()
        left, right, top, bottom = margins
        rows = fig.axes[0].get_subplotspec().get_gridspec().nrows
        panel = (height - top - bottom - row_gap * (rows - 1)) / rows
        fig.subplots_adjust(left=left / width, right=1.0 - right / width, top=1.0 - top / height,
                            bottom=bottom / height, hspace=row_gap / panel)
    fig.savefig(path, dpi=_DPI)
    plt.close(fig)
    return path


def _potential_contours(ax: plt.Axes, pf: PotentialField) -> None:
    e, n, q = _grid(_APF_LIMITS, _APF_LIMITS, 301)
    u = pf.potential(q)
    cap = float(np.nanpercentile(u[np.isfinite(u)], 90))
    ax.contour(e, n, np.minimum(u, cap), levels=30, cmap="viridis", linewidths=0.6)
    _plot_obstacles(ax, pf.obstacles)
    ax.plot(pf.goal[1], pf.goal[0], "*", color="gold", mec="black", ms=14, zorder=5, label="target")


def _potential_trajectories(ax: plt.Axes, pf: PotentialField, starts: list[tuple[float, float]]) -> None:
    seen: set[PlanStatus] = set()
    for start in starts:
        run = descend(pf, start, _APF_STEP, max_steps=4000)
        color, meaning = _STATUS_STYLE[run.status]
        ax.plot(run.points[:, 1], run.points[:, 0], color=color, lw=1.3,
                label=meaning if run.status not in seen else None, zorder=4)
        ax.plot(start[1], start[0], "o", mfc="white", mec="black", ms=6, zorder=6)
        if not run.ok:
            ax.plot(run.points[-1, 1], run.points[-1, 0], "x", color=color, ms=9, mew=2, zorder=6)
        seen.add(run.status)
    ax.set_xlim(*_APF_LIMITS)
    ax.set_ylim(*_APF_LIMITS)


def figure_4_3(outdir: Path) -> Path:
    """Fig. 4.3: two closely spaced obstacles create a local minimum in front of the gap."""
    pf = PotentialField((5.0, 9.0), (Obstacle((5.0, 4.3), 0.6), Obstacle((5.0, 5.7), 0.6)), **_APF_GAINS)
    fig = plt.figure(figsize=(12, 5.2))
    ax = fig.add_subplot(1, 2, 1)
    _potential_contours(ax, pf)
    run = descend(pf, (5.0, 1.0), _APF_STEP)
    ax.plot(run.points[:, 1], run.points[:, 0], color=_STATUS_STYLE[run.status][0], lw=1.5,
            label=f"virtual vehicle: {run.status.name}")
    ax.plot(run.points[-1, 1], run.points[-1, 0], "x", color="tab:red", ms=10, mew=2, zorder=6)
    ax.plot(1.0, 5.0, "o", mfc="white", mec="black", ms=6, zorder=6, label="start")
    ax.set_xlim(*_APF_LIMITS)
    ax.set_ylim(*_APF_LIMITS)
    _chart(ax, f"Fig. 4.3 (a): contour of U_total with a local minimum\n{run.message.split(':')[0]}")
    ax.legend(loc="lower right", fontsize=8)

    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    e, n, q = _grid((2.0, 8.0), (2.0, 8.0), 161)
    u = pf.potential(q)
    cap = float(pf.potential(np.array([5.0, 1.0])))
    ax3.plot_surface(e, n, np.minimum(u, cap), cmap="viridis", linewidth=0, antialiased=True)
    ax3.set_xlabel("y, east [m]")
    ax3.set_ylabel("x, north [m]")
    ax3.set_zlabel("U_total (clipped)")
    ax3.set_title("Fig. 4.3 (b): potential surface", fontsize=10)
    return _save(fig, outdir, "fig_4_3_local_minimum.png")


def figure_4_4(outdir: Path) -> Path:
    """Fig. 4.4: potential-field trajectories among (a) three and (b) four obstacles."""
    cases = (
        ("(a) three obstacles", (Obstacle((3.0, 5.0), 0.6), Obstacle((6.7, 6.3), 0.5), Obstacle((5.9, 7.3), 0.5))),
        ("(b) four obstacles", (Obstacle((3.2, 4.4), 0.6), Obstacle((5.2, 6.5), 0.5), Obstacle((6.8, 4.2), 0.6),
                                Obstacle((4.6, 2.6), 0.6))),
    )
    starts = [(5.0 + 4.5 * math.cos(a), 5.0 + 4.5 * math.sin(a)) for a in np.radians(np.arange(0.0, 360.0, 30.0))]
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.8))
    for ax, (label, obstacles) in zip(axes, cases):
        pf = PotentialField((5.0, 5.0), obstacles, **_APF_GAINS)
        _potential_contours(ax, pf)
        _potential_trajectories(ax, pf, starts)
        _chart(ax, f"Fig. 4.4 {label}")
        ax.legend(loc="upper left", fontsize=7, framealpha=0.9)
    return _save(fig, outdir, "fig_4_4_potential_field_trajectories.png")


def figure_4_5(outdir: Path) -> Path:
    """Fig. 4.5: level sets of |Q| (eq. 4.8) for two to five equally weighted nodes."""
    layouts = {
        2: [(-50.0, -60.0), (-50.0, 60.0)],
        3: [(-50.0, -60.0), (-50.0, 60.0), (50.0, 0.0)],
        4: [(-50.0, -60.0), (-50.0, 60.0), (50.0, -40.0), (60.0, 50.0)],
        5: [(-50.0, -60.0), (-50.0, 60.0), (50.0, -40.0), (60.0, 50.0), (0.0, -90.0)],
    }
    fig, axes = plt.subplots(2, 2, figsize=(11, 10))
    for ax, (count, nodes), letter in zip(axes.flat, layouts.items(), "abcd"):
        nodes = np.array(nodes)
        e, n, q = _grid((-200.0, 200.0), (-200.0, 200.0))
        levels = ax.contour(e, n, field_norm(q, nodes, np.ones(count)), levels=20, cmap="viridis", linewidths=0.7)
        fig.colorbar(levels, ax=ax, shrink=0.8, label="|Q|")
        _plot_nodes(ax, nodes, labels=False)
        _chart(ax, f"Fig. 4.5 ({letter}): level sets of |Q|, {count} sensor nodes")
    return _save(fig, outdir, "fig_4_5_level_sets.png")


def _weighted_maps(outdir: Path, name: str, title: str, filled: bool) -> Path:
    p = GuidanceParams()
    nodes = _mission_nodes_2d()
    fig, axes = plt.subplots(1, 2, figsize=(12, 6))
    for ax, weights, stage in zip(axes, (p.weights_stage1, p.weights_stage2), ("(a) stage 1", "(b) stage 2")):
        e, n, q = _grid((-250.0, 250.0), (-350.0, 150.0))
        values = field_norm(q, nodes, weights)
        if filled:
            mesh = ax.pcolormesh(e, n, values, cmap="jet", shading="auto")
            fig.colorbar(mesh, ax=ax, shrink=0.8, label="|Q|")
        else:
            levels = ax.contour(e, n, values, levels=25, cmap="viridis", linewidths=0.7)
            fig.colorbar(levels, ax=ax, shrink=0.8, label="|Q|")
        minimum = field_minimum(nodes, weights)
        ax.plot(minimum[1], minimum[0], "w*" if filled else "r*", mec="black", ms=13, label="minimum of |Q|")
        _plot_nodes(ax, nodes)
        weight_text = ", ".join(f"{w:g}" for w in weights)
        _chart(ax, f"{title} {stage}: weights [{weight_text}]")
        ax.legend(loc="lower right", fontsize=8)
    return _save(fig, outdir, name)


def figure_4_6(outdir: Path) -> Path:
    """Fig. 4.6: level sets of the weighted field (eq. 4.10) for the two weight sets."""
    return _weighted_maps(outdir, "fig_4_6_weighted_level_sets.png", "Fig. 4.6", filled=False)


def figure_4_12(outdir: Path) -> Path:
    """Fig. 4.12: colour maps of |Q| for the switching weight sets; the minimum moves toward N3."""
    return _weighted_maps(outdir, "fig_4_12_switching_weights.png", "Fig. 4.12", filled=True)


def _vector_field_starts(geometry: DockingGeometry) -> list[np.ndarray]:
    """Starts on a circle of radius 0.95 * 2D around the dock, behind the sensor nodes."""
    radius = 0.95 * geometry.region_radius
    angles = np.radians([-60.0, -40.0, -20.0, 0.0, 20.0, 40.0, 60.0])
    back = -geometry.axis[:2]
    side = np.array([-back[1], back[0]])
    return [geometry.dock[:2] + radius * (math.cos(a) * back + math.sin(a) * side) for a in angles]


def figure_4_15(outdir: Path) -> Path:
    """Fig. 4.15: trajectories from (a) the attractive potential of the dock and (b) the vector field."""
    p = GuidanceParams()
    nodes = _mission_nodes_2d()
    geometry = DockingGeometry.from_nodes(p.node1, p.node2, p.node3)
    starts = _vector_field_starts(geometry)
    fig, axes = plt.subplots(1, 2, figsize=(12, 6.5))
    e, n, q = _grid((-350.0, 350.0), (-350.0, 100.0))

    pf = PotentialField(tuple(nodes[2]), (), xi_a=1.0, m=1, xi_r=1.0, rho0=1.0)
    axes[0].contour(e, n, pf.potential(q), levels=25, cmap="viridis", linewidths=0.6)
    for start in starts:
        run = descend(pf, start, 1.0)
        axes[0].plot(run.points[:, 1], run.points[:, 0], color="tab:blue", lw=1.2)
    _chart(axes[0], "Fig. 4.15 (a): conventional potential field (target N3)")

    vf = SwitchingVectorField(nodes, p.weights_stage1, p.weights_stage1)
    axes[1].contour(e, n, field_norm(q, nodes, p.weights_stage1), levels=25, cmap="viridis", linewidths=0.6)
    for start in starts:
        run = generate_path(vf, start, 1.0, p.field_epsilon)
        axes[1].plot(run.points[:, 1], run.points[:, 0], color="tab:blue", lw=1.2)
    minimum = vf.final_minimum
    axes[1].plot(minimum[1], minimum[0], "r*", ms=12, label="minimum of |Q|")
    weight_text = ", ".join(f"{w:g}" for w in p.weights_stage1)
    _chart(axes[1], f"Fig. 4.15 (b): vector field, constant weights [{weight_text}]")
    for ax in axes:
        ax.plot([s[1] for s in starts], [s[0] for s in starts], "o", mfc="white", mec="black", ms=6, label="starts")
        _plot_nodes(ax, nodes)
        ax.legend(loc="lower right", fontsize=8)
    return _save(fig, outdir, "fig_4_15_potential_vs_vector_field.png")


def figure_4_16(outdir: Path) -> Path:
    """Fig. 4.16: vector-field trajectories with switching weights, then the final approach to N3."""
    p = GuidanceParams()
    nodes = _mission_nodes_2d()
    geometry = DockingGeometry.from_nodes(p.node1, p.node2, p.node3)
    vf = SwitchingVectorField(nodes, p.weights_stage1, p.weights_stage2, p.switch_start, p.switch_length)
    fig, ax = plt.subplots(figsize=(8, 7.5))
    e, n, q = _grid((-350.0, 350.0), (-350.0, 100.0))
    levels = ax.contour(e, n, field_norm(q, nodes, p.weights_stage2), levels=25, cmap="viridis", linewidths=0.5)
    fig.colorbar(levels, ax=ax, shrink=0.7, label="|Q|, stage-2 weights")
    for i, start in enumerate(_vector_field_starts(geometry)):
        run = generate_path(vf, start, 1.0, p.field_epsilon)
        ax.plot(run.points[:, 1], run.points[:, 0], color="tab:blue", lw=1.3,
                label="vector-field path" if i == 0 else None)
        ax.plot(start[1], start[0], "o", mfc="white", mec="black", ms=6, label="starts" if i == 0 else None)
    stage1, stage2 = vf.minimum(0.0), vf.final_minimum
    ax.plot([stage2[1], nodes[2, 1]], [stage2[0], nodes[2, 0]], "--", color="tab:red", lw=1.5,
            label="final approach along the axis")
    ax.plot(stage1[1], stage1[0], "s", color="tab:orange", ms=8, label="stage-1 minimum")
    ax.plot(stage2[1], stage2[0], "*", color="tab:red", ms=13, label="stage-2 minimum")
    _plot_nodes(ax, nodes)
    w1 = ", ".join(f"{w:g}" for w in p.weights_stage1)
    w2 = ", ".join(f"{w:g}" for w in p.weights_stage2)
    _chart(ax, f"Fig. 4.16: switching weights [{w1}] -> [{w2}]\n"
               f"(Delta_0 = {p.switch_start:g} m, Delta_s = {p.switch_length:g} m)")
    ax.legend(loc="upper left", fontsize=8)
    return _save(fig, outdir, "fig_4_16_switching_trajectories.png")


def figure_mission(outdir: Path) -> Path:
    """The predefined path of the default mission around one obstacle (section 4.6, cf. fig. 5.7)."""
    start = (-800.0, -250.0, 5.0)
    obstacle = {"center": [-560.0, -130.0, 12.0], "radius": 30.0}
    params = GuidanceParams(obstacles_json=json.dumps([obstacle]))
    plan = plan_docking_path(start, params, parse_obstacles(params.obstacles_json))
    geometry = DockingGeometry.from_nodes(params.node1, params.node2, params.node3)
    w = plan.waypoints
    fig, (ax, side) = plt.subplots(1, 2, figsize=(13, 6.5), gridspec_kw={"width_ratios": [1.3, 1]})
    ax.add_patch(plt.Circle((geometry.dock[1], geometry.dock[0]), geometry.region_radius, fill=False, ls=":",
                            color="0.4", label="docking region |q - N3| = 2D"))
    _plot_obstacles(ax, parse_obstacles(params.obstacles_json))
    gate = int(np.argmax(plan.docking))
    homing, docking = w[: gate + 1], w[gate:]
    ax.plot(homing[:, 1], homing[:, 0], ".-", ms=3, color="tab:blue", label="homing (potential field)")
    ax.plot(docking[:, 1], docking[:, 0], ".-", ms=3, color="tab:red", label="docking preparation (vector field)")
    ax.plot(start[1], start[0], "o", mfc="white", mec="black", ms=7, label="start")
    _plot_nodes(ax, geometry.nodes)
    _chart(ax, f"Predefined homing and docking path: {plan.status.name}\n{plan.message}")
    ax.legend(loc="upper left", fontsize=8)
    s = arc_lengths(w)
    side.plot(s, w[:, 2], color="black")
    side.axvline(s[plan.final_approach_index], color="tab:red", ls="--", label="final approach starts")
    side.invert_yaxis()
    side.set_xlabel("path length [m]")
    side.set_ylabel("z, depth [m]")
    side.set_title("Depth along the path", fontsize=10)
    side.legend(fontsize=8)
    return _save(fig, outdir, "mission_path.png")
