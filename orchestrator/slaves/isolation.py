"""Crash isolation: one FMU instance in a worker process of its own.

`IsolatedInstance` is a drop-in for `fmi2.Instance`: the worker builds a
real `Instance` and the master drives it through a pipe. Values move through
one shared-memory block per instance (a memfd both processes map): the master
copies its buffers into the block on `push_inputs` and out of it on
`pull_outputs`, and each FMI call costs one tiny command and one tiny reply.
`do_step` also reads the outputs right after the step (the in-process
`pull_outputs` that follows would read the same values), so a step is one
round trip; a set of inputs is sent with the next command.

When the worker dies (a signal, exit, abort), does not answer within the
call time limit, or the run is interrupted while it works, the master raises
one `SimulationError` naming the component, the FMI call, the time and the
signal or exit status, kills the worker, and lives on to close the CSV.

The protocol is generic over `Instance`: buffers of any fixed-size ctypes
type travel through the shared block, others (pointers such as strings) are
pickled with the command, and each other call of the `Slave` protocol is a
CALL naming the method, which the worker calls on its `Instance`.
"""

from __future__ import annotations

import ctypes
import mmap
import os
import pickle
import select
import signal
import struct
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any, Callable

from ..errors import Interrupted, SimulationError
from .description import FmuInfo, Variable, read_fmu
from .fmi2 import Instance
from .protocol import COMPLETE, TERMINATE, StepResult

_COMMAND = struct.Struct("<BBddI")  # op, flags, t, h, payload length
_REPLY = struct.Struct("<BiI")  # kind, status, payload length
OPEN, CALL, STEP, PULL, CLOSE = range(5)
PUSH = 1  # flag: take the inputs from the shared block and set them first
OK, FAILED, BROKEN = range(3)  # reply kinds: result, SimulationError, a bug in the worker
_STEP_RESULTS = (COMPLETE, TERMINATE)  # a step's result on the wire: its index here
# what the worker is doing, written to the block's first byte before each FMI call
PHASES = ("fmi2Instantiate", "fmi2Set* (inputs)", "fmi2DoStep", "fmi2Get* (outputs)", "a set-up call",
          "fmi2Terminate/fmi2FreeInstance")
_PHASE_SET, _PHASE_STEP, _PHASE_GET, _PHASE_CALL, _PHASE_CLOSE = range(1, 6)
_HEADER = 8  # bytes before the first buffer
_POINTER_CODES = "zZP"  # ctypes simple types that hold pointers: cannot cross a process boundary

# the calls IsolatedInstance sends by name: the worker calls nothing else
_FORWARDED = {name: name for name in ("set_start", "setup", "enter_initialization", "exit_initialization",
                                      "last_successful_time", "get_state", "set_state", "free_state")}
START_ALLOWANCE = 30.0  # s a worker may take to start (Python, fmpy) on top of the call time limit
_busy = 0  # > 0 while the master waits for a worker: a stop signal may then interrupt at once
_pending_stop = 0  # a stop signal the run has noted and not acted on yet (orchestrator/core/stopping.py)


def waiting_on_worker() -> bool:
    """Whether the main thread is blocked on a worker (so interrupting it touches no FMU code)."""
    return _busy > 0


def note_stop(signum: int) -> None:
    """A stop signal arrived (0: none): the next wait for a worker is not begun."""
    global _pending_stop
    _pending_stop = signum


class _Shared:
    """One exchanged buffer on the master's side, in the shape of fmi2's: a ctypes
    array copied to and from the shared block, or a list of values (strings) pickled."""

    def __init__(self, names: list[str], ctype: Any, block: mmap.mmap, offset: int | None, values: Any) -> None:
        self.names, self.size = names, len(names)
        self.slots = {name: i for i, name in enumerate(names)}
        self.values = (ctype * self.size)() if offset is not None else values
        self.shared = None if offset is None else (ctype * self.size).from_buffer(block, offset)
        self.nbytes = ctypes.sizeof(self.values) if offset is not None else 0


