"""`auv-cosim export-ssp WIRING`: a wiring file's system as an SSP 1.0 archive (docs/ssp.md)."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..exits import EXIT_OK
from ..jsonout import json_option, print_json


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    parser = subparsers.add_parser(
        "export-ssp", parents=[common], help="write a wiring file's system as an SSP 1.0 archive (.ssp)",
        description="Check a wiring file against its FMUs and write SystemStructure.ssd, the FMUs and one "
                    "parameter set per component into one .ssp archive, for other SSP tools (fmpy, libcosim, "
                    "OMSimulator) and for `auv-cosim run system.ssp`. See docs/ssp.md for what each tool "
                    "makes of it.")
    parser.add_argument("wiring", type=Path, help="wiring file (.toml)")
    parser.add_argument("-o", "--out", type=Path, metavar="SSP",
                        help="archive to write (default: <wiring name>.ssp in the current folder)")
    json_option(parser, "the archive and its system")
    parser.set_defaults(handler=_export)


def _export(args: argparse.Namespace) -> int:
    from ..ssp.writer import export_ssp
    from ..wiring import load_wiring

    wiring = load_wiring(args.wiring)
    path = export_ssp(wiring, args.out or Path(f"{args.wiring.stem}.ssp"))
    if args.json:
        print_json({"ssp": path, "components": {c.name: c.fmu.name for c in wiring.components.values()},
                    "connections": len(wiring.connections)})
        return EXIT_OK
    if args.quiet:
        return EXIT_OK
    components = ", ".join(f"{c.name} ({c.fmu.name})" for c in wiring.components.values())
    print(f"{path}: {len(wiring.components)} component(s): {components}; {len(wiring.connections)} connection(s)")
    print(f"run it with: auv-cosim run {path}")
    return EXIT_OK
