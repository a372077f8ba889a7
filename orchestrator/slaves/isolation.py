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
pickled with the command, and every other public method of `Instance` is
forwarded by name.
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

_COMMAND = struct.Struct("<BBddI")  # op, flags, t, h, payload length
_REPLY = struct.Struct("<BiI")  # kind, status, payload length
OPEN, CALL, STEP, PULL, CLOSE = range(5)
PUSH = 1  # flag: take the inputs from the shared block and set them first
OK, FAILED, BROKEN = range(3)  # reply kinds: result, SimulationError, a bug in the worker
# what the worker is doing, written to the block's first byte before each FMI call
PHASES = ("fmi2Instantiate", "fmi2Set* (inputs)", "fmi2DoStep", "fmi2Get* (outputs)", "a set-up call",
          "fmi2Terminate/fmi2FreeInstance")
_PHASE_SET, _PHASE_STEP, _PHASE_GET, _PHASE_CALL, _PHASE_CLOSE = range(1, 6)
_HEADER = 8  # bytes before the first buffer
_POINTER_CODES = "zZP"  # ctypes simple types that hold pointers: cannot cross a process boundary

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
    """An `Instance` running in a worker process (same public interface)."""

    def __init__(self, name: str, info: FmuInfo, unzip_dir: Path, on_log: Callable[[str, str, int, str], None],
                 inputs: list[Variable], outputs: list[Variable], call_timeout: float | None = None) -> None:
        self.name, self.info = name, info
        self.feedthrough = False
        self.failed_fatally = False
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
        self.inputs = {k: _Shared(n, c, self._block, o, v) for k, n, c, o, v in layout_in}
        self.outputs = {k: _Shared(n, c, self._block, o, v) for k, n, c, o, v in layout_out}
        self._copy_in = [(b.shared, b.values, b.nbytes) for b in self.inputs.values() if b.shared is not None]
        self._copy_out = [(b.values, b.shared, b.nbytes) for b in self.outputs.values() if b.shared is not None]
        self._pickled_in = [b for b in self.inputs.values() if b.shared is None]
        self._pickled_out = [b for b in self.outputs.values() if b.shared is None]

    def __getattr__(self, attribute: str) -> Any:
        if attribute in ("inputs", "outputs") and not self.__dict__.get("_opened", True):
            self._open()
            return self.__dict__[attribute]
        if attribute.startswith("_") or not callable(getattr(Instance, attribute, None)):
            raise AttributeError(attribute)
        return lambda *args: self._forward(attribute, args)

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
        block = self.__dict__.get("_block")
        return PHASES[phase if block is None else block[0]]

    def _at(self) -> str:
        return "" if self.__dict__.get("_block") is None else f" at t={self._now:g} s"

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

    # -- the interface of Instance ------------------------------------------------

    def _forward(self, method: str, args: tuple[Any, ...]) -> Any:
        if not self._opened:
            self._open()
        if method == "setup":
            self._now = args[0]
        self._send(CALL, self._push, self._now, 0.0, (method, args, self._strings()))
        self._push, self._fresh = 0, False
        return self._receive(_PHASE_CALL)[1]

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

    def do_step(self, t: float, h: float) -> int:
        self._now = t
        self._send(STEP, self._push, t, h, self._strings())
        self._push, self._fresh = 0, False
        status, pulled = self._receive(_PHASE_STEP)
        self._now = t + h
        self._take(pulled)
        self._fresh = status != 2
        return status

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
        self.inputs = self.outputs = {}
        self._copy_in = self._copy_out = []
        block = self.__dict__.pop("_block", None)
        if block is not None:
            try:
                block.close()
            except BufferError:  # a caller still holds a view of it; the mapping goes with the process
                pass

    def __del__(self) -> None:
        process = self.__dict__.get("_process")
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
    logs: list[tuple[str, str, int, str]] = []

    def answer(kind: int, status: int, result: Any = None) -> None:
        payload = pickle.dumps((logs, result)) if logs or result is not None else b""
        os.write(reply, _REPLY.pack(kind, status, len(payload)) + payload)
        logs.clear()

    def command() -> tuple[int, int, float, float, Any]:
        head = _read_exactly(cmd, _COMMAND.size)
        if not head:
            os._exit(0)
        op, flags, t, h, length = _COMMAND.unpack(head)
        return op, flags, t, h, pickle.loads(_read_exactly(cmd, length)) if length else None

    _, _, _, _, (name, path, unzip_dir, inputs, outputs) = command()
    block = mmap.mmap(-1, 1)
    try:
        inst = Instance(name, read_fmu(Path(path)), Path(unzip_dir), lambda *entry: logs.append(entry),
                        inputs, outputs)
        layout_in, end = _layout(inst.inputs, _HEADER)
        layout_out, end = _layout(inst.outputs, end)
        os.ftruncate(memfd, end)
        block = mmap.mmap(memfd, end)
        answer(OK, 0, (layout_in, layout_out, end))
    except SimulationError as exc:
        answer(FAILED, 0, (str(exc), exc.component, exc.time, False))
        os._exit(0)
    moves_in = [(b.values, (b.values._type_ * b.size).from_buffer(block, o), ctypes.sizeof(b.values))
                for (_, _, _, o, _), b in zip(layout_in, inst.inputs.values()) if o is not None]
    moves_out = [((b.values._type_ * b.size).from_buffer(block, o), b.values, ctypes.sizeof(b.values))
                 for (_, _, _, o, _), b in zip(layout_out, inst.outputs.values()) if o is not None]
    pickled_in = [b for (_, _, _, o, _), b in zip(layout_in, inst.inputs.values()) if o is None]
    pickled_out = [b for (_, _, _, o, _), b in zip(layout_out, inst.outputs.values()) if o is None]

    def push(strings: Any) -> None:
        for values, shared, nbytes in moves_in:
            ctypes.memmove(values, shared, nbytes)
        for buf, values in zip(pickled_in, strings or ()):
            buf.values[:] = values
        block[0] = _PHASE_SET
        inst.push_inputs()

    def pull() -> Any:
        """Read the outputs into the block; the strings and the error travel in the reply."""
        block[0] = _PHASE_GET
        try:
            inst.pull_outputs()
        except SimulationError as exc:
            return [], (str(exc), exc.component, exc.time)
        for shared, values, nbytes in moves_out:
            ctypes.memmove(shared, values, nbytes)
        return ([list(b.values) for b in pickled_out], None) if pickled_out else None

    while True:
        op, flags, t, h, payload = command()
        try:
            if op == STEP:
                if flags & PUSH:
                    push(payload)
                block[0] = _PHASE_STEP
                status = inst.do_step(t, h)
                pulled = pull() if status != 2 else None
                answer(OK, status, pulled)
            elif op == PULL:
                if flags & PUSH:
                    push(payload)
                answer(OK, 0, pull())
            elif op == CALL:
                method, args, strings = payload
                if flags & PUSH:
                    push(strings)
                block[0] = _PHASE_CALL
                answer(OK, 0, getattr(inst, method)(*args))
            elif op == CLOSE:
                block[0] = _PHASE_CLOSE
                inst.close()
                answer(OK, 0)
                os._exit(0)
        except SimulationError as exc:
            answer(FAILED, 0, (str(exc), exc.component, exc.time, inst.failed_fatally))
        except Exception as exc:  # a bug of ours: report it rather than die silently
            answer(BROKEN, 0, f"{type(exc).__name__}: {exc}")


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
