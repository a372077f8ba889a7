"""Python components: a pythonfmu slave class run in the master's process, with no FMU built.

A wiring component ``python = "file.py:ClassName"`` names a class with the
Python interface of a pythonfmu 0.7.0 slave (``pythonfmu.Fmi2Slave``: made
with ``instance_name`` and ``resources``; ``to_xml``, ``setup_experiment``,
``enter_initialization_mode``, ``exit_initialization_mode``, ``do_step``,
``terminate``, ``get_<type>`` / ``set_<type>`` by value reference, messages
appended to ``log_queue``). The master relies on that interface only (duck
typing): it imports the user's file, and the file imports what it needs, e.g.
auv-cosim's CoreSlave.

The interface comes from the class's own ``to_xml``, the modelDescription
that `auv-cosim build` writes into its FMU, read by fmpy's parser and the same
`info_from_description` as an FMU's: one source of truth for units,
causality, variability and dependencies, and the same checks.
"""

from __future__ import annotations

import hashlib
import importlib.util
import inspect
import signal
import sys
import tempfile
import threading
from pathlib import Path
from types import ModuleType
from typing import Any, Callable
from xml.etree.ElementTree import tostring

from fmpy import read_model_description

from ..errors import (Interrupted, SimulationError, UserError, cut, did_you_mean, missing_file, one_line, printable,
                      with_article)
from .buffers import ACCESSOR, make_buffers
from .protocol import COMPLETE, TERMINATE, StepResult
from .status import ERROR, STATUS, fmu_message
from .description import FmuInfo, Variable, info_from_description

_INTERFACE = ("to_xml", "do_step", "setup_experiment", "enter_initialization_mode", "exit_initialization_mode",
              "get_real", "set_real")


def load_class(path: Path, name: str) -> type:
    """The class `name` of the Python file at path, imported once per process; a UserError says
    what is wrong (no such file, an exception while importing it, no such class, no slave class)."""
    problem = missing_file(path, "Python")
    if problem:
        raise UserError(f"{printable(path)}: {problem}")
    module = _module(path.resolve())
    found = getattr(module, name, None)
    if not inspect.isclass(found):
        classes = [n for n, c in vars(module).items() if inspect.isclass(c) and c.__module__ == module.__name__]
        raise UserError(f"{path}: no class {name}; {did_you_mean(name, classes)}")
    missing = [method for method in _INTERFACE if not callable(getattr(found, method, None))]
    if missing or inspect.isabstract(found):
        why = f"it has no {', '.join(missing)}" if missing else "it is abstract (a method is not implemented)"
        raise UserError(f"{path}: {name} is not a component class: {why}; derive it from "
                        "auv_cosim.components.fmi.slave.CoreSlave (docs/python-components.md)")
    return found


