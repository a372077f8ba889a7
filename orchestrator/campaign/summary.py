"""A campaign's summary: one row per case (summary.csv) and its metrics per case (summary.png)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from .case import OK, CaseRecord
from .spec import Campaign

RUN_COLUMNS = ("status", "message", "error", "steps", "end_time", "wall_time", "attempts")
MAX_PANELS = 12
MAX_LABELLED_CASES = 40  # beyond this, tick labels would overlap: cases are numbered instead


def summary_frame(campaign: Campaign, records: dict[str, CaseRecord]) -> Any:
    """case_id, name, every varied setting, every metric, then how the run went; campaign order."""
    import pandas as pd

    columns = campaign.metrics.columns()
    rows = []
    for case in campaign.cases:
        record = records[case.id]
        rows.append({"case_id": case.id, "name": case.name,
                     **{name: case.varied.get(name) for name in campaign.parameters},
                     **{name: record.metrics.get(name, math.nan) for name in columns},
                     **{name: getattr(record, name) for name in RUN_COLUMNS}})
    return pd.DataFrame(rows, columns=["case_id", "name", *campaign.parameters, *columns, *RUN_COLUMNS])


def plot_summary(summary: Any, campaign: Campaign, path: Path) -> Path:
    """summary.png: `summary_figure`, written."""
    import matplotlib.pyplot as plt

    fig = summary_figure(summary, campaign)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def summary_figure(summary: Any, campaign: Campaign) -> Any:
    """One panel per main metric and the wall time, one point per case; failed and lost cases shaded red.

    The cases are categories, not a sequence, so their points are not joined; angles in rad are
    shown in degrees; the lowest panel of each column names the cases."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    columns = [c for c in campaign.metrics.main_columns() if summary[c].notna().any()][:MAX_PANELS - 1]
    columns.append("wall_time")
    units = {**campaign.units, "wall_time": "s"}
    ncols = 2 if len(columns) > 3 else 1
    nrows = -(-len(columns) // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(7 * ncols, 2.2 * nrows + 1.2), sharex=True, squeeze=False)
    index = range(len(summary))
    bad = [i for i, ok in enumerate(summary["status"].isin(OK)) if not ok]
    panels = list(axes.flat)
    for ax, column in zip(panels, columns):
        values, unit = summary[column].astype(float), units.get(column)
        if unit == "rad":
            values, unit = values * (180.0 / math.pi), "deg"
        ax.plot(index, values, "o", ms=4)
        for i in bad:
            ax.axvspan(i - 0.5, i + 0.5, color="tab:red", alpha=0.15)
        ax.set_ylabel(column + (f" [{unit}]" if unit else ""), fontsize=8)
        ax.grid(alpha=0.3)
    for ax in panels[len(columns):]:
        ax.set_visible(False)
    for col in range(ncols):  # the lowest panel drawn in each column names the cases
        lowest = max(row for row in range(nrows) if row * ncols + col < len(columns))
        ax = axes[lowest][col]
        ax.tick_params(labelbottom=True)
        if len(summary) <= MAX_LABELLED_CASES:
            ax.set_xticks(list(index), summary["name"], rotation=90, fontsize=7)
        ax.set_xlabel("case")
    fig.suptitle(f"{campaign.name}: {len(summary)} cases, {len(bad)} failed or lost (shaded)")
    fig.tight_layout()
    return fig
