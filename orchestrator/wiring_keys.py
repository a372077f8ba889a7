"""The keys of a wiring file: one definition that wiring.py checks files by and
schema.py turns into the JSON Schema that editors complete and check them with.

Each table's keys, their kinds, choices, defaults and bounds live here; what a
schema cannot say (stop after start, a step that fits the experiment, an FMU's
variables) stays in wiring.py and system.py.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any

NAME_PATTERN = r"^[A-Za-z_][A-Za-z0-9_]*$"  # components and sources
REFERENCE_PATTERN = r"^(?P<file>.+\.py):(?P<name>[A-Za-z_][A-Za-z0-9_]*)$"  # python = "file.py:ClassName"
ARROW_PATTERN = r"^\s*([^\s]+)\s*->\s*([^\s]+)\s*$"  # "a.y -> b.u"
FMI_INTEGER = (-(2**31), 2**31 - 1)  # fmi2Integer is a C int

INTERPOLATIONS = ("linear", "hold")
EXTRAPOLATIONS = ("hold", "error")


class MasterAlgorithm(StrEnum):
    """experiment.algorithm: how the slaves step (core/algorithm.py)."""

    JACOBI = "jacobi"
    GAUSS_SEIDEL = "gauss-seidel"


class ExchangeKind(StrEnum):
    """experiment.exchange: consistent values at a point, or each output read once after a step."""

    CONSISTENT = "consistent"
    DELAYED = "delayed"


class Initialization(StrEnum):
    """experiment.initialization: an exchange in initialization mode, or none."""

    EXCHANGE = "exchange"
    NONE = "none"


class Coupling(StrEnum):
    """experiment.coupling: explicit, or each step repeated from saved states until its inputs settle."""

    EXPLICIT = "explicit"
    ITERATIVE = "iterative"


class NanPolicy(StrEnum):
    """experiment.nan: what a NaN or Inf among the exchanged Real outputs does."""

    ERROR = "error"
    WARN = "warn"
    IGNORE = "ignore"


def _names(kind: type[StrEnum]) -> tuple[str, ...]:
    return tuple(member.value for member in kind)


ALGORITHMS, EXCHANGES, INITIALIZATIONS = _names(MasterAlgorithm), _names(ExchangeKind), _names(Initialization)
COUPLINGS, NAN_POLICIES = _names(Coupling), _names(NanPolicy)
SETTINGS = {"algorithm": MasterAlgorithm, "exchange": ExchangeKind, "initialization": Initialization,
            "coupling": Coupling, "nan": NanPolicy}  # Experiment's typed settings

FORMATS = ("csv", "mat", "parquet")  # orchestrator/results/formats.py
SOURCE_TYPES = ("Real", "Integer", "Boolean")


@dataclass(frozen=True)
class Key:
    """One key of a table. kind: number, integer, boolean, string, strings, path, scalars (a table
    of start values), texts (a table of strings), real_time (true, false or a factor),
    relaxation ("aitken" or a factor); `above` is an exclusive lower bound, `minimum` an integer's."""

    kind: str
    description: str
    default: Any = None
    required: bool = False
    choices: tuple[str, ...] = ()
    minimum: int | None = None
    above: float | None = None
    below: float | None = None
    pattern: str = ""


EXPERIMENT = {
    "start": Key("number", "start time [s]", 0.0),
    "stop": Key("number", "stop time [s]", required=True),
    "step": Key("number", "communication step [s]", required=True, above=0.0),
    "algorithm": Key("string", "master algorithm", "jacobi", choices=ALGORITHMS),
    "order": Key("strings", "component order under gauss-seidel", ()),
    "stop_when": Key("string", "a Boolean output (component.variable) whose true value ends the run", ""),
    "nan": Key("string", "what a non-finite exchanged value does", "error", choices=NAN_POLICIES),
    "init_iterations": Key("integer", "passes of the initial exchange", 20, minimum=1),
    "exchange": Key("string", "when outputs are read under jacobi", "consistent", choices=EXCHANGES),
    "initialization": Key("string", "exchange values in initialization mode, or not", "exchange",
                          choices=INITIALIZATIONS),
    "call_timeout": Key("number", "s an isolated FMU's call may take (docs/reliability.md)", above=0.0),
    "real_time": Key("real_time", "pace the run: true, or simulated s per wall-clock s", above=0.0),
    "fail_when": Key("string", "a Boolean output whose true value fails the run", ""),
    "loop_tolerance": Key("number", "algebraic loops: change allowed per pass, relative to max(1, |value|)",
                          1e-10, above=0.0, below=1.0),
    "loop_iterations": Key("integer", "algebraic loops: passes per communication point", 100, minimum=1),
    "loop_relaxation": Key("relaxation", "algebraic loops: \"aitken\" or a constant factor in (0, 2)", "aitken",
                           above=0.0, below=2.0),
    "coupling": Key("string", "explicit, or iterative: each step repeated until its inputs converge", "explicit",
                    choices=COUPLINGS),
}

COMPONENT = {
    "fmu": Key("path", "the FMU, relative to the wiring file"),
    "python": Key("string", "a Python component: \"file.py:ClassName\" (docs/python-components.md)",
                  pattern=REFERENCE_PATTERN),
    "parameters": Key("scalars", "start values of parameters and inputs by variable name", {}),
    "step_multiple": Key("integer", "step every n-th communication point", 1, minimum=1),
    "isolate": Key("boolean", "run the FMU in a worker process of its own (docs/reliability.md)"),
    "unconnected": Key("strings", "inputs meant to keep their start values, by name or glob: no warning", ()),
}

SOURCE = {
    "csv": Key("path", "a CSV time series: time first, then `name [unit]` columns"),
    "constant": Key("scalars", "constant signals by name", {}),
    "interpolation": Key("string", "Reals between samples", "linear", choices=INTERPOLATIONS),
    "extrapolation": Key("string", "before the first and after the last sample", "hold", choices=EXTRAPOLATIONS),
    "units": Key("texts", "column -> unit, where the header gives none", {}),
    "types": Key("texts", "column -> Real, Integer or Boolean (default Real)", {}, choices=SOURCE_TYPES),
}

CONNECTION = {
    "from": Key("string", "component.output, or a component with `variables`", required=True),
    "to": Key("string", "component.input, or a component with `variables`", required=True),
    "variables": Key("strings", "names connected from `from` to `to` alike"),
    "gain": Key("number", "target = gain * source + offset"),
    "offset": Key("number", "target = gain * source + offset"),
    "convert": Key("boolean", "convert between the two variables' units", False),
}

EVENT = {
    "time": Key("number", "when [s], inside the experiment", required=True),
    "set": Key("scalars", "\"component.variable\" = value", required=True),
}

OUTPUT = {
    "dir": Key("path", "output folder, relative to the wiring file (default: out/<wiring name>)"),
    "log": Key("strings", "columns to log, component.variable (default: every output)", ()),
    "plots": Key("boolean", "draw plots", True),
    "figures": Key("string", "an application's figures (a plugin name, docs/plugins.md)", ""),
    "interval": Key("number", "s between logged rows, a multiple of the step (default: every step)", above=0.0),
    "format": Key("string", "results file format (docs/wiring.md)", "csv", choices=FORMATS),
}

TOP_LEVEL = ("experiment", "components", "sources", "connections", "events", "output")
