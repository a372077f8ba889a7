"""Plots of a run: by default one PNG per component, its logged signals over time;
``[output] figures`` adds an application's figure set, registered as an
`auv_cosim.figures` entry point (orchestrator/plugins.py).

Every axis carries its unit from results.meta.json, in the FMU's display unit
where it declares one (angles in degrees); Integer, Boolean and Enumeration
signals are drawn as steps, Booleans on a false/true axis.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .. import plugins
from ..paths import inside
from .metadata import read_metadata
from ..core.system import System

MAX_PANELS = 12
TIME_LABEL = "time [s]"  # the one time axis of every plot
# Figure margins and gaps in inches: for the title, the time axis, between rows, right of the
# panels and beside each text; left of each column, what its y tick labels and y label measure.
_TITLE, _TIME_AXIS, _ROW_GAP, _RIGHT, _PAD = 0.45, 0.5, 0.22, 0.15, 0.1


def plot_results(csv: Path, out_dir: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    data = pd.read_csv(csv)
    columns_meta = (read_metadata(csv) or {}).get("columns", {})
    groups: dict[str, list[str]] = {}
    for column in data.columns[1:]:
        groups.setdefault(column.split(".", 1)[0], []).append(column)
    written = []
    for component, columns in groups.items():
        for part, start in enumerate(range(0, len(columns), MAX_PANELS)):
            chunk = columns[start:start + MAX_PANELS]
            ncols = 2 if len(chunk) > 4 else 1
            nrows = -(-len(chunk) // ncols)
            fig, axes = plt.subplots(nrows, ncols, figsize=(6 * ncols, 1.8 * nrows + 0.8), sharex=True,
                                     squeeze=False)
            for ax, column in zip(axes.flat, chunk):
                draw_signal(ax, data["time"], data[column], column.split(".", 1)[1], columns_meta.get(column, {}))
            for ax in list(axes.flat)[len(chunk):]:
                ax.set_visible(False)
            for column_axes in axes.T:  # the lowest visible panel of each column carries the time axis
                lowest = [ax for ax in column_axes if ax.get_visible()][-1]
                lowest.xaxis.set_tick_params(labelbottom=True)
                lowest.set_xlabel(TIME_LABEL)
            fig.suptitle(f"{component}: logged signals")
            place_panels(fig, axes)
            suffix = f"_{part + 1}" if len(columns) > MAX_PANELS else ""
            path = inside(out_dir / f"{component}{suffix}.png", out_dir)
            fig.savefig(path, dpi=110)
            plt.close(fig)
            written.append(path)
    return written


def place_panels(fig: Any, axes: Any) -> None:
    """Margins and gaps that fit each column's y tick labels and y label, the time axis and the title.

    What fig.tight_layout() finds for these figures, from the widths of the y tick labels alone:
    tight_layout lays out every text of the figure in an extra pass before the figure is drawn,
    a third of the time of these plots."""
    renderer = fig.canvas.get_renderer()
    width, height = fig.get_size_inches()
    nrows, ncols = axes.shape
    room = [max((_y_labels_width(ax, renderer) for ax in column if ax.get_visible()), default=0.0) + _PAD
            for column in axes.T]
    room[1:] = [r + _PAD for r in room[1:]]  # clear of the panel to the left too
    panel_width = (width - sum(room) - _RIGHT) / ncols
    panel_height = (height - _TITLE - _TIME_AXIS - _ROW_GAP * (nrows - 1)) / nrows
    fig.subplots_adjust(left=room[0] / width, right=1.0 - _RIGHT / width, top=1.0 - _TITLE / height,
                        bottom=_TIME_AXIS / height, wspace=sum(room[1:]) / max(ncols - 1, 1) / panel_width,
                        hspace=_ROW_GAP / panel_height)


def _y_labels_width(ax: Any, renderer: Any) -> float:
    """Inches left of an axes taken by its y tick marks, tick labels and y label."""
    from matplotlib import rcParams
    from matplotlib.font_manager import FontProperties

    low, high = sorted(ax.get_ylim())
    ticks = [v for v in ax.yaxis.get_major_locator()() if low <= v <= high]
    font = FontProperties(size=rcParams["ytick.labelsize"])
    widest = max((renderer.get_text_width_height_descent(label, font, ismath="$" in label)[0]
                  for label in ax.yaxis.get_major_formatter().format_ticks(ticks) if label), default=0.0)
    label = ax.yaxis.label
    label_height = (renderer.get_text_width_height_descent("Ag", label.get_fontproperties(), ismath=False)[1]
                    if label.get_text() else 0.0)
    points = rcParams["ytick.major.size"] + rcParams["ytick.major.pad"] + rcParams["axes.labelpad"]
    return (widest + label_height) / renderer.dpi + points / 72.0


def draw_signal(ax: Any, time: Any, values: Any, name: str, meta: dict[str, Any]) -> None:
    """One signal on one axis, labelled `name [unit]`, as a line (Real) or as steps (others)."""
    kind = meta.get("type", "Real")
    unit = meta.get("unit") or ""
    shown = meta.get("display_unit")
    if kind == "Real":
        if shown:
            values, unit = shown["factor"] * values + shown["offset"], shown["name"]
        ax.plot(time, values, lw=1.2)
        if values.nunique() == 1:  # a constant: a readable axis around it, not matplotlib's +-0.05 of noise
            level = float(values.iloc[0])
            margin = max(abs(level) * 0.1, 1.0)
            ax.set_ylim(level - margin, level + margin)
    elif kind == "String":
        ax.text(0.5, 0.5, f"String, {values.nunique()} distinct value(s): see results.csv", ha="center",
                va="center", transform=ax.transAxes, fontsize=8)
        ax.set_yticks([])
    else:
        from matplotlib.ticker import MaxNLocator

        numbers = values.astype(float) if kind != "Boolean" else values.map(_truth).astype(float)
        ax.step(time, numbers, where="post", lw=1.2)
        if kind == "Boolean":
            ax.set_yticks([0, 1], ["false", "true"])
            ax.set_ylim(-0.2, 1.2)
        else:
            ax.yaxis.set_major_locator(MaxNLocator(integer=True, min_n_ticks=1))  # a constant: one tick, not 0.1 steps
            low, high = float(numbers.min()), float(numbers.max())
            ax.set_ylim(low - 0.5, high + 0.5)
    ax.set_ylabel(f"{name} [{unit}]" if unit and unit != "1" else name)
    ax.grid(alpha=0.3)


def _truth(value: Any) -> bool:
    return value if isinstance(value, bool) else str(value).strip().lower() in ("true", "1", "1.0")


def plot_figure_set(name: str, csv: Path, system: System, out_dir: Path) -> list[Path]:
    """Draw the named figure set (checked against the registered names when the wiring was read)."""
    return plugins.load("figures", name)(csv, system, out_dir)
