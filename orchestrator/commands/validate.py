"""`auv-cosim validate FMU --reference X_ref.csv`: one FMU against Cross-Check reference results."""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from ..exits import EXIT_FAILED, EXIT_OK
from ..jsonout import json_option, print_json


def register(sub: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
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


def _validate(args: argparse.Namespace) -> int:
    from ..validation.validate import format_report, validate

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
    elif not args.quiet:  # the exit status says whether it passed
        print("\n".join(format_report(report, args.reference)))
    return EXIT_OK if report.passed else EXIT_FAILED
