"""The experiment: the DefaultExperiment, our org.auv-cosim settings and libcosim's OSP annotations."""

from __future__ import annotations

from lxml import etree

from ..errors import did_you_mean
from ..wiring import Event, Experiment, loop_problem
from ..wiring_keys import ALGORITHMS, EXCHANGES, INITIALIZATIONS, NAN_POLICIES
from .document import NS, Document, Part
from .format import AUV, AUV_ANNOTATION, OSP_ANNOTATION, Value, parse_typed

_SETTINGS = {"version", "stepSize", "algorithm", "nan", "initIterations", "plots", "order", "stopWhen", "failWhen",
             "exchange", "initialization", "loopTolerance", "loopIterations", "loopRelaxation"}


def read_settings(doc: Document, experiment: etree._Element | None) -> etree._Element | None:
    """Our annotation's auv:Settings, checked for unknown attributes, elements and versions."""
    annotation = doc.annotation(experiment, AUV_ANNOTATION)
    if annotation is None:
        return None
    settings = annotation.find("auv:Settings", NS)
    if settings is None:
        raise doc.fail(annotation, f"an {AUV_ANNOTATION} annotation without auv:Settings")
    if settings.get("version") != "1":
        raise doc.fail(settings, f"version {settings.get('version')!r}; this auv-cosim reads version 1")
    for name in settings.attrib:
        if name not in _SETTINGS:
            raise doc.fail(settings, f"unknown attribute {name!r}", did_you_mean(name, _SETTINGS))
    for child in settings:
        if child.tag not in (f"{{{AUV}}}StepMultiple", f"{{{AUV}}}Event", f"{{{AUV}}}Log"):
            raise doc.fail(child, f"unknown element {child.tag}")
    return settings



def read_experiment(doc: Document, element: etree._Element | None, settings: etree._Element | None, parts: dict[str, Part],
               default_step: float | None, default_stop: float | None) -> Experiment:
    start = doc.number(element, "startTime", 0.0) if element is not None else 0.0
    stop = default_stop
    if element is not None and element.get("stopTime") is not None:
        stop = doc.number(element, "stopTime")
    if stop is None:
        raise doc.fail(element, "no DefaultExperiment stopTime", "give the stop time with --stop")
    step = _step(doc, element, settings, parts, default_step)
    if settings is None:
        return _checked(doc, element, Experiment(start, stop, step))
    algorithm = settings.get("algorithm", "jacobi")
    nan = settings.get("nan", "error")
    exchange = settings.get("exchange", "consistent")
    initialization = settings.get("initialization", "exchange")
    for what, value, choices in (("algorithm", algorithm, ALGORITHMS), ("nan", nan, NAN_POLICIES),
                                 ("exchange", exchange, EXCHANGES),
                                 ("initialization", initialization, INITIALIZATIONS)):
        if value not in choices:
            raise doc.fail(settings, f"{what} {value!r} is not one of {', '.join(choices)}")
    iterations = settings.get("initIterations", "20")
    if not iterations.isdigit() or int(iterations) < 1:
        raise doc.fail(settings, f"initIterations {iterations!r} is not an integer >= 1")
    loop_iterations = settings.get("loopIterations", "100")
    if not loop_iterations.isdigit() or int(loop_iterations) < 1:
        raise doc.fail(settings, f"loopIterations {loop_iterations!r} is not an integer >= 1")
    tolerance = doc.number(settings, "loopTolerance", 1e-10)
    relaxation: str | float = settings.get("loopRelaxation", "aitken")
    if relaxation != "aitken":
        relaxation = doc.number(settings, "loopRelaxation")
    problem = loop_problem(tolerance, relaxation)
    if problem:
        raise doc.fail(settings, f"{problem[0]} {problem[1]}", problem[2])
    order = tuple(settings.get("order", "").split())
    if order and algorithm != "gauss-seidel":
        raise doc.fail(settings, "an order only applies to algorithm gauss-seidel")
    if exchange == "delayed" and algorithm != "jacobi":
        raise doc.fail(settings, "the delayed exchange only applies to algorithm jacobi")
    return _checked(doc, settings, Experiment(start, stop, step, algorithm, order, settings.get("stopWhen", ""),
                                             nan, int(iterations), exchange, initialization,
                                             fail_when=settings.get("failWhen", ""), loop_tolerance=tolerance,
                                             loop_iterations=int(loop_iterations), loop_relaxation=relaxation))



def _step(doc: Document, element: etree._Element | None, settings: etree._Element | None, parts: dict[str, Part],
         default_step: float | None) -> float:
    """Ours, else libcosim's base step, else --step, else the smallest of the FMUs' stepSize."""
    if settings is not None:
        return doc.number(settings, "stepSize")
    osp = doc.annotation(element, OSP_ANNOTATION)
    algorithm = osp.find("osp:Algorithm/osp:FixedStepAlgorithm", NS) if osp is not None else None
    if algorithm is not None:
        return doc.number(algorithm, "baseStepSize")
    if default_step is not None:
        return default_step
    steps = [p.info.default_experiment["stepSize"] for p in parts.values() if "stepSize" in p.info.default_experiment]
    if not steps:
        raise doc.fail(element, "no communication step: no org.auv-cosim or OSP annotation and no FMU "
                       "DefaultExperiment stepSize", "give the step with --step")
    return min(steps)



def _checked(doc: Document, element: etree._Element | None, e: Experiment) -> Experiment:
    if e.step <= 0:
        raise doc.fail(element, f"step must be > 0, got {e.step:g}")
    if e.stop <= e.start:
        raise doc.fail(element, f"stop ({e.stop:g}) must be after start ({e.start:g})")
    return e



def step_multiples(doc: Document, settings: etree._Element | None, parts: dict[str, Part], step: float) -> dict[str, int]:
    if settings is None:  # libcosim's rule: the base steps that fit into the hint, at least one
        return {name: max(1, int(p.step_hint / step + 1e-9)) for name, p in parts.items() if p.step_hint}
    multiples = {}
    for element in settings.iterfind("auv:StepMultiple", NS):
        component, value = element.get("component", ""), element.get("value", "")
        if component not in parts:
            raise doc.fail(element, f"unknown component {component!r}", did_you_mean(component, parts))
        if not value.isdigit() or int(value) < 1:
            raise doc.fail(element, f"value {value!r} is not an integer >= 1")
        multiples[component] = int(value)
    return multiples



def read_events(doc: Document, settings: etree._Element, experiment: Experiment) -> list[Event]:
    events = []
    for element in settings.iterfind("auv:Event", NS):
        time = doc.number(element, "time")
        if not experiment.start <= time <= experiment.stop:
            raise doc.fail(element, f"{time:g} s lies outside the experiment "
                           f"[{experiment.start:g}, {experiment.stop:g}]")
        assignments: dict[str, Value] = {}
        for assignment in element.iterfind("auv:Set", NS):
            kind, text = assignment.get("type", ""), assignment.get("value", "")
            try:
                assignments[assignment.get("variable", "")] = parse_typed(kind, text)
            except ValueError:
                raise doc.fail(assignment, f"{text!r} is not a valid {kind or 'value without a type'}") from None
        if not assignments:
            raise doc.fail(element, "sets nothing")
        events.append(Event(time, assignments, doc.where(element)))
    return sorted(events, key=lambda e: e.time)
