"""SSP 1.0 exchange: export a wiring file as a .ssp archive, run a .ssp or .ssd.

`export_ssp` writes the archive (writer.py), `load_ssp` reads one back into a
`Wiring` (reader.py), and `unpacked_ssp` keeps a .ssp's unpacked files for as
long as a run needs them. docs/ssp.md describes the mapping and what other
SSP masters make of the files.
"""

from __future__ import annotations

import argparse
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from importlib import import_module
from pathlib import Path
from typing import Any

from ..stopping import removed_on_stop
from ..wiring import Wiring

SUFFIXES = (".ssp", ".ssd")

__all__ = ["SUFFIXES", "export_ssp", "load_ssp", "register", "unpacked_ssp"]

# Loaded on first use (PEP 562): every `auv-cosim` command imports this package to register
# `export-ssp`, and a run of a wiring file needs neither the reader nor the writer (lxml, 70 ms).
_HOMES = {"load_ssp": "reader", "export_ssp": "writer"}


def __getattr__(name: str) -> Any:
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(import_module(f".{_HOMES[name]}", __name__), name)


@contextmanager
def unpacked_ssp(path: Path, default_step: float | None = None,
                 default_stop: float | None = None) -> Iterator[Wiring]:
    """`load_ssp` with a private folder for a .ssp's files, removed when the block ends."""
    with tempfile.TemporaryDirectory(prefix="auvcosim_ssp_") as workdir, removed_on_stop(Path(workdir)):
        from .reader import load_ssp

        yield load_ssp(path, Path(workdir), default_step, default_stop)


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
    parser.set_defaults(handler=_export)


def _export(args: argparse.Namespace) -> int:
    from ..cli import EXIT_OK
    from ..wiring import load_wiring

    from .writer import export_ssp

    wiring = load_wiring(args.wiring)
    path = export_ssp(wiring, args.out or Path(f"{args.wiring.stem}.ssp"))
    components = ", ".join(f"{c.name} ({c.fmu.name})" for c in wiring.components.values())
    print(f"{path}: {len(wiring.components)} component(s): {components}; {len(wiring.connections)} connection(s)")
    print(f"run it with: auv-cosim run {path}")
    return EXIT_OK