def _module(path: Path) -> ModuleType:
    # one module per file, named by its path: two files of the same name stay apart
    key = f"auv_cosim_python_{path.stem}_{hashlib.sha256(str(path).encode()).hexdigest()[:12]}"
    if key in sys.modules:
        return sys.modules[key]
    spec = importlib.util.spec_from_file_location(key, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[key] = module
    try:
        spec.loader.exec_module(module)
    except Interrupted:
        del sys.modules[key]
        raise
    except BaseException as exc:  # the user's code: any exception is theirs to fix; sys.exit fails the run
        del sys.modules[key]
        line = _user_line(exc, path)
        error = SimulationError if isinstance(exc, (SystemExit, KeyboardInterrupt)) else UserError
        raise error(f"{printable(path)}{line}: importing it {_raised(exc)}") from None
    return module


def _raised(exc: BaseException) -> str:
    """What the user's code did, for a message: 'called sys.exit(3)', 'raised ValueError: ...'."""
    if isinstance(exc, SystemExit):
        return f"called sys.exit({cut(repr(exc.code)) if exc.code is not None else ''})"
    return f"raised {type(exc).__name__}: {cut(one_line(str(exc)))}".removesuffix(": ")


def _user_line(exc: BaseException, path: Path) -> str:
    if isinstance(exc, SyntaxError) and exc.lineno:
        return f":{exc.lineno}"
    frames = [f for f in inspect.getinnerframes(exc.__traceback__, 0) if Path(f.filename) == path] \
        if exc.__traceback__ else []
    return f":{frames[-1].lineno}" if frames else ""


def describe(path: Path, name: str) -> FmuInfo:
    """The interface of class `name` in the file at path, read from its modelDescription."""
    cls = load_class(path, name)
    try:
        root = cls(instance_name=name, resources=None).to_xml()
    except Interrupted:
        raise
    except BaseException as exc:
        error = SimulationError if isinstance(exc, (SystemExit, KeyboardInterrupt)) else UserError
        raise error(f"{printable(path)}: {name}'s modelDescription {_raised(exc)}") from None
    with tempfile.TemporaryDirectory(prefix="auvcosim_python_") as tmp:
        xml = Path(tmp) / "modelDescription.xml"
        xml.write_bytes(tostring(root, encoding="utf-8", xml_declaration=True))
        md = read_model_description(str(xml), validate=False)
    return info_from_description(path, md)


class PythonInstance:
    """One instance of a Python component, a `Slave` (protocol.py) like an FMU instance:
    its calls, with the values exchanged through the same buffers."""

    def __init__(self, name: str, info: FmuInfo, cls: type, on_log: Callable[[str, str, int, str], None],
                 inputs: list[Variable], outputs: list[Variable], call_timeout: float | None = None) -> None:
        self.name, self.info = name, info
        self.can_get_state = False  # the class's state methods are not driven in process (core/system.py)
        self.can_handle_variable_step = info.can_handle_variable_step
        self._timeout = call_timeout if call_timeout is not None and timeout_applies() else None
        self._timed_out = False
        self.failed_fatally = False
        self.feedthrough = False
        self._log = on_log
        self.messages: list[tuple[int, str]] = []  # (status, text) as the slave logged them
        self._errors: list[str] = []  # the messages of status error or worse, as logged
        self.inputs = {t: make_buffers(t, [v for v in inputs if v.type == t]) for t in {v.type for v in inputs}}
        self.outputs = {t: make_buffers(t, [v for v in outputs if v.type == t]) for t in {v.type for v in outputs}}
        self.slave = self._call("instantiating it", lambda: cls(instance_name=name, resources=None))
        self._pushes = [(getattr(self.slave, f"set_{ACCESSOR[t].lower()}"), list(b.refs), b.values, _python(t))
                        for t, b in self.inputs.items()]
        self._pulls = [(getattr(self.slave, f"get_{ACCESSOR[t].lower()}"), list(b.refs), b.values, t, b.names)
                       for t, b in self.outputs.items()]

    def _call(self, what: str, action: Callable[[], Any], time: float | None = None) -> Any:
        try:
            result = action() if self._timeout is None else self._timed(action)
        except Interrupted:  # a stop signal, the master's (orchestrator/core/stopping.py)
            raise
        except _CallTimeout:
            self._timed_out = True
            when = f" at t={time:g} s" if time is not None else ""
            raise SimulationError(f"{self.name}: {what}{when} did not return within {self._timeout:g} s "
                                  "(experiment.call_timeout); it was interrupted", self.name, time) from None
        except BaseException as exc:  # the user's code, also sys.exit and KeyboardInterrupt: the run fails
            self._drain()
            when = f" at t={time:g} s" if time is not None else ""
            raise SimulationError(f"{self.name}: {what}{when} {_raised(exc)}", self.name, time) from None
        self._drain()
        return result

    def _timed(self, action: Callable[[], Any]) -> Any:
        """action() under a SIGALRM after call_timeout s, which raises _CallTimeout in the component's
        code wherever it is (a Python loop or sleep; not inside a C extension's long call)."""
        previous = signal.signal(signal.SIGALRM, _alarm)
        signal.setitimer(signal.ITIMER_REAL, self._timeout)
        try:
            return action()
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)

    def _drain(self) -> None:
        """Hand the messages the slave logged (pythonfmu's log_queue) to the master's logger."""
        queue = getattr(getattr(self, "slave", None), "log_queue", None)
        while queue:
            message = queue.pop(0)
            status = int(getattr(message, "status", 0))
            text = fmu_message(str(getattr(message, "msg", message)))
            self.messages.append((status, text))
            if status >= ERROR:
                self._errors.append(text)
            self._log(self.name, STATUS[status] if 0 <= status < len(STATUS) else str(status), status, text)

    def set_start(self, variable: Variable, value: Any) -> None:
        setter = getattr(self.slave, f"set_{ACCESSOR[variable.type].lower()}")
        self._call(f"setting {variable.name}", lambda: setter([variable.value_reference], [value]))

    def setup(self, start: float, stop: float) -> None:
        self._call("setup_experiment", lambda: self.slave.setup_experiment(start, stop, None))

    def enter_initialization(self) -> None:
        self._call("enter_initialization_mode", self.slave.enter_initialization_mode)

    def exit_initialization(self) -> None:
        self._call("exit_initialization_mode", self.slave.exit_initialization_mode)

    def push_inputs(self) -> None:
        for setter, refs, values, convert in self._pushes:
            self._call(setter.__name__, lambda: setter(refs, [convert(v) for v in values]))

    def pull_outputs(self) -> None:
        for getter, refs, values, kind, names in self._pulls:
            got = self._call(getter.__name__, lambda: getter(refs))
            try:
                values[:] = got
            except (TypeError, ValueError, OverflowError):  # not numbers, too many or too few, beyond a double
                raise self._bad_outputs(getter.__name__, got, kind, names) from None
            if kind == "String":
                if not all(isinstance(value, str) for value in got):
                    raise self._bad_outputs(getter.__name__, got, kind, names)
            elif kind != "Real" and (max(got) > _INT_MAX or min(got) < _INT_MIN):  # ctypes would keep the low bits
                raise self._bad_outputs(getter.__name__, got, kind, names)

    def _bad_outputs(self, getter: str, got: Any, kind: str, names: list[str]) -> SimulationError:
        """The first value of `got` that an output of type `kind` cannot hold, in one line."""
        expected = _EXPECTED[kind]
        try:
            values = list(got)
        except TypeError:
            values = []
        if len(values) != len(names):
            return SimulationError(f"{self.name}: {getter} returned {cut(repr(got))} for {len(names)} outputs "
                                   f"({', '.join(names)}): give one value each", self.name)
        name, value = next((n, v) for n, v in zip(names, values) if not _holds(kind, v))
        return SimulationError(f"{self.name}: {getter} returned {cut(repr(value))} for {name}, which is "
                               f"{with_article(kind)} output: {expected}", self.name)

    def do_step(self, t: float, h: float) -> StepResult:
        """COMPLETE on success; TERMINATE when the slave declines the step (do_step returns False)
        with no error logged: it asks to stop, as an FMU's discard with terminate does; an error
        fails the run."""
        errors = len(self._errors)
        if self._call("do_step", lambda: self.slave.do_step(t, h), t) is not False:
            return COMPLETE
        if len(self._errors) == errors:
            return TERMINATE
        raise SimulationError(f"{self.name}: do_step at t={t:g} s failed -- it says: {self._errors[-1]}",
                              self.name, t)

    def last_successful_time(self) -> float | None:
        return None

    def get_state(self) -> Any:
        raise SimulationError(f"{self.name}: a Python component's state is not saved in process", self.name)

    def set_state(self, saved: Any) -> None:
        self.get_state()

    def free_state(self, saved: Any) -> None:
        self.get_state()

    def close(self) -> None:
        if self._timed_out:  # interrupted anywhere in its code: its state is unknown, and it may hang again
            return
        terminate = getattr(self.slave, "terminate", None)
        try:
            if callable(terminate):
                self._call("terminate", terminate)
        except SimulationError:  # the run is over: its message was logged, as an FMU's terminate is ignored
            pass


class _CallTimeout(BaseException):
    """A call of the component's ran past experiment.call_timeout."""


def _alarm(signum: int, frame: Any) -> None:
    raise _CallTimeout


def timeout_applies() -> bool:
    """Whether call_timeout can be applied in this process: a timer signal reaches the main thread only."""
    return hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()


_INT_MIN, _INT_MAX = -2**31, 2**31 - 1  # an fmi2Integer is a C int
_EXPECTED = {"Real": "give a float within the range of a double", "Integer": "give an int of 32 bits",
             "Boolean": "give a bool", "Enumeration": "give an int of 32 bits", "String": "give a str"}


def _holds(kind: str, value: Any) -> bool:
    if kind == "String":
        return isinstance(value, str)
    if kind == "Real":
        try:
            float(value)
        except (TypeError, ValueError, OverflowError):
            return False
        return not isinstance(value, str)
    return isinstance(value, int) and _INT_MIN <= value <= _INT_MAX


def _python(kind: str) -> Callable[[Any], Any]:
    """ctypes buffers hold a Boolean as an int; the slave gets a bool."""
    return bool if kind == "Boolean" else (lambda value: value)
