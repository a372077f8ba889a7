"""An FMI 2.0 co-simulation slave: one running instance of an FMU, on fmpy's `FMU2Slave`.

Value references and ctypes buffers are prepared once per instance, and each
step costs one batched get or set per variable type. Any FMI 2.0
co-simulation FMU works, whoever built it.
"""

from __future__ import annotations

import ctypes
from pathlib import Path
from typing import Any, Callable

from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE
from fmpy.fmi2 import fmi2CallbackFreeMemoryTYPE, fmi2StepFinishedTYPE
from fmpy import calloc, free

from ..errors import SimulationError
from .buffers import ACCESSOR, make_buffers
from .description import TYPES, FmuInfo, Variable
from .protocol import COMPLETE, TERMINATE, StepResult
from .status import DISCARD, ERROR, FATAL, STATUS, WARNING, _PYTHONFMU_EXCEPTION, fmu_message

fmi2LastSuccessfulTime, fmi2Terminated = 2, 3  # fmi2StatusKind


class Instance:
    """One running FMU instance with prepared, batched I/O: a `Slave` (protocol.py).

    ``inputs[type]`` and ``outputs[type]`` hold the variables the master
    exchanges, for each of the five types; their ``values`` are read and
    written in place (ctypes arrays, a list of str for String). Beyond the
    protocol, terminate and reset serve the instance pool (orchestrator/core/pool.py).
    """

    def __init__(self, name: str, info: FmuInfo, unzip_dir: Path, on_log: Callable[[str, str, int, str], None],
                 inputs: list[Variable], outputs: list[Variable]) -> None:
        self.name, self.info = name, info
        self.can_get_state = info.can_get_state
        self.can_handle_variable_step = info.can_handle_variable_step
        self.failed_fatally = False
        self._terminated = False
        self.feedthrough = False  # set by the master: an output depends directly on a connected input
        self.errors_logged = 0
        self.messages: list[tuple[int, str]] = []  # (status, text) as the FMU logged them
        self._log = on_log
        self.inputs = {t: make_buffers(t, [v for v in inputs if v.type == t]) for t in TYPES}
        self.outputs = {t: make_buffers(t, [v for v in outputs if v.type == t]) for t in TYPES}
        self.inputs = {t: b for t, b in self.inputs.items() if b.size}
        self.outputs = {t: b for t, b in self.outputs.items() if b.size}
        try:
            self.fmu = FMU2Slave(guid=info.guid, unzipDirectory=str(unzip_dir), modelIdentifier=info.identifier,
                                 instanceName=name)
        except Exception as exc:  # fmpy raises a bare Exception when the shared library does not load
            raise SimulationError(f"{name}: cannot load {info.path.name}'s shared library: {exc}", name) from None
        self._callbacks = fmi2CallbackFunctions()
        self._callbacks.logger = fmi2CallbackLoggerTYPE(self._on_log)
        self._callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self._callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self._callbacks.stepFinished = fmi2StepFinishedTYPE()
        self._call("instantiate", lambda: self.fmu.instantiate(callbacks=self._callbacks, loggingOn=True))
        f = self.fmu._functions  # hot path: raw ctypes functions, status checked here
        self._doStep, self._component = f["fmi2DoStep"], self.fmu.component
        # one prepared call per exchanged type, so a step pays no lookups
        self._pushes = [(b.call(f[f"fmi2Set{ACCESSOR[k]}"]), self._component, b.refs, b.size, b.values)
                        for k, b in self.inputs.items()]
        self._pulls = [(b.call(f[f"fmi2Get{ACCESSOR[k]}"]), self._component, b.refs, b.size, b.values)
                       for k, b in self.outputs.items()]

    def _on_log(self, env: Any, instance: bytes, status: int, category: bytes, message: bytes) -> None:
        text = message.decode("utf-8", "replace") if message else ""
        self.messages.append((status, text))
        self.errors_logged += status >= ERROR
        self._log(self.name, STATUS[status] if 0 <= status < len(STATUS) else str(status), status, fmu_message(text))

    def _call(self, what: str, action: Callable[[], Any]) -> Any:
        try:
            return action()
        except FMICallException as exc:
            self.failed_fatally = exc.status >= FATAL
            raise self.error(what, exc.status) from None
        except Exception as exc:  # fmpy raises a bare Exception when instantiation fails
            raise SimulationError(f"{self.name}: {what} failed: {exc}{self._last_message()}", self.name) from None

    def _last_message(self) -> str:
        """The FMU's last word, preferring its own message to pythonfmu's report of the exception."""
        errors = [text for status, text in self.messages if status >= ERROR]
        own = [text for text in errors if not _PYTHONFMU_EXCEPTION.match(text)]
        chosen = (own or errors or [text for _, text in self.messages])[-1:]
        return f" -- FMU says: {fmu_message(chosen[0])}" if chosen else ""

    def error(self, what: str, status: int, time: float | None = None) -> SimulationError:
        when = f" at t={time:g} s" if time is not None else ""
        label = STATUS[status] if 0 <= status < len(STATUS) else f"illegal status {status}"
        return SimulationError(f"{self.name}: {what}{when} returned {label}{self._last_message()}", self.name, time)

    # -- set-up -------------------------------------------------------------------

    def set_start(self, variable: Variable, value: Any) -> None:
        """Set one parameter or input start value (before or during initialization)."""
        setter = getattr(self.fmu, f"set{ACCESSOR[variable.type]}")
        self._call(f"setting {variable.name}", lambda: setter([variable.value_reference], [value]))

    def setup(self, start: float, stop: float) -> None:
        self._call("fmi2SetupExperiment", lambda: self.fmu.setupExperiment(startTime=start, stopTime=stop))

    def enter_initialization(self) -> None:
        self._call("fmi2EnterInitializationMode", self.fmu.enterInitializationMode)

    def exit_initialization(self) -> None:
        self._call("fmi2ExitInitializationMode", self.fmu.exitInitializationMode)

    # -- hot path -----------------------------------------------------------------

    def push_inputs(self) -> None:
        for function, component, refs, size, values in self._pushes:
            status = function(component, refs, size, values)
            if status > WARNING:
                self.failed_fatally = status >= FATAL
                raise self.error(function.__name__, status)

    def pull_outputs(self) -> None:
        for function, component, refs, size, values in self._pulls:
            status = function(component, refs, size, values)
            if status > WARNING:
                self.failed_fatally = status >= FATAL
                raise self.error(function.__name__, status)

    def do_step(self, t: float, h: float) -> StepResult:
        """fmi2DoStep: COMPLETE after ok or warning; raises on anything worse, except a
        discard that comes with the FMU's request to terminate (TERMINATE). A discard
        with an error logged during the step is a failure: pythonfmu reports a failed
        step as discard plus 'terminated'."""
        errors_before = self.errors_logged
        status = self._doStep(self._component, t, h, 1)
        if status <= WARNING:  # fmi2OK, fmi2Warning
            return COMPLETE
        if status == DISCARD and self.errors_logged == errors_before and self._wants_to_terminate():
            return TERMINATE
        self.failed_fatally = status >= FATAL
        raise self.error("fmi2DoStep", status, t)

    def get_state(self) -> Any:
        return self._call("fmi2GetFMUstate", self.fmu.getFMUstate)

    def set_state(self, saved: Any) -> None:
        self._call("fmi2SetFMUstate", lambda: self.fmu.setFMUstate(saved))

    def free_state(self, saved: Any) -> None:
        self._call("fmi2FreeFMUstate", lambda: self.fmu.freeFMUstate(saved))

    def last_successful_time(self) -> float | None:
        """fmi2GetRealStatus(fmi2LastSuccessfulTime): where an FMU that discarded a step stopped;
        None if it does not say."""
        time = ctypes.c_double(0.0)
        try:
            status = self.fmu._functions["fmi2GetRealStatus"](self._component, fmi2LastSuccessfulTime,
                                                              ctypes.byref(time))
        except Exception:
            return None
        return time.value if status == 0 else None

    def _wants_to_terminate(self) -> bool:
        flag = ctypes.c_int(0)
        try:
            status = self.fmu._functions["fmi2GetBooleanStatus"](self._component, fmi2Terminated, ctypes.byref(flag))
        except Exception:
            return False
        return status == 0 and bool(flag.value)

    def reset(self, on_log: Callable[[str, str, int, str], None]) -> None:
        """fmi2Reset, for another run of this instance (orchestrator/core/pool.py): the FMU as right after
        instantiation, its buffers and messages as a new Instance's; raises SimulationError if it fails."""
        self._log = on_log
        self.messages.clear()
        self.errors_logged = 0
        for buffers in (*self.inputs.values(), *self.outputs.values()):
            buffers.clear()
        self._call("fmi2Reset", self.fmu.reset)
        self._terminated = False

    def terminate(self) -> None:
        """fmi2Terminate, once, at the end of a run; raises SimulationError if the FMU reports an error."""
        if self._terminated or self.failed_fatally or self.fmu.component is None:
            return
        self._terminated = True
        self._call("fmi2Terminate", self.fmu.terminate)

    def close(self) -> None:
        """Terminate and free the instance; after a fatal status the FMI standard
        forbids any further call, so the instance is left alone."""
        if self.failed_fatally or self.fmu.component is None:
            return
        try:
            self.terminate()
        except SimulationError:
            pass
        try:
            self.fmu.freeInstance()
        except Exception:
            pass
        self.fmu.component = None
