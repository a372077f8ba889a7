"""The Python API: `simulate` a wiring, `sweep` a campaign (docs/python-api.md).

What `auv-cosim run` and `auv-cosim sweep` do, as calls: the same checks raise
the same typed exceptions whose one-line message the command line prints
(`WiringError` for a bad wiring, `UserError` for any other bad input), and the
same run writes the same files. A run that fails mid-way is no exception: its
`Result` says ``status == "failed"`` and why, and holds every completed step;
`Result.raise_for_status()` turns it into a `SimulationError`. pandas is
imported when a DataFrame is first asked for, not before.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any, Callable, Mapping

from .core.execution import RunResult, run
from .errors import SimulationError, UserError
from .results.figure_worker import FigureWorker
from .results.formats import convert, read_results
from .results.metadata import sidecar
from .wiring import Wiring, load_wiring, parse_wiring, with_overrides

WiringLike = Wiring | Mapping[str, Any] | Path | str


@dataclass
class Result:
    """One run: its outcome, its files, and its results as a DataFrame."""

    status: str  # completed | stopped | failed
    reason: str  # why it stopped or failed ("" if it ran to experiment.stop)
    results: Path  # the results file: results.csv, .mat or .parquet
    metadata: Path  # results.meta.json, the sidecar: units and provenance
    figures: list[Path] = field(default_factory=list)
    run: RunResult | None = None  # the master's own record: steps, wall time, loop statistics

    @property
    def ok(self) -> bool:
        return self.status in ("completed", "stopped")

    @property
    def out_dir(self) -> Path:
        return self.results.parent

    @cached_property
    def df(self) -> Any:
        """The results as a pandas DataFrame indexed by time [s]; units in df.attrs["units"]."""
        return read_results(self.results)

    @property
    def units(self) -> dict[str, str]:
        """Each column's unit ("" if it has none)."""
        return self.df.attrs["units"]

    @cached_property
    def meta(self) -> dict[str, Any]:
        """The sidecar: each column's unit, type and description; the FMUs, the wiring, the versions."""
        return json.loads(self.metadata.read_text(encoding="utf-8"))

    def raise_for_status(self) -> Result:
        """This result, or the SimulationError of a failed run."""
        if not self.ok:
            raise SimulationError(self.reason)
        return self

    def __repr__(self) -> str:
        why = f": {self.reason}" if self.reason else ""
        return f"<Result {self.status}{why}; {self.results}>"


def load(wiring: WiringLike, base: Path | None = None) -> Wiring:
    """A Wiring from a path, a dict shaped like the TOML file (relative paths from `base`, default
    the current folder) or a Wiring; raises WiringError naming the key."""
    if isinstance(wiring, Wiring):
        return wiring
    if isinstance(wiring, Mapping):
        return parse_wiring(dict(wiring), (base or Path.cwd()) / "wiring.toml", source="wiring dict")
    if isinstance(wiring, (str, Path)):
        return load_wiring(wiring)
    raise UserError(f"a wiring is a path, a dict or a Wiring, not {type(wiring).__name__}")


def simulate(wiring: WiringLike, *, stop: float | None = None, step: float | None = None,
             set: Mapping[str, Any] | None = None, output: Path | str | None = None, format: str | None = None,
             plots: bool = False, isolate: bool = False, say: Callable[[str], None] = lambda text: None,
             base: Path | None = None) -> Result:
    """Run a wiring as `auv-cosim run` does: `set` maps "component.name" to a start value (--set),
    `output` is the folder (default: the wiring's output.dir, else out/<wiring name>), `format` one
    of csv, mat, parquet (default: the wiring's output.format), `plots` draws the figures too,
    `say` gets the warnings. Ctrl-C raises KeyboardInterrupt once the results are saved."""
    loaded = load(wiring, base)
    settings = [f"{name}={value}" for name, value in (set or {}).items()]
    loaded = with_overrides(loaded, stop, step, settings, results_format=format)
    out_dir = Path(output) if output is not None else loaded.output.dir or Path("out") / loaded.source.stem
    record, figures, results = execute(loaded, out_dir, plots=plots, say=say, isolate=isolate)
    if record.status == "interrupted":
        raise KeyboardInterrupt(record.message)
    return Result(record.status, record.message, results, sidecar(record.csv), figures, record)


def execute(wiring: Wiring, out_dir: Path, *, plots: bool, say: Callable[[str], None], progress: bool = False,
            verbose: bool = False, isolate: bool = False) -> tuple[RunResult, list[Path], Path]:
    """One run with its figures and its results file in the wiring's format: what `run` and
    `simulate` share. A run that does not end well keeps its CSV (results/formats.py)."""
    # figures are drawn by a worker that imports matplotlib while the run steps (figure_worker.py)
    worker = FigureWorker(wiring.output.figures) if plots and wiring.output.plots else None
    figures: list[Path] = []
    try:
        record = run(wiring, out_dir, progress=progress, say=say, verbose=verbose, isolate=isolate)
        if worker is not None and record.steps > 0:
            figures = worker.draw(record.csv, record.system, out_dir)
    finally:
        if worker is not None:
            worker.close()
    results = convert(record.csv, wiring.output.format) if record.ok else record.csv
    return record, figures, results


def sweep(campaign: Path | str | Any, *, output: Path | str | None = None, workers: int | None = None,
          serial: bool = False, plots: bool = False, reuse: bool = True,
          say: Callable[[str], None] = lambda text: None) -> Any:
    """Run a campaign as `auv-cosim sweep` does; the summary DataFrame, one row per case, with
    attrs "failed" (the ids of failed cases), "summary_csv", "plot" and "out_dir"."""
    from .campaign.runner import run_campaign
    from .campaign.spec import Campaign, load_campaign

    loaded = campaign if isinstance(campaign, Campaign) else load_campaign(Path(campaign))
    out_dir = Path(output) if output is not None else Path("out") / loaded.name
    result = run_campaign(loaded, out_dir, workers=workers, serial=serial, plot=plots, reuse=reuse, say=say)
    summary = result.summary
    summary.attrs.update(failed=list(result.failed), summary_csv=result.summary_csv, plot=result.plot,
                         out_dir=result.out_dir)
    return summary

