"""Read an SSP 1.0 system (a .ssp archive or a .ssd file) into a `Wiring`.

Semantics follow the SSP 1.0 standard (ssp-standard.org, section 5): connector
names are FMU variable names; a connection's start and end do not say which
way data flows, the connected variables do; a parameter binding's values are
applied by variable name, later bindings win and a system's bindings win over
its components'; a LinearTransformation acts after any unit conversion, unless
suppressUnitConversion is true. What auv-cosim cannot run (nested systems,
system connectors, parameter mappings, ...) is an error naming the element.
"""

from __future__ import annotations

import re
import zipfile
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import unquote, urlparse
from urllib.request import url2pathname

from lxml import etree

from ..errors import UserError, WiringError, did_you_mean
from ..fmu_import import FmuInfo, Variable, read_fmu
from ..wiring import (ALGORITHMS, EXCHANGES, INITIALIZATIONS, NAN_POLICIES, Component, Connection, Event, Experiment,
                      Output, Wiring)
from .format import (AUV, AUV_ANNOTATION, FMU_TYPE, OSP, OSP_ANNOTATION, PARAMETER_SET_TYPE, SSC, SSD, SSD_NAME,
                     SSV, Value, parse_typed)

NS = {"ssd": SSD, "ssc": SSC, "ssv": SSV, "osp": OSP, "auv": AUV}
_IDENTIFIER = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_VALUE_TYPES = ("Real", "Integer", "Boolean", "String")
_TRANSFORMATIONS = ("BooleanMappingTransformation", "IntegerMappingTransformation",
                    "EnumerationMappingTransformation")
_SETTINGS = {"version", "stepSize", "algorithm", "nan", "initIterations", "plots", "order", "stopWhen", "exchange",
             "initialization"}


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
    return TableReader(path, ssd).wiring(default_step, default_stop)


def _a(word: str) -> str:
    return ("an " if word[0].lower() in "aeiou" else "a ") + word


def _unpack(path: Path, workdir: Path) -> Path:
    try:
        with zipfile.ZipFile(path) as archive:
            if SSD_NAME not in archive.namelist():
                raise WiringError(str(path), "", f"no {SSD_NAME} at the top of the archive",
                                  "an .ssp is a zip file with SystemStructure.ssd at its root")
            archive.extractall(workdir)  # zipfile drops absolute paths and '..' from member names
    except zipfile.BadZipFile as exc:
        raise WiringError(str(path), "", f"not an SSP archive (a zip file): {exc}") from None
    return workdir / SSD_NAME


@dataclass
class _Part:
    """A component as read: its FMU, connectors and parameter values."""

    element: etree._Element
    name: str
    fmu: Path
    info: FmuInfo
    connectors: dict[str, Variable] = field(default_factory=dict)
    parameters: dict[str, Value] = field(default_factory=dict)
    step_hint: float | None = None


@dataclass(frozen=True)
class _Parameter:
    element: etree._Element
    name: str
    type: str
    value: Value
    unit: str | None


