"""Wiring files: the TOML description of a system (schema in docs/wiring.md).

This module checks the file's shape only: keys, value types and ranges.
Whether the named FMUs and variables exist is `system.py`'s job, since it
needs the FMUs' model descriptions.
"""

from __future__ import annotations

import math
import re
import reprlib
import tomllib
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import Any

from . import plugins
from .errors import WiringError, did_you_mean, missing_file, printable
from .wiring_keys import (ARROW_PATTERN, COMPONENT, CONNECTION, EVENT, EXPERIMENT, FMI_INTEGER, NAME_PATTERN, OUTPUT,
                          REFERENCE_PATTERN, SETTINGS, SOURCE, Coupling, ExchangeKind, Initialization, Key,
                          MasterAlgorithm, NanPolicy)
from .wiring_keys import TOP_LEVEL as _TOP_LEVEL

TOP_LEVEL = set(_TOP_LEVEL)
STEP_TOLERANCE = 1e-9  # of a step: a remainder this small is rounding, not a shorter last step
MAX_STEPS = 2**31 - 1  # communication steps in one experiment
MAX_NESTING = 16  # levels of tables and lists in a wiring or campaign file
_NAME = re.compile(NAME_PATTERN)
_REFERENCE = re.compile(REFERENCE_PATTERN)
_ARROW = re.compile(ARROW_PATTERN)

Value = float | int | bool | str


@dataclass(frozen=True)
class Experiment:
    start: float = 0.0
    stop: float = 10.0
    step: float = 0.1
    algorithm: MasterAlgorithm = MasterAlgorithm.JACOBI
    order: tuple[str, ...] = ()
    stop_when: str = ""
    nan: NanPolicy = NanPolicy.ERROR
    init_iterations: int = 20
    exchange: ExchangeKind = ExchangeKind.CONSISTENT
    initialization: Initialization = Initialization.EXCHANGE
    call_timeout: float | None = None  # s an isolated FMU's call may take (docs/reliability.md)
    real_time: float | None = None  # pace the run: simulated s per wall-clock s (orchestrator/core/realtime.py)
    fail_when: str = ""  # a Boolean output whose true value fails the run (e.g. a failed mission)
    # algebraic loops (orchestrator/core/loops.py): change allowed per pass, relative to max(1, |value|)
    loop_tolerance: float = 1e-10
    loop_iterations: int = 100  # passes per communication point
    loop_relaxation: str | float = "aitken"  # or a constant factor in (0, 2)
    coupling: Coupling = Coupling.EXPLICIT  # or iterative: each step repeated with rollback until its inputs converge

    def __post_init__(self) -> None:
        """The typed settings from their names, as a wiring or SSP file gives them (ValueError if none)."""
        for name, kind in SETTINGS.items():
            object.__setattr__(self, name, kind(getattr(self, name)))

    @cached_property  # read at every step
    def steps(self) -> int:
        """Number of communication steps; the last one is shortened to end at stop."""
        return max(0, math.ceil((self.stop - self.start) / self.step - STEP_TOLERANCE))

    def time(self, k: int) -> float:
        """Communication point k: start + k*step, computed; the last point is stop itself."""
        return self.stop if k >= self.steps else self.start + k * self.step

    def span(self, k: int, m: int = 1) -> float:
        """The step from point k over m points, cut at stop. A last step that a whole number of
        steps reaches keeps the size m*step, what other masters step; a remainder ends at stop."""
        j = min(k + m, self.steps)
        if j < self.steps or abs((self.stop - self.start) / self.step - self.steps) <= STEP_TOLERANCE:
            return (j - k) * self.step
        t = self.time(k)
        h = self.stop - t
        while t + h > self.stop:  # rounding must not take an FMU past stop
            h = math.nextafter(h, 0.0)
        return h

    def stop_time(self, m: int = 1) -> float:
        """The stopTime for an FMU that steps every m points: stop, or the end of its last step if
        the rounding of a whole number of steps takes that an ulp or so beyond stop."""
        k = (self.steps - 1) // m * m
        return max(self.stop, self.time(k) + self.span(k, m))


