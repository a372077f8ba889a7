"""Master algorithms: how the instances are stepped and their values exchanged.

Both algorithms share one exchange rule: at a communication point, outputs
are read in an order where every feedthrough component comes after its
sources and gets its inputs set before its outputs are read, so values at a
time point are consistent (no artificial delay through direct feedthrough).

* Jacobi: every instance steps from the same consistent inputs at t.
* Gauss-Seidel: instances step one after another in `System.order`; each
  reads the outputs at t + h of the instances stepped before it.

Two settings reproduce the simpler conventions of other masters, so that
their results can be compared with ours value for value (docs/ssp.md):

* exchange = "delayed" (Jacobi only): after a step, every output is read
  once, before any new input is set, as libcosim and fmpy's simulate_ssp do;
  each feedthrough component then adds one step of delay.
* initialization = "none": no exchange before the first step; connected
  inputs keep their start values until then (fmpy's simulate_ssp starts
  them at 0.0, as all of ours are).

Time points are t0 + k*h, computed, never accumulated; a last step that a
whole number of steps does not reach is shortened to end at the stop time.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from operator import itemgetter
from typing import Any

from ..errors import SimulationError
from ..slaves.buffers import fast_view
from ..slaves.protocol import TERMINATE, Slave as Instance
from .loops import LoopStatistics, Relaxation
from .system import System


class Master:
    def __init__(self, system: System, instances: dict[str, Instance]) -> None:
        e = system.wiring.experiment
        self.experiment = e
        self.t0, self.h, self.steps = e.start, e.step, e.steps
        self.gauss_seidel = e.algorithm == "gauss-seidel"
        self.delayed = e.exchange == "delayed"
        self.initial_exchange = e.initialization == "exchange"
        self.instances = instances
        self.multiple = {n: system.wiring.step_multiple(n) for n in instances}
        self.all_single_rate = all(m == 1 for m in self.multiple.values())
        self.feedthrough = system.feedthrough
        for inst in instances.values():
            inst.feedthrough = inst.name in system.feedthrough
        self.order = [instances[n] for n in system.order]
        self.exchange_order = [instances[n] for n in system.exchange_order]
        self.routes = {n: _router([l for l in system.links if l.source == n], instances) for n in instances}
        position = {n: i for i, n in enumerate(system.exchange_order)}
        # a feedthrough component whose source is read after it needs extra exchange passes
        self.exact_exchange = not system.loops and all(
            position[l.source] < position[l.target] for l in system.links
            if l.target in system.feedthrough and l.source != l.target)
        # the exact exchange pass and, when it is all there is to a step (Jacobi at one rate), the
        # inputs set before the step, as lists of bound calls: a step then makes no decision per instance
        self._exchange_calls = [call for inst in self.exchange_order for call in (
            (inst.push_inputs,) if inst.feedthrough else ()) + (inst.pull_outputs, self.routes[inst.name])]
        self.plain = (self.exact_exchange and self.all_single_rate and not (
            self.gauss_seidel or self.delayed or e.coupling == "iterative"))
        self._pushes_before_step = [inst.push_inputs for inst in self.order if not inst.feedthrough]
        self._describe_inputs()
        self._real_outputs = [(inst.name, inst.outputs["Real"].names, fast_view(inst.outputs["Real"].values))
                              for inst in instances.values() if "Real" in inst.outputs]
        # the loop's torn inputs: set from an output read after them in a pass (algebraic loops only)
        torn = {(l.target, l.input.name) for l in system.links if system.loops and l.input.type == "Real"
                and l.target in system.feedthrough and position[l.source] >= position[l.target]}
        self.torn = [i for i, slot in enumerate(self.input_names) if slot in torn]
        self.torn_slots = [(instances[c].inputs["Real"].values, instances[c].inputs["Real"].names.index(n))
                           for c, n in (self.input_names[i] for i in self.torn)]
        self.tolerance = e.loop_tolerance if system.loops else 0.0
        self.relaxation = Relaxation(e.loop_relaxation)
        self.loop_statistics = LoopStatistics(" and ".join(system.loops)) if system.loops else None
        self.iterative = e.coupling == "iterative"
        self.coupling_relaxation = Relaxation(e.loop_relaxation)
        self.coupling_statistics = LoopStatistics("") if self.iterative else None
        stepped = {n: i for i, n in enumerate(system.order)}
        self.post_sweep = [instances[n] for n in system.exchange_order if n in system.feedthrough and any(
            l.target == n and stepped[l.source] >= stepped[n] for l in system.links)]

    # -- exchange -----------------------------------------------------------------

    def _propagate(self, instance: Instance) -> None:
        self.routes[instance.name]()

    def _pass(self, sequence: list[Instance], push_all: bool) -> None:
        for inst in sequence:
            if push_all or inst.feedthrough:
                inst.push_inputs()
            inst.pull_outputs()
            self._propagate(inst)

    def _describe_inputs(self) -> None:
        """Name and kind of each value `_connected_inputs` returns, in its order."""
        self.input_names = [(inst.name, name) for inst in self.instances.values()
                            for buf in inst.inputs.values() for name in buf.names]
        self.input_is_real = [kind == "Real" for inst in self.instances.values()
                              for kind, buf in inst.inputs.items() for _ in buf.names]

    def _connected_inputs(self) -> list[Any]:
        return [v for inst in self.instances.values() for buf in inst.inputs.values() for v in buf.values]

    def _largest_change(self, before: list[Any], after: list[Any], tolerance: float | None = None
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

    def _settle(self, sequence: list[Instance], push_all: bool, what: str, time: float, bound: int) -> None:
        """Repeat exchange passes until no connected input changes: the fixed point of an
        algebraic loop, to the loop tolerance, with its torn inputs relaxed between passes."""
        before = self._connected_inputs()
        self.relaxation.restart()
        for passes in range(1, bound + 1):
            self._pass(sequence, push_all)
            after = self._connected_inputs()
            settled, largest, where = self._largest_change(before, after)
            if settled:
                if self.loop_statistics is not None:
                    self.loop_statistics.record(passes, largest)
                return
            if self.torn:
                relaxed = self.relaxation.next([before[i] for i in self.torn], [after[i] for i in self.torn])
                for i, (values, j), value in zip(self.torn, self.torn_slots, relaxed):
                    values[j] = after[i] = value
            before = after
        component, name = self.input_names[where]
        if self.loop_statistics is None:
            key = "init_iterations" if push_all else "loop_iterations"
            raise SimulationError(f"{what} at t={time:g} s did not reach a fixed point in {bound} passes "
                                  f"({component}.{name} still changes by {largest:.3g}); raise "
                                  f"experiment.{key} or check for an algebraic loop")
        raise SimulationError(
            f"algebraic loop {self.loop_statistics.loop} did not converge at t={time:g} s ({what}): residual "
            f"{largest:.3g} at {component}.{name} after {bound} passes (loop_tolerance "
            f"{self.tolerance:g}); relax it (experiment.loop_relaxation = \"aitken\" or a factor below 1) "
            "or raise experiment.loop_iterations")

    def initialize(self) -> None:
        """In initialization mode: exchange initial outputs to a fixed point; without the initial
        exchange, connected inputs keep the start values their buffers were given."""
        if self.initial_exchange:
            bound = self.experiment.init_iterations
            if self.loop_statistics is not None:  # a loop is solved there too, to its tolerance
                bound = max(bound, self.experiment.loop_iterations)
            self._settle(self.exchange_order, True, "initialization", self.t0, bound)

    def after_initialization(self) -> None:
        """Read the outputs as they are after fmi2ExitInitializationMode (an FMU may compute them
        there). The delayed exchange passes them on once, as after a step, as libcosim does."""
        if not self.initial_exchange:  # the initial outputs, for the record; they reach no input
            for inst in self.instances.values():
                inst.pull_outputs()
        elif self.delayed:
            for inst in self.order:
                inst.pull_outputs()
                self._propagate(inst)
        else:
            self.exchange(self.t0)

    def exchange(self, t: float) -> None:
        """Make the inputs consistent with the outputs at t (after a step or an event). With the
        delayed exchange, the step has already passed its outputs on, and an event's effect
        waits for the next step, as it does in the masters that convention comes from."""
        if self.delayed:
            return
        if self.exact_exchange:
            for call in self._exchange_calls:
                call()
        else:
            self._settle(self.exchange_order, False, "output exchange", t, self.experiment.loop_iterations)

    def after_events(self, touched: set[str], t: float) -> None:
        """Make the inputs that events set at t take effect at t: each touched instance gets them
        before its outputs are read, whether or not it has connected inputs (an unconnected input
        may feed an output through). The delayed exchange leaves them to the next step."""
        if self.delayed:
            return
        for name in touched:
            if not self.instances[name].feedthrough:  # else set in the exchange pass
                self.instances[name].push_inputs()
        self.exchange(t)

    # -- stepping -----------------------------------------------------------------

    def _span(self, inst: Instance, k: int) -> float:
        """Step size of an instance that starts a step at k: m*h, cut at the stop time."""
        m = self.multiple[inst.name]
        return m * self.h if k + m < self.steps else self.experiment.span(k, m)

    def stop_time(self, inst: Instance) -> float:
        """The stopTime to set the instance up with: never before the end of its last step."""
        return self.experiment.stop_time(self.multiple[inst.name])

    def _completes(self, inst: Instance, k: int) -> bool:
        """Whether the instance reaches a communication point of its own at k + 1; a slow
        instance's outputs are read only there, not ahead of the master's time."""
        return not (k + 1) % self.multiple[inst.name] or k + 1 == self.steps

    def step(self, k: int) -> list[Instance]:
        """Advance the due instances from t_k and exchange at t_k+1. Returns the instances that
        asked to terminate (discard + fmi2Terminated); the step then ends without any further
        exchange, as the standard allows such an instance no more inputs (see `final_point`)."""
        t = self.t0 + k * self.h
        if self.plain:
            for push in self._pushes_before_step:
                push()
            h = self.h if k + 1 < self.steps else self.experiment.span(k)
            terminated = [inst for inst in self.order if inst.do_step(t, h) is TERMINATE]
            if not terminated:
                for call in self._exchange_calls:
                    call()
            return terminated
        terminated = []
        if self.gauss_seidel:
            for inst in self.order:
                if not k % self.multiple[inst.name]:
                    inst.push_inputs()
                    if inst.do_step(t, self._span(inst, k)) is TERMINATE:
                        return [inst]
                if self._completes(inst, k):
                    inst.pull_outputs()
                    self._propagate(inst)
            if self.loop_statistics is not None:
                self._settle(self.exchange_order, False, "output exchange", self.experiment.time(k + 1),
                             self.experiment.loop_iterations)
            elif self.post_sweep:
                self._pass(self.post_sweep, False)
            return terminated
        if self.iterative:
            return self._iterative_step(k, t)
        due = self.order if self.all_single_rate else [i for i in self.order if not k % self.multiple[i.name]]
        for inst in due:
            if self.delayed or not inst.feedthrough:  # else set in the last exchange
                inst.push_inputs()
        for inst in due:
            if inst.do_step(t, self._span(inst, k)) is TERMINATE:
                terminated.append(inst)
        if terminated:
            return terminated
        if self.delayed:
            for inst in self.order:
                if self._completes(inst, k):
                    inst.pull_outputs()
                    self._propagate(inst)
        elif self.all_single_rate:
            self.exchange(self.experiment.time(k + 1))
        else:
            read = [i for i in self.exchange_order if i.name in self.feedthrough or self._completes(i, k)]
            if self.loop_statistics is not None:
                self._settle(read, False, "output exchange", self.experiment.time(k + 1),
                             self.experiment.loop_iterations)
            else:
                self._pass(read, False)
        return terminated

    def _iterative_step(self, k: int, t: float) -> list[Instance]:
        """Repeat the step from t_k, each time from the FMU states saved at t_k, until the connected
        inputs it was taken with equal (to the loop tolerance) those the outputs give at t_k+1, the
        inputs relaxed between repetitions as in `_settle`: the inputs held over the step are then
        those of its end, an implicit coupling. Every instance steps every step (system.py)."""
        saved = [(inst, inst.get_state()) for inst in self.order if inst.can_get_state]
        end = self.experiment.time(k + 1)
        real = [i for i, is_real in enumerate(self.input_is_real) if is_real]
        slots = [(self.instances[c].inputs["Real"].values, self.instances[c].inputs["Real"].names.index(n))
                 for c, n in (self.input_names[i] for i in real)]
        self.coupling_relaxation.restart()
        try:
            before = self._connected_inputs()
            for repetitions in range(1, self.experiment.loop_iterations + 1):
                for inst in self.order:
                    inst.push_inputs()
                terminated = [inst for inst in self.order if inst.do_step(t, self._span(inst, k)) is TERMINATE]
                if terminated:
                    return terminated
                self.exchange(end)
                after = self._connected_inputs()
                settled, largest, where = self._largest_change(before, after, self.experiment.loop_tolerance)
                if settled:
                    self.coupling_statistics.record(repetitions, largest)  # type: ignore[union-attr]
                    return []
                relaxed = self.coupling_relaxation.next([before[i] for i in real], [after[i] for i in real])
                for i, (values, j), value in zip(real, slots, relaxed):
                    values[j] = after[i] = value
                before = after
                for inst, state in saved:
                    inst.set_state(state)
        finally:
            for inst, state in saved:
                inst.free_state(state)
        component, name = self.input_names[where]
        raise SimulationError(
            f"iterative coupling did not converge in the step from t={t:g} s: residual {largest:.3g} at "
            f"{component}.{name} after {self.experiment.loop_iterations} repetitions (loop_tolerance "
            f"{self.experiment.loop_tolerance:g}); relax it (experiment.loop_relaxation = \"aitken\" or a factor "
            "below 1) or raise experiment.loop_iterations")

    def final_point(self, terminated: list[Instance], k: int) -> float | None:
        """The last valid point after instances asked to terminate in the step from t_k: the
        earliest fmi2LastSuccessfulTime they report within their step, with their outputs read
        there (FMI 2.0, 4.2.2); None if none reports a time after t_k. The other instances keep
        the outputs last read from them (at t_k under Jacobi; Gauss-Seidel has read at t_k+1
        those stepped before the one that terminated)."""
        t, tolerance = self.t0 + k * self.h, 1e-9 * self.h
        times = []
        for inst in terminated:
            last = inst.last_successful_time()
            if last is not None and t + tolerance < last <= t + self._span(inst, k) + tolerance:
                inst.pull_outputs()
                self._propagate(inst)
                times.append(last)
        return min(times, default=None)

    def first_non_finite(self) -> str | None:
        """Name of the first NaN/Inf among the exchanged Real outputs, if any."""
        for component, names, values in self._real_outputs:
            if not math.isfinite(sum(values)):
                for name, value in zip(names, values):
                    if not math.isfinite(value):
                        return f"{component}.{name}"
        return None


def _router(links: list[Any], instances: dict[str, Instance]) -> Callable[[], None]:
    """Copies one source's outputs into the inputs they are connected to. Each run of connections
    into consecutive slots of one input buffer is one slice assignment from a C-level gather
    (operator.itemgetter), so a step does no Python-level work per signal; a connection with a
    gain or offset applies it, gain * x + offset, and one without copies the value as it is."""
    runs: list[tuple[Any, int, Any, list[tuple[int, float, float]], bool]] = []  # dst, first slot, src, slots, unity
    for l in links:
        out, into = instances[l.source].outputs[l.output.type], instances[l.target].inputs[l.input.type]
        slot, unity = into.names.index(l.input.name), l.gain == 1.0 and l.offset == 0.0
        source = (out.names.index(l.output.name), l.gain, l.offset)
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