def _layout(buffers: dict[str, Any], offset: int) -> tuple[list[tuple[str, list[str], Any, int | None, Any]], int]:
    """Where each buffer lives in the shared block; a buffer that is not an array of plain
    numbers (strings: pointers or str) gets no place and travels pickled, with its values."""
    layout = []
    for kind, buf in buffers.items():
        ctype = getattr(buf.values, "_type_", None)
        if getattr(ctype, "_type_", "P") in _POINTER_CODES:
            layout.append((kind, list(buf.names), None, None, list(buf.values)))
            continue
        offset = (offset + 7) // 8 * 8
        layout.append((kind, list(buf.names), ctype, offset, None))
        offset += ctypes.sizeof(buf.values)
    return layout, offset


class IsolatedInstance:
    """An `Instance` running in a worker process: a `Slave` (protocol.py)."""

    def __init__(self, name: str, info: FmuInfo, unzip_dir: Path, on_log: Callable[[str, str, int, str], None],
                 inputs: list[Variable], outputs: list[Variable], call_timeout: float | None = None) -> None:
        self.name, self.info = name, info
        self.can_get_state = info.can_get_state
        self.can_handle_variable_step = info.can_handle_variable_step
        self.feedthrough = False
        self.failed_fatally = False
        self.messages: list[tuple[int, str]] = []
        self._log = on_log
        self._timeout = call_timeout
        self._now = 0.0
        self._push = 0
        self._fresh = False  # the block's outputs are those the FMU would give now
        self._pull_error: SimulationError | None = None
        self._broken = False
        self._memfd = _anonymous_file()
        cmd_read, self._cmd = os.pipe()
        self._reply_fd, reply_write = os.pipe()
        self._process = subprocess.Popen(
            [sys.executable, "-m", __name__, str(cmd_read), str(reply_write), str(self._memfd), str(os.getpid())],
            pass_fds=(cmd_read, reply_write, self._memfd), stdin=subprocess.DEVNULL)
        os.close(cmd_read)
        os.close(reply_write)
        self._poll = select.poll()
        self._poll.register(self._reply_fd, select.POLLIN | select.POLLHUP | select.POLLERR)
        self._opened = False
        self._send(OPEN, 0, 0.0, 0.0, (name, str(info.path), str(unzip_dir), inputs, outputs))

    def _open(self) -> None:
        """Wait for the worker's instance (sent at construction, so several workers start in parallel)."""
        self._opened = True
        layout_in, layout_out, size = self._receive(0, START_ALLOWANCE)[1]
        self._block = mmap.mmap(self._memfd, size)
        self._inputs = {k: _Shared(n, c, self._block, o, v) for k, n, c, o, v in layout_in}
        self._outputs = {k: _Shared(n, c, self._block, o, v) for k, n, c, o, v in layout_out}
        self._copy_in = [(b.shared, b.values, b.nbytes) for b in self._inputs.values() if b.shared is not None]
        self._copy_out = [(b.values, b.shared, b.nbytes) for b in self._outputs.values() if b.shared is not None]
        self._pickled_in = [b for b in self._inputs.values() if b.shared is None]
        self._pickled_out = [b for b in self._outputs.values() if b.shared is None]

    @property
    def inputs(self) -> dict[str, _Shared]:
        if not self._opened:
            self._open()
        return self._inputs

    @property
    def outputs(self) -> dict[str, _Shared]:
        if not self._opened:
            self._open()
        return self._outputs

    # -- the wire -------------------------------------------------------------

    def _send(self, op: int, flags: int, t: float, h: float, payload: Any = None) -> None:
        data = b"" if payload is None else pickle.dumps(payload)
        try:
            os.write(self._cmd, _COMMAND.pack(op, flags, t, h, len(data)) + data)
        except BrokenPipeError:
            pass  # the worker is gone: reading its reply says how

    def _strings(self) -> list[list[Any]] | None:
        """The values of pickled input buffers, when a set of inputs goes with the command."""
        return [list(b.values) for b in self._pickled_in] if self._push and self._pickled_in else None

    def _receive(self, phase: int, allowance: float = 0.0, interruptible: bool = True) -> tuple[int, Any]:
        """The status and result of the last command; raises what the worker raised, and
        Interrupted for a stop signal noted before or during the wait."""
        global _busy
        _busy += 1  # before the check: a signal after it finds the wait begun and interrupts it
        try:
            if _pending_stop and interruptible:
                raise Interrupted(_pending_stop)
            kind, status, length = _REPLY.unpack(self._read(_REPLY.size, phase, allowance))
            payload = pickle.loads(self._read(length, phase, allowance)) if length else None
        except BaseException:
            self._broken = True
            raise
        finally:
            _busy -= 1
        if payload is None:
            return status, None
        logs, result = payload
        for entry in logs:
            self.messages.append((entry[2], entry[3]))
            self._log(*entry)
        if kind == FAILED:
            message, component, time, fatal = result
            self.failed_fatally = fatal
            raise SimulationError(message, component, time)
        if kind == BROKEN:
            self._broken = True
            raise RuntimeError(f"{self.name}: isolation worker failed: {result}")
        return status, result

    def _read(self, n: int, phase: int, allowance: float) -> bytes:
        data = b""
        while len(data) < n:
            if self._timeout is not None and not self._poll.poll((self._timeout + allowance) * 1000):
                self._stop_worker()
                raise SimulationError(f"{self.name}: {self._call_name(phase)}{self._at()} did not return within "
                                      f"{self._timeout:g} s (experiment.call_timeout); its process was stopped",
                                      self.name, self._now)
            chunk = os.read(self._reply_fd, n - len(data))
            if not chunk:
                raise self._death(phase)
            data += chunk
        return data

    def _call_name(self, phase: int) -> str:
        block = getattr(self, "_block", None)
        return PHASES[phase if block is None else block[0]]

    def _at(self) -> str:
        return "" if getattr(self, "_block", None) is None else f" at t={self._now:g} s"

    def _death(self, phase: int) -> SimulationError:
        call = self._call_name(phase)
        code = self._process.wait()
        if code < 0:
            how = f"killed by {signal.Signals(-code).name} ({signal.strsignal(-code)})"
        else:
            how = f"exited with status {code}"
        self.failed_fatally = True
        return SimulationError(f"{self.name}: the FMU's process died in {call}{self._at()}: {how}", self.name,
                               self._now)

    def _stop_worker(self) -> None:
        self._broken = True
        if self._process.poll() is None:
            self._process.kill()
        self._process.wait()

    # -- the Slave protocol ---------------------------------------------------------

    def _forward(self, method: str, *args: Any) -> Any:
        """Call the worker's Instance's method of this name (one of _FORWARDED)."""
        if not self._opened:
            self._open()
        self._send(CALL, self._push, self._now, 0.0, (method, args, self._strings()))
        self._push, self._fresh = 0, False
        return self._receive(_PHASE_CALL)[1]

    def set_start(self, variable: Variable, value: Any) -> None:
        self._forward("set_start", variable, value)

    def setup(self, start: float, stop: float) -> None:
        self._now = start
        self._forward("setup", start, stop)

    def enter_initialization(self) -> None:
        self._forward("enter_initialization")

    def exit_initialization(self) -> None:
        self._forward("exit_initialization")

    def last_successful_time(self) -> float | None:
        return self._forward("last_successful_time")

    def get_state(self) -> Any:
        return self._forward("get_state")

    def set_state(self, saved: Any) -> None:
        self._forward("set_state", saved)

    def free_state(self, saved: Any) -> None:
        self._forward("free_state", saved)

    def push_inputs(self) -> None:
        for shared, values, nbytes in self._copy_in:
            ctypes.memmove(shared, values, nbytes)
        self._push = PUSH

    def pull_outputs(self) -> None:
        if self._push or not self._fresh:
            self._send(PULL, self._push, self._now, 0.0, self._strings())
            self._push, self._fresh = 0, True
            self._take(self._receive(_PHASE_GET)[1])
        if self._pull_error is not None:
            error, self._pull_error, self._fresh = self._pull_error, None, False
            raise error
        for values, shared, nbytes in self._copy_out:
            ctypes.memmove(values, shared, nbytes)

    def _take(self, pulled: Any) -> None:
        """The outputs that cannot travel through the block, and the error of the worker's read."""
        strings, error = pulled or ((), None)
        self._pull_error = None if error is None else SimulationError(*error)
        for buf, values in zip(self._pickled_out, strings):
            buf.values[:] = values

    def do_step(self, t: float, h: float) -> StepResult:
        self._now = t
        self._send(STEP, self._push, t, h, self._strings())
        self._push, self._fresh = 0, False
        status, pulled = self._receive(_PHASE_STEP)
        self._now = t + h
        self._take(pulled)
        result = _STEP_RESULTS[status]
        self._fresh = result is COMPLETE
        return result

    def close(self) -> None:
        if self._process.returncode is None and not self._broken:
            try:
                self._send(CLOSE, 0, self._now, 0.0)
                self._receive(_PHASE_CLOSE, interruptible=False)
                self._process.wait(timeout=self._timeout or 10)
            except (SimulationError, RuntimeError, subprocess.TimeoutExpired, KeyboardInterrupt):
                pass  # the run is over either way: the worker is killed below
        self._stop_worker()
        for fd in (self._cmd, self._reply_fd, self._memfd):
            os.close(fd)
        self._inputs = self._outputs = {}
        self._opened = True
        self._copy_in = self._copy_out = []
        block, self._block = getattr(self, "_block", None), None
        if block is not None:
            try:
                block.close()
            except BufferError:  # a caller still holds a view of it; the mapping goes with the process
                pass

    def __del__(self) -> None:
        process = getattr(self, "_process", None)
        if process is not None and process.poll() is None:
            process.kill()