@dataclass(frozen=True)
class Component:
    name: str
    fmu: Path
    parameters: dict[str, Value]
    step_multiple: int = 1
    isolate: bool | None = None  # in a worker process of its own; None: the default (docs/reliability.md)
    python_class: str | None = None  # a Python component: the class in the .py file `fmu` (python_component.py)
    unconnected: tuple[str, ...] = ()  # inputs meant to keep their start values (names or globs): not warned of
    # where a parameter's value came from when not from the wiring file: name -> (source, key),
    # e.g. ("command line", "--set plant.u0=fast"), so that an error names it
    origins: dict[str, tuple[str, str]] = field(default_factory=dict)

    def origin(self, parameter: str, wiring_source: str) -> tuple[str, str]:
        """The (source, key) an error about a parameter's value names."""
        return self.origins.get(parameter, (wiring_source, f"components.{self.name}.parameters.{parameter}"))


@dataclass(frozen=True)
class Connection:
    source: str  # "component.variable"
    target: str
    key: str  # where it was written, for error messages
    gain: float | None = None
    offset: float | None = None
    convert: bool = False


@dataclass(frozen=True)
class Event:
    time: float
    assignments: dict[str, Value]
    key: str



@dataclass(frozen=True)
class Output:
    dir: Path | None = None
    log: tuple[str, ...] = ()
    plots: bool = True
    figures: str = ""
    interval: float | None = None  # s between logged rows, a multiple of the step; None: every step
    format: str = "csv"  # of the results file: csv, mat or parquet (orchestrator/results/formats.py)

    def every(self, step: float) -> int:
        """Log every n-th communication point; raises ValueError if interval is no multiple of the step."""
        if self.interval is None:
            return 1
        n = round(self.interval / step)
        if n < 1 or abs(n * step - self.interval) > 1e-9 * self.interval:
            raise ValueError(f"{self.interval:g} s is not a multiple of the step ({step:g} s)")
        return n


@dataclass(frozen=True)
class Source:
    """Signals that no FMU computes: a CSV time series or constants (orchestrator/slaves/sources.py)."""

    name: str
    csv: Path | None  # first column time, then one column per signal, `name [unit]` headers
    constant: dict[str, Value] = field(default_factory=dict)
    interpolation: str = "linear"  # Reals between samples: linear, or hold the last sample
    extrapolation: str = "hold"  # before the first / after the last sample: hold, or error
    units: dict[str, str] = field(default_factory=dict)  # column -> unit, where the header gives none
    types: dict[str, str] = field(default_factory=dict)  # column -> Real, Integer or Boolean (default Real)


@dataclass(frozen=True)
class Wiring:
    source: Path
    experiment: Experiment
    components: dict[str, Component]
    connections: tuple[Connection, ...]
    events: tuple[Event, ...] = ()
    output: Output = field(default_factory=Output)
    sources: dict[str, Source] = field(default_factory=dict)

    def step_multiple(self, name: str) -> int:
        """A component's step multiple; a source is read at every communication point."""
        component = self.components.get(name)
        return component.step_multiple if component is not None else 1


def read_toml(path: Path, what: str) -> dict[str, Any]:
    """A TOML file's tables; a WiringError names the file and says what is wrong with it."""
    source = str(path)
    problem = missing_file(path, what)
    if problem:
        hint = "`auv-cosim examples DIR` copies the examples into DIR" if problem.startswith("no such") else ""
        raise WiringError(printable(path), "", problem, hint)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise WiringError(source, "", f"not valid TOML: {exc}") from None
    except UnicodeDecodeError as exc:
        raise WiringError(source, "", f"not UTF-8 text: {exc}") from None
    except RecursionError:  # tomllib recurses once per level of nested arrays and inline tables
        data = None
    if data is None or _nesting(data) > MAX_NESTING:
        raise WiringError(source, "", f"tables and lists nested more than {MAX_NESTING} levels deep",
                          f"no {what} file needs more than a few")
    return data


