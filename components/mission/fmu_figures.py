"""Thesis figs. 5.5 and 5.6 from co-simulation runs: the AUV model through the FMUs on the thesis's geometry.

Each run is a case of examples/campaigns/figures_5_5_5_6.toml: (name, guidance parameters, results), the
name starting with the figure ("fig5_5 ...", "fig5_6 ..."). A figure draws, over the level sets of |Q| for
its weights (eq. 4.10; the stage-2 set where they switch), each run's predefined path as the guidance
planned it and the vehicle's position every ``MARK_EVERY`` s ("each step of the motion is shown in .",
the captions), with the nodes and the destination N3.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from ..guidance.figures import _chart, _grid, _plot_nodes, _save  # noqa: E402
from ..guidance.geometry import DockingGeometry  # noqa: E402
from ..guidance.params import GuidanceParams  # noqa: E402
from ..guidance.vector_field import field_norm  # noqa: E402
from .figures import planned_path  # noqa: E402

Run = tuple[str, GuidanceParams, pd.DataFrame]
MARK_EVERY = 10.0  # s between the dots of the vehicle's motion
CAPTIONS = {
    "fig5_5": ("Fig. 5.5", "constant weights"),
    "fig5_6": ("Fig. 5.6", "switching weights"),
}


def _weights_label(params: GuidanceParams) -> str:
    first, second = (", ".join(f"{w:g}" for w in ws) for ws in (params.weights_stage1, params.weights_stage2))
    return f"[{first}]" if first == second else f"[{first}] then [{second}]"


def figure(runs: Sequence[Run], outdir: Path, prefix: str, plant: str = "plant") -> Path:
    """One of figs. 5.5/5.6 from the runs whose names start with ``prefix``."""
    mine = [run for run in runs if run[0].startswith(prefix)]
    if not mine:
        raise ValueError(f"no run named {prefix} ...")
    params = mine[0][1]
    geometry = DockingGeometry.from_nodes(params.node1, params.node2, params.node3)
    nodes = geometry.nodes[:, :2]
    reach = 1.05 * max(float(np.abs(frame[f"{plant}.{k}"]).max()) for _, _, frame in mine for k in "xy")
    e, n, q = _grid((-reach, reach), (-reach, 0.25 * reach), 181)
    fig, ax = plt.subplots(figsize=(8.5, 6.5))
    ax.contour(e, n, field_norm(q, nodes, params.weights_stage2), levels=25, cmap="viridis", linewidths=0.5)
    for i, (_, case, frame) in enumerate(mine):
        start = tuple(float(frame[f"{plant}.{k}"].iloc[0]) for k in "xyz")
        path = planned_path(case, start)
        ax.plot(path[:, 1], path[:, 0], color="black", lw=1.0, label="predefined path" if i == 0 else None)
        marks = frame[np.isclose(np.mod(frame["time"], MARK_EVERY), 0.0, atol=1e-6) | (frame.index == frame.index[-1])]
        ax.plot(marks[f"{plant}.y"], marks[f"{plant}.x"], ".", color="tab:red", ms=3,
                label=f"AUV every {MARK_EVERY:g} s (FMUs)" if i == 0 else None)
        ax.plot(start[1], start[0], "o", mfc="white", mec="black", ms=6)
    _plot_nodes(ax, nodes)
    ax.legend(loc="lower right", fontsize=8)
    number, kind = CAPTIONS[prefix]
    _chart(ax, f"{kind} {_weights_label(params)}; level sets of |Q| for {list(params.weights_stage2)}")
    fig.suptitle(f"{number} after the thesis: the AUV model (AuvPlant), our SMC (AuvController) and plain LOS\n"
                 "(AuvGuidance, profile thesis) through the FMUs at 1.3 m/s, on the thesis's geometry "
                 f"(D = {geometry.radius:.0f} m),\nfrom OUR {len(mine)} starts; the centre node N3 is the destination; "
                 "past the path's end the AUV flies its last segment on to N3's plane", fontsize=8)
    return _save(fig, outdir, f"{prefix.replace('fig5_', 'fig5_0')}_auv_fmus.png")


def draw_fmu_figures(runs: Sequence[Run], outdir: Path) -> list[Path]:
    outdir.mkdir(parents=True, exist_ok=True)
    return [figure(runs, outdir, prefix) for prefix in CAPTIONS]
