"""FMU import layer: read an FMU's interface, and drive one instance of it.

`FmuInfo` is what the system checks need (variables, units, feedthrough).
`Instance` wraps fmpy's `FMU2Slave`: value references and ctypes buffers are
prepared once per instance, and each step costs one batched get or set per
variable type. Any FMI 2.0 co-simulation FMU works, whoever built it.
"""

from __future__ import annotations

import ast
import ctypes
import hashlib
import os
import re
import shutil
import sys
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

import fmpy
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2CallbackAllocateMemoryTYPE
from fmpy.fmi2 import fmi2CallbackFreeMemoryTYPE, fmi2StepFinishedTYPE
from fmpy import calloc, free

from .cache import cache_root
from .errors import SimulationError, UserError, missing_file, one_line, printable

STATUS = ("ok", "warning", "discard", "error", "fatal", "pending")
# The five FMI 2.0 types: the buffer element and the fmi2Get/Set<Accessor> that exchange them.
# An Enumeration is exchanged as its item's value, through the Integer accessors (FMI 2.0, 2.1.7).
TYPES = ("Real", "Integer", "Boolean", "String", "Enumeration")
CTYPES = {"Real": ctypes.c_double, "Integer": ctypes.c_int, "Boolean": ctypes.c_int, "String": ctypes.c_char_p,
          "Enumeration": ctypes.c_int}
ACCESSOR = {"Real": "Real", "Integer": "Integer", "Boolean": "Boolean", "String": "String", "Enumeration": "Integer"}
fmi2LastSuccessfulTime, fmi2Terminated = 2, 3  # fmi2StatusKind
# How FMI 3.0's types are exchanged as the five kinds above (orchestrator/fmi3.py)
FMI3_KINDS = {"Float64": "Real", "Float32": "Real", "Boolean": "Boolean", "String": "String",
              "Enumeration": "Enumeration", **{f"{s}Int{n}": "Integer" for s in ("", "U") for n in (8, 16, 32, 64)}}


@dataclass(frozen=True)
class Variable:
    name: str
    value_reference: int
    type: str
    causality: str
    variability: str
    unit: str | None
    start: str | None
    description: str
    declared_type: str | None = None
    items: tuple[tuple[str, int], ...] = ()  # an Enumeration's (name, value) pairs, in declaration order
    fmi_type: str = ""  # an FMI 3.0 variable's own type (Float32, UInt16, ...); `type` is the kind exchanged


@dataclass(frozen=True)
class Unit:
    """Dimension (exponents of kg m s A K mol cd rad) and affine map to SI."""

    dimension: tuple[int, ...]
    factor: float
    offset: float


@dataclass
class FmuInfo:
    path: Path
    identifier: str
    model_name: str
    guid: str
    generation_tool: str
    description: str
    variables: dict[str, Variable]
    feedthrough: dict[str, tuple[str, ...]]  # output -> inputs it depends on directly
    units: dict[str, Unit]
    default_experiment: dict[str, float] = field(default_factory=dict)
    model_description: Any = None
    assumed_feedthrough: frozenset[str] = frozenset()  # outputs without declared dependencies
    fmi_version: str = "2.0"


    def names(self, causality: str) -> list[str]:
        return [v.name for v in self.variables.values() if v.causality == causality]


def read_fmu(path: Path) -> FmuInfo:
    """Read and check an FMU's modelDescription; a UserError says what is wrong."""
    problem = missing_file(path, "FMU")
    if problem:
        raise UserError(f"{printable(path)}: {problem}")
    if not zipfile.is_zipfile(path):
        raise UserError(f"{path}: not an FMU: an FMU is a zip archive of modelDescription.xml and binaries"
                        + (", not the XML file alone" if path.suffix.lower() == ".xml" else ""))
    try:
        md = read_model_description(str(path), validate=False)
    except (zipfile.BadZipFile, KeyError) as exc:
        raise UserError(f"{path}: not an FMU (a zip archive with modelDescription.xml): {exc}") from exc
    except Exception as exc:
        raise UserError(f"{path}: unreadable modelDescription.xml: {exc}") from exc
    return info_from_description(path, md)