def _nesting(value: Any) -> int:
    """How deep tables and lists nest in a TOML document (without recursion: it may be deep)."""
    deepest, stack = 0, [(value, 0)]
    while stack:
        item, depth = stack.pop()
        deepest = max(deepest, depth)
        if depth <= MAX_NESTING:
            children = item.values() if isinstance(item, dict) else item if isinstance(item, list) else ()
            stack += [(child, depth + 1) for child in children]
    return deepest


def load_wiring(path: Path | str) -> Wiring:
    """Parse and shape-check a wiring file; raises WiringError naming file and key."""
    path = Path(path)
    return parse_wiring(read_toml(path, "wiring"), path)


def parse_wiring(data: dict[str, Any], path: Path, source: str = "") -> Wiring:
    """A wiring from its tables; relative paths are from path's folder, errors name `source` (default: path)."""
    reader = TableReader(source or str(path))
    reader.keys("", data, TOP_LEVEL)
    experiment = _experiment(reader, reader.table("experiment", data.get("experiment", {})))
    components = _components(reader, data.get("components"), path.parent)
    connections = _connections(reader, data.get("connections", []))
    events = _events(reader, data.get("events", []), experiment)
    output = _output(reader, reader.table("output", data.get("output", {})), path.parent)
    sources = _sources(reader, reader.table("sources", data.get("sources", {})), path.parent, components)
    return Wiring(path, experiment, components, tuple(connections), tuple(events), output, sources)


def with_overrides(wiring: Wiring, stop: float | None = None, step: float | None = None,
                   settings: list[str] = (), origins: dict[str, tuple[str, str]] | None = None,
                   real_time: float | None = None, results_format: str | None = None) -> Wiring:
    """Apply the command line's --stop, --step, --set comp.name=value, --real-time and --format. An error
    names the option, or, for a setting listed in origins ("comp.name" -> (source, key)), where it was given."""
    reader = TableReader("command line")
    experiment = wiring.experiment
    given = []
    if stop is not None:
        experiment = replace(experiment, stop=reader.number("--stop", stop))
        given.append(f"--stop {stop:g}")
    if step is not None:
        experiment = replace(experiment, step=reader.number("--step", step))
        given.append(f"--step {step:g}")
    if given:
        _check_times(reader, experiment, " ".join(given))
    if real_time is not None:
        experiment = replace(experiment, real_time=_real_time(reader, "--real-time", real_time))
    if real_time is not None or given:
        _check_pace(reader, experiment, "--real-time" if real_time is not None else " ".join(given))
    output = wiring.output
    if results_format is not None:
        output = replace(output, format=reader.string("--format", results_format, OUTPUT["format"].choices))
    components = dict(wiring.components)
    for setting in settings:
        target, sep, text = setting.partition("=")
        component, dot, name = target.strip().partition(".")
        source, key = (origins or {}).get(target.strip(), ("command line", f"--set {setting}"))
        if not sep or not dot or not name:
            raise WiringError(source, key, "expected COMPONENT.NAME=VALUE", "for example --set plant.u0=1.3")
        if component not in components:
            raise WiringError(source, key, f"unknown component {component!r}", did_you_mean(component, components))
        old = components[component]
        components[component] = replace(old, parameters={**old.parameters, name: text.strip()},
                                        origins={**old.origins, name: (source, key)})
    return replace(wiring, experiment=experiment, components=components, output=output)


