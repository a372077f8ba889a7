"""auv-cosim from Python (docs/python-api.md).

    import auv_cosim
    result = auv_cosim.simulate("examples/docking.toml", stop=60)
    result.df["plant.u"].plot()

`simulate` runs a wiring (a path, a dict or a `Wiring`) and returns a `Result`
(`.df`, `.units`, `.meta`, `.status`, `.reason`, the files); `sweep` runs a
campaign and returns its summary DataFrame; `read_results` reads a results file
of any format; bad input raises the typed errors that the command line prints
in one line. The master itself is `auv_cosim.orchestrator`, the AUV application
`auv_cosim.components`.
"""

from importlib import import_module
from typing import Any

__version__ = "0.1.0"

# Loaded on first use (PEP 562): `import auv_cosim` imports neither fmpy nor numpy nor pandas,
# as the command line's start-up must not (docs/reliability.md).
_HOMES = {
    "simulate": "api", "sweep": "api", "Result": "api", "load": "api",
    "Wiring": "wiring", "read_results": "results.formats", "wiring_schema": "schema",
    "UserError": "errors", "WiringError": "errors", "SimulationError": "errors",
}
__all__ = sorted(_HOMES)


def __getattr__(name: str) -> Any:
    if name not in _HOMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(import_module(f"auv_cosim.orchestrator.{_HOMES[name]}"), name)


def __dir__() -> list[str]:
    return [*__all__, "__version__"]
