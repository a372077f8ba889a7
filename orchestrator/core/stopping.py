"""Stop signals during a run: Ctrl-C (SIGINT), SIGTERM and SIGHUP.

The first stop signal becomes a flag that the run checks between steps, so it
never lands inside an FMU's Python code (pythonfmu would report that as a
fatal error). It interrupts at once when the master only waits for an
isolated FMU's worker (nothing of an FMU runs in this process then).

Python runs signal handlers only between bytecodes, so an FMU call that does
not return (a hung C FMU in this process) would keep the flag unread forever.
A watchdog thread therefore wakes on every signal (through the interpreter's
wakeup fd) and, if the run has not ended GRACE seconds after a stop signal,
calls `on_stuck`, which saves what the run has and leaves the process. A
second stop signal calls it at once. See docs/reliability.md.
"""

from __future__ import annotations

import os
import shutil
import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from ..slaves import isolation
from ..errors import Interrupted

STOP_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))
GRACE = 2.0  # s a run has to reach its next step after a stop signal before it is ended where it is

_folders: list[Path] = []  # temporary folders to remove when the process is ended where it is
_requested = 0  # the stop signal the current run got and has not acted on yet


def requested() -> int:
    """The stop signal the run got (0: none), for work that runs long between two steps (a loop solve)."""
    return _requested


def describe(signum: int) -> str:
    return "interrupted by the user" if signum == signal.SIGINT else f"stopped by {signal.Signals(signum).name}"


@contextmanager
def removed_on_stop(folder: Path) -> Iterator[Path]:
    """Mark a temporary folder for removal also when a stuck run is ended by a stop signal."""
    _folders.append(folder)
    try:
        yield folder
    finally:
        _folders.remove(folder)


def remove_marked_folders() -> None:
    for folder in list(_folders):
        shutil.rmtree(folder, ignore_errors=True)


class StopFlag(threading.Event):
    signum = 0


class StopSignals:
    """Context of a run: the stop flag, and the watchdog that ends a stuck run."""

    def __init__(self, on_stuck: Callable[[int], None]) -> None:
        self._on_stuck = on_stuck

    def __enter__(self) -> StopFlag:
        global _requested
        _requested = 0
        self.flag = StopFlag()
        self.previous: dict[int, Any] = {}
        self._ended = threading.Event()
        self._wakeup: tuple[int, int] | None = None
        isolation.note_stop(0)
        if threading.current_thread() is not threading.main_thread():
            return self.flag  # a run in a thread (a campaign worker): its process handles signals
        self.previous = {s: signal.signal(s, self._handle) for s in STOP_SIGNALS}
        read, write = os.pipe()
        os.set_blocking(write, False)
        self._previous_wakeup = signal.set_wakeup_fd(write, warn_on_full_buffer=False)
        self._wakeup = (read, write)
        self._watchdog = threading.Thread(target=self._watch, args=(read,), name="auv-cosim stop watchdog",
                                          daemon=True)
        self._watchdog.start()
        return self.flag

    def _handle(self, signum: int, frame: Any) -> None:
        if self.flag.is_set():
            self._on_stuck(self.flag.signum)
        global _requested
        self.flag.signum = _requested = signum
        self.flag.set()
        isolation.note_stop(signum)
        if isolation.waiting_on_worker():
            raise Interrupted(signum)

    def _watch(self, read: int) -> None:
        while True:
            received = os.read(read, 64)
            if self._ended.is_set() or not received:
                return
            stops = [s for s in received if s in STOP_SIGNALS]
            if stops and not self._ended.wait(GRACE):
                self._on_stuck(self.flag.signum or stops[0])

    def __exit__(self, *exc: Any) -> None:
        global _requested
        _requested = 0
        self._ended.set()
        isolation.note_stop(0)
        for signum, previous in self.previous.items():
            signal.signal(signum, previous)
        if self._wakeup is not None:
            signal.set_wakeup_fd(self._previous_wakeup)
            read, write = self._wakeup
            os.write(write, b"\0")  # wakes the watchdog, which sees the run ended
            self._watchdog.join(1.0)
            os.close(write)
            os.close(read)
