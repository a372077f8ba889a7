"""System structure: what is wired to what, checked against the FMUs.

`resolve` turns a shape-checked `Wiring` plus each FMU's model description
into a `System`, or raises a `WiringError` that names the file, the key and
the variables involved. Checks, in order: unknown components and variables,
causality and single sources, types, units, start values, events, algebraic
loops (cycles of direct feedthrough, which the master solves), and the Gauss-Seidel order.
"""

from __future__ import annotations

import fnmatch
import math
from dataclasses import dataclass, field, replace
from typing import Any

from .. import plugins, supervisor
from ..errors import SimulationError, UserError, WiringError, did_you_mean, with_article
from ..slaves.python_component import describe
from ..slaves.sources import read_source
from ..slaves.description import FmuInfo, Variable, check_binary, read_fmu
from ..wiring import FMI_INTEGER, STEP_TOLERANCE, Coupling, ExchangeKind, MasterAlgorithm, Value, Wiring, shown


@dataclass(frozen=True)
class Link:
    source: str  # component name
    output: Variable
    target: str
    input: Variable
    gain: float = 1.0
    offset: float = 0.0
    key: str = ""


@dataclass(frozen=True)
class ScheduledEvent:
    """One assignment of an [[events]] table: at `time`, component.variable = value."""

    time: float
    component: str
    variable: Variable
    value: Any  # of the variable's type (parse_value)
    key: str  # where it was written, e.g. events[0].set.c.psi_d


@dataclass
class Ports:
    """What the master exchanges with one component, each variable once, in buffer order."""

    inputs: list[Variable]  # set in the instance: connected, set by events, logged
    outputs: list[Variable]  # read from it: connected, logged, the stop and fail flags
    events: list[ScheduledEvent]  # in time order, the wiring's order at one time
    logged: list[Variable]  # its columns of the CSV, in their order


@dataclass
class System:
    wiring: Wiring
    infos: dict[str, FmuInfo]
    links: list[Link]
    starts: dict[str, list[tuple[Variable, Any]]]  # component -> start values to set
    events: list[ScheduledEvent]  # in time order, the wiring's order at one time
    logged: list[tuple[str, Variable]]
    stop_when: tuple[str, Variable] | None
    order: list[str]  # stepping order (Gauss-Seidel); declaration order for Jacobi
    exchange_order: list[str]  # order in which outputs are read so feedthrough sees fresh inputs
    feedthrough: set[str]  # components with a connected output that depends directly on a connected input
    warnings: list[str] = field(default_factory=list)
    log_every: int = 1  # a row every n-th communication point (output.interval)
    fail_when: tuple[str, Variable] | None = None
    loops: list[str] = field(default_factory=list)  # algebraic loops the consistent exchange solves
    ports: dict[str, Ports] = field(default_factory=dict)  # component -> what it exchanges


def load_infos(wiring: Wiring) -> dict[str, FmuInfo]:
    infos = {}
    for name, component in wiring.components.items():
        if component.python_class:  # runs in process: its interface from its class (python_component.py)
            supervisor.note(name, f"importing {component.fmu.name}")
            try:
                infos[name] = describe(component.fmu, component.python_class)
            except SimulationError as exc:  # its code ended the process (sys.exit): a failed run, not bad input
                raise SimulationError(f"{name}: {exc}", name) from None
            except UserError as exc:
                raise WiringError(str(wiring.source), f"components.{name}.python", str(exc)) from None
            continue
        try:
            infos[name] = read_fmu(component.fmu)
            check_binary(infos[name])
        except UserError as exc:
            raise WiringError(str(wiring.source), f"components.{name}.fmu", str(exc),
                              plugins.fmu_hint(component.fmu)) from None
    for name, source in wiring.sources.items():  # signal sources take part like FMUs (orchestrator/slaves/sources.py)
        infos[name] = read_source(source, wiring.source)[0]
    return infos


