"""`CoreSlave`: a pythonfmu slave that wraps a pure-Python model core.

Life cycle, as FMI 2.0 co-simulation prescribes it:

* instantiate -> parameters and inputs may be set;
* initialization mode -> outputs are readable; the core is (re)built from the
  parameters on first need, so parameters set in initialization mode count;
* doStep(t, h) -> ``advance`` the core from t to t + h with the inputs held.

Outputs with direct feedthrough (``Port.depends_on``) are recomputed lazily on
the first read after any input changed, so a master that sets inputs and then
reads outputs at the same time point sees consistent values.

All state lives on the instance: module globals would be shared by every
instance of every FMU loaded into the same Python process. That makes the
instance's fields, core included, the FMU state of fmi2GetFMUstate and
fmi2SerializeFMUstate (components/fmi/state.py).
"""

from __future__ import annotations

import sys
import uuid
from operator import attrgetter
from pathlib import Path
from typing import Any, ClassVar
from xml.etree.ElementTree import Element, SubElement, tostring

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real, String
from pythonfmu.enums import Fmi2Initial, Fmi2Status

from . import state
from .digest import source_digest
from .exit_order import finalize_pythonfmu_first
from .provenance import stale_warning
from .ports import Port
from .units import DISPLAY_UNITS, UNITS

# pythonfmu 0.7.0's fmi2Instantiate (findClass in its C++ wrapper) re-executes the
# slave script in the module's __dict__ and then releases a borrowed reference to
# that dict: one reference too few per instance. Once the count reaches zero the
# dict is freed while sys.modules still holds the module, and the next instance
# (or interpreter exit) reads freed memory. Every execution of a script that
# defines a CoreSlave subclass gives one reference back, before it is taken, in
# __init_subclass__. This list is process bookkeeping, not model state.
_PYTHONFMU_REFERENCE_DEBT: list[dict[str, Any]] = []

# Fields that tie an instance to its host, or caches and constants rebuilt by __init__: never part of
# an FMU state. The first group is set by pythonfmu's Fmi2Slave.__init__; "vars" holds getters bound
# to this instance and the C++ wrapper keeps a reference to "log_queue", so neither may be replaced.
_NOT_STATE = frozenset({
    "vars", "instance_name", "resources", "visible", "log_queue", "guid",
    "author", "license", "version", "copyright", "modelName", "description", "default_experiment",
    "_parameter_refs", "_accessors",
})

_VARIABLE_CLASSES = {"Real": Real, "Integer": Integer, "Boolean": Boolean, "String": String}
_ZERO = {"Real": 0.0, "Integer": 0, "Boolean": False, "String": ""}
_PACKAGE_DIR = Path(__file__).resolve().parents[1]


def _pythonfmu_variable(port: Port) -> Any:
    kwargs: dict[str, Any] = {
        "causality": Fmi2Causality[port.causality],
        "variability": Fmi2Variability[port.variability],
        "description": port.description or None,
    }
    if port.causality == "parameter":
        kwargs["initial"] = Fmi2Initial.exact
    return _VARIABLE_CLASSES[port.type](port.name, **kwargs)


