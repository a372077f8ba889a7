"""The `auv-cosim` command line.

Every user error ends as one line on stderr and a non-zero exit status; pass
--debug for the traceback.
"""

from __future__ import annotations

import argparse
import dataclasses
import importlib
import json
import math
import os
import signal
import sys
import traceback
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn

from . import __version__, plugins
from .errors import Interrupted, UserError, one_line

if TYPE_CHECKING:
    from .wiring import Wiring

EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_BUG, EXIT_INTERRUPTED = 0, 1, 2, 70, 130

# Further commands live beside their concern; each module has
# register(subparsers, common) adding a parser whose handler returns an exit status.
_COMMAND_MODULES: tuple[str, ...] = ("auv_cosim.orchestrator.ssp", "auv_cosim.orchestrator.hostenv",
                                     "auv_cosim.orchestrator.campaign.cli", "auv_cosim.orchestrator.cache",
                                     "auv_cosim.orchestrator.crosscheck")
_BUILT_IN = ("run", "info", "validate", "export-ssp", "env", "sweep", "cache", "crosscheck")


def main(argv: list[str] | None = None) -> None:
    sys.exit(_main(argv))


def _raise_interrupted(signum: int, frame: Any) -> None:
    raise Interrupted(signum)


def _main(argv: list[str] | None) -> int:
    for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):  # from start-up on: one line, 128 + signal
        signal.signal(signum, _raise_interrupted)
    args = argparse.Namespace(debug=False)
    try:
        parser = _parser(sys.argv[1:] if argv is None else argv)
        if "_ARGCOMPLETE" in os.environ:  # a shell asking for completions; importing argcomplete costs 50 ms otherwise
            import argcomplete

            argcomplete.autocomplete(parser)
        args = parser.parse_args(argv)
        return args.handler(args)
    except UserError as exc:
        if args.debug:
            traceback.print_exc()
        print(f"auv-cosim: error: {one_line(str(exc))}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt as exc:
        signum = getattr(exc, "signum", signal.SIGINT)  # a sweep's own interruption says how to resume
        stopped = "interrupted" if signum == signal.SIGINT else f"stopped by {signal.Signals(signum).name}"
        print(f"auv-cosim: {str(exc) or stopped}", file=sys.stderr)
        return 128 + signum
    except BrokenPipeError:  # e.g. `auv-cosim info X.fmu | head -1`
        _drop_stdout()
        print("auv-cosim: error: the output pipe was closed before everything was written", file=sys.stderr)
        return EXIT_FAILED
    except OSError as exc:  # the environment's: a full disk, a folder that vanished, a name too long
        if args.debug:
            traceback.print_exc()
        print(f"auv-cosim: error: {_os_error(exc)}", file=sys.stderr)
        return EXIT_FAILED
    except Exception as exc:
        if args.debug:
            traceback.print_exc()
        print(f"auv-cosim: internal error: {type(exc).__name__}: {one_line(str(exc))} (rerun with --debug for the traceback "
              "and report it)", file=sys.stderr)
        return EXIT_BUG
    finally:
        try:
            sys.stdout.flush()
        except BrokenPipeError:  # output that only a pipe closed early was waiting for
            _drop_stdout()
        sys.stderr.flush()


def _drop_stdout() -> None:
    """Send what stdout still holds to /dev/null: the reader has gone."""
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


def _os_error(exc: OSError) -> str:
    """An operating system error as one line: the file, then what went wrong with it."""
    from .errors import printable

    what = exc.strerror or str(exc)
    return f"{printable(Path(exc.filename))}: {what}" if isinstance(exc.filename, str) else what


class _Parser(argparse.ArgumentParser):
    """argparse whose errors are one line, as every other error is; --help still shows the usage.
    Its subcommands' parsers are of this class too."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {one_line(message)} (see {self.prog} --help)\n")


def _parser(argv: list[str]) -> argparse.ArgumentParser:
    parser = _Parser(
        prog="auv-cosim",
        description="FMI 2.0 co-simulation of AUV guidance, control and vehicle dynamics.",
        epilog="Start with: auv-cosim build && auv-cosim run examples/docking.toml",
    )
    parser.add_argument("--version", action="version", version=f"auv-cosim {__version__}")
    _global_options(parser, argparse.SUPPRESS)
    common = argparse.ArgumentParser(add_help=False)
    _global_options(common, argparse.SUPPRESS)
    parser.set_defaults(debug=False, verbose=False, quiet=False)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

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
    run.add_argument("--no-plots", action="store_true", help="write the CSV only")
    json_option(run, "the run's summary")
    run.add_argument("--isolate", action="store_true",
                     help="run every FMU in a worker process of its own, so that a crash or hang inside one "
                          "ends the run with a message and a complete CSV (docs/reliability.md)")
    run.set_defaults(handler=_run)

    info = sub.add_parser("info", parents=[common], help="list an FMU's variables, causality and units")
    info.add_argument("fmu", type=Path, help="FMU file")
    json_option(info, "the FMU's interface")
    info.set_defaults(handler=_info)

    check = sub.add_parser("validate", parents=[common], help="check one FMU against Cross-Check reference results",
                           description="Drive one FMU with the inputs of X_in.csv and compare each signal of "
                                       "X_ref.csv: Reals inside the FMI Cross-Check tolerance band, other types "
                                       "exactly. Plots the failing signals. Exit status 0 if every signal passes, "
                                       "1 otherwise.")
    check.add_argument("fmu", type=Path, help="FMU file")
    check.add_argument("--input", type=Path, metavar="X_in.csv",
                       help="inputs over time (default: the inputs keep their start values; one row: constant)")
    check.add_argument("--reference", type=Path, required=True, metavar="X_ref.csv", help="expected outputs")
    check.add_argument("--opt", type=Path, metavar="X_ref.opt",
                       help="StartTime/StopTime/StepSize/RelTol (default: X_ref.opt beside the reference, "
                            "else the reference's time grid)")
    check.add_argument("--exchange", choices=("consistent", "delayed"), default="consistent",
                       help="when outputs are read: consistent (default: with the inputs of the same time) or "
                            "delayed (right after each step, as fmpy's simulate_fmu and FMUComplianceChecker)")
    check.add_argument("-o", "--out", type=Path, default=Path("out") / "validate",
                       help="folder for plots of failing signals (default: out/validate)")
    json_option(check, "the report")
    check.set_defaults(handler=_validate)

    for module in _COMMAND_MODULES:
        importlib.import_module(module).register(sub, common)
    for name in _plugin_commands(argv):
        plugins.load("commands", name)(sub, common)
    return parser


def _global_options(parser: argparse.ArgumentParser, default: Any) -> None:
    """--debug, -v and -q, accepted before or after the command. The copy after the command
    defaults to SUPPRESS, so it does not undo the one before it."""
    parser.add_argument("--debug", action="store_true", default=default, help="show the traceback of an error")
    volume = parser.add_mutually_exclusive_group()
    volume.add_argument("-v", "--verbose", action="store_true", default=default,
                        help="also show the FMUs' informational log messages")
    volume.add_argument("-q", "--quiet", action="store_true", default=default,
                        help="no progress bar, no warnings and no summary; errors still print")


def json_option(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument("--json", action="store_true", help=f"print {what} as one JSON document on stdout")


def print_json(document: Any) -> None:
    """Strict JSON (no NaN: a value that is not a number is null), paths as strings."""
    print(json.dumps(_strict(document), indent=1, default=str, allow_nan=False))


def _strict(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _strict(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_strict(v) for v in value]
    return value


def _plugin_commands(argv: list[str]) -> tuple[str, ...]:
    """The application commands to load: only the one asked for, so that running any
    built-in command imports no application code; all of them for the overview."""
    asked = next((a for a in argv if not a.startswith("-")), None)
    if asked in _BUILT_IN:
        return ()
    return (asked,) if asked in plugins.names("commands") else plugins.names("commands")


def _run(args: argparse.Namespace) -> int:
    from . import ssp
    from .wiring import load_wiring

    if args.wiring.suffix.lower() in ssp.SUFFIXES:
        with ssp.unpacked_ssp(args.wiring, args.step, args.stop) as wiring:  # a .ssp's FMUs live until the run ends
            return _simulate(args, wiring)
    return _simulate(args, load_wiring(args.wiring))


def _simulate(args: argparse.Namespace, wiring: Wiring) -> int:
    from .execution import run
    from .figure_worker import FigureWorker
    from .metadata import sidecar
    from .wiring import with_overrides

    wiring = with_overrides(wiring, args.stop, args.step, args.set, real_time=args.real_time)
    out_dir = args.out or wiring.output.dir or Path("out") / args.wiring.stem
    say = (lambda text: None) if args.quiet else (lambda text: print(text, file=sys.stderr))
    # figures are drawn by a worker that imports matplotlib while the run steps (figure_worker.py)
    worker = FigureWorker(wiring.output.figures) if wiring.output.plots and not args.no_plots else None
    figures: list[Path] = []
    try:
        result = run(wiring, out_dir, progress=not args.quiet and not args.json and sys.stderr.isatty(), say=say,
                     verbose=args.verbose, isolate=args.isolate)
        if worker is not None and result.steps > 0:
            figures = worker.draw(result.csv, result.system, out_dir)
    finally:
        if worker is not None:
            worker.close()
    if args.json:
        print_json({"status": result.status, "message": result.message, "steps": result.steps,
                    "end_time": result.end_time, "wall_time": result.wall_time,
                    "real_time_factor": result.real_time_factor, "results": result.csv,
                    "metadata": sidecar(result.csv), "plots": figures, "warnings": result.warnings,
                    "lateness": dataclasses.asdict(result.lateness) if result.lateness else None,
                    "loops": dataclasses.asdict(result.loops) if result.loops else None,
                    "coupling": dataclasses.asdict(result.coupling) if result.coupling else None})
    if result.ok:
        if not args.quiet and not args.json:
            print(f"{result.status}: {result.steps} steps to t={result.end_time:g} s in {result.wall_time:.2f} s "
                  f"({result.real_time_factor:.0f}x real time){'; ' + result.message if result.message else ''}")
            for statistics in (result.lateness, result.loops, result.coupling):
                if statistics is not None:
                    print(statistics)
            print(f"results: {result.csv}")
            for figure in figures:
                print(f"plot:    {figure}")
        return EXIT_OK
    partial = f"; results up to t={result.end_time:g} s in {result.csv}" if result.csv.is_file() else ""
    what = result.message if result.status == "interrupted" else f"{result.status}: {result.message}"
    print(f"auv-cosim: {one_line(what)}{partial}", file=sys.stderr)
    return 128 + result.signal if result.status == "interrupted" else EXIT_FAILED


def _validate(args: argparse.Namespace) -> int:
    from .validation import format_report, validate

    options = args.opt
    if options is None:
        beside = args.reference.with_suffix(".opt")
        options = beside if beside.is_file() else None
    report = validate(args.fmu, args.input, args.reference, options, args.out, args.exchange)
    if args.json:
        print_json({"fmu": report.fmu, "reference": args.reference, "passed": report.passed,
                    "experiment": report.experiment, "exchange": report.exchange,
                    "stopped_at": report.stopped.time if report.stopped else None,
                    "other_exchange_passes": report.other_exchange_passes,
                    "signals": [dataclasses.asdict(c) for c in report.checks], "plots": report.plots})
    else:
        print("\n".join(format_report(report, args.reference)))
    return EXIT_OK if report.passed else EXIT_FAILED


def _info(args: argparse.Namespace) -> int:
    from .fmu_import import read_fmu

    info = read_fmu(args.fmu)
    if args.json:
        print_json({"model_name": info.model_name, "identifier": info.identifier, "guid": info.guid,
                    "fmi_version": info.fmi_version,
                    "generation_tool": info.generation_tool, "description": info.description,
                    "default_experiment": info.default_experiment,
                    "variables": [{**dataclasses.asdict(v), "depends_on": list(info.feedthrough.get(v.name, ()))
                                   if v.causality == "output" else []} for v in info.variables.values()]})
        return EXIT_OK
    print(f"{info.model_name}  (identifier {info.identifier}, FMI {info.fmi_version}, "
          f"{info.generation_tool or 'unknown tool'})")
    if info.description:
        print(info.description)
    if info.default_experiment:
        print("default experiment: " + ", ".join(f"{k}={v:g}" for k, v in info.default_experiment.items()))
    rows: list[tuple[Any, ...]] = [("name", "causality", "type", "unit", "start", "depends on", "description")]
    for v in info.variables.values():
        depends = " ".join(info.feedthrough.get(v.name, ())) if v.causality == "output" else ""
        rows.append((v.name, v.causality, v.fmi_type or v.type, v.unit or "", v.start if v.start is not None else "",
                     depends, v.description))
    widths = [max(len(str(r[i])) for r in rows) for i in range(6)]
    for row in rows:
        print("  ".join(str(c).ljust(w) for c, w in zip(row, widths)) + "  " + str(row[6]))
    return EXIT_OK
