"""`auv-cosim sweep CAMPAIGN.toml`: run a campaign and write its summary."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    from ..jsonout import json_option

    parser = subparsers.add_parser(
        "sweep", parents=[common], help="run a campaign: a parameter sweep or Monte Carlo study of a wiring file",
        description="Run every case of a campaign file (TOML, see docs/campaigns.md) in parallel and write "
                    "cases/<id>/results.csv, summary.csv (one row per case) and summary.png into the output "
                    "folder. A rerun skips the cases already finished. Exit status 0 if every case ran, "
                    "1 if any failed.")
    parser.add_argument("campaign", type=Path, help="campaign file (.toml)")
    parser.add_argument("-o", "--out", type=Path, help="output folder (default: out/<campaign name>)")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, metavar="N",
                       help="local worker processes (default: one per core)")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help="run on an existing Dask cluster, e.g. tcp://127.0.0.1:8786; its workers must see "
                            "the FMUs and the output folder at the same paths")
    where.add_argument("--serial", action="store_true",
                       help="run the cases one after another in this process, without Dask")
    parser.add_argument("--no-plots", action="store_true", help="write summary.csv without summary.png")
    parser.add_argument("--fresh-instances", action="store_true",
                        help="instantiate every case's FMUs anew instead of resetting the worker's instances "
                             "(fmi2Reset) of its earlier cases: for an FMU whose reset is not to be trusted")
    parser.add_argument("--dry-run", action="store_true",
                        help="check the campaign and list its cases (id, name, settings, done or to run); run nothing")
    json_option(parser, "the sweep's summary")
    parser.set_defaults(handler=_sweep)


def _sweep(args: argparse.Namespace) -> int:
    from ..exits import EXIT_FAILED, EXIT_OK
    from ..jsonout import print_json
    from ..campaign.runner import run_campaign
    from ..campaign.spec import load_campaign

    campaign = load_campaign(args.campaign)
    out_dir = args.out or Path("out") / campaign.name
    if args.dry_run:
        return _list_cases(campaign, out_dir, args.json)
    say = (lambda text: None) if args.quiet else (lambda text: print(text, file=sys.stderr))
    result = run_campaign(campaign, out_dir, workers=args.workers, scheduler=args.scheduler, serial=args.serial,
                          reuse=not args.fresh_instances, plot=not args.no_plots, progress=not args.quiet and not args.json and sys.stderr.isatty(), say=say)
    if args.json:
        print_json({"cases": len(result.summary), "run": len(result.summary) - result.reused,
                    "reused": result.reused, "failed": result.failed, "wall_time": result.wall_time,
                    "summary": result.summary_csv, "plot": result.plot})
    elif not args.quiet:
        ran = len(result.summary) - result.reused
        print(f"{len(result.summary)} cases ({ran} run, {result.reused} from an earlier sweep) in "
              f"{result.wall_time:.1f} s: {len(result.summary) - len(result.failed)} ok, {len(result.failed)} failed")
        print(f"summary: {result.summary_csv}")
        if result.plot is not None:
            print(f"plot:    {result.plot}")
    if result.failed:
        print(f"auv-cosim: {len(result.failed)} of {len(result.summary)} cases failed; their errors are in "
              f"{result.summary_csv}", file=sys.stderr)
        return EXIT_FAILED
    return EXIT_OK


def _list_cases(campaign: Any, out_dir: Path, as_json: bool) -> int:
    from ..exits import EXIT_OK
    from ..jsonout import print_json
    from ..campaign.case import CaseTask, DamagedCase, finished_record

    cases = []
    for case in campaign.cases:
        try:
            finished = finished_record(CaseTask(campaign.wiring, case, campaign.metrics, out_dir / "cases" / case.id))
            state = "done" if finished is not None else "to run"
        except DamagedCase:
            state = "damaged: to run again"
        cases.append({"id": case.id, "name": case.name, "done": state == "done", "state": state,
                      "settings": case.settings})
    done = sum(case["done"] for case in cases)
    if as_json:
        print_json({"out": out_dir, "cases": cases, "done": done, "to_run": len(cases) - done})
        return EXIT_OK
    for case in cases:
        settings = " ".join(f"{key}={value}" for key, value in case["settings"].items())
        print(f"{case['id']}  {case['name']}  [{case['state']}]  {settings}")
    print(f"{len(campaign.cases)} cases: {done} done in {out_dir}, {len(campaign.cases) - done} to run")
    return EXIT_OK
