"""auv-cosim orchestrator: a generic FMI 2.0/3.0 co-simulation master on fmpy.

One sub-package per concept, after libcosim's units, each floor importing
only the floors below it:

* bottom: `errors`, `exits`, `jsonout`, `plugins`, `cache`, and `wiring` (the file);
* `slaves`: importing a component and driving one instance of it (FMI 2.0,
  FMI 3.0, an isolated worker, a Python component, a signal source);
* `core`: the system structure, the master algorithm, manipulators and one
  run's life cycle;
* `results`: observers, the CSV and its metadata, tables and plots;
* `validation`, `campaign`, `ssp`: what is built on runs;
* `commands`: the command line, one module per command.
"""

from importlib import import_module
from typing import Any

__all__ = ["RunResult", "Wiring", "load_wiring", "prepare", "run", "with_overrides"]
__version__ = "0.1.0"

# Loaded on first use (PEP 562): the command line imports this package before it can
# handle Ctrl-C, so importing it must not import fmpy and numpy (docs/reliability.md).
_HOMES = {"RunResult": "core.execution", "prepare": "core.execution", "run": "core.execution",
          "Wiring": "wiring", "load_wiring": "wiring", "with_overrides": "wiring"}


def __getattr__(name: str) -> Any:
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(import_module(f".{_HOMES[name]}", __name__), name)
