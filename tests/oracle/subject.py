"""The master under test, run in process: the oracle's only import of auv_cosim.orchestrator."""

from __future__ import annotations

import csv
from pathlib import Path

from auv_cosim.orchestrator import load_wiring, run


def simulate(wiring: Path, out: Path) -> tuple[str, list[list[str]]]:
    """Our master's run of the wiring: its status and the rows of its results.csv (header left out)."""
    result = run(load_wiring(wiring), out, say=lambda _: None)
    with open(result.csv, newline="") as f:
        rows = list(csv.reader(f))
    return result.status, rows[1:]
