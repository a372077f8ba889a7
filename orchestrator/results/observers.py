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
    Enumerations as their value, Strings quoted by the csv module's rules.
    A row's values are kept as they come and formatted in blocks of up to
    ``BLOCK`` rows by one %-format, the hot path of a run (one call per block
    costs less than one per row; the text is the same); the columns that hold
    strings are found in the first row (their buffers hold str). Rows are
    written whole, at least every ``flush_seconds`` of wall time and on
    finish, each time in one write of complete lines, the block begun so far
    included: a process killed at any moment leaves a valid CSV that lacks at
    most the rows of the last ``flush_seconds`` (measured in
    benchmarks/isolation.py, docs/reliability.md).
    """

    BLOCK = 64

    def __init__(self, path: Path, flush_seconds: float = 0.5) -> None:
        self.path = path
        self._flush_seconds = flush_seconds
        self._fd = -1
        self._row_format = ""
        self._block_format = ""
        self._width = self._block_size = 0  # values in a row, its time included, and in a block
        self._texts: tuple[int, ...] | None = None  # indices of the String columns, from the first row
        self._block: list[Any] = []  # the values of the rows not formatted yet, row after row, each time first
        self._pending: list[str] = []  # text not written yet: the header, blocks of rows
        self._last_flush = 0.0
        self._size = 0  # bytes of whole rows in the file
        self._times: list[float | None] = []  # of the formatted pending rows (None: the header)
        self.written_until: float | None = None  # time of the last row in the file
        self.rows = 0

    def start(self, columns: list[str]) -> None:
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666)
        except OSError as exc:
            raise WriteError(f"cannot write {self.path}: {exc.strerror or exc}") from None
        self._pending = [",".join(csv_field(c) for c in ["time", *columns]) + "\n"]
        self._times = [None]
        self._flush()

    def observe(self, t: float, row: list[Any]) -> None:
        if self._texts is None:
            self._texts = tuple(i for i, value in enumerate(row) if isinstance(value, str))
            # one row's format: the time as on the step grid (grid_text), then repr of the values (shortest
            # round-trip floats, and ints) and %s of the quoted strings
            self._row_format = ",".join(["%s", *("%s" if isinstance(v, str) else "%r" for v in row)]) + "\n"
            self._block_format = self._row_format * self.BLOCK
            self._width = 1 + len(row)
            self._block_size = self._width * self.BLOCK
        if self._texts:
            row = list(row)
            for i in self._texts:
                row[i] = csv_field(row[i])
        block = self._block
        block.append(t)
        block += row
        self.rows += 1
        if len(block) == self._block_size:
            self._format_block()
        if time.perf_counter() - self._last_flush > self._flush_seconds:
            self._flush()

    def _format_block(self) -> None:
        """The rows observed since the last block, as text in the pending writes. The block is taken
        away first, so that a signal's handler that finishes the run meanwhile formats no row twice."""
        block, self._block, width = self._block, [], self._width
        rows = len(block) // width
        del block[rows * width:]  # a row begun when a signal's handler finishes the run is not one
        times = block[::width]
        block[::width] = map(grid_text, times)
        self._times += times
        text = self._block_format if rows == self.BLOCK else self._row_format * rows
        self._pending.append(text % tuple(block))

    def _flush(self) -> None:
        if self._block:
            self._format_block()
        if not self._pending:  # finish right after a flush
            return
        data = "".join(self._pending).encode("utf-8")
        times, self._times = self._times, []
        self._pending.clear()
        view, done = memoryview(data), 0
        try:
            while done < len(data):
                done += os.write(self._fd, view[done:])
        except OSError as exc:  # a full disk: keep the whole rows, cut a row the disk took only part of
            whole = data.rfind(b"\n", 0, done) + 1
            try:
                os.ftruncate(self._fd, self._size + whole)
            except OSError:  # not a regular file (/dev/full)
                pass
            os.close(self._fd)
            self._fd = -1
            rows = data.count(b"\n", 0, whole)
            if rows:
                self.written_until = times[rows - 1]
            raise WriteError(f"cannot write {self.path}: {exc.strerror or exc}", time=self.written_until) from None
        self._size += len(data)
        if times[-1] is not None:
            self.written_until = times[-1]
        self._last_flush = time.perf_counter()

    def finish(self) -> None:
        if self._fd >= 0:
            try:
                self._flush()
            finally:
                if self._fd >= 0:
                    os.close(self._fd)
                    self._fd = -1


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
