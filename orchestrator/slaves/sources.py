"""Signal sources: recorded data or constants as outputs of the system, with no FMU to write.

A ``[sources.NAME]`` table of a wiring file becomes a participant named NAME
whose outputs are the columns of a CSV file (time first) or the keys of a
``constant`` table. It has an `FmuInfo` like any FMU, so connections, logging
and the type and unit checks treat ``NAME.column`` as any other output, and a
`SourceInstance` that the master steps like an FMU instance: its outputs are
the signals at the instance's time.

* CSV headers are ``name`` or ``name [unit]`` (a ``units`` table may give the
  unit instead); columns are Real unless ``types`` says Integer or Boolean;
  Boolean cells are true/false, 1/0 or 1.0/0.0.
* Reals are interpolated linearly between samples, or held at the last sample
  with ``interpolation = "hold"``; Integers and Booleans are always held. Two
  rows with the same time make a jump: from that time on, the later row holds.
* Before the first and after the last sample the values are held, or, with
  ``extrapolation = "error"``, the run fails at the first such time.
"""

from __future__ import annotations

import bisect
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import SimulationError, UserError, WiringError, cut, missing_file, printable
from ..readers import csv_rows
from .description import FmuInfo, Variable
from .buffers import make_buffers
from .protocol import COMPLETE, StepResult
from ..wiring import Source, Value

_HEADER = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(?:\[([^\]]*)\])?\s*$")
_TRUE, _FALSE = ("true", "1", "1.0"), ("false", "0", "0.0")


@dataclass(frozen=True)
class Signals:
    """A source's samples: one time axis, one list of values per signal."""

    times: tuple[float, ...]
    values: dict[str, tuple[Value, ...]]


def read_source(source: Source, wiring: Path) -> tuple[FmuInfo, Signals]:
    """The source's interface and samples; a WiringError names the file, the line and the column."""
    where = f"sources.{source.name}"
    if source.csv is None:
        signals = Signals((0.0,), {name: (value,) for name, value in source.constant.items()})
        kinds = {name: _kind_of(value) for name, value in source.constant.items()}
        units = dict(source.units)
        path = wiring
    else:
        signals, kinds, units = _read_csv(source, wiring, where)
        path = source.csv
    unknown = sorted((set(source.units) | set(source.types)) - set(signals.values))
    if unknown:
        raise WiringError(str(wiring), f"{where}.units" if unknown[0] in source.units else f"{where}.types",
                          f"{unknown[0]!r} is none of the source's signals", f"signals: {', '.join(signals.values)}")
    variables = {name: Variable(name, i, kinds[name], "output", "continuous" if kinds[name] == "Real" else "discrete",
                                units.get(name) if kinds[name] == "Real" else None, None, f"source {source.name}")
                 for i, name in enumerate(signals.values)}
    info = FmuInfo(path, source.name, f"source {source.name}", "", "auv-cosim source", "", variables,
                   {name: () for name in variables}, {})
    return info, signals


def _kind_of(value: Value) -> str:
    if isinstance(value, bool):
        return "Boolean"
    return "String" if isinstance(value, str) else "Real"


def _read_csv(source: Source, wiring: Path, where: str) -> tuple[Signals, dict[str, str], dict[str, str]]:
    rows = _rows(source.csv, wiring, where)
    names, units = _header(rows[0], source.csv, dict(source.units))
    kinds = {name: source.types.get(name, "Real") for name in names}
    return _samples(rows, names, kinds, source.csv), kinds, units


def _rows(path: Path, wiring: Path, where: str) -> list[list[str]]:
    """The file's rows, with at least a header of time and one signal."""
    problem = missing_file(path, "CSV")
    if problem:
        raise WiringError(str(wiring), f"{where}.csv", f"{cut(printable(path))}: {problem}")
    try:
        rows = csv_rows(path, "CSV")
    except UserError as exc:
        raise WiringError(str(wiring), f"{where}.csv", str(exc)) from None
    if not rows or len(rows[0]) < 2:
        separated = next((s for s in ";\t|" if rows and rows[0] and s in rows[0][0]), None)
        hint = f"its cells are separated by {separated!r}: write commas" if separated else ""
        raise WiringError(str(path), "line 1", "a source needs a header: time, then one column per signal, "
                          "separated by commas", hint)
    return rows


def _header(header: list[str], path: Path, units: dict[str, str]) -> tuple[list[str], dict[str, str]]:
    """The signals' names, and their units where the wiring gives none: `name [unit]`."""
    names: list[str] = []
    for cell in header[1:]:
        match = _HEADER.match(cell)
        if match is None:
            raise WiringError(str(path), "line 1", f"cannot read the column name {cut(repr(cell))}",
                              "write name or name [unit]")
        if match[1] in names:
            raise WiringError(str(path), "line 1", f"the column {cut(repr(match[1]))} appears twice")
        names.append(match[1])
        if match[2]:
            units.setdefault(match[1], match[2].strip())
    return names, units