def info_from_description(path: Path, md: Any) -> FmuInfo:
    """The interface of fmpy's parsed modelDescription (of an FMU, or of a Python component)."""
    if md.fmiVersion not in ("2.0", "3.0"):
        raise UserError(f"{path}: FMI {md.fmiVersion} FMU; auv-cosim runs FMI 2.0 and 3.0 co-simulation FMUs")
    if md.coSimulation is None:
        raise UserError(f"{path}: model-exchange only; auv-cosim needs a co-simulation FMU")

    variables: dict[str, Variable] = {}
    kinds = FMI3_KINDS if md.fmiVersion == "3.0" else {t: t for t in TYPES}
    for v in md.modelVariables:
        if v.type not in kinds:  # FMI 3.0 Binary and Clock: no kind of value the master exchanges
            continue
        declared = v.declaredType
        unit = v.unit or (declared.unit if declared is not None else None)
        items = tuple((i.name, int(i.value)) for i in declared.items) if v.type == "Enumeration" and declared else ()
        variables[v.name] = Variable(v.name, v.valueReference, kinds[v.type], v.causality, v.variability, unit,
                                     v.start, v.description or "", declared.name if declared is not None else None,
                                     items, v.type if md.fmiVersion == "3.0" else "")
    inputs = tuple(name for name, v in variables.items() if v.causality == "input")
    feedthrough, assumed = {}, set()
    listed = {u.variable.name: u for u in md.outputs}
    for name in (name for name, v in variables.items() if v.causality == "output"):
        unknown = listed.get(name)
        if unknown is None or unknown.dependencies is None:
            feedthrough[name] = inputs  # no information: assume it depends on every input
            assumed.add(name)
        else:
            feedthrough[name] = tuple(d.name for d in unknown.dependencies if d.name in inputs)
    units = {}
    for u in md.unitDefinitions:
        b = u.baseUnit
        units[u.name] = (Unit((b.kg, b.m, b.s, b.A, b.K, b.mol, b.cd, b.rad), b.factor, b.offset)
                         if b is not None else Unit((0,) * 8, 1.0, 0.0))
    experiment = {}
    if md.defaultExperiment is not None:
        for key in ("startTime", "stopTime", "stepSize", "tolerance"):
            value = getattr(md.defaultExperiment, key)
            if value is not None:
                experiment[key] = float(value)
    return FmuInfo(path, md.coSimulation.modelIdentifier, md.modelName, md.guid, md.generationTool or "",
                   md.description or "", variables, feedthrough, units, experiment, md, frozenset(assumed),
                   md.fmiVersion)


# pythonfmu reports an exception raised in a slave's method as this, then the exception's repr
_PYTHONFMU_EXCEPTION = re.compile(r"Fatal py exception encountered: (?:\[\w+\] PyObject_CallMethod)?\s*(.*)", re.S)
_EXCEPTION_REPR = re.compile(r"([A-Za-z_][\w.]*)\((.*)\)", re.S)


def fmu_message(text: str) -> str:
    """An FMU's message on one line; pythonfmu's report of a Python exception as "Type: text"."""
    match = _PYTHONFMU_EXCEPTION.match(text)
    if match:
        text = _exception_text(match[1].strip()) or text
    return one_line(text)


def _exception_text(exception: str) -> str:
    """'ValueError: bad k' from pythonfmu's repr of the exception, ValueError('bad k')."""
    match = _EXCEPTION_REPR.fullmatch(exception)
    if not match:
        return exception
    try:
        args = ast.literal_eval(f"({match[2]},)") if match[2].strip() else ()
    except (ValueError, SyntaxError, MemoryError, RecursionError):
        return exception
    return f"{match[1]}: {' '.join(str(a) for a in args)}" if args else match[1]