def resolve(wiring: Wiring, infos: dict[str, FmuInfo]) -> System:
    checker = _Checker(wiring, infos)
    links = checker.links()
    starts = checker.starts()
    connected_inputs = {(l.target, l.input.name) for l in links}
    events = checker.events(connected_inputs)
    stop_when = checker.boolean_output("stop_when")
    fail_when = checker.boolean_output("fail_when")
    logged = checker.logged()
    loops = checker.algebraic_loops(links)
    checker.iterative_coupling()
    feedthrough = _feedthrough_components(links, infos)
    order = checker.order(links, feedthrough)
    exchange_order = _topological(list(infos), links, feedthrough)
    warnings = checker.warnings
    _check_unconnected(wiring, infos)
    unconnected = [f"{c}.{name}" for c, info in infos.items() for name in info.names("input")
                   if (c, name) not in connected_inputs and name not in wiring.components[c].parameters
                   and not _meant_unconnected(wiring, c, name)]
    if unconnected:
        warnings.append(f"{len(unconnected)} input(s) not connected, kept at their start values: "
                        + ", ".join(unconnected))
    try:
        log_every = wiring.output.every(wiring.experiment.step)
    except ValueError as exc:
        raise WiringError(str(wiring.source), "output.interval", str(exc), "log every n-th step: n times the step")
    wiring = checker.fixed_steps()
    system = System(wiring, infos, links, starts, events, logged, stop_when, order, exchange_order,
                    feedthrough, warnings, log_every, fail_when, loops)
    system.ports = _ports(system)
    return system


def _ports(system: System) -> dict[str, Ports]:
    """Each component's exchanged variables, each once (in linear time: by name), in a fixed order:
    inputs connected, set by events, logged; outputs connected, logged, stop and fail flags. An
    input that several events set, or that is logged too, is one buffer slot, so the FMU gets every
    value set there and the CSV logs what the FMU got."""
    inputs: dict[str, dict[str, Variable]] = {name: {} for name in system.infos}
    outputs: dict[str, dict[str, Variable]] = {name: {} for name in system.infos}
    events: dict[str, list[ScheduledEvent]] = {name: [] for name in system.infos}
    logged: dict[str, list[Variable]] = {name: [] for name in system.infos}
    for l in system.links:
        inputs[l.target].setdefault(l.input.name, l.input)
    for event in system.events:
        events[event.component].append(event)
        if event.variable.causality == "input":
            inputs[event.component].setdefault(event.variable.name, event.variable)
    for l in system.links:
        outputs[l.source].setdefault(l.output.name, l.output)
    for component, v in system.logged:
        logged[component].append(v)
        if v.causality == "output":
            outputs[component].setdefault(v.name, v)
    for flag in (system.stop_when, system.fail_when):
        if flag is not None:
            outputs[flag[0]].setdefault(flag[1].name, flag[1])
    for component, v in system.logged:
        if v.causality == "input":
            inputs[component].setdefault(v.name, v)
    return {name: Ports(list(inputs[name].values()), list(outputs[name].values()), events[name], logged[name])
            for name in system.infos}


def _check_unconnected(wiring: Wiring, infos: dict[str, FmuInfo]) -> None:
    """Each pattern of components.X.unconnected names an input of X."""
    for name, component in wiring.components.items():
        inputs = infos[name].names("input")
        for i, pattern in enumerate(component.unconnected):
            if not fnmatch.filter(inputs, pattern):
                raise WiringError(str(wiring.source), f"components.{name}.unconnected[{i}]",
                                  f"{pattern!r} matches no input of {name}", did_you_mean(pattern, inputs))


def _meant_unconnected(wiring: Wiring, component: str, name: str) -> bool:
    """Whether the wiring declares this input as meant to keep its start value (components.X.unconnected)."""
    spec = wiring.components.get(component)
    return spec is not None and any(fnmatch.fnmatchcase(name, pattern) for pattern in spec.unconnected)


def parse_value(variable: Variable, value: Value, where: str, source: str) -> Any:
    """Convert a wiring/CLI value to the variable's FMI type, or explain why not."""
    kind = variable.type
    try:
        if kind == "Real":
            if isinstance(value, bool):
                raise ValueError
            return _finite(value)
        if kind == "Integer":
            if isinstance(value, bool) or (isinstance(value, float) and not value.is_integer()):
                raise ValueError
            return _fmi_integer(int(value), variable.fmi_type)
        if kind == "Boolean":
            if isinstance(value, bool):
                return value
            text = str(value).strip().lower()
            if text in ("true", "1"):
                return True
            if text in ("false", "0"):
                return False
            raise ValueError
        if kind == "String":
            return str(value)
        if kind == "Enumeration":
            return _enumeration_value(variable, value, where, source)
    except _OutOfRange as exc:
        raise WiringError(source, where, f"{shown(value)} {exc} for {variable.name}") from None
    except (ValueError, TypeError):
        pass
    raise WiringError(source, where, f"{shown(value)} is not a valid {kind} for {variable.name}")


