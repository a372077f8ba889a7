"""Write a wiring file's system as an SSP 1.0 archive (.ssp); see docs/ssp.md.

The archive holds SystemStructure.ssd, every FMU under resources/ and one
ParameterSet per component, resources/<component>.ssv. What SSP 1.0 cannot
say travels in the annotations defined in `ssp_format`.
"""

from __future__ import annotations

import zipfile
from pathlib import Path
from typing import Any

from lxml import etree

from .. import __version__
from ..errors import UserError, WiringError
from ..core.execution import prepare
from ..slaves.description import Variable
from .format import AUV, AUV_ANNOTATION, FMU_TYPE, OSP, OSP_ANNOTATION, SSC, SSD, SSD_NAME, SSV, ssv_text, xml_double
from ..core.system import System, item_name
from ..wiring import Experiment, Wiring

CONNECTOR_TYPES = ("Real", "Integer", "Boolean", "String", "Enumeration")
OBSERVABLE_TYPES = ("Real", "Integer", "Boolean")  # the connector types fmpy's simulate_ssp can read
# fixed entry times make the same system export to the same bytes
_ZIP_TIME = (1980, 1, 1, 0, 0, 0)


def export_ssp(wiring: Wiring, path: Path) -> Path:
    """Check the wiring against its FMUs and write it as a .ssp archive at path."""
    for name in wiring.sources:  # SSP 1.0 has FMU components only: no time series, no constants
        raise WiringError(str(wiring.source), f"sources.{name}", "SSP 1.0 has no element for a signal source",
                          "give the signals as parameters or an FMU of their own for the export")
    for name, component in wiring.components.items():
        if component.python_class:
            raise WiringError(str(wiring.source), f"components.{name}.python", "SSP 1.0 references FMUs only",
                              f"build it with `auv-cosim build {component.fmu.name}:{component.python_class}` "
                              "and give its fmu for the export")
    system = prepare(wiring)
    sources = _resource_names(wiring)
    units = _UnitTable(system)
    enumerations = _EnumerationTable()
    ssd = _system_structure(system, sources, units, enumerations)
    parameter_sets = {name: _parameter_set(system, name, units) for name in wiring.components}
    path.parent.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(path, "w") as archive:
        _store(archive, SSD_NAME, _xml(ssd), zipfile.ZIP_DEFLATED)
        for fmu, name in dict((wiring.components[c].fmu, n) for c, n in sources.items()).items():
            _store(archive, name, fmu.read_bytes(), zipfile.ZIP_STORED)  # an FMU is compressed already
        for name, parameter_set in parameter_sets.items():
            _store(archive, parameter_source(name), _xml(parameter_set), zipfile.ZIP_DEFLATED)
    return path


def parameter_source(component: str) -> str:
    return f"resources/{component}.ssv"


def _resource_names(wiring: Wiring) -> dict[str, str]:
    """Component -> resources/<file>.fmu; one copy per FMU file, distinct names for distinct files."""
    names: dict[Path, str] = {}
    for component in wiring.components.values():
        if component.fmu in names:
            continue
        name, n = f"resources/{component.fmu.name}", 1
        while name in names.values():
            n += 1
            name = f"resources/{component.fmu.stem}_{n}{component.fmu.suffix}"
        names[component.fmu] = name
    return {c.name: names[c.fmu] for c in wiring.components.values()}


def exported_connectors(system: System, component: str) -> list[Variable]:
    """The connected inputs and outputs, the outputs experiment.stop_when and .fail_when name, and
    the Real, Integer and Boolean outputs an explicit output.log names (other masters record
    connectors).

    Nothing else gets a connector. An unconnected input would be overwritten:
    fmpy's simulate_ssp wires every input connector to some connection and sets
    it each step; its start value goes into the ParameterSet instead, whose
    binding reaches any variable by name. An output connector of a type fmpy
    cannot read (String) would stop fmpy at its first step, and libcosim 0.0.6
    aborts the process on any Enumeration connector ("Don't know how to handle
    Enumeration type!"): a system whose Enumerations are unconnected still runs there.
    """
    named = {(c, v.name) for c, v in filter(None, (system.stop_when, system.fail_when))}
    if system.wiring.output.log:
        named |= {(c, v.name) for c, v in system.logged if v.causality == "output" and v.type in OBSERVABLE_TYPES}
    named |= {(l.target, l.input.name) for l in system.links} | {(l.source, l.output.name) for l in system.links}
    return [v for v in system.infos[component].variables.values() if v.type in CONNECTOR_TYPES
            and v.causality in ("input", "output") and (component, v.name) in named]


