"""Random systems of the oracle's FMUs (hypothesis strategies), written as TOML wiring files.

The strategies that make our master disagree with the reference through a bug being fixed, or
a finding not yet decided, stay off behind the constants below; each names its issue.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

from hypothesis import strategies as st

from tests.oracle.fmus import KINDS, MODE_ITEMS

# Issue 23, part 2: two [[events]] on one input are silently dropped (both values are logged, the
# FMU receives neither).
SEVERAL_EVENTS_ON_ONE_INPUT = True
# Issue 23, part 2: start values are set before fmi2SetupExperiment, so an FMU that, like the
# 20-sim one, takes a parameter only in initialization mode ignores it (x0 of our blocks).
START_VALUES_IN_INITIALIZATION_MODE = True
# Issue 23, part 2: canHandleVariableCommunicationStepSize="false" is never read; such an FMU
# (OFixedGain) still gets a shortened last step at a stop off the grid.
FIXED_STEP_FMU_AT_AN_OFF_GRID_STOP = True
# Finding (tests/oracle/README.md, F1): an event at a point inside a slow component's step makes
# the master read that component's outputs at its step's end, ahead of time.
EVENTS_INSIDE_A_SLOW_STEP = False
# Finding (tests/oracle/README.md, F2): with any step_multiple > 1, two feedthrough components that
# feed each other (no algebraic loop, e.g. OTypes s -> s and i -> i) get one exchange pass only,
# and one steps from its input of the point before while the CSV logs the new one.
MULTI_RATE_FEEDTHROUGH_CYCLES = False
# Finding (tests/oracle/README.md, F3): Gauss-Seidel's post-sweep re-reads a feedthrough component
# stepped before its source, but not the feedthrough components it feeds: their outputs stay stale.
GAUSS_SEIDEL_BEYOND_THE_POST_SWEEP = False
# Finding (tests/oracle/README.md, F4): a slow component with a connected feedthrough input has its
# inputs set and outputs read at every communication point, not only at those of its own.
SLOW_FEEDTHROUGH = False
# Finding (tests/oracle/README.md, F5): with initialization = "none", an event at the start time
# reaches the FMU only at its first step; the t = start row logs the new input beside the outputs
# of the old one.
EVENTS_AT_START_WITHOUT_INITIAL_EXCHANGE = True

STEPS = (0.1, 0.25, 0.125)
GAINS = (2.0, -0.5, 0.1, 3.0)
OFFSETS = (0.0, 1.0, -0.3)
REALS = (0.0, 1.0, -2.5, 0.7, 1e-3)
TEXTS = ("", "a", "x,y", 'q"')
KIND_NAMES = ("gain", "integrator", "delay", "ftstate", "types", "fixedgain")


@dataclass
class System:
    components: dict[str, str]  # name -> kind
    fmus: dict[str, str]  # kind -> FMU file name
    connections: list[dict[str, Any]] = field(default_factory=list)
    sources: dict[str, dict[str, Any]] = field(default_factory=dict)
    parameters: dict[str, dict[str, Any]] = field(default_factory=dict)
    multiples: dict[str, int] = field(default_factory=dict)
    events: list[tuple[float, str, Any]] = field(default_factory=list)
    experiment: dict[str, Any] = field(default_factory=dict)
    interval: float | None = None

    def logged(self) -> list[str]:
        ports = [f"{name}.{port}" for name, kind in self.components.items()
                 for port in (*KINDS[kind].outputs, *KINDS[kind].inputs)]
        return ports + [f"{name}.{signal}" for name, values in self.sources.items() for signal in values]

    def toml(self) -> str:
        lines = ["connections = ["]
        for c in self.connections:
            extra = "".join(f", {k} = {_toml(c[k])}" for k in ("gain", "offset") if k in c)
            lines.append(f'  {{ from = "{c["from"]}", to = "{c["to"]}"{extra} }},')
        lines += ["]", "[experiment]"] + [f"{k} = {_toml(v)}" for k, v in self.experiment.items()]
        for name, values in self.sources.items():
            lines += [f"[sources.{name}]", f"constant = {_inline(values)}"]
        for name, kind in self.components.items():
            lines += [f"[components.{name}]", f'fmu = "{self.fmus[kind]}"',
                      f"step_multiple = {self.multiples.get(name, 1)}"]
            if self.parameters.get(name):
                lines.append(f"parameters = {_inline(self.parameters[name])}")
        for time, ref, value in self.events:
            lines += ["[[events]]", f"time = {time!r}", f"set = {{ {json.dumps(ref)} = {_toml(value)} }}"]
        lines += ["[output]", f"log = {_toml(self.logged())}", "plots = false"]
        if self.interval is not None:
            lines.append(f"interval = {self.interval!r}")
        return "\n".join(lines) + "\n"


def _toml(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return repr(value)


def _inline(values: dict[str, Any]) -> str:
    return "{ " + ", ".join(f"{k} = {_toml(v)}" for k, v in values.items()) + " }"


def _value_of(draw: Any, fmi_type: str) -> Any:
    if fmi_type == "Real":
        return draw(st.sampled_from(REALS))
    if fmi_type == "Integer":
        return draw(st.integers(-3, 3))
    if fmi_type == "Boolean":
        return draw(st.booleans())
    if fmi_type == "String":
        return draw(st.sampled_from(TEXTS))
    return draw(st.sampled_from([*MODE_ITEMS, *MODE_ITEMS.values()]))  # an item's name or value


def _reaches(edges: dict[Any, set[Any]], start: Any, goal: Any) -> bool:
    seen, todo = set(), [start]
    while todo:
        node = todo.pop()
        if node == goal:
            return True
        if node not in seen:
            seen.add(node)
            todo.extend(edges.get(node, ()))
    return False


def _feeds_through(system: System, link: dict[str, Any]) -> bool:
    name, port = link["to"].split(".")
    return port in KINDS[system.components[name]].feedthrough.values()


def _without_stale_post_sweep(system: System) -> list[dict[str, Any]]:
    """The connections less those from a component the post-sweep re-reads (a feedthrough input fed
    by one stepped at or after it) into a feedthrough input of one it does not."""
    position = {name: i for i, name in enumerate(system.experiment["order"])}
    position.update((name, -1) for name in system.sources)
    swept = {c["to"].split(".")[0] for c in system.connections if _feeds_through(system, c)
             and position[c["from"].split(".")[0]] >= position[c["to"].split(".")[0]]}
    return [c for c in system.connections if not (
        c["from"].split(".")[0] in swept and c["to"].split(".")[0] not in swept and _feeds_through(system, c))]


@st.composite
def systems(draw: Any, fmus: dict[str, str], kinds: tuple[str, ...] = KIND_NAMES, size: tuple[int, int] = (2, 6)
            ) -> System:
    """A system of 2-6 of our FMUs with random connections (no algebraic loop), parameters,
    events, step multiples and master settings."""
    n = draw(st.integers(*size))
    components = {f"c{i}": draw(st.sampled_from(kinds)) for i in range(n)}
    system = System(components, fmus)
    if draw(st.booleans()):
        system.sources["src"] = {"level": draw(st.sampled_from(REALS)), "flag": draw(st.booleans())}
    algorithm = draw(st.sampled_from(("jacobi", "gauss-seidel")))
    exchange = "consistent" if algorithm == "gauss-seidel" else draw(st.sampled_from(("consistent", "delayed")))
    step = draw(st.sampled_from(STEPS))
    steps = draw(st.integers(2, 7))
    start = draw(st.sampled_from((0.0, 0.5)))
    off_grid = draw(st.booleans())
    stop = start + (steps + (0.5 if off_grid else 0.0)) * step
    system.experiment = {"start": start, "stop": stop, "step": step, "algorithm": algorithm, "exchange": exchange,
                         "initialization": draw(st.sampled_from(("exchange", "none")))}
    if algorithm == "gauss-seidel":
        system.experiment["order"] = draw(st.permutations(list(components)))
    if off_grid and not FIXED_STEP_FMU_AT_AN_OFF_GRID_STOP:
        components.update((name, "gain") for name, kind in components.items() if kind == "fixedgain")
    if draw(st.booleans()):  # an FMU that cannot vary its step keeps the base step
        system.multiples = {name: draw(st.sampled_from((1, 1, 2, 3))) for name, kind in components.items()
                            if kind != "fixedgain"}
    multi_rate = any(m > 1 for m in system.multiples.values())

    # connections: each input at most one source of its type; no cycle through direct feedthrough
    variable_edges: dict[str, set[str]] = {}  # "c.port" -> the ports it feeds at once
    component_edges: dict[str, set[str]] = {}  # feedthrough component -> those whose inputs it sets
    for name, kind in components.items():
        for out, inp in KINDS[kind].feedthrough.items():
            variable_edges.setdefault(f"{name}.{inp}", set()).add(f"{name}.{out}")
    outputs = [(f"{name}.{port}", t) for name, kind in components.items() for port, t in KINDS[kind].outputs.items()]
    outputs += [(f"src.level", "Real"), (f"src.flag", "Boolean")] if system.sources else []
    connected = set()
    for name, kind in components.items():
        for port, fmi_type in KINDS[kind].inputs.items():
            candidates = [ref for ref, t in outputs if t == fmi_type and not ref.startswith(f"{name}.")]
            if not candidates or not draw(st.booleans()):
                continue
            source = draw(st.sampled_from(candidates))
            target = f"{name}.{port}"
            if _reaches(variable_edges, target, source):
                continue  # would close an algebraic loop
            owner = source.split(".")[0]
            feeds_through = port in KINDS[kind].feedthrough.values()
            if (feeds_through and multi_rate and not MULTI_RATE_FEEDTHROUGH_CYCLES
                    and _reaches(component_edges, name, owner)):
                continue
            variable_edges.setdefault(source, set()).add(target)
            if feeds_through:
                component_edges.setdefault(owner, set()).add(name)
            link: dict[str, Any] = {"from": source, "to": target}
            if fmi_type == "Real" and draw(st.booleans()):
                link["gain"], link["offset"] = draw(st.sampled_from(GAINS)), draw(st.sampled_from(OFFSETS))
            system.connections.append(link)
            connected.add(target)

    if algorithm == "gauss-seidel" and not GAUSS_SEIDEL_BEYOND_THE_POST_SWEEP:
        system.connections = _without_stale_post_sweep(system)
    connected = {c["to"] for c in system.connections}
    if not SLOW_FEEDTHROUGH:
        for c in system.connections:
            if _feeds_through(system, c):
                system.multiples.pop(c["to"].split(".")[0], None)

    for name, kind in components.items():
        values = {}
        for parameter in KINDS[kind].parameters:
            if parameter == "x0" and not START_VALUES_IN_INITIALIZATION_MODE:
                continue
            if draw(st.booleans()):
                values[parameter] = draw(st.sampled_from(TEXTS)) if parameter == "label" else \
                    draw(st.sampled_from(GAINS + REALS))
        for port, fmi_type in KINDS[kind].inputs.items():
            if draw(st.integers(0, 3)) == 0:  # a start value, connected or not
                values[port] = _value_of(draw, fmi_type)
        system.parameters[name] = values

    free = [(f"{name}.{port}", t) for name, kind in components.items() for port, t in KINDS[kind].inputs.items()
            if f"{name}.{port}" not in connected]
    if free and (not multi_rate or EVENTS_INSIDE_A_SLOW_STEP):
        used: set[str] = set()
        for _ in range(draw(st.integers(0, 4))):
            ref, fmi_type = draw(st.sampled_from(free))
            if ref in used and not SEVERAL_EVENTS_ON_ONE_INPUT:
                continue
            used.add(ref)
            # on the grid, between points (acts at the next one), or at the start
            first = 0 if EVENTS_AT_START_WITHOUT_INITIAL_EXCHANGE or system.experiment["initialization"] == "exchange" \
                else 1
            k = draw(st.integers(first, steps))
            time = start + (k + draw(st.sampled_from((0.0, 0.0, 0.5)))) * step
            system.events.append((min(time, stop), ref, _value_of(draw, fmi_type)))
    if draw(st.integers(0, 3)) == 0:
        system.interval = 2 * step
    return system
