"""A reference co-simulation master: a plain loop over fmpy's FMU2Slave, for differential tests.

Written from the FMI 2.0 standard and the semantics docs/wiring.md gives the master, sharing no
code with orchestrator/. It reads the subset of the wiring format the oracle generates
(tests/oracle/README.md lists it and the decisions taken where the docs are silent) and returns
the logged rows, each cell as results.csv writes it.

The life cycle is the standard's (FMI 2.0, 4.2.4): instantiate, setupExperiment, enter
initialization mode, start values and parameters, initial exchange, exit, then doStep at
t_k = start + k*step. The exchange at a communication point repeats passes, each setting every
taking-part component's inputs and reading its outputs, until no input changes: for systems
without an algebraic loop that is the consistent solution whatever the order, with no use of
the FMUs' declared dependencies; an algebraic loop is iterated to a fixed point.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

EVENT_TOLERANCE = 1e-6  # of a step: an event acts at the first point at or after its time
GRID_TOLERANCE = 1e-9  # of a step: a remainder this small is rounding, not a shorter last step
LOOP_TOLERANCE, LOOP_PASSES = 1e-15, 1000  # an algebraic loop's plain fixed-point iteration


@dataclass
class Port:
    name: str
    vr: int
    type: str  # Real, Integer, Boolean, String, Enumeration
    causality: str
    start: Any
    items: dict[str, int] = field(default_factory=dict)  # an Enumeration's items


@dataclass
class Participant:
    """An FMU (slave is set) or a constant source (slave None, outputs fixed)."""
    name: str
    ports: dict[str, Port]
    multiple: int = 1
    slave: FMU2Slave | None = None
    fixed_step: bool = False  # canHandleVariableCommunicationStepSize="false"
    inputs: dict[str, Any] = field(default_factory=dict)  # the value each input has or is to get
    outputs: dict[str, Any] = field(default_factory=dict)  # the values last read


def _value(port: Port, raw: Any) -> Any:
    if port.type == "Real":
        return float(raw)
    if port.type == "Boolean":
        return raw if isinstance(raw, bool) else str(raw).lower() in ("true", "1")
    if port.type == "String":
        return str(raw)
    if port.type == "Enumeration" and isinstance(raw, str) and raw in port.items:
        return port.items[raw]
    return int(raw)


def _ports(description: Any) -> dict[str, Port]:
    ports = {}
    for v in description.modelVariables:
        items = {i.name: int(i.value) for i in v.declaredType.items} if v.type == "Enumeration" else {}
        port = Port(v.name, v.valueReference, v.type, v.causality, None, items)
        port.start = _value(port, v.start) if v.start is not None else None
        ports[v.name] = port
    return ports


def _fmi_type(port: Port) -> str:
    return "Integer" if port.type == "Enumeration" else port.type


def _set(p: Participant, names: list[str], values: list[Any]) -> None:
    for name, value in zip(names, values):
        port = p.ports[name]
        getattr(p.slave, f"set{_fmi_type(port)}")([port.vr], [value])


def _get(p: Participant, name: str) -> Any:
    port = p.ports[name]
    value = getattr(p.slave, f"get{_fmi_type(port)}")([port.vr])[0]
    if port.type == "String":
        return value.decode()
    return bool(value) if port.type == "Boolean" else value


def cell(port_type: str, value: Any) -> str:
    """A value as results.csv writes it (docs/wiring.md, Types)."""
    if port_type == "Real":
        return repr(float(value))
    if port_type == "Boolean":
        return "1" if value else "0"
    return str(value) if port_type == "String" else str(int(value))


@dataclass
class Connection:
    source: str
    output: str
    target: str
    input: str
    gain: float = 1.0
    offset: float = 0.0


def _connection(entry: Any) -> Connection:
    if isinstance(entry, str):
        left, right = (s.strip() for s in entry.split("->"))
        return Connection(*left.split("."), *right.split("."))
    return Connection(*entry["from"].split("."), *entry["to"].split("."), float(entry.get("gain", 1.0)),
                      float(entry.get("offset", 0.0)))


class Reference:
    def __init__(self, wiring: Path, unpacked: Path) -> None:
        spec = tomllib.loads(wiring.read_text())
        e = spec["experiment"]
        self.start, self.stop, self.step = float(e.get("start", 0.0)), float(e["stop"]), float(e["step"])
        self.algorithm = e.get("algorithm", "jacobi")
        self.delayed = e.get("exchange", "consistent") == "delayed"
        self.initial_exchange = e.get("initialization", "exchange") == "exchange"
        self.connections = [_connection(c) for c in spec.get("connections", [])]
        self.participants: dict[str, Participant] = {}
        for name, source in spec.get("sources", {}).items():
            ports = {k: Port(k, -1, "Boolean" if isinstance(v, bool) else "Real", "output", v)
                     for k, v in source["constant"].items()}
            self.participants[name] = Participant(name, ports, outputs={k: p.start for k, p in ports.items()})
        self.parameters: dict[str, dict[str, Any]] = {}
        for name, component in spec.get("components", {}).items():
            fmu = (wiring.parent / component["fmu"]).resolve()
            description = read_model_description(str(fmu))
            folder = unpacked / fmu.stem
            if not folder.exists():
                extract(str(fmu), str(folder))
            slave = FMU2Slave(guid=description.guid, unzipDirectory=str(folder),
                              modelIdentifier=description.coSimulation.modelIdentifier, instanceName=name)
            p = Participant(name, _ports(description), int(component.get("step_multiple", 1)), slave,
                            not description.coSimulation.canHandleVariableCommunicationStepSize)
            p.inputs = {k: port.start for k, port in p.ports.items() if port.causality == "input"}
            self.parameters[name] = {k: _value(p.ports[k], v) for k, v in component.get("parameters", {}).items()}
            self.participants[name] = p
        ratio = (self.stop - self.start) / self.step
        self.n = max(0, math.ceil(ratio - GRID_TOLERANCE))
        self.on_grid = abs(ratio - self.n) <= GRID_TOLERANCE
        cut = not self.on_grid and any(p.fixed_step for p in self.participants.values())
        if cut:  # no shortened step for an FMU that cannot take one: the run ends at the last full step
            self.n, self.on_grid = self.n - 1, True
        self.end = self.start + self.n * self.step if cut else self.stop
        self.order = list(spec.get("sources", {})) + list(e.get("order", spec.get("components", {})))
        self.events = sorted(((float(ev["time"]), *ref.split("."), value)
                              for ev in spec.get("events", []) for ref, value in ev["set"].items()),
                             key=lambda event: event[0])  # stable: events at one time act in file order
        out = spec.get("output", {})
        self.log = [tuple(ref.split(".")) for ref in out["log"]]
        self.log_every = round(out["interval"] / self.step) if "interval" in out else 1

    # -- time ---------------------------------------------------------------------

    def time(self, k: int) -> float:
        return self.end if k >= self.n else self.start + k * self.step

    def span(self, p: Participant, k: int) -> float:
        """The step p takes from point k: m*step, the last one cut to end at stop."""
        j = min(k + p.multiple, self.n)
        if j < self.n or self.on_grid:
            return (j - k) * self.step
        h, t = self.stop - self.time(k), self.time(k)
        while t + h > self.stop:
            h = math.nextafter(h, 0.0)
        return h

    def own_point(self, p: Participant, k: int) -> bool:
        """Whether point k is a communication point of p's own (where a step of it starts or ends)."""
        return k % p.multiple == 0 or k == self.n

    # -- exchange -----------------------------------------------------------------

    def route(self, p: Participant) -> None:
        for c in self.connections:
            if c.source == p.name:
                value = p.outputs[c.output]
                if (c.gain, c.offset) != (1.0, 0.0):
                    value = c.gain * value + c.offset
                self.participants[c.target].inputs[c.input] = value

    def set_inputs(self, p: Participant) -> None:
        if p.slave is not None:
            _set(p, list(p.inputs), list(p.inputs.values()))

    def read_outputs(self, p: Participant) -> None:
        if p.slave is not None:
            p.outputs = {name: _get(p, name) for name, port in p.ports.items() if port.causality == "output"}

    def exchange(self, taking_part: list[Participant]) -> None:
        """Inputs consistent with outputs at one time point: passes until no input changes. Without
        an algebraic loop that happens within one pass per component; a loop is iterated plainly
        (converging where its gain is below 1) until no Real input changes by more than
        LOOP_TOLERANCE relative to max(1, |value|)."""
        every_input = lambda: [(q.name, k, v) for q in self.participants.values()  # noqa: E731
                               for k, v in q.inputs.items()]
        for passes in range(1, LOOP_PASSES + 1):
            before = every_input()
            for p in taking_part:
                self.set_inputs(p)
                self.read_outputs(p)
                self.route(p)
            after = every_input()
            if after == before or passes > len(self.participants) + 1 and all(
                    isinstance(b, float) and abs(b - a) <= LOOP_TOLERANCE * max(1.0, abs(b)) or a == b
                    for (_, _, a), (_, _, b) in zip(before, after)):
                return
        raise AssertionError(f"the reference's exchange found no fixed point in {LOOP_PASSES} passes")

    def apply_events(self, t: float) -> None:
        while self.events and self.events[0][0] <= t + EVENT_TOLERANCE * self.step:
            _, component, name, value = self.events.pop(0)
            p = self.participants[component]
            p.inputs[name] = _value(p.ports[name], value)

    # -- the run ------------------------------------------------------------------

    def row(self, t: float) -> list[str]:
        cells = [repr(float(f"{t:.15g}"))]
        for component, name in self.log:
            p = self.participants[component]
            value = p.outputs[name] if p.ports[name].causality == "output" else p.inputs[name]
            cells.append(cell(p.ports[name].type, value))
        return cells

    def run(self) -> list[list[str]]:
        fmus = [p for p in (self.participants[n] for n in self.order) if p.slave is not None]
        everyone = [self.participants[n] for n in self.order]
        for p in fmus:
            p.slave.instantiate()
            last = (self.n - 1) // p.multiple * p.multiple
            p.slave.setupExperiment(startTime=self.start,
                                    stopTime=max(self.stop, self.time(last) + self.span(p, last)))
        try:
            for p in fmus:
                p.slave.enterInitializationMode()
            for p in fmus:  # in initialization mode, as the FMI 2.0 state machine has start values set
                values = self.parameters[p.name]
                _set(p, list(values), list(values.values()))
                p.inputs.update((k, v) for k, v in values.items() if k in p.inputs)
            self.apply_events(self.start)
            if self.initial_exchange:
                self.exchange(everyone)
            else:
                for p in fmus:
                    self.set_inputs(p)
            for p in fmus:
                p.slave.exitInitializationMode()
            for p in fmus:
                self.read_outputs(p)
            if self.initial_exchange:
                if self.delayed:
                    for p in everyone:
                        self.route(p)
                else:
                    self.exchange(everyone)
            rows = [self.row(self.start)]
            for k in range(self.n):
                self.advance(k, everyone)
                self.apply_events(self.time(k + 1))
                if not self.delayed:
                    self.exchange([p for p in everyone if self.own_point(p, k + 1)])
                if (k + 1) % self.log_every == 0 or k + 1 == self.n:
                    rows.append(self.row(self.time(k + 1)))
            for p in fmus:
                p.slave.terminate()
            return rows
        finally:  # after an error the standard allows no fmi2Terminate, only fmi2FreeInstance
            for p in fmus:
                p.slave.freeInstance()

    def advance(self, k: int, everyone: list[Participant]) -> None:
        """The step from t_k: Jacobi steps every due FMU from the inputs of t_k; Gauss-Seidel steps
        them in order, each from the outputs at t_k+1 of those stepped before it."""
        t = self.time(k)
        due = [p for p in everyone if p.slave is not None and k % p.multiple == 0]
        ending = [p for p in everyone if self.own_point(p, k + 1)]
        if self.algorithm == "gauss-seidel":
            for p in everyone:
                if p in due:
                    self.set_inputs(p)
                    p.slave.doStep(t, self.span(p, k))
                if p in ending:
                    self.read_outputs(p)
                    self.route(p)
            return
        for p in due:
            self.set_inputs(p)
        for p in due:
            p.slave.doStep(t, self.span(p, k))
        for p in ending:
            self.read_outputs(p)
            self.route(p)


def simulate(wiring: Path, unpacked: Path) -> list[list[str]]:
    """The rows the reference logs for the wiring: time, then each logged column, as CSV text."""
    return Reference(wiring, unpacked).run()