class _UnitTable:
    """The units named by connectors and parameters, defined once for the whole file."""

    def __init__(self, system: System) -> None:
        self.system = system
        self.used: dict[str, tuple[Any, str]] = {}  # name -> (Unit, FMU that defines it)

    def name(self, component: str, variable: Variable) -> str | None:
        """The variable's unit if its FMU defines it (an SSP file must define every unit it names)."""
        info = self.system.infos[component]
        unit = info.units.get(variable.unit) if variable.unit else None
        if unit is None:
            return None
        known = self.used.setdefault(variable.unit, (unit, info.path.name))
        if known[0] != unit:
            raise UserError(f"unit {variable.unit!r} is defined differently by {known[1]} and {info.path.name}; "
                            "an SSP file has one unit table, so rename one of them")
        return variable.unit

    def element(self, namespace: str, names: set[str]) -> etree._Element:
        units = etree.Element(f"{{{namespace}}}Units")
        for name in sorted(names):
            unit = self.used[name][0]
            base = {key: str(exponent) for key, exponent in
                    zip(("kg", "m", "s", "A", "K", "mol", "cd", "rad"), unit.dimension) if exponent}
            if unit.factor != 1.0:
                base["factor"] = xml_double(unit.factor)
            if unit.offset != 0.0:
                base["offset"] = xml_double(unit.offset)
            element = etree.SubElement(units, f"{{{SSC}}}Unit", name=name)
            etree.SubElement(element, f"{{{SSC}}}BaseUnit", base)
        return units


class _EnumerationTable:
    """The Enumeration types that connectors name, defined once in the SSD (SSP 1.0, ssd:Enumerations).
    Each is named by its FMU's declared type; a second definition of one name with other items gets
    the name with a suffix, _2, _3 ..., since FMUs declare their types independently."""

    def __init__(self) -> None:
        self.items: dict[str, tuple[tuple[str, int], ...]] = {}

    def name(self, variable: Variable) -> str:
        base = variable.declared_type or variable.name
        name, n = base, 1
        while self.items.setdefault(name, variable.items) != variable.items:
            n += 1
            name = f"{base}_{n}"
        return name

    def element(self) -> etree._Element:
        enumerations = etree.Element(f"{{{SSD}}}Enumerations")
        for name, items in self.items.items():
            enumeration = etree.SubElement(enumerations, f"{{{SSC}}}Enumeration", name=name)
            for item, value in items:
                etree.SubElement(enumeration, f"{{{SSC}}}Item", name=item, value=str(value))
        return enumerations


def _system_structure(system: System, sources: dict[str, str], units: _UnitTable,
                      enumerations: _EnumerationTable) -> etree._Element:
    wiring = system.wiring
    name = wiring.source.stem
    root = etree.Element(f"{{{SSD}}}SystemStructureDescription", nsmap={"ssd": SSD, "ssc": SSC, "osp": OSP, "auv": AUV},
                         version="1.0", name=name, generationTool=f"auv-cosim {__version__}")
    body = etree.SubElement(root, f"{{{SSD}}}System", name=name)
    elements = etree.SubElement(body, f"{{{SSD}}}Elements")
    for component in wiring.components.values():
        element = etree.SubElement(elements, f"{{{SSD}}}Component", name=component.name, type=FMU_TYPE,
                                   source=sources[component.name])
        connectors = exported_connectors(system, component.name)
        if connectors:
            listed = etree.SubElement(element, f"{{{SSD}}}Connectors")
            for variable in connectors:
                connector = etree.SubElement(listed, f"{{{SSD}}}Connector", name=variable.name,
                                             kind=variable.causality)
                kind = etree.SubElement(connector, f"{{{SSC}}}{variable.type}")
                unit = units.name(component.name, variable) if variable.type == "Real" else None
                if unit:
                    kind.set("unit", unit)
                if variable.type == "Enumeration":
                    kind.set("name", enumerations.name(variable))
        bindings = etree.SubElement(element, f"{{{SSD}}}ParameterBindings")
        etree.SubElement(bindings, f"{{{SSD}}}ParameterBinding", source=parameter_source(component.name))
        if component.step_multiple > 1:  # libcosim's per-component step
            hint = etree.Element(f"{{{OSP}}}StepSizeHint",
                                 value=xml_double(component.step_multiple * wiring.experiment.step))
            _annotate(etree.SubElement(element, f"{{{SSD}}}Annotations"), OSP_ANNOTATION, hint)
    if system.links:
        connections = etree.SubElement(body, f"{{{SSD}}}Connections")
        for link in system.links:
            connection = etree.SubElement(connections, f"{{{SSD}}}Connection", startElement=link.source,
                                          startConnector=link.output.name, endElement=link.target,
                                          endConnector=link.input.name)
            transformed = (link.gain, link.offset) != (1.0, 0.0)
            if transformed or link.output.unit != link.input.unit:
                # the gain and offset auv-cosim resolved are the whole conversion: no unit conversion on top
                connection.set("suppressUnitConversion", "true")
            if transformed:
                etree.SubElement(connection, f"{{{SSC}}}LinearTransformation", factor=xml_double(link.gain),
                                 offset=xml_double(link.offset))
    if enumerations.items:  # the schema's order: Enumerations, Units, DefaultExperiment
        root.append(enumerations.element())
    if units.used:
        root.append(units.element(SSD, set(units.used)))
    root.append(_default_experiment(system))
    return root


