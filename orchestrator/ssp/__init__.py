"""SSP 1.0 exchange: export a wiring file as a .ssp archive, run a .ssp or .ssd.

`export_ssp` writes the archive (writer.py), `load_ssp` reads one back into a
`Wiring` (reader.py), and `unpacked_ssp` keeps a .ssp's unpacked files for as
long as a run needs them. docs/ssp.md describes the mapping and what other
SSP masters make of the files.
"""

from __future__ import annotations

import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from importlib import import_module
from pathlib import Path
from typing import Any

from ..core.stopping import removed_on_stop
from ..wiring import Wiring

SUFFIXES = (".ssp", ".ssd")

__all__ = ["SUFFIXES", "export_ssp", "load_ssp", "unpacked_ssp"]

# Loaded on first use (PEP 562): a run of a wiring file needs neither the reader nor the writer (lxml, 70 ms).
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