class _OutOfRange(ValueError):
    """A value of the right type that FMI cannot carry; its text says why."""


def _finite(value: Value) -> float:
    try:
        number = float(value)
    except OverflowError:
        number = math.inf
    if not math.isfinite(number):
        raise _OutOfRange("is not a finite Real")
    return number


def _fmi_integer(value: int, fmi_type: str = "") -> int:
    """An FMI 2.0 Integer is a C int; an FMI 3.0 integer has the range of its own type."""
    low, high = FMI_INTEGER
    if fmi_type:
        bits = int(fmi_type.lstrip("UInt"))
        low, high = (0, 2**bits - 1) if fmi_type.startswith("U") else (-(2 ** (bits - 1)), 2 ** (bits - 1) - 1)
    if not low <= value <= high:
        raise _OutOfRange(f"is outside the {fmi_type or 'FMI Integer'} range {low} to {high}")
    return value


def _enumeration_value(variable: Variable, value: Value, where: str, source: str) -> int:
    """An Enumeration given by item name or by value (an int, or its text as from --set)."""
    by_name = dict(variable.items)
    if isinstance(value, str) and value.strip() in by_name:
        return by_name[value.strip()]
    if isinstance(value, bool) or (isinstance(value, float) and not value.is_integer()):
        number = None
    else:
        try:
            number = int(value)
        except ValueError:
            number = None
    if number is not None and FMI_INTEGER[0] <= number <= FMI_INTEGER[1] and (
            not variable.items or number in by_name.values()):
        return number
    raise WiringError(source, where, f"{value!r} is not an item of {variable.name}'s enumeration "
                      f"{variable.declared_type}", "give an item by name or value: " + _items(variable))


def item_name(variable: Variable, value: int) -> str:
    """The name of an Enumeration's item of this value (as an SSP parameter set gives it)."""
    return next(name for name, number in variable.items if number == value)


def _items(variable: Variable) -> str:
    return ", ".join(f"{name} = {value}" for name, value in variable.items)


