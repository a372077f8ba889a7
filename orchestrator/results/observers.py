"""Observers: what is recorded during a run.

Each observer has the same life cycle: ``start(columns)`` once, ``observe(t,
row)`` at every communication point, ``finish()`` once, also after a failure
or Ctrl-C, so that what was observed is never lost.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path
from typing import Any, Protocol

from ..errors import SimulationError, UserError, printable


class Observer(Protocol):
    def start(self, columns: list[str]) -> None: ...
    def observe(self, t: float, row: list[Any]) -> None: ...
    def finish(self) -> None: ...


def grid_time(t: float) -> float:
    """t0 + k*h as a person writes it: 0.15, not 0.15000000000000002 (15 significant digits,
    below which a double's last bit lies), still a float so the column reads back as one."""
    return float("%.15g" % t)


def grid_text(t: float) -> str:
    """repr(grid_time(t)) at the cost of one formatting instead of two. The 15 significant digits
    of %.15g are those repr chooses for the double they give, since any decimal of at most 15
    digits comes back from its double unchanged (DBL_DIG); the texts differ only where repr adds
    ".0" to a whole number, and where one writes an exponent that the other does not."""
    text = "%.15g" % t
    if "e" in text or "n" in text:  # repr writes 1e15 to 1e16 without an exponent; inf and nan
        return repr(float(text))
    return text if "." in text else text + ".0"


def csv_field(text: str) -> str:
    """A text as the csv module writes it by default (excel dialect: QUOTE_MINIMAL, doubled quotes)."""
    if "," in text or '"' in text or "\n" in text or "\r" in text:
        return '"' + text.replace('"', '""') + '"'
    return text


class WriteError(SimulationError):
    """The results file could not be written (a full disk); it holds the rows up to `time`."""


class CsvObserver:
    """Streams rows to a CSV file: ``time`` first, then ``component.variable``.

    Numbers are written with repr (shortest round trip), Booleans as 0/1,
    Enumerations as their value, Strings quoted by the csv module's rules
    (the columns that hold strings are found in the first row). Each row is
    handed to the kernel by one ``os.write`` of its whole line as soon as it
    is observed, before the master calls into a component again: a process
    that dies at any moment, by a segfault in an FMU or SIGKILL, leaves every
    completed row in the file and never half a row (docs/reliability.md;
    the cost, one system call per row, is measured by benchmarks/durability.py).
    """

    def __init__(self, path: Path) -> None:
        self.path = path
        self._fd = -1
        self._row_format = ""
        self._texts: tuple[int, ...] | None = None  # indices of the String columns, from the first row
        self._size = 0  # bytes of whole rows in the file
        self.written_until: float | None = None  # time of the last row in the file
        self.rows = 0

    def start(self, columns: list[str]) -> None:
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666)
        except OSError as exc:
            raise WriteError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        self._write((",".join(csv_field(c) for c in ["time", *columns]) + "\n").encode("utf-8"), None)

    def observe(self, t: float, row: list[Any]) -> None:
        if self._texts is None:
            self._texts = tuple(i for i, value in enumerate(row) if isinstance(value, str))
            # the time as on the step grid (grid_text), then repr of the values (shortest round-trip
            # floats, and ints) and %s of the quoted strings
            self._row_format = ",".join(["%s", *("%s" if isinstance(v, str) else "%r" for v in row)]) + "\n"
        if self._texts:
            row = list(row)
            for i in self._texts:
                row[i] = csv_field(row[i])
        line = (self._row_format % (grid_text(t), *row)).encode("utf-8")
        if self._fd >= 0:  # not finished meanwhile (a signal's handler that ends the run, stopping.py)
            self._write(line, t)
            self.rows += 1

    def _write(self, data: bytes, t: float | None) -> None:
        try:
            done = os.write(self._fd, data)
            while done < len(data):
                done += os.write(self._fd, data[done:])
        except OSError as exc:  # a full disk: keep the whole rows, cut a row the disk took only part of
            try:
                os.ftruncate(self._fd, self._size)
            except OSError:  # not a regular file (/dev/full)
                pass
            os.close(self._fd)
            self._fd = -1
            raise WriteError(f"cannot write {self.path}: {exc.strerror or exc}", time=self.written_until) from None
        self._size += len(data)
        if t is not None:
            self.written_until = t

    def finish(self) -> None:
        if self._fd >= 0:
            fd, self._fd = self._fd, -1
            os.close(fd)


class ProgressObserver:
    """A progress bar with simulated time and real-time factor, on a terminal only."""

    def __init__(self, t0: float, stop: float, steps: int) -> None:
        self._t0, self._stop, self._steps = t0, stop, steps
        self._bar: Any = None
        self._started = 0.0
        self._last = 0.0
        self._done = 0

    def start(self, columns: list[str]) -> None:
        from tqdm import tqdm

        self._bar = tqdm(total=self._steps, unit="step", file=sys.stderr, leave=False, dynamic_ncols=True)
        self._started = self._last = time.perf_counter()

    def observe(self, t: float, row: list[Any]) -> None:
        # from the time, not a count of rows: output.interval logs only some of the points
        self._done = 1 + round((t - self._t0) / (self._stop - self._t0) * (self._steps - 1))
        now = time.perf_counter()
        if now - self._last < 0.2:
            return
        self._last = now
        rtf = (t - self._t0) / max(now - self._started, 1e-9)
        self._bar.set_postfix_str(f"t={t:.2f}/{self._stop:g} s, {rtf:.0f}x real time", refresh=False)
        self._bar.update(self._done - self._bar.n)

    def finish(self) -> None:
        if self._bar is not None:
            self._bar.close()


def output_folder(path: Path) -> Path:
    """Create the output folder, or say in one line why it cannot be (checked before any FMU is loaded)."""
    where = f"output folder {printable(path)}"
    if "\0" in str(path):
        raise UserError(f"{where}: the path contains a NUL character")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except FileExistsError:
        raise UserError(f"{where} is a file; give another folder") from None
    except NotADirectoryError:
        blocker = next((parent for parent in path.parents if parent.is_file()), path.parent)
        raise UserError(f"{where} cannot be created: {blocker} is a file, not a folder") from None
    except OSError as exc:
        raise UserError(f"{where} cannot be created: {exc.strerror or exc}") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise UserError(f"{where} is not writable; give another folder")
    return path
