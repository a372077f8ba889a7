"""FMI 3.0 co-simulation FMUs, driven through fmpy's FMU3Slave (docs/fmi3.md).

FMI 3.0 has eleven numeric types where FMI 2.0 has Real and Integer; the
master exchanges five kinds, so each FMI 3 type is carried as one of them:
Float64 and Float32 as Real; Int8 to Int64 and UInt8 to UInt64 as Integer
(held as 64-bit integers); Boolean, String and Enumeration (an Int64 item
value) as themselves. Binary and Clock variables have no such kind and are
left out of the interface. An `Instance3` keeps, per FMI 3 type, the value
references and a C array of that type, and copies between those and the
master's buffers around each fmi3Set/fmi3Get call.
"""

from __future__ import annotations

import ctypes
from pathlib import Path
from typing import Any, Callable

from fmpy.fmi3 import FMU3Slave, fmi3IntermediateUpdateCallback, fmi3LogMessageCallback

from ..errors import SimulationError
from .description import FmuInfo, Variable
from .fmi2 import Instance
from .buffers import _Buffers, _StringBuffers
from .protocol import COMPLETE, TERMINATE, StepResult
from .status import DISCARD, FATAL, WARNING

_C = {"Float64": ctypes.c_double, "Float32": ctypes.c_float, "Boolean": ctypes.c_bool, "String": ctypes.c_char_p,
      "Enumeration": ctypes.c_int64, "Int8": ctypes.c_int8, "Int16": ctypes.c_int16, "Int32": ctypes.c_int32,
      "Int64": ctypes.c_int64, "UInt8": ctypes.c_uint8, "UInt16": ctypes.c_uint16, "UInt32": ctypes.c_uint32,
      "UInt64": ctypes.c_uint64}
_BUFFER = {"Real": ctypes.c_double, "Integer": ctypes.c_int64, "Boolean": ctypes.c_int, "Enumeration": ctypes.c_int64}


def accessor(fmi_type: str) -> str:
    """The fmi3Get/Set<accessor> of a type: an Enumeration goes through the Int64 functions."""
    return "Int64" if fmi_type == "Enumeration" else fmi_type


class _Group:
    """The variables of one FMI 3 type within one of the master's buffers."""

    def __init__(self, fmi_type: str, positions: list[int], variables: list[Variable]) -> None:
        self.positions = positions
        self.refs = (ctypes.c_uint32 * len(positions))(*[variables[i].value_reference for i in positions])
        self.values: Any = (_C[fmi_type] * len(positions))()
        self.string = fmi_type == "String"


def _groups(variables: list[Variable]) -> list[tuple[str, _Group]]:
    by_type: dict[str, list[int]] = {}
    for i, v in enumerate(variables):
        by_type.setdefault(v.fmi_type, []).append(i)
    return [(t, _Group(t, positions, variables)) for t, positions in by_type.items()]


