"""What the benchmark scripts share: the docking mission they time, best-of-N, Markdown tables, the load."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pandas as pd

from auv_cosim.components.controller.parameters import ControllerInputs

ROOT = Path(__file__).resolve().parents[1]
WIRING = ROOT / "examples" / "docking.toml"
FMUS = ROOT / "fmus"
STOP, STEP = 300.0, 0.05
STEPS = round(STOP / STEP)
REPEATS = 3  # best of: the least disturbed by the rest of the machine


def best(measure, repeats: int = REPEATS) -> float:
    return min(measure() for _ in range(repeats))


def table(header: list[str], body: list[list[str]]) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    return "\n".join(out + ["| " + " | ".join(row) + " |" for row in body]) + "\n"


def met(ok: bool) -> str:
    return "yes" if ok else "**no**"


def load_average() -> str:
    """The 1-, 5- and 15-minute load averages, as printed beside every number."""
    return ", ".join(f"{a:.2f}" for a in os.getloadavg())


def rows(data: pd.DataFrame, names: tuple[str, ...], prefix: str) -> list[tuple[float, ...]]:
    return list(data[[f"{prefix}.{n}" for n in names]].itertuples(index=False, name=None))


def controller_inputs(data: pd.DataFrame) -> list[ControllerInputs]:
    """The controller's inputs at each row of a docking mission's results."""
    plant = rows(data, ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "z"), "plant")
    commands = rows(data, ("psi_d", "theta_d", "z_d", "u_d"), "guidance")
    return [ControllerInputs(*p, *c) for p, c in zip(plant, commands)]


class LoopClock:
    """An observer after the CSV's: CPU seconds (this process) from the first row, logged just before
    the stepping loop, to its finish, called right after the CSV observer's (its last write included)."""

    def __init__(self) -> None:
        self.begun = self.seconds = 0.0

    def start(self, columns: list[str]) -> None:
        pass

    def observe(self, t: float, row: list) -> None:
        self.begun = time.process_time()
        self.observe = lambda t, row: None  # the later rows cost one call

    def finish(self) -> None:
        self.seconds = time.process_time() - self.begun