class TableReader:
    """Typed access to TOML values, raising WiringError with the key path."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, key: str, message: str, hint: str = "") -> WiringError:
        return WiringError(self.source, key, message, hint)

    def keys(self, where: str, table: dict[str, Any], allowed: set[str]) -> None:
        for key in table:
            if key not in allowed:
                name = f"{where}.{key}" if where else key
                hint = did_you_mean(key, allowed)
                if where and key in TOP_LEVEL:
                    hint = (f"in TOML a key after the [{where}] header belongs to that table; "
                            f"move {key} above the first [table] header")
                raise self.fail(name, "unknown key", hint)

    def get(self, where: str, table: dict[str, Any], name: str, spec: Key, base: Path | None = None) -> Any:
        """Key `name` of the table at `where`, checked by its definition (wiring_keys.py), or its default."""
        key = f"{where}.{name}"
        if name not in table:
            if spec.required:
                raise self.fail(key, "missing")
            return dict(spec.default) if isinstance(spec.default, dict) else spec.default
        value = table[name]
        if spec.kind == "number":
            return self.number(key, value)
        if spec.kind == "integer":
            return self.integer(key, value, spec.minimum)
        if spec.kind == "boolean":
            return self.boolean(key, value)
        if spec.kind == "string":
            return self.string(key, value, spec.choices)
        if spec.kind == "strings":
            return self.strings(key, value)
        if spec.kind == "path":
            return self.path(key, value, base)
        if spec.kind == "real_time":
            return _real_time(self, key, value)
        if spec.kind == "relaxation":
            return _relaxation(self, key, value)
        table = self.table(key, value)  # scalars, texts: what each entry must be is the caller's to check
        for entry, text in table.items() if spec.kind == "texts" else ():
            self.string(f"{key}.{entry}", text, spec.choices)
        return dict(table)

    def table(self, key: str, value: Any) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(key, f"expected a table, got {type(value).__name__}")
        return value

    def number(self, key: str, value: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not finite_float(value):
            raise self.fail(key, f"expected a finite number, got {shown(value)}")
        return float(value)

    def integer(self, key: str, value: Any, minimum: int, maximum: int = FMI_INTEGER[1]) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or not minimum <= value <= maximum:
            raise self.fail(key, f"expected an integer from {minimum} to {maximum}, got {shown(value)}")
        return value

    def boolean(self, key: str, value: Any) -> bool:
        if not isinstance(value, bool):
            raise self.fail(key, f"expected true or false, got {value!r}")
        return value

    def string(self, key: str, value: Any, choices: tuple[str, ...] = ()) -> str:
        if not isinstance(value, str):
            raise self.fail(key, f"expected a string, got {shown(value)}")
        if choices and value not in choices:
            raise self.fail(key, f"{shown(value)} is not one of {', '.join(choices)}", did_you_mean(value, choices))
        return value

    def path(self, key: str, value: Any, base: Path) -> Path:
        """A path relative to the file's folder, made absolute."""
        text = self.string(key, value)
        if "\0" in text:
            raise self.fail(key, "the path contains a NUL character")
        try:
            return (base / text).resolve()
        except OSError as exc:  # e.g. a name too long for the file system
            raise self.fail(key, f"{exc.strerror or exc}: {shown(text)}") from None

    def scalar(self, key: str, value: Any) -> Value:
        """A start value: a number, boolean or string (what it must be is the FMU's to say)."""
        if isinstance(value, dict):
            raise self.fail(key, f"expected a number, boolean or string, got the table {shown(value)}",
                            'quote a name with a dot in it: "component.name" = value')
        if not isinstance(value, (bool, int, float, str)):
            raise self.fail(key, f"expected a number, boolean or string, got {shown(value)}")
        return value

    def strings(self, key: str, value: Any) -> tuple[str, ...]:
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise self.fail(key, f"expected a list of strings, got {shown(value)}")
        return tuple(value)


def finite_float(value: float | int) -> bool:
    """Whether a number is a finite double (an int of 400 digits is not)."""
    try:
        return math.isfinite(value)
    except OverflowError:
        return False


def shown(value: Any) -> str:
    """A value as an error message quotes it: its repr, shortened if long or deeply nested."""
    return _SHORT_REPR.repr(value)


_SHORT_REPR = reprlib.Repr()
_SHORT_REPR.maxlevel, _SHORT_REPR.maxstring, _SHORT_REPR.maxlong, _SHORT_REPR.maxother = 3, 60, 40, 60


