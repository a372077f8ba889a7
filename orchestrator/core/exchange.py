"""The exchange: how values move from outputs to inputs at a communication point.

One `Exchange` per run holds what every algorithm shares (algorithm.py): the
routes of the connections, with their unit conversion (gain * x + offset),
the order in which outputs are read so that every feedthrough component
comes after its sources and gets its inputs set before its outputs are read
(values at a time point are then consistent, with no artificial delay
through direct feedthrough), and the fixed-point iteration, with relaxation
(loops.py), that solves algebraic loops.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from operator import itemgetter
from typing import Any

from . import stopping
from ..errors import Interrupted, SimulationError
from ..slaves.protocol import Slave
from ..wiring import Experiment
from .loops import LoopStatistics, Relaxation
from .system import Link, System


class Exchange:
    def __init__(self, system: System, slaves: dict[str, Slave]) -> None:
        self.slaves = slaves
        self.experiment: Experiment = system.wiring.experiment
        for slave in slaves.values():
            slave.feedthrough = slave.name in system.feedthrough
        self.order = [slaves[n] for n in system.order]  # the stepping order
        self.exchange_order = [slaves[n] for n in system.exchange_order]
        self.routes = _routes(system.links, slaves)
        position = {n: i for i, n in enumerate(system.exchange_order)}
        self.exact = _exact(system, position)
        # the exact exchange pass as a list of bound calls: a step then makes no decision per instance
        self.exact_calls = [call for inst in self.exchange_order for call in _pass_calls(inst, self.routes)]
        # name and kind of each value `connected_inputs` returns, in its order
        self.input_names = [(inst.name, name) for inst in slaves.values()
                            for buf in inst.inputs.values() for name in buf.names]
        self.input_is_real = [kind == "Real" for inst in slaves.values()
                              for kind, buf in inst.inputs.items() for _ in buf.names]
        torn = _torn(system, position)
        self.torn = [i for i, slot in enumerate(self.input_names) if slot in torn]
        self.torn_slots = [self.real_slot(*self.input_names[i]) for i in self.torn]
        self.tolerance = self.experiment.loop_tolerance if system.loops else 0.0
        self.relaxation = Relaxation(self.experiment.loop_relaxation)
        self.loop_statistics = LoopStatistics(" and ".join(system.loops)) if system.loops else None

    def real_slot(self, component: str, name: str) -> tuple[Any, int]:
        """The Real input buffer's values and the index of one input in them."""
        buf = self.slaves[component].inputs["Real"]
        return buf.values, buf.slots[name]

    def propagate(self, slave: Slave) -> None:
        self.routes[slave.name]()

    def pass_(self, sequence: list[Slave], push_all: bool) -> None:
        """One exchange pass: each slave's inputs set (if it has feedthrough), outputs read and routed."""
        for inst in sequence:
            if push_all or inst.feedthrough:
                inst.push_inputs()
            inst.pull_outputs()
            self.routes[inst.name]()

    def consistent(self, t: float) -> None:
        """Make the inputs consistent with the outputs at t: one exact pass, or a loop solved."""
        if self.exact:
            for call in self.exact_calls:
                call()
        else:
            self.settle(self.exchange_order, False, "output exchange", t, self.experiment.loop_iterations)

    def connected_inputs(self) -> list[Any]:
        return [v for inst in self.slaves.values() for buf in inst.inputs.values() for v in buf.values]

    def largest_change(self, before: list[Any], after: list[Any], tolerance: float | None = None
                       ) -> tuple[bool, float, int]:
        """Whether every input settled (within the loop tolerance, relative to max(1, |value|), a
        Real; exactly, any other type; NaN where it was NaN), the largest change and where."""
        tolerance = self.tolerance if tolerance is None else tolerance
        settled, largest, where = True, 0.0, -1
        for i, (a, b) in enumerate(zip(before, after)):
            if a == b or (a != a and b != b):
                continue
            real = self.input_is_real[i]
            change = abs(b - a) if real else math.inf
            if not change <= (tolerance * max(1.0, abs(b)) if real else 0.0):
                settled = False
            if not change <= largest:
                largest, where = change, i
        return settled, largest, where

    def settle(self, sequence: list[Slave], push_all: bool, what: str, time: float, bound: int) -> None:
        """Repeat exchange passes until no connected input changes: the fixed point of an
        algebraic loop, to the loop tolerance, with its torn inputs relaxed between passes."""
        before = self.connected_inputs()
        self.relaxation.restart()
        for passes in range(1, bound + 1):
            if stopping.requested():  # a solve of many passes answers a stop signal between two of them
                raise Interrupted(stopping.requested())
            self.pass_(sequence, push_all)
            after = self.connected_inputs()
            settled, largest, where = self.largest_change(before, after)
            if settled:
                if self.loop_statistics is not None:  # settled on NaN is no residual of 0
                    self.loop_statistics.record(passes, largest if all(v == v for v in after) else math.nan)
                return
            if self.torn:
                relaxed = self.relaxation.next([before[i] for i in self.torn], [after[i] for i in self.torn])
                for i, (values, j), value in zip(self.torn, self.torn_slots, relaxed):
                    values[j] = after[i] = value
            before = after
        raise self._unsettled(what, time, bound, largest, where, push_all)

    def _unsettled(self, what: str, time: float, bound: int, largest: float, where: int,
                   push_all: bool) -> SimulationError:
        component, name = self.input_names[where]
        if self.loop_statistics is None:
            key = "init_iterations" if push_all else "loop_iterations"
            return SimulationError(f"{what} at t={time:g} s did not reach a fixed point in {bound} passes "
                                   f"({component}.{name} still changes by {largest:.3g}); raise "
                                   f"experiment.{key} or check for an algebraic loop")
        return SimulationError(
            f"algebraic loop {self.loop_statistics.loop} did not converge at t={time:g} s ({what}): residual "
            f"{largest:.3g} at {component}.{name} after {bound} passes (loop_tolerance "
            f"{self.tolerance:g}); relax it (experiment.loop_relaxation = \"aitken\" or a factor below 1) "
            "or raise experiment.loop_iterations")


