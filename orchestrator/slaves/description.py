"""An FMU's interface as the master needs it: variables, units, feedthrough, experiment.

`read_fmu` reads and checks an FMU's modelDescription.xml into an `FmuInfo`;
`info_from_description` does the same for any parsed model description (a
Python component's too), and `check_binary` refuses an FMU without a loadable
shared library for this platform before anything is instantiated.
"""

from __future__ import annotations

import sys
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import fmpy
from fmpy import read_model_description

from ..errors import UserError, missing_file, printable
from .archive import check_description

# The five kinds of value the master exchanges, FMI 2.0's types (buffers.py holds them)
TYPES = ("Real", "Integer", "Boolean", "String", "Enumeration")
# How FMI 3.0's types are exchanged as the five kinds above (orchestrator/slaves/fmi3.py)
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
    initial: str | None = None  # exact, approx or calculated, as declared (None: not given)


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
    can_get_state: bool = False  # canGetAndSetFMUstate
    can_handle_variable_step: bool = True  # canHandleVariableCommunicationStepSize (a source's: any step)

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
    check_description(path)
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
    variables = _variables(md)
    feedthrough, assumed = _feedthrough(md, variables)
    cs = md.coSimulation
    return FmuInfo(path, cs.modelIdentifier, md.modelName, md.guid, md.generationTool or "",
                   md.description or "", variables, feedthrough, _units(md), _default_experiment(md), md,
                   frozenset(assumed), md.fmiVersion, bool(cs.canGetAndSetFMUstate),
                   bool(cs.canHandleVariableCommunicationStepSize))


def _variables(md: Any) -> dict[str, Variable]:
    variables: dict[str, Variable] = {}
    fmi3 = md.fmiVersion == "3.0"
    kinds = FMI3_KINDS if fmi3 else {t: t for t in TYPES}
    for v in md.modelVariables:
        if v.type not in kinds:  # FMI 3.0 Binary and Clock: no kind of value the master exchanges
            continue
        declared = v.declaredType
        unit = v.unit or (declared.unit if declared is not None else None)
        items = tuple((i.name, int(i.value)) for i in declared.items) if v.type == "Enumeration" and declared else ()
        variables[v.name] = Variable(v.name, v.valueReference, kinds[v.type], v.causality, v.variability, unit,
                                     v.start, v.description or "", declared.name if declared is not None else None,
                                     items, v.type if fmi3 else "", v.initial)
    return variables


def _feedthrough(md: Any, variables: dict[str, Variable]) -> tuple[dict[str, tuple[str, ...]], set[str]]:
    """Each output's direct dependencies among the inputs, and the outputs that declare none
    (assumed to depend on every input)."""
    inputs = tuple(name for name, v in variables.items() if v.causality == "input")
    is_input = set(inputs)
    feedthrough, assumed = {}, set()
    listed = {u.variable.name: u for u in md.outputs}
    for name in (name for name, v in variables.items() if v.causality == "output"):
        unknown = listed.get(name)
        if unknown is None or unknown.dependencies is None:
            feedthrough[name] = inputs  # no information: assume it depends on every input
            assumed.add(name)
        else:
            feedthrough[name] = tuple(d.name for d in unknown.dependencies if d.name in is_input)
    return feedthrough, assumed


def _units(md: Any) -> dict[str, Unit]:
    units = {}
    for u in md.unitDefinitions:
        b = u.baseUnit
        units[u.name] = (Unit((b.kg, b.m, b.s, b.A, b.K, b.mol, b.cd, b.rad), b.factor, b.offset)
                         if b is not None else Unit((0,) * 8, 1.0, 0.0))
    return units


def _default_experiment(md: Any) -> dict[str, float]:
    experiment = {}
    if md.defaultExperiment is not None:
        for key in ("startTime", "stopTime", "stepSize", "tolerance"):
            value = getattr(md.defaultExperiment, key)
            if value is not None:
                experiment[key] = float(value)
    return experiment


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