def _check_times(reader: TableReader, e: Experiment, key: str) -> None:
    for name in ("start", "stop", "step"):
        if not finite_float(getattr(e, name)):
            raise reader.fail(key, f"{name} must be a finite number, got {getattr(e, name)}")
    if e.step <= EXPERIMENT["step"].above:
        raise reader.fail(key, f"step must be > 0, got {e.step:g}")
    if e.stop <= e.start:
        raise reader.fail(key, f"stop ({e.stop:g}) must be after start ({e.start:g})")
    if e.step > e.stop - e.start:
        raise reader.fail(key, f"step ({e.step:g} s) is longer than the experiment ({e.start:g} s to {e.stop:g} s)",
                          "shorten the step or run longer")
    if (e.stop - e.start) / e.step > MAX_STEPS:
        raise reader.fail(key, f"{e.start:g} s to {e.stop:g} s in steps of {e.step:g} s is more than "
                          f"{MAX_STEPS} steps", "take a longer step or a shorter experiment")
    if e.step < math.ulp(max(abs(e.start), abs(e.stop))) * 2**20:
        raise reader.fail(key, f"step ({e.step:g} s) is too small for times of {max(abs(e.start), abs(e.stop)):g} s: "
                          "the time points would round", "start nearer 0 or take a longer step")


MAX_PACED_WALL_TIME = 1e9  # s (32 years): a paced run planned longer is a mistyped factor


def _check_pace(reader: TableReader, e: Experiment, key: str) -> None:
    """A paced run must end within MAX_PACED_WALL_TIME of the wall clock (and sleep no longer)."""
    if e.real_time is not None and (e.stop - e.start) / e.real_time > MAX_PACED_WALL_TIME:
        raise reader.fail(key, f"real time x{e.real_time:g} would take {(e.stop - e.start) / e.real_time:.3g} s of "
                          f"wall time for {e.stop - e.start:g} s simulated, more than {MAX_PACED_WALL_TIME:g} s",
                          "give a factor nearer 1, which is real time")


def _real_time(r: TableReader, key: str, value: Any) -> float | None:
    """true (real time), false (as fast as it goes) or a factor > 0."""
    if isinstance(value, bool):
        return 1.0 if value else None
    factor = r.number(key, value)
    if factor <= 0:
        raise r.fail(key, f"must be > 0 (simulated s per wall-clock s), got {factor:g}", "1 is real time")
    return factor


def _relaxation(r: TableReader, key: str, value: Any) -> str | float:
    """"aitken", or a constant under-/over-relaxation factor: 1 is plain fixed-point iteration."""
    return r.string(key, value, ("aitken",)) if isinstance(value, str) else r.number(key, value)


def loop_problem(tolerance: float, relaxation: str | float) -> tuple[str, str, str] | None:
    """(setting, problem, hint) of an algebraic-loop setting out of range: wiring files and SSP share it."""
    bounds = EXPERIMENT["loop_tolerance"]
    if not bounds.above < tolerance < bounds.below:
        return "loop_tolerance", f"must be > {bounds.above:g} and < {bounds.below:g}, got {tolerance:g}", "e.g. 1e-10"
    bounds = EXPERIMENT["loop_relaxation"]
    if not isinstance(relaxation, str) and not bounds.above < relaxation < bounds.below:
        return ("loop_relaxation", f"a constant relaxation must be > {bounds.above:g} and < {bounds.below:g}, "
                f"got {relaxation:g}", '"aitken" adapts it; 1 is plain iteration')
    return None


