"""`auv-cosim info FMU`: an FMU's variables, causality, units and dependencies."""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path
from typing import Any

from ..exits import EXIT_OK
from ..jsonout import json_option, print_json


def register(sub: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    info = sub.add_parser("info", parents=[common], help="list an FMU's variables, causality and units")
    info.add_argument("fmu", type=Path, help="FMU file")
    json_option(info, "the FMU's interface")
    info.set_defaults(handler=_info)


def _info(args: argparse.Namespace) -> int:
    from ..slaves.description import read_fmu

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
