"""Cross-Check tables: the CSV files of inputs, references and results, and the .opt file.

The format is that of the FMI Cross-Check rules (appendix B): a header of quoted
variable names with "time" first, one row per time, time non-decreasing (a time
given twice is a step). A cell is read by the FMI type of its variable, as other
tools write them: a Boolean as true/false (any case), 1/0 or 1.0/0.0 (fmpy's
write_csv writes True/False, the Reference FMUs true/false, the rules 1/0); an
Enumeration by its item's value or name; a String as its text.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..errors import UserError
from ..slaves.description import Variable

OPTIONS_HINT = "lines like StartTime,0.0 / StopTime,10.0 / StepSize,0.1 / RelTol,1e-6"


@dataclass(frozen=True)
class Table:
    """A Cross-Check CSV: time and its columns by name, as read (cells not yet typed)."""

    path: Path
    names: list[str]
    time: np.ndarray
    cells: dict[str, list[str]]

    def column(self, variable: Variable) -> np.ndarray:
        """A column in its variable's type: float for Real, int for Integer, Boolean and
        Enumeration, str (object) for String; a bad cell is a UserError naming row and column."""
        parse = _PARSERS[variable.type]
        values = []
        for row, text in enumerate(self.cells[variable.name], start=2):
            try:
                values.append(parse(text.strip(), variable))
            except ValueError:
                raise UserError(f"{self.path}: row {row}, column {variable.name!r}: {text!r} is not "
                                f"{_EXPECTED[variable.type](variable)}") from None
        return np.array(values, dtype=object if variable.type == "String" else _DTYPE[variable.type])


def _real(text: str, _: Variable) -> float:
    return float(text)


def _integer(text: str, _: Variable) -> int:
    value = float(text)
    if not value.is_integer():
        raise ValueError
    return int(value)


def _boolean(text: str, _: Variable) -> int:
    lower = text.lower()
    if lower in ("true", "false"):
        return int(lower == "true")
    value = float(text)
    if value not in (0.0, 1.0):
        raise ValueError
    return int(value)


def _enumeration(text: str, variable: Variable) -> int:
    items = dict(variable.items)
    if text in items:
        return items[text]
    value = _integer(text, variable)
    if items and value not in items.values():
        raise ValueError
    return value


def _string(text: str, _: Variable) -> str:
    return text


_PARSERS = {"Real": _real, "Integer": _integer, "Boolean": _boolean, "Enumeration": _enumeration, "String": _string}
_DTYPE = {"Real": float, "Integer": np.int64, "Boolean": np.int64, "Enumeration": np.int64}
_EXPECTED = {
    "Real": lambda v: "a number",
    "Integer": lambda v: "an integer",
    "Boolean": lambda v: "a Boolean (true/false, 1/0 or 1.0/0.0)",
    "Enumeration": lambda v: ("an item of " + (v.declared_type or "the enumeration") + ": "
                              + ", ".join(f"{name} ({value})" for name, value in v.items)),
    "String": lambda v: "a string",
}


def read_table(path: Path, what: str, min_rows: int = 1) -> Table:
    """Read a Cross-Check CSV; a UserError names the file and what is wrong."""
    rows = _rows(path, what)
    names = _header(path, rows)
    body = rows[1:]
    for number, row in enumerate(body, start=2):
        if len(row) != len(names) + 1:
            raise UserError(f"{path}: row {number} has {len(row)} cells, the header {len(names) + 1}")
    time = _time(path, body, min_rows)
    return Table(path, names, time, {name: [row[i + 1] for row in body] for i, name in enumerate(names)})


def _rows(path: Path, what: str) -> list[list[str]]:
    """The file's non-blank rows."""
    if not path.is_file():
        raise UserError(f"{path}: no such {what} file")
    try:
        with path.open(newline="") as f:
            return [row for row in csv.reader(f) if row and any(cell.strip() for cell in row)]
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise UserError(f"{path}: not a Cross-Check CSV (header \"time\",names...; one row per time): {exc}") from None


def _header(path: Path, rows: list[list[str]]) -> list[str]:
    """The column names after "time", each once."""
    if not rows or rows[0][0].strip() != "time":
        raise UserError(f"{path}: the first column must be \"time\"")
    names = [n.strip() for n in rows[0][1:]]
    if len(set(names)) < len(names):
        raise UserError(f"{path}: a column is given twice: {sorted(n for n in names if names.count(n) > 1)[0]!r}")
    return names


def _time(path: Path, body: list[list[str]], min_rows: int) -> np.ndarray:
    """The time column: at least min_rows, finite and non-decreasing."""
    try:
        time = np.array([float(row[0]) for row in body])
    except ValueError as exc:
        raise UserError(f"{path}: a time that is not a number: {exc}") from None
    if len(time) < min_rows or np.any(np.diff(time) < 0) or not np.all(np.isfinite(time)):
        rows_needed = "at least one row" if min_rows == 1 else f"at least {min_rows} rows"
        raise UserError(f"{path}: needs {rows_needed} with finite, non-decreasing time")
    return time


def write_table(path: Path, time: np.ndarray, columns: Mapping[str, tuple[str, np.ndarray]]) -> None:
    """Write a result in the Cross-Check format: {name: (FMI type, values)}; Booleans as 1/0,
    Enumerations by value, Reals at full precision."""
    with path.open("w", newline="") as f:
        writer = csv.writer(f, quoting=csv.QUOTE_MINIMAL, lineterminator="\n")
        f.write(",".join(f'"{n}"' for n in ("time", *columns)) + "\n")
        cells = [[repr(float(v)) if kind == "Real" else str(v if kind == "String" else int(v)) for v in values]
                 for kind, values in columns.values()]
        for k, t in enumerate(time):
            writer.writerow([repr(float(t)), *(column[k] for column in cells)])


def read_options(path: Path | None, reference: Table) -> dict[str, float]:
    """StartTime, StopTime, StepSize and RelTol from the .opt file, else from the reference's grid."""
    from fmpy.util import read_ref_opt_file

    if path is None:
        t = reference.time
        return {"StartTime": float(t[0]), "StopTime": float(t[-1]), "StepSize": float(t[1] - t[0]), "RelTol": 1e-6}
    if not path.is_file():
        raise UserError(f"{path}: no such options file")
    try:
        return read_ref_opt_file(str(path))  # it checks the required keys and their ranges
    except Exception as exc:
        raise UserError(f"{path}: {exc} ({OPTIONS_HINT})") from None


def experiment_step(options: dict[str, float]) -> float:
    """The communication step: StepSize, or for StepSize 0 ("a variable step solver") fmpy's
    choice of output interval for the run's length."""
    from fmpy.simulation import auto_interval

    step = options["StepSize"]
    return step if step > 0 else float(auto_interval(options["StopTime"] - options["StartTime"]))


def describe(variable: Variable, value: Any) -> str:
    """A value as a report shows it: an Enumeration with its item name."""
    if variable.type == "Enumeration":
        names = {v: n for n, v in variable.items}
        return f"{names[int(value)]} ({int(value)})" if int(value) in names else str(int(value))
    if variable.type == "Boolean":
        return "true" if value else "false"
    return repr(value) if variable.type == "String" else f"{value:g}"