class CoreSlave(Fmi2Slave):
    """Base class of every auv-cosim FMU. Subclasses declare ``ports`` and implement
    ``create_core``, ``update_outputs`` and ``advance``."""

    ports: ClassVar[tuple[Port, ...]] = ()
    author = "auv-cosim developers"
    license = "MIT"

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        frame = sys._getframe(1)  # up through ABCMeta.__new__ to the script running the class statement
        while frame is not None and frame.f_code.co_name != "<module>":
            frame = frame.f_back
        if frame is not None:
            _PYTHONFMU_REFERENCE_DEBT.append(frame.f_globals)

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        finalize_pythonfmu_first(self.resources)
        self.time = 0.0  # of the current state: the start time, then the end of the last step
        self.core: Any = None
        self._outputs_stale = True
        self._started = False
        self._parameter_refs: set[int] = set()
        self._accessors: dict[tuple[str, tuple[int, ...]], tuple[tuple[str, ...], Any]] = {}
        for port in self.ports:
            setattr(self, port.name, _ZERO[port.type] if port.start is None else port.start)
            variable = _pythonfmu_variable(port)
            self.register_variable(variable)
            if port.causality == "parameter":
                self._parameter_refs.add(variable.value_reference)
        stale = stale_warning(_PACKAGE_DIR)
        if stale:
            self.log(stale, Fmi2Status.warning)

    # -- hooks for subclasses -------------------------------------------------

    @classmethod
    def built_files(cls) -> dict[str, str]:
        """Files the build computes once and writes into the FMU's copy of the package, by path
        relative to it (the controller's placed gains, components/controller/design.py); none here."""
        return {}

    def create_core(self) -> Any:
        """Build the model core from the parameter attributes; raise ValueError on bad values."""
        raise NotImplementedError

    def update_outputs(self) -> None:
        """Write every output attribute from the core (and, for feedthrough, the inputs)."""
        raise NotImplementedError

    def advance(self, t: float, h: float) -> None:
        """Advance the core from t to t + h with the current inputs held."""
        raise NotImplementedError

    # -- FMI life cycle --------------------------------------------------------

    @property
    def started(self) -> bool:
        """Whether initialization mode is over (parameters are then fixed)."""
        return self._started

    def setup_experiment(self, start_time: float, stop_time: float | None, tolerance: float | None) -> None:
        self.time = start_time

    def exit_initialization_mode(self) -> None:
        self._sync()
        self._started = True

    def do_step(self, current_time: float, step_size: float) -> bool:
        try:
            self._sync()
            self.advance(current_time, step_size)
        except Exception as exc:  # reported to the master as fmi2Discard with a logged error
            self.log(f"{type(exc).__name__} at t={current_time:g}: {exc}", Fmi2Status.error)
            return False
        self.time = current_time + step_size
        self._outputs_stale = True
        return True

    def _sync(self) -> None:
        try:
            if self.core is None:
                self.core = self.create_core()
                self._outputs_stale = True
                finalize_pythonfmu_first(self.resources)  # after what a core imports late (e.g. scipy)
            if self._outputs_stale:
                self.update_outputs()
                self._outputs_stale = False
        except Exception as exc:
            self.log(f"{type(exc).__name__}: {exc}", Fmi2Status.error)
            raise

    def _touched(self, vrs: list[int]) -> None:
        self._outputs_stale = True
        if not self._started and not self._parameter_refs.isdisjoint(vrs):
            self.core = None

    # Real, Integer and Boolean values move through attribute accessors prepared once per list of
    # value references (a master asks for the same lists every step); pythonfmu's generic path
    # (a getter lambda, an isinstance and a conversion per variable) cost several microseconds a call.

    def _accessor(self, kind: str, vrs: list[int]) -> tuple[tuple[str, ...], Any]:
        key = (kind, tuple(vrs))
        found = self._accessors.get(key)
        if found is None:
            names = []
            for vr in vrs:
                if not 0 <= vr < len(self.ports) or self.ports[vr].type != kind:
                    raise TypeError(f"Variable with valueReference={vr} is not of type {kind}!")
                names.append(self.ports[vr].name)
            found = self._accessors[key] = (tuple(names), attrgetter(*names) if names else None)
        return found

    def _get(self, kind: str, vrs: list[int]) -> list[Any]:
        self._sync()
        names, read = self._accessor(kind, vrs)
        if not names:
            return []
        return [read(self)] if len(names) == 1 else list(read(self))

    def _set(self, kind: str, vrs: list[int], values: list[Any]) -> None:
        names, _ = self._accessor(kind, vrs)
        for name, value in zip(names, values):
            setattr(self, name, value)
        self._touched(vrs)

    def get_real(self, vrs: list[int]) -> list[float]:
        return self._get("Real", vrs)

    def get_integer(self, vrs: list[int]) -> list[int]:
        return self._get("Integer", vrs)

    def get_boolean(self, vrs: list[int]) -> list[bool]:
        return self._get("Boolean", vrs)

    def get_string(self, vrs: list[int]) -> list[str]:
        self._sync()
        return super().get_string(vrs)

    def set_real(self, vrs: list[int], values: list[float]) -> None:
        self._set("Real", vrs, values)

    def set_integer(self, vrs: list[int], values: list[int]) -> None:
        self._set("Integer", vrs, values)

    def set_boolean(self, vrs: list[int], values: list[bool]) -> None:
        self._set("Boolean", vrs, values)

    def set_string(self, vrs: list[int], values: list[str]) -> None:
        super().set_string(vrs, values)
        self._touched(vrs)

    # -- FMU state (components/fmi/state.py) ---------------------------------------------

    def _get_fmu_state(self) -> state.FmuState:
        return state.capture(self, _NOT_STATE)

    def _set_fmu_state(self, saved: state.FmuState) -> None:
        try:
            state.restore(self, saved, _NOT_STATE)
        except Exception as exc:  # raised, it would be fmi2Fatal, and pythonfmu frees the instance's objects
            self.log(f"FMU state not set: {exc}", Fmi2Status.error)

    @staticmethod
    def _fmu_state_to_bytes(saved: state.FmuState) -> bytes:
        return state.to_bytes(saved)

    @staticmethod
    def _fmu_state_from_bytes(data: bytes) -> state.FmuState:
        return state.from_bytes(data)

    # -- modelDescription ----------------------------------------------------------

    def to_xml(self, model_options: dict[str, str] = {}) -> Element:
        """pythonfmu's description plus units, exact Real start values, ModelStructure dependencies, a
        reproducible guid and date-free header, and the FMU-state capabilities this class implements."""
        root = super().to_xml({**model_options, "canGetAndSetFMUstate": True, "canSerializeFMUstate": True})
        root.attrib.pop("generationDateAndTime", None)
        index = {port.name: i + 1 for i, port in enumerate(self.ports)}

        for port, element in zip(self.ports, root.find("ModelVariables")):
            real = element.find("Real")
            if port.unit is not None:
                real.set("unit", port.unit)
                if port.unit in DISPLAY_UNITS:  # angles are shown in degrees, computed in radians
                    real.set("displayUnit", DISPLAY_UNITS[port.unit][0])
            if real is not None and "start" in real.attrib:  # pythonfmu writes 16 digits; a double needs 17
                real.set("start", repr(float(getattr(self, port.name))))

        root.insert(1, _unit_definitions(sorted({p.unit for p in self.ports if p.unit})))

        structure = root.find("ModelStructure")
        structure.clear()
        outputs = [p for p in self.ports if p.causality == "output"]
        parameters = [index[p.name] for p in self.ports if p.causality == "parameter"]
        if outputs:
            listed = SubElement(structure, "Outputs")
            initial = SubElement(structure, "InitialUnknowns")
            for port in outputs:
                direct = sorted(index[name] for name in port.depends_on)
                SubElement(listed, "Unknown", index=str(index[port.name]), dependencies=_join(direct))
                # initial values may depend on every parameter: a safe over-approximation
                SubElement(initial, "Unknown", index=str(index[port.name]),
                           dependencies=_join(sorted(direct + parameters)))

        root.set("guid", "{%s}" % _reproducible_guid(root))
        return root


def _join(indices: list[int]) -> str:
    return " ".join(str(i) for i in indices)


def _unit_definitions(names: list[str]) -> Element:
    definitions = Element("UnitDefinitions")
    for name in names:
        exponents, factor = UNITS[name]
        unit = SubElement(definitions, "Unit", name=name)
        base = {key: str(value) for key, value in exponents.items()}
        if factor != 1.0:
            base["factor"] = repr(factor)
        SubElement(unit, "BaseUnit", base)
        if name in DISPLAY_UNITS:
            shown, display_factor = DISPLAY_UNITS[name]
            SubElement(unit, "DisplayUnit", name=shown, factor=repr(display_factor))
    return definitions


def _reproducible_guid(root: Element) -> uuid.UUID:
    """Same sources and same interface -> same guid; any change -> a new one."""
    root.set("guid", "")
    text = tostring(root, encoding="unicode")
    return uuid.uuid5(uuid.NAMESPACE_URL, f"auv-cosim:{source_digest(_PACKAGE_DIR)}:{text}")