class _Checker:
    def __init__(self, wiring: Wiring, infos: dict[str, FmuInfo]) -> None:
        self.wiring, self.infos = wiring, infos
        self.source = str(wiring.source)
        self.warnings: list[str] = []

    def fail(self, key: str, message: str, hint: str = "") -> WiringError:
        return WiringError(self.source, key, message, hint)

    def variable(self, ref: str, key: str) -> tuple[str, Variable]:
        component, dot, name = ref.partition(".")
        if not dot or not name:
            raise self.fail(key, f"{ref!r} is not COMPONENT.VARIABLE")
        if component not in self.infos:
            raise self.fail(key, f"unknown component {component!r}", did_you_mean(component, self.infos))
        variables = self.infos[component].variables
        if name not in variables:
            raise self.fail(key, f"{component} ({self.infos[component].path.name}) has no variable {name!r}",
                            did_you_mean(name, variables))
        return component, variables[name]

    def links(self) -> list[Link]:
        links, sources = [], {}
        for c in self.wiring.connections:
            src_comp, out = self.variable(c.source, f"{c.key} from")
            dst_comp, inp = self.variable(c.target, f"{c.key} to")
            if out.causality != "output":
                raise self.fail(c.key, f"{c.source} is {out.causality}, not an output",
                                "connections go from an output to an input")
            if inp.causality != "input":
                raise self.fail(c.key, f"{c.target} is {inp.causality}, not an input",
                                "connections go from an output to an input")
            if (dst_comp, inp.name) in sources:
                raise self.fail(c.key, f"{c.target} already has a source ({sources[dst_comp, inp.name]})",
                                "an input takes exactly one connection")
            sources[dst_comp, inp.name] = c.key
            if inp.type != out.type:
                raise self.fail(c.key, f"type mismatch: {c.source} is {out.type}, {c.target} is {inp.type}",
                                "connect variables of one type (Real, Integer, Boolean, String or Enumeration)")
            if out.type == "Enumeration":
                self.check_items(c, out, inp)
            gain, offset = self.conversion(c, src_comp, out, dst_comp, inp)
            links.append(Link(src_comp, out, dst_comp, inp, gain, offset, c.key))
        return links

    def check_items(self, c: Any, out: Variable, inp: Variable) -> None:
        """An Enumeration connection passes item values, so every item the source can take must
        mean the same in the target: same name, same value. The declared types' names may differ
        (each FMU declares its own)."""
        missing = [item for item in out.items if item not in inp.items]
        if missing:
            name, value = missing[0]
            raise self.fail(c.key, f"enumeration mismatch: {c.source} ({out.declared_type}) has item {name} = {value}, "
                            f"{c.target} ({inp.declared_type}) has not",
                            f"connect enumerations whose target has every item of the source; {c.target} has "
                            + (_items(inp) or "no items"))

    def conversion(self, c: Any, src_comp: str, out: Variable, dst_comp: str, inp: Variable) -> tuple[float, float]:
        explicit = c.gain is not None or c.offset is not None
        if explicit:
            if out.type != "Real":
                raise self.fail(c.key, "gain and offset apply to Real connections only")
            return (1.0 if c.gain is None else c.gain), (0.0 if c.offset is None else c.offset)
        if out.type != "Real" or out.unit == inp.unit or out.unit is None or inp.unit is None:
            return 1.0, 0.0
        a = self.infos[src_comp].units.get(out.unit)
        b = self.infos[dst_comp].units.get(inp.unit)
        same_dimension = a is not None and b is not None and a.dimension == b.dimension
        if not c.convert:
            hint = ("set convert = true to convert, or give gain/offset" if same_dimension
                    else "these quantities differ; check the wiring")
            raise self.fail(c.key, f"unit mismatch: {c.source} is [{out.unit}], {c.target} is [{inp.unit}]", hint)
        if not same_dimension:
            raise self.fail(c.key, f"cannot convert [{out.unit}] to [{inp.unit}]: different dimensions or undefined units")
        # value_SI = factor*value + offset, for both ends
        gain = a.factor / b.factor
        return gain, (a.offset - b.offset) / b.factor

    def starts(self) -> dict[str, list[tuple[Variable, Any]]]:
        starts: dict[str, list[tuple[Variable, Any]]] = {}
        for name, component in self.wiring.components.items():
            variables = self.infos[name].variables
            settable = {n: v for n, v in variables.items() if v.causality in ("parameter", "input")}
            for pname, value in component.parameters.items():
                source, key = component.origin(pname, self.source)
                if pname not in settable:
                    why = (f"{pname} is {variables[pname].causality}, not a parameter or input"
                           if pname in variables else f"{name} ({self.infos[name].path.name}) has no parameter {pname!r}")
                    raise WiringError(source, key, why, did_you_mean(pname, settable))
                variable = settable[pname]
                starts.setdefault(name, []).append((variable, parse_value(variable, value, key, source)))
        return starts

    def events(self, connected: set[tuple[str, str]]) -> list[ScheduledEvent]:
        events = []
        for event in self.wiring.events:
            for ref, value in event.assignments.items():
                key = f"{event.key}.set.{ref}"
                component, variable = self.variable(ref, key)
                if variable.causality != "input" and variable.variability != "tunable":
                    raise self.fail(key, f"{ref} is {with_article(variable.variability)} {variable.causality}",
                                    "events set inputs or tunable parameters")
                if (component, variable.name) in connected:
                    raise self.fail(key, f"{ref} is connected, so the connection would overwrite it",
                                    "events set unconnected inputs")
                events.append(ScheduledEvent(event.time, component, variable,
                                             parse_value(variable, value, key, self.source), key))
        return events

    def boolean_output(self, key: str) -> tuple[str, Variable] | None:
        """The Boolean output that experiment.stop_when or .fail_when names, if any."""
        ref = getattr(self.wiring.experiment, key)
        if not ref:
            return None
        component, variable = self.variable(ref, f"experiment.{key}")
        if variable.causality != "output" or variable.type != "Boolean":
            raise self.fail(f"experiment.{key}",
                            f"{ref} must be a Boolean output, it is {with_article(variable.type)} {variable.causality}")
        return component, variable

    def logged(self) -> list[tuple[str, Variable]]:
        patterns = self.wiring.output.log or tuple(f"{c}.*" for c in self.infos)
        logged: dict[tuple[str, str], tuple[str, Variable]] = {}  # by component and name, in order
        for i, pattern in enumerate(patterns):
            key = f"output.log[{i}]"
            component, dot, name = pattern.partition(".")
            if not dot:
                raise self.fail(key, f"{pattern!r} is not COMPONENT.VARIABLE", "use COMPONENT.* for all outputs")
            comps = fnmatch.filter(self.infos, component)
            if not comps:
                raise self.fail(key, f"no component matches {component!r}", did_you_mean(component, self.infos))
            matched = []
            for comp in comps:
                variables = self.infos[comp].variables.values()
                if name == "*":  # every output
                    matched += [(comp, v) for v in variables if v.causality == "output"]
                else:
                    matched += [(comp, v) for v in variables if fnmatch.fnmatchcase(v.name, name)
                                and v.causality in ("output", "input")]
            if not matched:
                names = [v.name for c in comps for v in self.infos[c].variables.values()]
                raise self.fail(key, f"{pattern!r} matches no input or output", did_you_mean(name, names))
            for comp, v in matched:
                logged.setdefault((comp, v.name), (comp, v))
        return list(logged.values())

    def algebraic_loops(self, links: list[Link]) -> list[str]:
        """The cycles through connections and declared direct feedthrough, which the consistent
        exchange solves by fixed-point iteration at each communication point (the delayed exchange
        reads each output once per step, so it runs them with one step of delay in the loop).
        A cycle that closes only through outputs without declared dependencies (assumed to depend
        on every input) may be no loop at all: the delayed exchange and Gauss-Seidel run it, as
        they never iterate within a step; the consistent exchange refuses it."""
        edges = [(f"{l.source}.{l.output.name}", f"{l.target}.{l.input.name}", True) for l in links]
        for comp, info in self.infos.items():
            for out, inputs in info.feedthrough.items():
                edges += [(f"{comp}.{inp}", f"{comp}.{out}", out not in info.assumed_feedthrough) for inp in inputs]
        e = self.wiring.experiment
        cycle = _find_cycle(_graph(edge for edge in edges if edge[2]))
        if cycle:
            loop = "algebraic loop: " + " -> ".join(cycle)
            if e.exchange is not ExchangeKind.DELAYED:
                return [" -> ".join(cycle)]
            self.warnings.append(f"{loop}; the delayed exchange runs it, reading each output once per step")
            return []
        cycle = _find_cycle(_graph(edges))
        if not cycle:
            return []
        silent = sorted({node.split(".")[0] for node in cycle
                         if node.split(".", 1)[1] in self.infos[node.split(".")[0]].assumed_feedthrough})
        loop = (f"loop through outputs without declared dependencies: {' -> '.join(cycle)} "
                f"({', '.join(silent)} declare no ModelStructure dependencies, so each output is assumed "
                "to depend on every input)")
        if e.exchange is ExchangeKind.DELAYED or e.algorithm is MasterAlgorithm.GAUSS_SEIDEL:
            how = "the delayed exchange" if e.exchange is ExchangeKind.DELAYED else "Gauss-Seidel"
            self.warnings.append(f"{loop}; {how} runs it, reading each output once per step")
            return []
        raise self.fail("connections", loop, 'the consistent exchange cannot order it; run it with '
                        'experiment.exchange = "delayed" or experiment.algorithm = "gauss-seidel"')

    def iterative_coupling(self) -> None:
        """Iterative coupling restores every FMU's state before it repeats a step (FMI 2.0, 2.1.8)."""
        if self.wiring.experiment.coupling is not Coupling.ITERATIVE:
            return
        for name, component in self.wiring.components.items():  # signal sources hold no state but the time
            info, md = self.infos[name], self.infos[name].model_description
            if component.python_class or info.fmi_version != "2.0" or not md.coSimulation.canGetAndSetFMUstate:
                raise self.fail("experiment.coupling", f"iterative coupling repeats each step from a saved state, and "
                                f"{name} ({info.path.name}) cannot get and set its FMU state", 'use "explicit"')
            if component.step_multiple != 1:
                raise self.fail("experiment.coupling", f"iterative coupling steps every component every step; "
                                f"{name} has step_multiple = {component.step_multiple}")

    def fixed_steps(self) -> Wiring:
        """An FMU with canHandleVariableCommunicationStepSize = false never gets a shortened step:
        with a stop off its grid (of step * step_multiple), the run stops at the last point every
        such FMU reaches with full steps, as fmpy does, and says so in one warning."""
        e = self.wiring.experiment
        fixed = [name for name, info in self.infos.items() if not info.can_handle_variable_step]
        if not fixed:
            return self.wiring
        whole = abs((e.stop - e.start) / e.step - e.steps) <= STEP_TOLERANCE
        period = math.lcm(*(self.wiring.step_multiple(name) for name in fixed))
        steps = (e.steps if whole else e.steps - 1) // period * period
        if steps == e.steps:
            return self.wiring
        names = ", ".join(fixed)
        why = f"{names} cannot take a shortened step (canHandleVariableCommunicationStepSize = false)"
        if steps == 0:
            raise self.fail("experiment.stop", f"{why}, and the experiment is shorter than one of its full "
                            f"steps ({period * e.step:g} s)", "run at least one full step")
        stop = e.start + steps * e.step
        self.warnings.append(f"{why}: the run stops at t={stop:g} s, the last full step before "
                             f"experiment.stop = {e.stop:g} s")
        return replace(self.wiring, experiment=replace(e, stop=stop))

    def order(self, links: list[Link], feedthrough: set[str]) -> list[str]:
        """Sources first (they depend on nothing), then the components."""
        names = list(self.wiring.components)
        sources = list(self.wiring.sources)
        explicit = list(self.wiring.experiment.order)
        if not explicit:
            return sources + [n for n in _topological(list(self.infos), links, feedthrough, by_data_flow=True)
                              if n not in sources]
        unknown = [n for n in explicit if n not in self.infos]
        if unknown:
            raise self.fail("experiment.order", f"unknown component {unknown[0]!r}", did_you_mean(unknown[0], names))
        if sorted(explicit) != sorted(names):
            missing = sorted(set(names) - set(explicit))
            raise self.fail("experiment.order", "must list every component exactly once"
                            + (f"; missing {', '.join(missing)}" if missing else ""))
        return sources + explicit