def _exact(system: System, position: dict[str, int]) -> bool:
    """Whether one pass in exchange order is exact: no loop, and no feedthrough component whose
    source is read after it (which would need extra passes)."""
    return not system.loops and all(position[l.source] < position[l.target] for l in system.links
                                    if l.target in system.feedthrough and l.source != l.target)


def _torn(system: System, position: dict[str, int]) -> set[tuple[str, str]]:
    """The loop's torn inputs: set from an output read after them in a pass (algebraic loops only)."""
    if not system.loops:
        return set()
    return {(l.target, l.input.name) for l in system.links if l.input.type == "Real"
            and l.target in system.feedthrough and position[l.source] >= position[l.target]}


def _pass_calls(slave: Slave, routes: dict[str, Callable[[], None]]) -> tuple[Callable[[], None], ...]:
    """One slave's part of an exchange pass: its inputs set if it has feedthrough, its outputs read and routed."""
    return ((slave.push_inputs,) if slave.feedthrough else ()) + (slave.pull_outputs, routes[slave.name])


def _routes(links: list[Link], slaves: dict[str, Slave]) -> dict[str, Callable[[], None]]:
    by_source: dict[str, list[Link]] = {name: [] for name in slaves}
    for link in links:
        by_source[link.source].append(link)
    return {name: _router(mine, slaves) for name, mine in by_source.items()}


def _router(links: list[Link], slaves: dict[str, Slave]) -> Callable[[], None]:
    """Copies one source's outputs into the inputs they are connected to. Each run of connections
    into consecutive slots of one input buffer is one slice assignment from a C-level gather
    (operator.itemgetter), so a step does no Python-level work per signal; a connection with a
    gain or offset applies it, gain * x + offset, and one without copies the value as it is."""
    runs: list[tuple[Any, int, Any, list[tuple[int, float, float]], bool]] = []  # dst, first slot, src, slots, unity
    for l in links:
        out, into = slaves[l.source].outputs[l.output.type], slaves[l.target].inputs[l.input.type]
        slot, unity = into.slots[l.input.name], l.gain == 1.0 and l.offset == 0.0
        source = (out.slots[l.output.name], l.gain, l.offset)
        last = runs[-1] if runs else None
        if last and last[0] is into.values and last[2] is out.values and last[4] == unity and (
                last[1] + len(last[3]) == slot):
            last[3].append(source)
        else:
            runs.append((into.values, slot, out.values, [source], unity))
    prepared = [(dst, first, first + len(slots), _gather(slots, unity), src) for dst, first, src, slots, unity in runs]

    def route() -> None:
        for dst, first, end, gather, src in prepared:
            dst[first:end] = gather(src)
    return route


def _gather(slots: list[tuple[int, float, float]], unity: bool) -> Callable[[Any], Any]:
    """The values at these (slot, gain, offset) of a buffer, as a sequence."""
    if not unity:
        return lambda values: [gain * values[j] + offset for j, gain, offset in slots]
    if len(slots) == 1:
        return itemgetter(slice(slots[0][0], slots[0][0] + 1))
    return itemgetter(*(j for j, _, _ in slots))