class _Buffers:
    """Prepared value references and values for one direction and one type."""

    def __init__(self, ctype: Any, variables: list[Variable]) -> None:
        n = len(variables)
        self.names = [v.name for v in variables]
        self.size = n
        self.refs = (ctypes.c_uint * n)(*[v.value_reference for v in variables])
        self.values: Any = (ctype * n)()

    def call(self, function: Any) -> Any:
        """The prepared FMI call that exchanges these values: function(component, refs, size, values)."""
        return function

    def clear(self) -> None:
        """Every value back to what a new buffer holds (0), for an instance's next run."""
        ctypes.memset(self.values, 0, ctypes.sizeof(self.values))


class _StringBuffers(_Buffers):
    """Strings are held as Python str. The FMU's pointers are valid only until its next call
    (FMI 2.0, 2.1.7), so a get copies them at once; a set passes UTF-8 copies that live until
    the next set."""

    def __init__(self, variables: list[Variable]) -> None:
        super().__init__(ctypes.c_char_p, variables)
        self.raw = self.values
        self.values = [""] * self.size

    def call(self, function: Any) -> Any:
        raw = self.raw

        if function.__name__ == "fmi2GetString":
            def exchange(component: Any, refs: Any, size: int, values: list[str]) -> int:
                status = function(component, refs, size, raw)
                if status <= 1:
                    values[:] = [b.decode("utf-8", "replace") if b is not None else "" for b in raw]
                return status
        else:
            def exchange(component: Any, refs: Any, size: int, values: list[str]) -> int:
                raw[:] = [text.encode("utf-8") for text in values]
                return function(component, refs, size, raw)
        exchange.__name__ = function.__name__
        return exchange

    def clear(self) -> None:
        ctypes.memset(self.raw, 0, ctypes.sizeof(self.raw))
        self.values[:] = [""] * self.size


def fast_view(values: Any) -> Any:
    """A buffer's values as a sequence that Python iterates and indexes at C speed: a memoryview
    in the native format over a ctypes array of numbers, which reads the same memory and so sees
    every later change; anything else (a list of str) as it is."""
    code = getattr(getattr(values, "_type_", None), "_type_", None)
    if isinstance(values, ctypes.Array) and isinstance(code, str) and code in "bBhHiIlLqQfd?":
        return memoryview(values).cast("B").cast(code)
    return values


def make_buffers(kind: str, variables: list[Variable]) -> _Buffers:
    return _StringBuffers(variables) if kind == "String" else _Buffers(CTYPES[kind], variables)