def _feedthrough_components(links: list[Link], infos: dict[str, FmuInfo]) -> set[str]:
    connected_in = {(l.target, l.input.name) for l in links}
    result = set()
    for comp, info in infos.items():
        if any((comp, inp) in connected_in for inputs in info.feedthrough.values() for inp in inputs):
            result.add(comp)
    return result


def _topological(names: list[str], links: list[Link], feedthrough: set[str], by_data_flow: bool = False) -> list[str]:
    """Order components so each comes after the components it reads from.

    Only edges into feedthrough components must be respected (their outputs
    change with their inputs); with ``by_data_flow`` every edge is preferred,
    which gives Gauss-Seidel its natural order, e.g. plant -> guidance ->
    controller. Ties and cycles resolve by declaration order, starting with
    components whose outputs depend on state only.
    """
    preds: dict[str, set[str]] = {n: set() for n in names}
    for l in links:
        if l.source != l.target and (by_data_flow or l.target in feedthrough):
            preds[l.target].add(l.source)
    placed: list[str] = []
    remaining = list(names)
    while remaining:
        ready = [n for n in remaining if preds[n] <= set(placed)]
        if not ready:  # a cycle: enter it at a state-only component if there is one
            ready = [n for n in remaining if n not in feedthrough] or remaining
        placed.append(ready[0])
        remaining.remove(ready[0])
    return placed


def _graph(edges: Any) -> dict[str, list[str]]:
    graph: dict[str, list[str]] = {}
    for start, end, _ in edges:
        graph.setdefault(start, []).append(end)
    return graph


def _find_cycle(graph: dict[str, list[str]]) -> list[str]:
    state: dict[str, int] = {}  # 1 = on the stack, 2 = done
    stack: list[str] = []

    def visit(node: str) -> list[str]:
        state[node] = 1
        stack.append(node)
        for nxt in graph.get(node, ()):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt)
                if found:
                    return found
        stack.pop()
        state[node] = 2
        return []

    for node in list(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return []


def find_component(system: System, outputs: tuple[str, ...]) -> str | None:
    """The first component that has all these outputs: how an application recognises a role in any wiring."""
    return next((name for name, info in system.infos.items() if set(outputs) <= set(info.names("output"))), None)


def parameter_values(system: System, component: str) -> dict[str, Any]:
    """A component's parameter values in a run: the FMU's start values, overridden by the wiring's."""
    info = system.infos[component]
    values = {v.name: parse_value(v, v.start, v.name, str(info.path))
              for v in info.variables.values() if v.causality == "parameter" and v.start is not None}
    values.update({v.name: value for v, value in system.starts.get(component, [])})
    return values