def _default_experiment(system: System) -> etree._Element:
    e = system.wiring.experiment
    experiment = etree.Element(f"{{{SSD}}}DefaultExperiment", startTime=xml_double(e.start),
                               stopTime=xml_double(e.stop))
    annotations = etree.SubElement(experiment, f"{{{SSD}}}Annotations")
    _annotate(annotations, AUV_ANNOTATION, _settings(system))
    algorithm = etree.Element(f"{{{OSP}}}Algorithm")
    etree.SubElement(algorithm, f"{{{OSP}}}FixedStepAlgorithm", baseStepSize=xml_double(e.step))
    _annotate(annotations, OSP_ANNOTATION, algorithm)
    return experiment


def _settings(system: System) -> etree._Element:
    """The org.auv-cosim annotation: everything of the wiring file that SSP 1.0 has no element for."""
    wiring = system.wiring
    e = wiring.experiment
    settings = etree.Element(f"{{{AUV}}}Settings", version="1", stepSize=xml_double(e.step),
                             algorithm=e.algorithm, nan=e.nan, initIterations=str(e.init_iterations),
                             plots=ssv_text(wiring.output.plots))
    if e.exchange != "consistent":
        settings.set("exchange", e.exchange)
    if e.initialization != "exchange":
        settings.set("initialization", e.initialization)
    if e.order:
        settings.set("order", " ".join(e.order))
    if e.stop_when:
        settings.set("stopWhen", e.stop_when)
    if e.fail_when:
        settings.set("failWhen", e.fail_when)
    defaults = Experiment()
    if e.loop_tolerance != defaults.loop_tolerance:
        settings.set("loopTolerance", xml_double(e.loop_tolerance))
    if e.loop_iterations != defaults.loop_iterations:
        settings.set("loopIterations", str(e.loop_iterations))
    if e.loop_relaxation != defaults.loop_relaxation:
        relaxation = e.loop_relaxation
        settings.set("loopRelaxation", relaxation if isinstance(relaxation, str) else xml_double(relaxation))
    for component in wiring.components.values():
        if component.step_multiple != 1:
            etree.SubElement(settings, f"{{{AUV}}}StepMultiple", component=component.name,
                             value=str(component.step_multiple))
    typed = {event.key: (event.variable, event.value) for event in system.events}
    for event in wiring.events:
        element = etree.SubElement(settings, f"{{{AUV}}}Event", time=xml_double(event.time))
        for ref in event.assignments:
            variable, value = typed[f"{event.key}.set.{ref}"]
            etree.SubElement(element, f"{{{AUV}}}Set", variable=ref, type=variable.type, value=ssv_text(value))
    for pattern in wiring.output.log:
        etree.SubElement(settings, f"{{{AUV}}}Log", pattern=pattern)
    return settings


def _parameter_set(system: System, component: str, units: _UnitTable) -> etree._Element:
    root = etree.Element(f"{{{SSV}}}ParameterSet", nsmap={"ssv": SSV, "ssc": SSC}, version="1.0", name=component,
                         generationTool=f"auv-cosim {__version__}")
    parameters = etree.SubElement(root, f"{{{SSV}}}Parameters")
    named = set()
    for variable, value in system.starts.get(component, []):
        parameter = etree.SubElement(parameters, f"{{{SSV}}}Parameter", name=variable.name)
        text = item_name(variable, value) if variable.type == "Enumeration" else ssv_text(value)  # SSV: by name
        typed = etree.SubElement(parameter, f"{{{SSV}}}{variable.type}", value=text)
        unit = units.name(component, variable) if variable.type == "Real" else None
        if unit:
            typed.set("unit", unit)
            named.add(unit)
    if named:
        root.append(units.element(SSV, named))
    return root


def _annotate(annotations: etree._Element, kind: str, content: etree._Element) -> None:
    annotation = etree.SubElement(annotations, f"{{{SSC}}}Annotation", type=kind)
    annotation.append(content)


def _xml(root: etree._Element) -> bytes:
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def _store(archive: zipfile.ZipFile, name: str, data: bytes, compression: int) -> None:
    archive.writestr(zipfile.ZipInfo(name, _ZIP_TIME), data, compress_type=compression)
