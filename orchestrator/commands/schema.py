"""`auv-cosim schema`: the JSON Schema of a wiring file, for editors (orchestrator/schema.py)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..exits import EXIT_OK


def register(sub: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    parser = sub.add_parser("schema", parents=[common], help="print the JSON Schema of a wiring file",
                            description="Print the JSON Schema (draft-07) that wiring files follow, made from "
                                        "the definitions the checks use, for an editor to complete and check "
                                        "them: with taplo or Even Better TOML, a first line "
                                        "`#:schema ./wiring.schema.json` (docs/wiring.md). The schema is JSON "
                                        "already, so --json prints the same.")
    parser.add_argument("-o", "--out", type=Path, metavar="FILE", help="write it to FILE instead of stdout")
    parser.add_argument("--json", action="store_true", help="print it as JSON (it is JSON already)")
    parser.set_defaults(handler=_schema)


def _schema(args: argparse.Namespace) -> int:
    from ..schema import schema_text

    if args.out is None:
        sys.stdout.write(schema_text())
        return EXIT_OK
    args.out.write_text(schema_text(), encoding="utf-8")
    if not args.quiet:
        print(f"schema: {args.out}", file=sys.stderr if args.json else sys.stdout)
    return EXIT_OK