def _experiment(r: TableReader, t: dict[str, Any]) -> Experiment:
    r.keys("experiment", t, set(EXPERIMENT))
    for required in ("stop", "step"):
        if required not in t:
            raise r.fail(f"experiment.{required}", "missing", "every wiring file sets experiment.stop and .step in s")
    e = Experiment(**{name: r.get("experiment", t, name, spec) for name, spec in EXPERIMENT.items()})
    problem = loop_problem(e.loop_tolerance, e.loop_relaxation)
    if problem:
        raise r.fail(f"experiment.{problem[0]}", *problem[1:])
    if e.call_timeout is not None and e.call_timeout <= EXPERIMENT["call_timeout"].above:
        raise r.fail("experiment.call_timeout", f"must be > 0 s, got {e.call_timeout:g}", "leave it out for no limit")
    _check_times(r, e, "experiment")
    _check_pace(r, e, "experiment.real_time")
    if e.order and e.algorithm is not MasterAlgorithm.GAUSS_SEIDEL:
        raise r.fail("experiment.order", "an explicit order only applies to algorithm = \"gauss-seidel\"")
    if e.exchange is ExchangeKind.DELAYED and e.algorithm is not MasterAlgorithm.JACOBI:
        raise r.fail("experiment.exchange", "the delayed exchange only applies to algorithm = \"jacobi\"")
    if e.coupling is Coupling.ITERATIVE and (e.algorithm is not MasterAlgorithm.JACOBI
                                             or e.exchange is not ExchangeKind.CONSISTENT):
        raise r.fail("experiment.coupling", "iterative coupling applies to algorithm = \"jacobi\" with the "
                     "consistent exchange")
    return e


def _components(r: TableReader, value: Any, base: Path) -> dict[str, Component]:
    if value is None:
        raise r.fail("components", "missing", "add a [components.NAME] table with fmu = \"path/to.fmu\"")
    table = r.table("components", value)
    if not table:
        raise r.fail("components", "no components defined")
    components = {}
    for name, spec in table.items():
        key = f"components.{name}"
        if not _NAME.match(name):
            raise r.fail(key, "component names must be identifiers (letters, digits, _; no dots)")
        spec = r.table(key, spec)
        r.keys(key, spec, set(COMPONENT))
        path, python_class = _model(r, key, spec, base)
        parameters = r.get(key, spec, "parameters", COMPONENT["parameters"])
        for pname, pvalue in parameters.items():
            r.scalar(f"{key}.parameters.{pname}", pvalue)
        components[name] = Component(
            name=name,
            fmu=path,
            parameters=parameters,
            step_multiple=r.get(key, spec, "step_multiple", COMPONENT["step_multiple"]),
            isolate=r.get(key, spec, "isolate", COMPONENT["isolate"]),
            python_class=python_class,
            unconnected=tuple(r.get(key, spec, "unconnected", COMPONENT["unconnected"])),
        )
        if python_class and components[name].isolate:
            raise r.fail(f"{key}.isolate", "a Python component runs in the master's process",
                         "build it into an FMU with `auv-cosim build FILE.py:CLASS` to isolate it")
    return components


def parse_reference(text: str) -> tuple[str, str]:
    """("path/to/file.py", "ClassName") from "path/to/file.py:ClassName"; ValueError if malformed."""
    match = _REFERENCE.match(text.strip())
    if match is None:
        raise ValueError(f"{text!r} is not FILE.py:ClassName")
    return match["file"], match["name"]


def _model(r: TableReader, key: str, spec: dict[str, Any], base: Path) -> tuple[Path, str | None]:
    """An FMU's path, or a Python component's file and class (`python = "file.py:ClassName"`)."""
    if "fmu" in spec and "python" in spec:
        raise r.fail(key, "give fmu or python, not both")
    if "python" in spec:
        text = r.string(f"{key}.python", spec["python"])
        try:
            file, name = parse_reference(text)
        except ValueError as exc:
            raise r.fail(f"{key}.python", str(exc), "write python = \"path/to/file.py:ClassName\"") from None
        return r.path(f"{key}.python", file, base), name
    if "fmu" not in spec:
        raise r.fail(f"{key}.fmu", "missing", "give the FMU path relative to the wiring file, "
                                              "or python = \"file.py:ClassName\" for a Python component")
    return r.path(f"{key}.fmu", spec["fmu"], base), None