class TableReader:
    def __init__(self, path: Path, ssd: Path) -> None:
        self.source = str(path)
        self.ssd = ssd.resolve()
        self.base = self.ssd.parent
        self.parser = etree.XMLParser(resolve_entities=False, no_network=True, remove_comments=True, remove_pis=True)

    # -- errors ---------------------------------------------------------------------

    def fail(self, element: etree._Element | None, message: str, hint: str = "") -> WiringError:
        return WiringError(self.source, self.where(element) if element is not None else "", message, hint)

    def where(self, element: etree._Element) -> str:
        """e.g. 'SystemStructure.ssd:14 Component 'plant' Connector 'x''."""
        file = self.relative(element.getroottree().docinfo.URL)
        parts = []
        for node in reversed([element, *element.iterancestors()]):
            tag = etree.QName(node).localname
            if tag in ("Component", "Connector", "Parameter", "ParameterSet"):
                parts.append(f"{tag} {node.get('name')!r}")
            elif tag == "Connection":
                start, end = (".".join(filter(None, (node.get(f"{side}Element"), node.get(f"{side}Connector"))))
                              for side in ("start", "end"))
                parts.append(f"Connection {start} -> {end}")
            elif tag in ("ParameterBinding", "DefaultExperiment", "Settings", "Event", "Set", "StepMultiple"):
                parts.append(tag)
        return f"{file}:{element.sourceline} " + (" ".join(parts) or etree.QName(element).localname)

    def relative(self, url: str | None) -> str:
        if not url:
            return "?"
        try:
            return Path(url).relative_to(self.base).as_posix()
        except ValueError:
            return url

    # -- files ----------------------------------------------------------------------

    def parse(self, path: Path, referrer: etree._Element | None) -> etree._Element:
        if not path.is_file():
            raise self.fail(referrer, f"no such file {self.relative(str(path))}")
        try:
            return etree.parse(str(path), self.parser).getroot()
        except etree.XMLSyntaxError as exc:
            raise WiringError(self.source, self.relative(str(path)), f"not well-formed XML: {exc}") from None

    def resolve(self, element: etree._Element, attribute: str) -> Path:
        """A source URI relative to the .ssd (SSP's default sourceBase) or a file: URI, as a path."""
        uri = element.get(attribute)
        if not uri:
            raise self.fail(element, f"missing {attribute} attribute")
        parsed = urlparse(uri)
        if parsed.scheme == "file":
            return Path(url2pathname(parsed.path))
        if parsed.scheme:
            raise self.fail(element, f"{attribute}={uri!r}: only relative and file: URIs are supported")
        return (self.base / unquote(parsed.path)).resolve()

    # -- the system -----------------------------------------------------------------

    def wiring(self, default_step: float | None, default_stop: float | None) -> Wiring:
        root = self.parse(self.ssd, None)
        if root.tag != f"{{{SSD}}}SystemStructureDescription":
            raise self.fail(root, f"the root element is {root.tag}, not ssd:SystemStructureDescription",
                            f"an SSP 1.0 system description uses the namespace {SSD}")
        if not root.get("version", "").startswith("1."):
            raise self.fail(root, f"SSP version {root.get('version')!r}; auv-cosim reads SSP 1.0")
        system = root.find("ssd:System", NS)
        if system is None:
            raise self.fail(root, "no ssd:System element")
        parts = self.parts(system)
        for parameter in self.bindings(system):  # after the components': a system's bindings take precedence
            component, dot, name = parameter.name.partition(".")
            if not dot or component not in parts:
                raise self.fail(parameter.element, f"{parameter.name!r} names no component's variable",
                                "system-level parameters are named COMPONENT.VARIABLE")
            self.apply(parts[component], parameter, name)
        connections = self.connections(system, parts)
        experiment_element = root.find("ssd:DefaultExperiment", NS)
        settings = self.settings(experiment_element)
        experiment = self.experiment(experiment_element, settings, parts, default_step, default_stop)
        multiples = self.step_multiples(settings, parts, experiment.step)
        components = {name: Component(name, part.fmu, dict(part.parameters), multiples.get(name, 1))
                      for name, part in parts.items()}
        events = self.events(settings, experiment) if settings is not None else ()
        log = tuple(e.get("pattern", "") for e in settings.iterfind("auv:Log", NS)) if settings is not None else ()
        plots = self.boolean(settings, "plots", True) if settings is not None else True
        return Wiring(Path(self.source), experiment, components, tuple(connections), tuple(events),
                      Output(None, log, plots))

    def parts(self, system: etree._Element) -> dict[str, _Part]:
        connector = system.find("ssd:Connectors/ssd:Connector", NS)
        if connector is not None:
            raise self.fail(connector, "system connectors are not supported", "connect component connectors directly")
        elements = system.find("ssd:Elements", NS)
        parts: dict[str, _Part] = {}
        for element in elements if elements is not None else ():
            tag = etree.QName(element).localname
            if tag != "Component":
                raise self.fail(element, f"{tag} elements are not supported; auv-cosim runs one flat system of FMUs")
            part = self.part(element)
            if part.name in parts:
                raise self.fail(element, f"a second component named {part.name!r}")
            parts[part.name] = part
        if not parts:
            raise self.fail(system, "the system has no components")
        return parts

    def part(self, element: etree._Element) -> _Part:
        name = element.get("name", "")
        if not _IDENTIFIER.match(name):
            raise self.fail(element, "auv-cosim needs component names that are identifiers (letters, digits, _)",
                            "rename the component; a dot would make COMPONENT.VARIABLE ambiguous")
        kind = element.get("type", FMU_TYPE)
        if kind != FMU_TYPE:
            raise self.fail(element, f"type {kind!r}: auv-cosim runs FMUs ({FMU_TYPE}) only")
        if element.get("implementation", "any") == "ModelExchange":
            raise self.fail(element, "implementation 'ModelExchange': auv-cosim runs co-simulation FMUs")
        fmu = self.resolve(element, "source")
        try:
            info = read_fmu(fmu)
        except UserError as exc:
            raise self.fail(element, str(exc)) from None
        part = _Part(element, name, fmu, info)
        for connector in element.iterfind("ssd:Connectors/ssd:Connector", NS):
            part.connectors[connector.get("name", "")] = self.connector(part, connector)
        for parameter in self.bindings(element):
            self.apply(part, parameter, parameter.name)
        osp = self.annotation(element, OSP_ANNOTATION)
        hint = osp.find("osp:StepSizeHint", NS) if osp is not None else None
        if hint is not None:
            part.step_hint = self.number(hint, "value")
        return part

    def connector(self, part: _Part, connector: etree._Element) -> Variable:
        name, fmu = connector.get("name", ""), part.info.path.name
        variable = part.info.variables.get(name)
        if variable is None:
            raise self.fail(connector, f"{fmu} has no variable {name!r}", did_you_mean(name, part.info.variables))
        kind = connector.get("kind")
        if kind != variable.causality:
            raise self.fail(connector, f"kind {kind!r}, but {name} is {_a(variable.causality)} of {fmu}")
        typed = next((child for child in connector if child.tag.startswith(f"{{{SSC}}}")), None)
        if typed is not None:
            type_name = etree.QName(typed).localname
            if type_name != variable.type:
                raise self.fail(connector, f"type {type_name}, but {name} is {_a(variable.type)} of {fmu}")
            unit = typed.get("unit")
            if unit and variable.unit and unit != variable.unit:
                raise self.fail(connector, f"unit [{unit}], but {fmu} gives {name} in [{variable.unit}]")
        return variable

    # -- parameters -----------------------------------------------------------------

    def bindings(self, element: etree._Element) -> Iterator[_Parameter]:
        """The parameters of an element's bindings in document order (later ones win)."""
        for binding in element.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", NS):
            kind = binding.get("type", PARAMETER_SET_TYPE)
            if kind != PARAMETER_SET_TYPE:
                raise self.fail(binding, f"type {kind!r}: only SSP parameter sets ({PARAMETER_SET_TYPE}) are read")
            if binding.find("ssd:ParameterMapping", NS) is not None:
                raise self.fail(binding, "parameter mappings are not supported", "give the values under their names")
            if binding.get("sourceBase", "SSD") != "SSD":
                raise self.fail(binding, "sourceBase 'component' (a parameter file inside the FMU) is not supported")
            if binding.get("source"):
                parameter_set = self.parse(self.resolve(binding, "source"), binding)
            else:
                parameter_set = binding.find("ssd:ParameterValues/ssv:ParameterSet", NS)
                if parameter_set is None:
                    raise self.fail(binding, "neither a source nor inline ssd:ParameterValues/ssv:ParameterSet")
            if parameter_set.tag != f"{{{SSV}}}ParameterSet":
                raise self.fail(parameter_set, f"{parameter_set.tag} is not an ssv:ParameterSet")
            prefix = binding.get("prefix", "")
            for parameter in parameter_set.iterfind("ssv:Parameters/ssv:Parameter", NS):
                yield self.parameter(parameter, prefix)

    def parameter(self, element: etree._Element, prefix: str) -> _Parameter:
        typed = next((child for child in element if child.tag.startswith(f"{{{SSV}}}")), None)
        kind = etree.QName(typed).localname if typed is not None else "no"
        if kind not in _VALUE_TYPES:
            raise self.fail(element, f"{kind} values are not supported", "use Real, Integer, Boolean or String")
        text = typed.get("value")
        try:
            value = parse_typed(kind, text if text is not None else "")
        except ValueError:
            raise self.fail(element, f"{text!r} is not a valid {kind}") from None
        return _Parameter(element, prefix + element.get("name", ""), kind, value, typed.get("unit"))

    def apply(self, part: _Part, parameter: _Parameter, name: str) -> None:
        fmu = part.info.path.name
        variable = part.info.variables.get(name)
        if variable is None:
            # SSP lets a master ignore such a value; auv-cosim refuses it, as it refuses a typo in a wiring file
            raise self.fail(parameter.element, f"{fmu} has no variable {name!r}",
                            did_you_mean(name, part.info.variables))
        if variable.causality not in ("parameter", "input"):
            raise self.fail(parameter.element, f"{name} is {_a(variable.causality)} of {fmu}; "
                            "parameter sets set parameters and input start values")
        if parameter.type != variable.type:
            raise self.fail(parameter.element, f"{_a(parameter.type)} value for {fmu}'s {variable.type} {name}")
        if parameter.unit and variable.unit and parameter.unit != variable.unit:
            raise self.fail(parameter.element, f"given in [{parameter.unit}], {fmu} has {name} in [{variable.unit}]",
                            "auv-cosim does not convert parameter units")
        part.parameters[name] = parameter.value

    # -- connections ----------------------------------------------------------------

    def connections(self, system: etree._Element, parts: dict[str, _Part]) -> list[Connection]:
        connections = []
        for element in system.iterfind("ssd:Connections/ssd:Connection", NS):
            (a, va), (b, vb) = (self.end(element, parts, side) for side in ("start", "end"))
            if va.causality == "input" and vb.causality == "output":  # start and end do not give the direction
                (a, va), (b, vb) = (b, vb), (a, va)
            key = self.where(element)
            gain, offset = self.transformation(element, a, va, b, vb)
            explicit = gain is not None
            connections.append(Connection(f"{a.name}.{va.name}", f"{b.name}.{vb.name}", key, gain, offset,
                                          convert=not explicit and va.type == "Real"))
        return connections

    def end(self, element: etree._Element, parts: dict[str, _Part], side: str) -> tuple[_Part, Variable]:
        component, connector = element.get(f"{side}Element"), element.get(f"{side}Connector", "")
        if component is None:
            raise self.fail(element, "connections to system connectors are not supported")
        if component not in parts:
            raise self.fail(element, f"unknown component {component!r}", did_you_mean(component, parts))
        part = parts[component]
        if connector not in part.connectors:
            raise self.fail(element, f"{component} has no Connector {connector!r}",
                            "every connected variable needs a Connector on its Component")
        return part, part.connectors[connector]

    def transformation(self, element: etree._Element, a: _Part, va: Variable, b: _Part,
                       vb: Variable) -> tuple[float | None, float | None]:
        """(gain, offset) for the wiring, or (None, None) to convert units by the FMUs' definitions."""
        for name in _TRANSFORMATIONS:
            if element.find(f"ssc:{name}", NS) is not None:
                raise self.fail(element, f"{name} is not supported", "only LinearTransformation is")
        linear = element.find("ssc:LinearTransformation", NS)
        suppress = self.boolean(element, "suppressUnitConversion", False)
        if va.type != "Real" or (linear is None and not suppress):
            return None, None
        factor = self.number(linear, "factor", 1.0) if linear is not None else 1.0
        offset = self.number(linear, "offset", 0.0) if linear is not None else 0.0
        if suppress or va.unit == vb.unit or va.unit is None or vb.unit is None:
            return factor, offset
        source, target = a.info.units.get(va.unit), b.info.units.get(vb.unit)
        if source is None or target is None or source.dimension != target.dimension:
            raise self.fail(element, f"cannot convert [{va.unit}] to [{vb.unit}] before the LinearTransformation",
                            'set suppressUnitConversion="true" if the transformation is the whole conversion')
        # the transformation acts on the value already converted to the target unit (SSP 1.0, ssc schema)
        unit_gain, unit_offset = source.factor / target.factor, (source.offset - target.offset) / target.factor
        return factor * unit_gain, factor * unit_offset + offset

    # -- experiment and annotations -------------------------------------------------

    def annotation(self, owner: etree._Element | None, kind: str) -> etree._Element | None:
        """The owner's ssc:Annotation of the given type, if any."""
        if owner is None:
            return None
        return next((a for a in owner.iterfind("ssd:Annotations/ssc:Annotation", NS) if a.get("type") == kind), None)

    def settings(self, experiment: etree._Element | None) -> etree._Element | None:
        """Our annotation's auv:Settings, checked for unknown attributes, elements and versions."""
        annotation = self.annotation(experiment, AUV_ANNOTATION)
        if annotation is None:
            return None
        settings = annotation.find("auv:Settings", NS)
        if settings is None:
            raise self.fail(annotation, f"an {AUV_ANNOTATION} annotation without auv:Settings")
        if settings.get("version") != "1":
            raise self.fail(settings, f"version {settings.get('version')!r}; this auv-cosim reads version 1")
        for name in settings.attrib:
            if name not in _SETTINGS:
                raise self.fail(settings, f"unknown attribute {name!r}", did_you_mean(name, _SETTINGS))
        for child in settings:
            if child.tag not in (f"{{{AUV}}}StepMultiple", f"{{{AUV}}}Event", f"{{{AUV}}}Log"):
                raise self.fail(child, f"unknown element {child.tag}")
        return settings

    def experiment(self, element: etree._Element | None, settings: etree._Element | None, parts: dict[str, _Part],
                   default_step: float | None, default_stop: float | None) -> Experiment:
        start = self.number(element, "startTime", 0.0) if element is not None else 0.0
        stop = default_stop
        if element is not None and element.get("stopTime") is not None:
            stop = self.number(element, "stopTime")
        if stop is None:
            raise self.fail(element, "no DefaultExperiment stopTime", "give the stop time with --stop")
        step = self.step(element, settings, parts, default_step)
        if settings is None:
            return self.checked(element, Experiment(start, stop, step))
        algorithm = settings.get("algorithm", "jacobi")
        nan = settings.get("nan", "error")
        exchange = settings.get("exchange", "consistent")
        initialization = settings.get("initialization", "exchange")
        for what, value, choices in (("algorithm", algorithm, ALGORITHMS), ("nan", nan, NAN_POLICIES),
                                     ("exchange", exchange, EXCHANGES),
                                     ("initialization", initialization, INITIALIZATIONS)):
            if value not in choices:
                raise self.fail(settings, f"{what} {value!r} is not one of {', '.join(choices)}")
        iterations = settings.get("initIterations", "20")
        if not iterations.isdigit() or int(iterations) < 1:
            raise self.fail(settings, f"initIterations {iterations!r} is not an integer >= 1")
        order = tuple(settings.get("order", "").split())
        if order and algorithm != "gauss-seidel":
            raise self.fail(settings, "an order only applies to algorithm gauss-seidel")
        if exchange == "delayed" and algorithm != "jacobi":
            raise self.fail(settings, "the delayed exchange only applies to algorithm jacobi")
        return self.checked(settings, Experiment(start, stop, step, algorithm, order, settings.get("stopWhen", ""),
                                                 nan, int(iterations), exchange, initialization))

    def step(self, element: etree._Element | None, settings: etree._Element | None, parts: dict[str, _Part],
             default_step: float | None) -> float:
        """Ours, else libcosim's base step, else --step, else the smallest of the FMUs' stepSize."""
        if settings is not None:
            return self.number(settings, "stepSize")
        osp = self.annotation(element, OSP_ANNOTATION)
        algorithm = osp.find("osp:Algorithm/osp:FixedStepAlgorithm", NS) if osp is not None else None
        if algorithm is not None:
            return self.number(algorithm, "baseStepSize")
        if default_step is not None:
            return default_step
        steps = [p.info.default_experiment["stepSize"] for p in parts.values() if "stepSize" in p.info.default_experiment]
        if not steps:
            raise self.fail(element, "no communication step: no org.auv-cosim or OSP annotation and no FMU "
                            "DefaultExperiment stepSize", "give the step with --step")
        return min(steps)

    def checked(self, element: etree._Element | None, e: Experiment) -> Experiment:
        if e.step <= 0:
            raise self.fail(element, f"step must be > 0, got {e.step:g}")
        if e.stop <= e.start:
            raise self.fail(element, f"stop ({e.stop:g}) must be after start ({e.start:g})")
        return e

    def step_multiples(self, settings: etree._Element | None, parts: dict[str, _Part], step: float) -> dict[str, int]:
        if settings is None:  # libcosim's rule: the base steps that fit into the hint, at least one
            return {name: max(1, int(p.step_hint / step + 1e-9)) for name, p in parts.items() if p.step_hint}
        multiples = {}
        for element in settings.iterfind("auv:StepMultiple", NS):
            component, value = element.get("component", ""), element.get("value", "")
            if component not in parts:
                raise self.fail(element, f"unknown component {component!r}", did_you_mean(component, parts))
            if not value.isdigit() or int(value) < 1:
                raise self.fail(element, f"value {value!r} is not an integer >= 1")
            multiples[component] = int(value)
        return multiples

    def events(self, settings: etree._Element, experiment: Experiment) -> list[Event]:
        events = []
        for element in settings.iterfind("auv:Event", NS):
            time = self.number(element, "time")
            if not experiment.start <= time <= experiment.stop:
                raise self.fail(element, f"{time:g} s lies outside the experiment "
                                f"[{experiment.start:g}, {experiment.stop:g}]")
            assignments: dict[str, Value] = {}
            for assignment in element.iterfind("auv:Set", NS):
                kind, text = assignment.get("type", ""), assignment.get("value", "")
                try:
                    assignments[assignment.get("variable", "")] = parse_typed(kind, text)
                except ValueError:
                    raise self.fail(assignment, f"{text!r} is not a valid {kind or 'value without a type'}") from None
            if not assignments:
                raise self.fail(element, "sets nothing")
            events.append(Event(time, assignments, self.where(element)))
        return sorted(events, key=lambda e: e.time)

    # -- attribute values -----------------------------------------------------------

    def number(self, element: etree._Element, name: str, default: float | None = None) -> float:
        text = element.get(name)
        if text is None:
            if default is None:
                raise self.fail(element, f"missing {name} attribute")
            return default
        try:
            return float(text)
        except ValueError:
            raise self.fail(element, f"{name}={text!r} is not a number") from None

    def boolean(self, element: etree._Element, name: str, default: bool) -> bool:
        text = element.get(name)
        try:
            return default if text is None else bool(parse_typed("Boolean", text))
        except ValueError:
            raise self.fail(element, f"{name}={text!r} is not true or false") from None
