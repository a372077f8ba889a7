"""A run's figures drawn by a worker process that gets ready while the run steps.

Importing matplotlib and pandas costs about 0.7 s of CPU, and drawing a run's figures 1-2 s:
as much as the docking mission itself. A run that will draw figures therefore starts this
worker first. It imports them on the machine's other core while the master steps the FMUs;
once the run is over it draws the master's plots (`plots.plot_results`) and the wiring's figure
set (`plots.plot_figure_set`), each in a process of its own forked from it. That pays only
with a core to spare (two cores or more, a load average under cores - 0.5 and no more than
cores - 1 other processes running): on a busy machine the run draws its figures itself, as before,
since there the worker's own start-up (0.2-0.3 s of CPU) buys nothing (at a load of 2.6-3.2
on 2 cores, best of 3: 4.85 s with the worker, 4.91 s without). The files, their order and an error in drawing them (one line,
or a traceback with --debug) are those of drawing them in the master's process, which is also
what happens if the worker cannot start or dies.
"""

from __future__ import annotations

import os
import pickle
import signal
import subprocess
import sys
import traceback
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

from ..core.system import System


class FigureWorker:
    """The worker of one run: start it before the run, then `draw` or `close` it. On a machine
    without a core to spare it starts none, and `draw` draws in this process."""

    def __init__(self, figure_set: str | None) -> None:
        self._figure_set = figure_set
        self._process: subprocess.Popen[bytes] | None = None
        if not _core_to_spare():
            return
        read, write = os.pipe()
        try:
            self._process = subprocess.Popen(
                [sys.executable, "-m", __name__, str(write), figure_set or ""], stdin=subprocess.PIPE,
                pass_fds=(write,))
        except OSError:
            self._process = None
            os.close(read)
        finally:
            os.close(write)
        self._replies = os.fdopen(read, "rb") if self._process is not None else None

    def draw(self, csv: Path, system: System, out_dir: Path) -> list[Path]:
        """The run's figures, drawn by the worker (in this process if it is gone)."""
        reply = None
        if self._process is not None:
            try:
                self._process.stdin.write(pickle.dumps((csv, system, out_dir)))
                self._process.stdin.close()
                reply = pickle.load(self._replies)
            except (OSError, EOFError, pickle.UnpicklingError):
                reply = None
            finally:
                self.close(wait=reply is not None)
        if reply is None:  # never forked here: this process holds the run's FMUs
            return draw_figures(csv, system, out_dir, self._figure_set, parallel=False)
        kind, value = reply
        if kind == "error":
            raise value
        return value

    def close(self, wait: bool = False) -> None:
        """End the worker: let it exit once it has replied (``wait``), else stop it now (no figures
        wanted, or an interruption while it drew)."""
        if self._process is None:
            return
        process, self._process = self._process, None
        if not wait:
            process.kill()
        if process.stdin and not process.stdin.closed:
            try:
                process.stdin.close()
            except OSError:  # the worker has gone already
                pass
        process.wait()
        self._replies.close()


def draw_figures(csv: Path, system: System, out_dir: Path, figure_set: str | None,
                 parallel: bool = True) -> list[Path]:
    """The master's plots, then the figure set's; with ``parallel``, each in a process of its own
    where that pays."""
    from .plots import plot_figure_set, plot_results

    tasks: list[Callable[[], list[Path]]] = [partial(plot_results, csv, out_dir)]
    if figure_set:
        tasks.append(partial(plot_figure_set, figure_set, csv, system, out_dir))
    if not (parallel and len(tasks) > 1 and sys.platform.startswith("linux") and _core_to_spare()):
        return [path for task in tasks for path in task()]
    return [path for paths in _in_parallel(tasks) for path in paths]


def _core_to_spare() -> bool:
    """Whether a second process would get a core of its own: two cores or more, a load average
    (last minute) under cores - 0.5, and at most cores - 1 other processes running right now
    (Linux: /proc/stat; on a quiet machine a kernel thread is often one of them). On a machine
    already busy the worker's own start-up (0.2-0.3 s of CPU) buys nothing."""
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    return cores > 1 and os.getloadavg()[0] < cores - 0.5 and _others_running() <= cores - 1


def _others_running() -> int:
    """Processes running or ready to run now besides this one (0 where the system does not say)."""
    try:
        with open("/proc/stat", encoding="ascii") as stat:
            for line in stat:
                if line.startswith("procs_running "):
                    return int(line.split()[1]) - 1
    except OSError:
        pass
    return 0


def _in_parallel(tasks: list[Callable[[], Any]]) -> list[Any]:
    """Each task's result, the first ones in forked children, the last here; in order."""
    children = []
    for task in tasks[:-1]:
        read, write = os.pipe()
        pid = os.fork()
        if pid == 0:  # the child: its task's outcome into the pipe, then leave without the parent's exit handlers
            try:
                os.close(read)
                with os.fdopen(write, "wb") as out:
                    out.write(pickle.dumps(_outcome(task)))
            finally:
                os._exit(0)
        os.close(write)
        children.append((pid, read))
    last = _outcome(tasks[-1])
    outcomes = []
    for pid, read in children:
        with os.fdopen(read, "rb") as replies:
            data = replies.read()
        os.waitpid(pid, 0)
        outcomes.append(pickle.loads(data) if data else ("error", RuntimeError("a figure process died")))
    results = []
    for kind, value in [*outcomes, last]:
        if kind == "error":
            raise value
        results.append(value)
    return results


def _outcome(task: Callable[[], Any]) -> tuple[str, Any]:
    """("ok", result) or ("error", the exception, picklable, with its traceback as a note)."""
    try:
        return "ok", task()
    except Exception as exc:  # carried to the master, which raises it as its own
        exc.add_note(f"in the figure worker:\n{traceback.format_exc()}")
        try:
            pickle.dumps(exc)
        except Exception:
            exc = RuntimeError(f"{type(exc).__name__}: {exc}")
        return "error", exc


def _serve(reply_fd: int, figure_set: str) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the master's to handle; it ends this worker
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401  (imported now, while the run steps)
    import pandas  # noqa: F401

    from . import plots  # noqa: F401
    from .. import plugins

    if figure_set:
        plugins.load("figures", figure_set)
    with os.fdopen(reply_fd, "wb") as replies:
        job = sys.stdin.buffer.read()
        if not job:  # the run drew nothing: closed without a job
            return
        csv, system, out_dir = pickle.loads(job)
        outcome = _outcome(partial(draw_figures, csv, system, out_dir, figure_set or None))
        replies.write(pickle.dumps(outcome))


if __name__ == "__main__":
    _serve(int(sys.argv[1]), sys.argv[2])
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)  # the figures are written: tearing down matplotlib and pandas took 0.1-0.2 s the master waited for