def _sources(r: TableReader, table: dict[str, Any], base: Path, components: dict[str, Component]) -> dict[str, Source]:
    sources = {}
    for name, spec in table.items():
        key = f"sources.{name}"
        if not _NAME.match(name):
            raise r.fail(key, "source names must be identifiers (letters, digits, _; no dots)")
        if name in components:
            raise r.fail(key, f"a component is named {name!r} too", "give the source a name of its own")
        spec = r.table(key, spec)
        r.keys(key, spec, set(SOURCE))
        if ("csv" in spec) == ("constant" in spec):
            raise r.fail(key, "give either csv = \"file.csv\" or constant = { NAME = value, ... }")
        constant = r.get(key, spec, "constant", SOURCE["constant"])
        for signal, value in constant.items():
            if not isinstance(value, (bool, int, float, str)) or (isinstance(value, float) and not math.isfinite(value)):
                raise r.fail(f"{key}.constant.{signal}", f"expected a finite number, a boolean or a string, got {value!r}")
        values = {field_name: r.get(key, spec, field_name, definition, base)
                  for field_name, definition in SOURCE.items() if field_name != "constant"}
        sources[name] = Source(name=name, constant=constant, **values)
    return sources


def _connections(r: TableReader, value: Any) -> list[Connection]:
    if not isinstance(value, list):
        raise r.fail("connections", "expected a list of \"a.x -> b.y\" strings or {from, to} tables")
    connections = []
    for i, item in enumerate(value):
        key = f"connections[{i}]"
        if isinstance(item, str):
            match = _ARROW.match(item)
            if not match:
                raise r.fail(key, f"cannot read {shown(item)}", "write \"component.output -> component.input\"")
            connections.append(Connection(match[1], match[2], key))
            continue
        item = r.table(key, item)
        r.keys(key, item, set(CONNECTION))
        source, target, names, gain, offset, convert = (r.get(key, item, name, spec) for name, spec in CONNECTION.items())
        if convert and (gain is not None or offset is not None):
            raise r.fail(key, "give either convert = true or an explicit gain/offset, not both")
        if names is not None:
            if "." in source or "." in target:
                raise r.fail(key, "with 'variables', from and to name components only", "e.g. from = \"plant\"")
            connections += [Connection(f"{source}.{n}", f"{target}.{n}", key, gain, offset, convert) for n in names]
        else:
            connections.append(Connection(source, target, key, gain, offset, convert))
    return connections


def _events(r: TableReader, value: Any, experiment: Experiment) -> list[Event]:
    if not isinstance(value, list):
        raise r.fail("events", "expected a list of [[events]] tables with time and set")
    events = []
    for i, item in enumerate(value):
        key = f"events[{i}]"
        item = r.table(key, item)
        r.keys(key, item, set(EVENT))
        if any(name not in item for name in EVENT):
            raise r.fail(key, "an event needs time and set", "e.g. time = 10.0, set = { \"controller.psi_d\" = 1.05 }")
        time = r.get(key, item, "time", EVENT["time"])
        if not experiment.start <= time <= experiment.stop:
            raise r.fail(f"{key}.time", f"{time:g} s lies outside the experiment [{experiment.start:g}, {experiment.stop:g}]")
        assignments = r.get(key, item, "set", EVENT["set"])
        if not assignments:
            raise r.fail(f"{key}.set", "sets nothing")
        for ref, assigned in assignments.items():
            r.scalar(f"{key}.set.{ref}", assigned)
        events.append(Event(time, dict(assignments), key))
    return sorted(events, key=lambda e: e.time)


def _output(r: TableReader, t: dict[str, Any], base: Path) -> Output:
    r.keys("output", t, set(OUTPUT))
    figures = OUTPUT["figures"]
    if "figures" in t:  # the choices are the installed figure plugins
        figures = Key(figures.kind, figures.description, figures.default, choices=tuple(plugins.names("figures")))
    output = Output(**{name: r.get("output", t, name, figures if name == "figures" else spec, base)
                       for name, spec in OUTPUT.items()})
    if output.interval is not None and output.interval <= OUTPUT["interval"].above:
        raise r.fail("output.interval", f"must be > 0 s, got {output.interval:g}")
    return output
