"""A run in a child process, so that a crash of code loaded into it is reported and costs no row.

An FMU runs inside the master's process by default, and a Python component
always does: a segfault, an abort or an exit in its code ends that process
at once, where no Python code of ours runs again. So `auv-cosim run` forks
(Linux, macOS): the child runs as the command always did, and the parent
only waits for it. Before each call into a component the child writes the
component, the call and the simulated time into a page of memory it shares
with the parent (`note`, `trace`), and when it ends by itself it writes its
exit status there (`finished`). A child that dies without that mark is
reported by the parent in one line, from the page; the CSV, which the child
hands to the kernel row by row (results/observers.py), is then complete to
the last completed point, and the parent only cuts a row that a kill from
outside may have left half written. See docs/reliability.md.

The child leads a process group of its own, so that a terminal's Ctrl-C
reaches it once, through the parent, like a signal sent to the parent alone.
``AUVCOSIM_SUPERVISE=0`` runs the command in one process, e.g. under a debugger.
"""

from __future__ import annotations

import mmap
import os
import signal
import struct
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .errors import printable
from .exits import EXIT_FAILED

# The shared page: an anonymous shared mapping, pages given only as they are touched. As doubles, [0]
# is the simulated time of the current call; as ints, [2] is 1 once a time was noted and 2 once the
# child finished, [3] its exit status, [4] the code of the current call, whose text ("component\0call")
# is at _LABELS + code * _SLOT. Item assignment through a memoryview costs a tenth of a slice's.
_SIZE = 1 << 20
_STATE, _STATUS, _CODE = 2, 3, 4
_RESULTS = 8192  # length (2 bytes), then the results file's path
_LABELS, _SLOT = 16384, 256
_STOP_SIGNALS = tuple(getattr(signal, s) for s in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, s))

_page: mmap.mmap | None = None  # the shared page, in the child of a supervised command only
_codes: dict[str, int] = {}  # the child's call labels, by text


def enabled() -> bool:
    return hasattr(os, "fork") and os.environ.get("AUVCOSIM_SUPERVISE", "1") != "0"


def supervised(task: Callable[[], int]) -> int:
    """task() in a child process; its exit status, or EXIT_FAILED with one line on stderr if it died."""
    global _page
    page = mmap.mmap(-1, _SIZE)
    sys.stdout.flush()
    sys.stderr.flush()
    blocked = signal.pthread_sigmask(signal.SIG_BLOCK, _STOP_SIGNALS)
    pid = os.fork()
    if pid == 0:
        _page = page
        _codes.clear()
        os.setpgid(0, 0)
        _die_with_parent()
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        status = EXIT_FAILED  # and no mark, if task() raises: the parent reports how the child ended
        try:
            status = task()
            finished(status)
        finally:
            for stream in (sys.stdout, sys.stderr):
                try:
                    stream.flush()
                except (OSError, ValueError):
                    pass
            os._exit(status)
    previous = {s: signal.signal(s, lambda signum, frame: _forward(pid, signum)) for s in _STOP_SIGNALS}
    signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
    try:
        _, code = os.waitpid(pid, 0)
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    if _ints(page)[_STATE] == 2 and os.WIFEXITED(code):
        return os.WEXITSTATUS(code)
    print(f"auv-cosim: failed: {_death(page, code)}", file=sys.stderr, flush=True)
    return EXIT_FAILED


def _forward(pid: int, signum: int) -> None:
    try:
        os.kill(pid, signum)
    except ProcessLookupError:  # it has just ended: waitpid returns
        pass


def _die_with_parent() -> None:
    """A child whose parent is killed outright stops as at SIGTERM (Linux: PR_SET_PDEATHSIG)."""
    if sys.platform.startswith("linux"):
        import ctypes

        try:
            ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            pass


def _death(page: mmap.mmap, code: int) -> str:
    """The line for a child that died: where (component, call, time), how, and what the CSV holds."""
    if os.WIFSIGNALED(code):
        signum = os.WTERMSIG(code)
        how = f"killed by {signal.Signals(signum).name} ({signal.strsignal(signum)})"
    else:
        how = f"exited with status {os.WEXITSTATUS(code)}"
    ints = _ints(page)
    label = _text(page, _LABELS + ints[_CODE] * _SLOT) if ints[_CODE] else ""
    at = f" at t={memoryview(page).cast('d')[0]:g} s" if ints[_STATE] == 1 else ""
    if label:
        component, _, call = label.partition("\0")
        where = f"{component}: the run's process died in {call}{at}: {how}"
    else:
        where = f"the run's process died{at}: {how}"
    results = _text(page, _RESULTS)
    return where + (results_note(Path(results), repair=True) if results else "")


def _ints(page: mmap.mmap) -> memoryview:
    return memoryview(page).cast("i")


def _text(page: mmap.mmap, offset: int) -> str:
    (length,) = struct.unpack_from("<H", page, offset)
    return page[offset + 2:offset + 2 + length].decode("utf-8", "replace")


def _put(offset: int, text: str, limit: int) -> None:
    data = text.encode("utf-8", "replace")[:limit]
    _page[offset:offset + 2 + len(data)] = struct.pack("<H", len(data)) + data


