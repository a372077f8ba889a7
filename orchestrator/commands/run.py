"""`auv-cosim run WIRING`: co-simulate a wiring file's (or an SSP's) system into an output folder."""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import one_line
from ..exits import EXIT_FAILED, EXIT_OK
from ..jsonout import json_option, print_json

if TYPE_CHECKING:
    from ..core.execution import RunResult
    from ..wiring import Wiring


def register(sub: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    run = sub.add_parser("run", parents=[common], help="co-simulate the system of a wiring file",
                         description="Co-simulate the FMUs of a wiring file (TOML, see docs/wiring.md) and "
                                     "write results.csv and plots into the output folder.")
    run.add_argument("wiring", type=Path, help="wiring file (.toml), or an SSP system (.ssp archive or .ssd file, "
                                               "see docs/ssp.md)")
    run.add_argument("-o", "--out", type=Path, help="output folder (default: output.dir of the wiring file, "
                                                    "else out/<wiring name>)")
    run.add_argument("--stop", type=float, metavar="T", help="override experiment.stop [s]")
    run.add_argument("--step", type=float, metavar="H", help="override experiment.step [s]")
    run.add_argument("--real-time", type=float, nargs="?", const=1.0, metavar="FACTOR",
                     help="pace the steps against the wall clock, FACTOR simulated s per s (default 1: real time); "
                          "the summary says how late the steps were")
    run.add_argument("--set", action="append", default=[], metavar="COMP.NAME=VALUE",
                     help="set a parameter or input start value, e.g. --set plant.u0=1.3 (repeatable)")
    run.add_argument("--no-plots", action="store_true", help="write the results only, no plots")
    run.add_argument("--format", choices=("csv", "mat", "parquet"),
                     help="results file format (default: output.format of the wiring file, else csv); "
                          "mat and parquet are written at the end of a run, from its CSV (docs/wiring.md)")
    json_option(run, "the run's summary")
    run.add_argument("--isolate", action="store_true",
                     help="run every FMU in a worker process of its own, so that a crash or hang inside one "
                          "ends the run with a message and a complete CSV (docs/reliability.md)")
    run.set_defaults(handler=_run, supervised=True)  # a crash in a component is reported (supervisor.py)


def _run(args: argparse.Namespace) -> int:
    from .. import ssp
    from ..wiring import load_wiring

    if args.wiring.suffix.lower() in ssp.SUFFIXES:
        with ssp.unpacked_ssp(args.wiring, args.step, args.stop) as wiring:  # a .ssp's FMUs live until the run ends
            return _simulate(args, wiring)
    return _simulate(args, load_wiring(args.wiring))


def _simulate(args: argparse.Namespace, wiring: Wiring) -> int:
    from ..api import execute
    from ..wiring import with_overrides

    wiring = with_overrides(wiring, args.stop, args.step, args.set, real_time=args.real_time,
                            results_format=args.format)
    out_dir = args.out or wiring.output.dir or Path("out") / args.wiring.stem
    say = (lambda text: None) if args.quiet else (lambda text: print(text, file=sys.stderr))
    result, figures, results = execute(wiring, out_dir, plots=not args.no_plots, say=say, verbose=args.verbose,
                                       isolate=args.isolate,
                                       progress=not args.quiet and not args.json and sys.stderr.isatty())
    if args.json:
        print_json(_summary(result, figures, results))
    if not result.ok:
        return _failed(result)
    if not args.quiet and not args.json:
        _print_summary(result, figures, results)
    return EXIT_OK


def _summary(result: RunResult, figures: list[Path], results: Path) -> dict[str, Any]:
    """--json's document."""
    from ..results.metadata import sidecar

    statistics = {name: dataclasses.asdict(value) if value else None
                  for name, value in (("lateness", result.lateness), ("loops", result.loops),
                                      ("coupling", result.coupling))}
    return {"status": result.status, "message": result.message, "steps": result.steps, "end_time": result.end_time,
            "wall_time": result.wall_time, "real_time_factor": result.real_time_factor, "results": results,
            "metadata": sidecar(result.csv), "plots": figures, "warnings": result.warnings, **statistics}


def _print_summary(result: RunResult, figures: list[Path], results: Path) -> None:
    print(f"{_outcome(result)}: {result.steps} steps to t={result.end_time:g} s in {result.wall_time:.2f} s "
          f"({_factor(result.real_time_factor)} real time){'; ' + result.message if result.message else ''}")
    for statistics in (result.lateness, result.loops, result.coupling):
        if statistics is not None:
            print(statistics)
    print(f"results: {results}")
    for figure in figures:
        print(f"plot:    {figure}")


def _outcome(result: RunResult) -> str:
    """A run that ends on its stop condition completed what it was for; the condition's own words
    (its variable's description) say what that was."""
    system = result.system
    stop = system.stop_when if system is not None else None
    if result.status != "stopped" or stop is None or " became true " not in result.message:
        return result.status
    _, variable = stop
    return f"completed ({variable.description})" if variable.description else "completed"


def _factor(factor: float) -> str:
    """A real-time factor with the digits that show it: 323x, 12.5x, 0.15x."""
    return f"{factor:.0f}x" if factor >= 100 else f"{factor:.3g}x"


def _failed(result: RunResult) -> int:
    """One line on stderr; the exit status of a failed or an interrupted run."""
    partial = (f"; results up to t={result.written_until:g} s in {result.csv}" if result.written_until is not None
               else f"; no row was written to {result.csv}" if os.path.lexists(result.csv) else "")
    what = result.message if result.status == "interrupted" else f"{result.status}: {result.message}"
    print(f"auv-cosim: {one_line(what)}{partial}", file=sys.stderr)
    return 128 + result.signal if result.status == "interrupted" else EXIT_FAILED