class Instance:
    """One running FMU instance with prepared, batched I/O.

    ``inputs[type]`` and ``outputs[type]`` hold the variables the master
    exchanges, for each of the five types; their ``values`` are read and
    written in place (ctypes arrays, a list of str for String). The calls
    the master makes: set_start, setup, exit_initialization, push_inputs,
    pull_outputs, do_step, last_successful_time (after a discard with a
    request to terminate), terminate and close; reset prepares the instance for another run.
    """

    def __init__(self, name: str, info: FmuInfo, unzip_dir: Path, on_log: Callable[[str, str, int, str], None],
                 inputs: list[Variable], outputs: list[Variable]) -> None:
        self.name, self.info = name, info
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
        self.errors_logged += status >= 3
        self._log(self.name, STATUS[status] if 0 <= status < len(STATUS) else str(status), status, fmu_message(text))

    def _call(self, what: str, action: Callable[[], Any]) -> Any:
        try:
            return action()
        except FMICallException as exc:
            self.failed_fatally = exc.status >= 4
            raise self.error(what, exc.status) from None
        except Exception as exc:  # fmpy raises a bare Exception when instantiation fails
            raise SimulationError(f"{self.name}: {what} failed: {exc}{self._last_message()}", self.name) from None

    def _last_message(self) -> str:
        """The FMU's last word, preferring its own message to pythonfmu's report of the exception."""
        errors = [text for status, text in self.messages if status >= 3]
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
        self._call("fmi2EnterInitializationMode", self.fmu.enterInitializationMode)

    def exit_initialization(self) -> None:
        self._call("fmi2ExitInitializationMode", self.fmu.exitInitializationMode)

    # -- hot path -----------------------------------------------------------------

    def push_inputs(self) -> None:
        for function, component, refs, size, values in self._pushes:
            status = function(component, refs, size, values)
            if status > 1:
                self.failed_fatally = status >= 4
                raise self.error(function.__name__, status)

    def pull_outputs(self) -> None:
        for function, component, refs, size, values in self._pulls:
            status = function(component, refs, size, values)
            if status > 1:
                self.failed_fatally = status >= 4
                raise self.error(function.__name__, status)

    def do_step(self, t: float, h: float) -> int:
        """fmi2DoStep; returns the status (0 ok, 1 warning); raises on anything worse,
        except a discard that comes with the FMU's request to terminate (returns 2).
        A discard with an error logged during the step is a failure: pythonfmu
        reports a failed step as discard plus 'terminated'."""
        errors_before = self.errors_logged
        status = self._doStep(self._component, t, h, 1)
        if status <= 1:
            return status
        if status == 2 and self.errors_logged == errors_before and self._wants_to_terminate():
            return 2
        self.failed_fatally = status >= 4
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
        """fmi2Reset, for another run of this instance (orchestrator/pool.py): the FMU as right after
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


# The first bytes of a shared library that this platform's loader takes (ELF, Mach-O, PE)
_LIBRARY_MAGIC = {"linux": (b"\x7fELF",), "darwin": (b"\xcf\xfa\xed\xfe", b"\xca\xfe\xba\xbe"), "win32": (b"MZ",)}


def check_binary(info: FmuInfo) -> None:
    """Refuse, before anything is instantiated, an FMU without a shared library for this platform,
    or whose library is no shared library at all."""
    platform = fmpy.platform_tuple if info.fmi_version == "3.0" else fmpy.platform
    member = f"binaries/{platform}/{info.identifier}{fmpy.sharedLibraryExtension}"
    with zipfile.ZipFile(info.path) as archive:
        names = archive.namelist()
        if member not in names:
            platforms = sorted({n.split("/")[1] for n in names if n.startswith("binaries/") and n.count("/") > 1})
            has = f"it has binaries for {', '.join(platforms)} only" if platforms else "it has no binaries"
            raise UserError(f"{info.path}: no binary for this platform ({member}): {has}; ask its supplier for a "
                            f"{platform} build")
        with archive.open(member) as library:
            head = library.read(4)
    magic = next((m for prefix, m in _LIBRARY_MAGIC.items() if sys.platform.startswith(prefix)), ())
    if magic and not head.startswith(magic):
        raise UserError(f"{info.path}: {member} is not a shared library for {platform} "
                        f"(it starts with {head!r})")


def cache_dir() -> Path:
    """Where FMUs are unpacked: fmus/ in the user cache (orchestrator/cache.py)."""
    return cache_root() / "fmus"


def extract_fmu(path: Path) -> Path:
    """Unpack an FMU once, into a cache folder named by its content, and keep it there.

    A pythonfmu FMU imports its bundled Python package from its own folder and that
    package stays in sys.modules; if the folder were deleted after a run, the next
    FMU in the process needing a not-yet-imported module of the same package would
    fail. A content-named folder also lets parallel workers share one extraction.
    """
    digest = hashlib.sha256(path.read_bytes()).hexdigest()[:16]
    target = cache_dir() / f"{path.stem}-{digest}"
    if not (target / "modelDescription.xml").is_file():
        target.parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=f".{path.stem}-", dir=target.parent))
        try:
            extract(str(path), unzipdir=str(staging))
        except (OSError, zipfile.BadZipFile, zipfile.LargeZipFile) as exc:  # a full disk, a damaged archive
            shutil.rmtree(staging, ignore_errors=True)
            raise UserError(f"{path}: cannot unpack it into {target.parent}: {exc}") from None
        try:
            os.replace(staging, target)
        except OSError:  # another process got there first: use its copy
            shutil.rmtree(staging, ignore_errors=True)
    return target