def _anonymous_file() -> int:
    if hasattr(os, "memfd_create"):
        return os.memfd_create("auvcosim-isolated", 0)
    handle = tempfile.TemporaryFile()
    fd = os.dup(handle.fileno())
    handle.close()
    return fd


# -- the worker -------------------------------------------------------------------


def _worker(cmd: int, reply: int, memfd: int, master: int) -> None:
    """Serve one instance until CLOSE or the master's end (EOF on the command pipe)."""
    for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(signum, signal.SIG_IGN)  # the master decides; it kills this process when it must
    _die_with_parent(master)
    _Worker(cmd, reply, memfd).serve()


class _Worker:
    """The worker's side of the wire: one `Instance`, its buffers mapped onto the shared block."""

    def __init__(self, cmd: int, reply: int, memfd: int) -> None:
        self.cmd, self.reply = cmd, reply
        self.logs: list[tuple[str, str, int, str]] = []
        _, _, _, _, (name, path, unzip_dir, inputs, outputs) = self.command()
        try:
            self.inst = Instance(name, read_fmu(Path(path)), Path(unzip_dir), lambda *entry: self.logs.append(entry),
                                 inputs, outputs)
            layout_in, end = _layout(self.inst.inputs, _HEADER)
            layout_out, end = _layout(self.inst.outputs, end)
            os.ftruncate(memfd, end)
            self.block = mmap.mmap(memfd, end)
            self.answer(OK, 0, (layout_in, layout_out, end))
        except SimulationError as exc:
            self.answer(FAILED, 0, (str(exc), exc.component, exc.time, False))
            os._exit(0)
        self.moves_in = [(b.values, self._shared(b, o), ctypes.sizeof(b.values))
                         for (_, _, _, o, _), b in zip(layout_in, self.inst.inputs.values()) if o is not None]
        self.moves_out = [(self._shared(b, o), b.values, ctypes.sizeof(b.values))
                          for (_, _, _, o, _), b in zip(layout_out, self.inst.outputs.values()) if o is not None]
        self.pickled_in = [b for (_, _, _, o, _), b in zip(layout_in, self.inst.inputs.values()) if o is None]
        self.pickled_out = [b for (_, _, _, o, _), b in zip(layout_out, self.inst.outputs.values()) if o is None]

    def _shared(self, buf: Any, offset: int) -> Any:
        return (buf.values._type_ * buf.size).from_buffer(self.block, offset)

    def answer(self, kind: int, status: int, result: Any = None) -> None:
        payload = pickle.dumps((self.logs, result)) if self.logs or result is not None else b""
        os.write(self.reply, _REPLY.pack(kind, status, len(payload)) + payload)
        self.logs.clear()

    def command(self) -> tuple[int, int, float, float, Any]:
        head = _read_exactly(self.cmd, _COMMAND.size)
        if not head:
            os._exit(0)
        op, flags, t, h, length = _COMMAND.unpack(head)
        return op, flags, t, h, pickle.loads(_read_exactly(self.cmd, length)) if length else None

    def push(self, strings: Any) -> None:
        for values, shared, nbytes in self.moves_in:
            ctypes.memmove(values, shared, nbytes)
        for buf, values in zip(self.pickled_in, strings or ()):
            buf.values[:] = values
        self.block[0] = _PHASE_SET
        self.inst.push_inputs()

    def pull(self) -> Any:
        """Read the outputs into the block; the strings and the error travel in the reply."""
        self.block[0] = _PHASE_GET
        try:
            self.inst.pull_outputs()
        except SimulationError as exc:
            return [], (str(exc), exc.component, exc.time)
        for shared, values, nbytes in self.moves_out:
            ctypes.memmove(shared, values, nbytes)
        return ([list(b.values) for b in self.pickled_out], None) if self.pickled_out else None

    def serve(self) -> None:
        handlers = {STEP: self.step, PULL: self.pull_command, CALL: self.call, CLOSE: self.close}
        while True:
            op, flags, t, h, payload = self.command()
            try:
                handlers[op](flags, t, h, payload)
            except SimulationError as exc:
                self.answer(FAILED, 0, (str(exc), exc.component, exc.time, self.inst.failed_fatally))
            except Exception as exc:  # a bug of ours: report it rather than die silently
                self.answer(BROKEN, 0, f"{type(exc).__name__}: {exc}")

    def step(self, flags: int, t: float, h: float, strings: Any) -> None:
        if flags & PUSH:
            self.push(strings)
        self.block[0] = _PHASE_STEP
        result = self.inst.do_step(t, h)
        pulled = self.pull() if result is COMPLETE else None
        self.answer(OK, _STEP_RESULTS.index(result), pulled)

    def pull_command(self, flags: int, t: float, h: float, strings: Any) -> None:
        if flags & PUSH:
            self.push(strings)
        self.answer(OK, 0, self.pull())

    def call(self, flags: int, t: float, h: float, payload: Any) -> None:
        method, args, strings = payload
        if flags & PUSH:
            self.push(strings)
        self.block[0] = _PHASE_CALL
        self.answer(OK, 0, getattr(self.inst, _FORWARDED[method])(*args))

    def close(self, flags: int, t: float, h: float, payload: Any) -> None:
        self.block[0] = _PHASE_CLOSE
        self.inst.close()
        self.answer(OK, 0)
        os._exit(0)


def _read_exactly(fd: int, n: int) -> bytes:
    data = b""
    while len(data) < n:
        chunk = os.read(fd, n - len(data))
        if not chunk:
            return b""
        data += chunk
    return data


def _die_with_parent(master: int) -> None:
    """Linux: end this worker with the master, even if the master is killed outright, also before this
    line: a master that died while this process started up is no longer its parent."""
    try:
        ctypes.CDLL(None).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
    if os.getppid() != master:
        os._exit(1)


if __name__ == "__main__":
    try:
        _worker(*(int(a) for a in sys.argv[1:5]))
    except BrokenPipeError:  # the master is gone: nobody to tell
        os._exit(1)