def results_note(csv: Path, repair: bool = False) -> str:
    """'; results up to t=T s in CSV' from the file's last row; '; no row was written to CSV' or ''
    (no file). `repair` cuts a last row left half written (the writer killed in its write)."""
    try:
        with open(csv, "r+b" if repair else "rb") as f:
            size = f.seek(0, os.SEEK_END)
            tail, start = b"", size
            while start > 0 and tail.count(b"\n") < 3:  # the last whole row, and the end of the one before
                start = max(0, start - 65536)
                f.seek(start)
                tail = f.read(size - start)
            if repair and tail and not tail.endswith(b"\n"):
                cut = tail.rfind(b"\n") + 1
                f.truncate(start + cut)
                tail = tail[:cut]
    except OSError:
        return ""
    lines = tail.splitlines()
    if len(lines) < 2 and start == 0:
        return f"; no row was written to {printable(csv)}"
    try:
        last = float(lines[-1].split(b",", 1)[0])
    except (IndexError, ValueError):
        return f"; results in {printable(csv)}"
    return f"; results up to t={last:g} s in {printable(csv)}"


# -- the child's side ---------------------------------------------------------------


def note(component: str, call: str, t: float | None = None) -> None:
    """The call the run is about to make into a component (and its time, if it has one)."""
    if _page is None:
        return
    ints = _ints(_page)
    ints[_CODE] = _code(component, call)
    if t is not None:
        memoryview(_page).cast("d")[0] = t
        ints[_STATE] = 1


def _code(component: str, call: str) -> int:
    """The code of a call's label, written into the page the first time (0, no label, once it is full)."""
    text = f"{component}\0{call}"
    if text not in _codes:
        code = len(_codes) + 1
        if _LABELS + (code + 1) * _SLOT > _SIZE:
            return 0
        _put(_LABELS + code * _SLOT, text, _SLOT - 2)
        _codes[text] = code
    return _codes[text]


def note_results(csv: Path) -> None:
    if _page is not None:
        _put(_RESULTS, str(csv), _LABELS - _RESULTS - 2)


def finished(status: int) -> None:
    """The child ends by itself with this status (also a stuck run's end, orchestrator/core/stopping.py)."""
    if _page is not None:
        ints = _ints(_page)
        ints[_STATUS], ints[_STATE] = status, 2


# one call name per method of an instance (fmi2.Instance, fmi3.Instance3, python_component.PythonInstance)
_CALLS = {
    "fmi2": {"set_start": "fmi2Set* (start values)", "setup": "fmi2SetupExperiment",
             "enter_initialization": "fmi2EnterInitializationMode",
             "exit_initialization": "fmi2ExitInitializationMode", "push_inputs": "fmi2Set* (inputs)",
             "pull_outputs": "fmi2Get* (outputs)", "get_state": "fmi2GetFMUstate", "set_state": "fmi2SetFMUstate",
             "free_state": "fmi2FreeFMUstate", "close": "fmi2Terminate/fmi2FreeInstance"},
    "fmi3": {"set_start": "fmi3Set* (start values)", "enter_initialization": "fmi3EnterInitializationMode",
             "exit_initialization": "fmi3ExitInitializationMode", "push_inputs": "fmi3Set* (inputs)",
             "pull_outputs": "fmi3Get* (outputs)", "get_state": "fmi3GetFMUState", "set_state": "fmi3SetFMUState",
             "free_state": "fmi3FreeFMUState", "close": "fmi3Terminate/fmi3FreeInstance"},
    "python": {"set_start": "set_<type> (start values)", "setup": "setup_experiment",
               "enter_initialization": "enter_initialization_mode",
               "exit_initialization": "exit_initialization_mode", "push_inputs": "set_<type> (inputs)",
               "pull_outputs": "get_<type> (outputs)", "close": "terminate"},
}
_STEP = {"fmi2": "fmi2DoStep", "fmi3": "fmi3DoStep", "python": "do_step"}


def trace(instance: Any, kind: str) -> None:
    """Make every call of the master into `instance` note itself first: instance attributes that
    wrap its methods (`kind`: fmi2, fmi3 or python). Nothing while unsupervised."""
    if _page is None:
        return
    ints, times, name = _ints(_page), memoryview(_page).cast("d"), instance.name
    for method, call in _CALLS[kind].items():
        if callable(getattr(instance, method, None)):
            setattr(instance, method, _noting(ints, _code(name, call), getattr(instance, method)))
    setup, step, code = instance.setup, instance.do_step, _code(name, _STEP[kind])

    def timed_setup(start: float, stop: float) -> None:
        times[0] = start
        ints[_STATE] = 1
        setup(start, stop)

    def do_step(t: float, h: float) -> Any:  # a StepResult
        ints[_CODE] = code
        times[0] = t
        status = step(t, h)
        times[0] = t + h  # the calls up to the next step are made at its end
        return status

    instance.setup, instance.do_step = timed_setup, do_step


def _noting(ints: memoryview, code: int, method: Callable[..., Any]) -> Callable[..., Any]:
    def call(*args: Any) -> Any:
        ints[_CODE] = code
        return method(*args)

    return call
