"""`auv-cosim crosscheck DIR`: run the models of an FMI Cross-Check tree (validation/crosscheck.py)."""

from __future__ import annotations

import argparse
from dataclasses import asdict
from pathlib import Path
from typing import Any

from ..exits import EXIT_FAILED, EXIT_OK
from ..jsonout import json_option, print_json
from ..validation.crosscheck import TIMEOUT, platform, run_tree, summary_table


def register(sub: Any, common: argparse.ArgumentParser) -> None:
    parser = sub.add_parser("crosscheck", parents=[common], help="run the models of an FMI Cross-Check tree",
                            description="Validate every FMI 2.0 co-simulation model of an FMI Cross-Check tree "
                                        "(fmus/2.0/cs/<platform>/<tool>/<version>/<model>/) for this platform "
                                        "against its references and write the importing tool's result files "
                                        "(passed, failed or rejected, README.md, <model>_out.csv) under "
                                        "results/. Exit status 0 if every model passed, 1 otherwise.")
    parser.add_argument("tree", type=Path, metavar="DIR", help="the Cross-Check tree (its root or its fmus/ folder)")
    parser.add_argument("--results", type=Path, metavar="DIR",
                        help="where the results/ layout goes (default: DIR/results beside DIR/fmus)")
    parser.add_argument("--platform", default=None, help="platform folder to run (default: this machine's)")
    parser.add_argument("--exchange", choices=("consistent", "delayed"), default="consistent",
                        help="when outputs are read (as for validate; default: consistent)")
    parser.add_argument("--timeout", type=float, default=TIMEOUT, metavar="S",
                        help=f"seconds an FMI call may take before its model is failed (default: {TIMEOUT:g})")
    json_option(parser, "the outcomes")
    parser.set_defaults(handler=_crosscheck)


def _crosscheck(args: argparse.Namespace) -> int:
    root = args.tree.parent if args.tree.name == "fmus" else args.tree
    results = args.results or root / "results"
    outcomes = run_tree(args.tree, results, args.platform or platform(), args.exchange, args.timeout)
    if args.json:
        print_json([asdict(o) for o in outcomes])
    elif not args.quiet:
        print("\n".join(summary_table(outcomes)))
    return EXIT_OK if all(o.verdict == "passed" for o in outcomes) else EXIT_FAILED
