"""Every chapter-4 figure: the path and field figures of figures.py and those of the fields
themselves (field_figures.py); `python -m auv_cosim.components.guidance.chapter4_figures OUTDIR`."""

from __future__ import annotations

import sys
from pathlib import Path

from .field_figures import draw_field_figures
from .figures import (figure_4_3, figure_4_4, figure_4_5, figure_4_6, figure_4_12, figure_4_15, figure_4_16,
                      figure_mission)


def draw_all(outdir: str | Path) -> list[Path]:
    """Write every figure into ``outdir`` (created if needed); returns the PNG paths."""
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    figures = (figure_4_3, figure_4_4, figure_4_5, figure_4_6, figure_4_12, figure_4_15, figure_4_16, figure_mission)
    return [draw(out) for draw in figures] + draw_field_figures(out)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python -m auv_cosim.components.guidance.chapter4_figures OUTDIR")
    for written in draw_all(sys.argv[1]):
        print(written)