def _samples(rows: list[list[str]], names: list[str], kinds: dict[str, str], path: Path) -> Signals:
    """The rows after the header as signals: times in order, each cell of its column's type."""
    body = [(number, row) for number, row in enumerate(rows[1:], 2) if row]
    if not body:
        raise WiringError(str(path), "line 2", "no samples", "give at least one row: time, values")
    times: list[float] = []
    columns: dict[str, list[Value]] = {name: [] for name in names}
    for number, row in body:
        if len(row) != len(names) + 1:
            raise WiringError(str(path), f"line {number}", f"{len(row)} cells, the header has {len(names) + 1}")
        t = _number(row[0], path, number, "time")
        if times and t < times[-1]:
            raise WiringError(str(path), f"line {number}", f"time {t:g} s comes after {times[-1]:g} s",
                              "sort the rows by time")
        times.append(t)
        for name, cell in zip(names, row[1:]):
            columns[name].append(_cell(cell, kinds[name], path, number, name))
    return Signals(tuple(times), {name: tuple(v) for name, v in columns.items()})


def _number(cell: str, path: Path, line: int, column: str) -> float:
    try:
        value = float(cell)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise WiringError(str(path), f"line {line}", f"{column}: {cut(repr(cell))} is not a finite number")
    return value


def _cell(cell: str, kind: str, path: Path, line: int, column: str) -> Value:
    if kind == "Boolean":
        text = cell.strip().lower()
        if text in _TRUE or text in _FALSE:
            return text in _TRUE
        raise WiringError(str(path), f"line {line}", f"{column}: {cut(repr(cell))} is not true/false, 1/0 or 1.0/0.0")
    value = _number(cell, path, line, column)
    if kind == "Integer":
        if not value.is_integer():
            raise WiringError(str(path), f"line {line}", f"{column}: {cut(repr(cell))} is not an Integer")
        return int(value)
    return value


class SourceInstance:
    """A source, a `Slave` (protocol.py) like an FMU instance: outputs at the instance's time.
    Its state is that time, which it saves and restores as an FMU its state."""

    def __init__(self, name: str, info: FmuInfo, signals: Signals, source: Source, outputs: list[Variable]) -> None:
        self.name, self.info = name, info
        self.inputs: dict[str, Any] = {}
        self.outputs = {t: make_buffers(t, [v for v in outputs if v.type == t]) for t in {v.type for v in outputs}}
        self.feedthrough = False
        self.failed_fatally = False
        self.messages: list[tuple[int, str]] = []
        self.can_get_state = self.can_handle_variable_step = True
        self._signals, self._source = signals, source
        self._time = 0.0
        self._linear = source.interpolation == "linear"

    def setup(self, start: float, stop: float) -> None:
        self._time = start

    def enter_initialization(self) -> None:
        pass

    def exit_initialization(self) -> None:
        pass

    def push_inputs(self) -> None:
        pass

    def pull_outputs(self) -> None:
        times, t = self._signals.times, self._time
        if self._source.extrapolation == "error" and not times[0] - 1e-9 <= t <= times[-1] + 1e-9:
            raise SimulationError(f"{self.name}: t={t:g} s lies outside {self.info.path.name} ({times[0]:g} to "
                                  f"{times[-1]:g} s); set extrapolation = \"hold\" to hold its first and last values",
                                  self.name, t)
        after = bisect.bisect_right(times, t)  # samples at or before t: [0, after)
        for kind, buf in self.outputs.items():
            for i, name in enumerate(buf.names):
                buf.values[i] = self._value(self._signals.values[name], after, t, kind == "Real")

    def _value(self, samples: tuple[Value, ...], after: int, t: float, real: bool) -> Value:
        times = self._signals.times
        if after == 0:
            return samples[0]
        if after == len(times) or not (real and self._linear) or times[after] == times[after - 1]:
            return samples[after - 1]
        t0, t1 = times[after - 1], times[after]
        return samples[after - 1] + (samples[after] - samples[after - 1]) * (t - t0) / (t1 - t0)

    def do_step(self, t: float, h: float) -> StepResult:
        self._time = t + h
        return COMPLETE

    def last_successful_time(self) -> float | None:
        return None

    def get_state(self) -> float:
        return self._time

    def set_state(self, saved: float) -> None:
        self._time = saved

    def free_state(self, saved: float) -> None:
        pass

    def set_start(self, variable: Variable, value: Any) -> None:
        raise SimulationError(f"{self.name}: a source has no parameters or inputs to set", self.name)

    def close(self) -> None:
        pass
