"""Read an SSP 1.0 system (a .ssp archive or a .ssd file) into a `Wiring`.

Semantics follow the SSP 1.0 standard (ssp-standard.org, section 5): connector
names are FMU variable names; parameter bindings (parameters.py) are applied
by name; connections (connections.py) take their direction from the
connected variables; the experiment (experiment.py) comes from the
DefaultExperiment and our or libcosim's annotations. What auv-cosim cannot
run (nested systems, system connectors, parameter mappings, ...) is an error
naming the element (document.py).
"""

from __future__ import annotations

import re
import zipfile
from pathlib import Path

from lxml import etree

from ..errors import UserError, WiringError, did_you_mean, with_article
from ..slaves.archive import safe_extract
from ..slaves.description import Variable, read_fmu
from ..wiring import Component, Output, Wiring
from .connections import read_connections
from .document import NS, Document, Part
from .experiment import read_events, read_experiment, read_settings, step_multiples
from .format import FMU_TYPE, OSP_ANNOTATION, SSC, SSD, SSD_NAME
from .parameters import apply, bindings

_IDENTIFIER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def load_ssp(path: Path, workdir: Path, default_step: float | None = None,
             default_stop: float | None = None) -> Wiring:
    """The system of a .ssp archive (unpacked into workdir, which must outlive the run) or
    of a .ssd file (read in place, its FMUs relative to it).

    default_step and default_stop are used where the SSP gives no step or stop
    time (the command line's --step and --stop). Raises WiringError naming the
    file and the element.
    """
    if not path.is_file():
        raise WiringError(str(path), "", "no such SSP file", "give a .ssp archive or a .ssd file")
    ssd = _unpack(path, workdir) if path.suffix.lower() == ".ssp" else path
    return _wiring(Document(path, ssd), default_step, default_stop)


def _unpack(path: Path, workdir: Path) -> Path:
    try:
        with zipfile.ZipFile(path) as archive:
            if SSD_NAME not in archive.namelist():
                raise WiringError(str(path), "", f"no {SSD_NAME} at the top of the archive",
                                  "an .ssp is a zip file with SystemStructure.ssd at its root")
    except zipfile.BadZipFile as exc:
        raise WiringError(str(path), "", f"not an SSP archive (a zip file): {exc}") from None
    safe_extract(path, workdir)  # bounded, member names checked (slaves/archive.py)
    return workdir / SSD_NAME


def _wiring(doc: Document, default_step: float | None, default_stop: float | None) -> Wiring:
    root = doc.parse(doc.ssd, None)
    if root.tag != f"{{{SSD}}}SystemStructureDescription":
        raise doc.fail(root, f"the root element is {root.tag}, not ssd:SystemStructureDescription",
                       f"an SSP 1.0 system description uses the namespace {SSD}")
    if not root.get("version", "").startswith("1."):
        raise doc.fail(root, f"SSP version {root.get('version')!r}; auv-cosim reads SSP 1.0")
    system = root.find("ssd:System", NS)
    if system is None:
        raise doc.fail(root, "no ssd:System element")
    parts = _parts(doc, system)
    for parameter in bindings(doc, system):  # after the components': a system's bindings take precedence
        component, dot, name = parameter.name.partition(".")
        if not dot or component not in parts:
            raise doc.fail(parameter.element, f"{parameter.name!r} names no component's variable",
                           "system-level parameters are named COMPONENT.VARIABLE")
        apply(doc, parts[component], parameter, name)
    connections = read_connections(doc, system, parts)
    experiment_element = root.find("ssd:DefaultExperiment", NS)
    settings = read_settings(doc, experiment_element)
    experiment = read_experiment(doc, experiment_element, settings, parts, default_step, default_stop)
    multiples = step_multiples(doc, settings, parts, experiment.step)
    components = {name: Component(name, part.fmu, dict(part.parameters), multiples.get(name, 1))
                  for name, part in parts.items()}
    events = read_events(doc, settings, experiment) if settings is not None else ()
    log = tuple(e.get("pattern", "") for e in settings.iterfind("auv:Log", NS)) if settings is not None else ()
    plots = doc.boolean(settings, "plots", True) if settings is not None else True
    return Wiring(Path(doc.source), experiment, components, tuple(connections), tuple(events),
                  Output(None, log, plots))


def _parts(doc: Document, system: etree._Element) -> dict[str, Part]:
    connector = system.find("ssd:Connectors/ssd:Connector", NS)
    if connector is not None:
        raise doc.fail(connector, "system connectors are not supported", "connect component connectors directly")
    elements = system.find("ssd:Elements", NS)
    parts: dict[str, Part] = {}
    for element in elements if elements is not None else ():
        tag = etree.QName(element).localname
        if tag != "Component":
            raise doc.fail(element, f"{tag} elements are not supported; auv-cosim runs one flat system of FMUs")
        part = _part(doc, element)
        if part.name in parts:
            raise doc.fail(element, f"a second component named {part.name!r}")
        parts[part.name] = part
    if not parts:
        raise doc.fail(system, "the system has no components")
    return parts


def _part(doc: Document, element: etree._Element) -> Part:
    name = element.get("name", "")
    if not _IDENTIFIER.match(name):
        raise doc.fail(element, "auv-cosim needs component names that are identifiers (letters, digits, _)",
                       "rename the component; a dot would make COMPONENT.VARIABLE ambiguous")
    kind = element.get("type", FMU_TYPE)
    if kind != FMU_TYPE:
        raise doc.fail(element, f"type {kind!r}: auv-cosim runs FMUs ({FMU_TYPE}) only")
    if element.get("implementation", "any") == "ModelExchange":
        raise doc.fail(element, "implementation 'ModelExchange': auv-cosim runs co-simulation FMUs")
    fmu = doc.resolve(element, "source")
    try:
        info = read_fmu(fmu)
    except UserError as exc:
        raise doc.fail(element, str(exc)) from None
    part = Part(element, name, fmu, info)
    for connector in element.iterfind("ssd:Connectors/ssd:Connector", NS):
        part.connectors[connector.get("name", "")] = _connector(doc, part, connector)
    for parameter in bindings(doc, element):
        apply(doc, part, parameter, parameter.name)
    osp = doc.annotation(element, OSP_ANNOTATION)
    hint = osp.find("osp:StepSizeHint", NS) if osp is not None else None
    if hint is not None:
        part.step_hint = doc.number(hint, "value")
    return part


def _connector(doc: Document, part: Part, connector: etree._Element) -> Variable:
    name, fmu = connector.get("name", ""), part.info.path.name
    variable = part.info.variables.get(name)
    if variable is None:
        raise doc.fail(connector, f"{fmu} has no variable {name!r}", did_you_mean(name, part.info.variables))
    kind = connector.get("kind")
    if kind != variable.causality:
        raise doc.fail(connector, f"kind {kind!r}, but {name} is {with_article(variable.causality)} of {fmu}")
    typed = next((child for child in connector if child.tag.startswith(f"{{{SSC}}}")), None)
    if typed is not None:
        type_name = etree.QName(typed).localname
        if type_name != variable.type:
            raise doc.fail(connector, f"type {type_name}, but {name} is {with_article(variable.type)} of {fmu}")
        unit = typed.get("unit")
        if unit and variable.unit and unit != variable.unit:
            raise doc.fail(connector, f"unit [{unit}], but {fmu} gives {name} in [{variable.unit}]")
    return variable