class Instance3(Instance):
    """One FMI 3.0 co-simulation instance with the calls and buffers of an FMI 2.0 `Instance`."""

    def __init__(self, name: str, info: FmuInfo, unzip_dir: Path, on_log: Callable[[str, str, int, str], None],
                 inputs: list[Variable], outputs: list[Variable]) -> None:
        self.name, self.info = name, info
        self.can_get_state = False  # iterative coupling takes FMI 2.0 FMUs only (core/system.py)
        self.can_handle_variable_step = info.can_handle_variable_step
        self.failed_fatally = False
        self.feedthrough = False
        self.errors_logged = 0
        self._times = (0.0, 0.0)
        self.messages: list[tuple[int, str]] = []
        self._log = on_log
        self._last_time: float | None = None
        self.inputs, self.outputs, self._pushes, self._pulls = {}, {}, [], []
        try:
            self.fmu = FMU3Slave(guid=info.guid, unzipDirectory=str(unzip_dir), modelIdentifier=info.identifier,
                                 instanceName=name)
        except Exception as exc:  # fmpy raises a bare Exception (or AttributeError: a missing function)
            raise SimulationError(f"{name}: cannot load {info.path.name}'s shared library: {exc}", name) from None
        self._on_message = fmi3LogMessageCallback(
            lambda env, status, category, message: self._on_log(env, b"", status, category, message))
        self._call("fmi3InstantiateCoSimulation", self._instantiate)
        f = self.fmu._functions
        self._doStep, self._component = f["fmi3DoStep"], self.fmu.component
        for direction, variables, store, calls in (("Set", inputs, self.inputs, self._pushes),
                                                   ("Get", outputs, self.outputs, self._pulls)):
            for kind in ("Real", "Integer", "Boolean", "String", "Enumeration"):
                chosen = [v for v in variables if v.type == kind]
                if chosen:
                    buf = _StringBuffers(chosen) if kind == "String" else _Buffers(_BUFFER[kind], chosen)
                    store[kind] = buf
                    calls += [(f[f"fmi3{direction}{accessor(t)}"], group, buf.values) for t, group in _groups(chosen)]

    def _instantiate(self) -> None:
        fmu = self.fmu
        fmu.logMessage, fmu.intermediateUpdate = self._on_message, fmi3IntermediateUpdateCallback()
        resources = str(Path(fmu.unzipDirectory) / "resources") + "/"
        fmu.component = fmu.fmi3InstantiateCoSimulation(
            self.name.encode(), self.info.guid.encode(), resources.encode(), False, True, False, False,
            (ctypes.c_uint32 * 0)(), 0, None, self._on_message, fmu.intermediateUpdate)
        if not fmu.component:
            raise SimulationError(f"{self.name}: fmi3InstantiateCoSimulation failed{self._last_message()}", self.name)

    def set_start(self, variable: Variable, value: Any) -> None:
        setter = getattr(self.fmu, f"set{accessor(variable.fmi_type)}")
        self._call(f"setting {variable.name}", lambda: setter([variable.value_reference], [value]))

    def setup(self, start: float, stop: float) -> None:
        """FMI 3.0 has no fmi2SetupExperiment: the times go with fmi3EnterInitializationMode."""
        self._times = (start, stop)

    def enter_initialization(self) -> None:
        start, stop = self._times
        self._call("fmi3EnterInitializationMode",
                   lambda: self.fmu.enterInitializationMode(startTime=start, stopTime=stop))

    def exit_initialization(self) -> None:
        self._call("fmi3ExitInitializationMode", self.fmu.exitInitializationMode)

    def _check(self, function: Any, status: int) -> None:
        if status > WARNING:
            self.failed_fatally = status >= FATAL
            raise self.error(function.__name__, status)

    def push_inputs(self) -> None:
        for function, group, values in self._pushes:
            if group.string:
                group.values[:] = [values[i].encode("utf-8") for i in group.positions]
            else:
                group.values[:] = [values[i] for i in group.positions]
            n = len(group.positions)
            self._check(function, function(self._component, group.refs, n, group.values, n))

    def pull_outputs(self) -> None:
        for function, group, values in self._pulls:
            n = len(group.positions)
            self._check(function, function(self._component, group.refs, n, group.values, n))
            for i, value in zip(group.positions, group.values):
                values[i] = (value or b"").decode("utf-8", "replace") if group.string else value

    def do_step(self, t: float, h: float) -> StepResult:
        """fmi3DoStep; TERMINATE when the FMU asks to end the simulation (terminateSimulation), after which
        `last_successful_time` says where it stopped. Event handling and early return are not asked
        for at instantiation, so an FMU must not use them."""
        event, terminate, early, last = ctypes.c_bool(), ctypes.c_bool(), ctypes.c_bool(), ctypes.c_double()
        errors_before = self.errors_logged
        status = self._doStep(self._component, t, h, True, ctypes.byref(event), ctypes.byref(terminate),
                              ctypes.byref(early), ctypes.byref(last))
        if status <= DISCARD and terminate.value and self.errors_logged == errors_before:
            self._last_time = last.value
            return TERMINATE
        if status <= WARNING:
            return COMPLETE
        self.failed_fatally = status >= FATAL
        raise self.error("fmi3DoStep", status, t)

    def last_successful_time(self) -> float | None:
        return self._last_time

    def close(self) -> None:
        if self.failed_fatally or self.fmu.component is None:
            return
        for call in (self.fmu.terminate, self.fmu.freeInstance):
            try:
                call()
            except Exception:
                pass
        self.fmu.component = None
