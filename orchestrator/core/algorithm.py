"""Master algorithms: how the slaves are stepped, behind one protocol, over one `Exchange`.

* Jacobi: every slave steps from the same consistent inputs at t, then the
  exchange makes the inputs consistent with the outputs at t + h.
* Gauss-Seidel: slaves step one after another in `System.order`; each reads
  the outputs at t + h of the slaves stepped before it.
* Iterative coupling (Jacobi): each step is repeated from the FMU states
  saved at t until its inputs equal those its outputs give at t + h.

Two settings reproduce the simpler conventions of other masters, so that
their results can be compared with ours value for value (docs/ssp.md):

* exchange = "delayed" (Jacobi only): after a step, every output is read
  once, before any new input is set, as libcosim and fmpy's simulate_ssp do;
  each feedthrough component then adds one step of delay.
* initialization = "none": no exchange before the first step; connected
  inputs keep their start values until then (fmpy's simulate_ssp starts
  them at 0.0, as all of ours are).

`choose` picks the algorithm from the experiment's typed settings
(wiring.py). Time points are t0 + k*h, computed, never accumulated; a last
step that a whole number of steps does not reach is shortened to end at the
stop time.
"""

from __future__ import annotations

from typing import Any, Protocol

from ..errors import SimulationError
from ..slaves.protocol import TERMINATE, Slave
from ..wiring import Coupling, ExchangeKind, Initialization, MasterAlgorithm
from .exchange import Exchange
from .loops import LoopStatistics, Relaxation
from .system import System


class Algorithm(Protocol):
    """What the execution (execution.py) asks of a master algorithm."""

    exchange: Exchange
    coupling_statistics: LoopStatistics | None

    def initialize(self, touched: set[str]) -> None:
        """In initialization mode, after the events at the start (which touched these slaves):
        the initial exchange, if any."""

    def after_initialization(self) -> None:
        """After fmi2ExitInitializationMode: read the outputs (and pass them on)."""

    def step(self, k: int) -> list[Slave]:
        """Step from t_k to t_k+1; the slaves that asked to terminate (then nothing is exchanged)."""

    def after_events(self, touched: set[str], t: float) -> None:
        """Make the inputs events set at t take effect at t."""

    def final_point(self, terminated: list[Slave], k: int) -> float | None:
        """The last valid time after slaves asked to terminate in the step from t_k."""


class Jacobi:
    """Jacobi with the consistent exchange, at any step multiples."""

    def __init__(self, system: System, exchange: Exchange) -> None:
        e = system.wiring.experiment
        self.experiment, self.exchange = e, exchange
        self.t0, self.h, self.steps = e.start, e.step, e.steps
        self.initial_exchange = e.initialization is Initialization.EXCHANGE
        self.order = exchange.order
        self.multiple = {n: system.wiring.step_multiple(n) for n in exchange.slaves}
        self.all_single_rate = all(m == 1 for m in self.multiple.values())
        self.feedthrough = system.feedthrough
        self.coupling_statistics: LoopStatistics | None = None
        self.at_point = self.exchange.exchange_order  # the slaves at a communication point of their own

    # -- the life cycle -------------------------------------------------------------

    def initialize(self, touched: set[str]) -> None:
        """Exchange initial outputs to a fixed point; without the initial exchange, connected
        inputs keep the start values their buffers were given, and the slaves that events at the
        start touched get their inputs here, so the start row shows their effect."""
        if not self.initial_exchange:
            for name in touched:
                self.exchange.slaves[name].push_inputs()
            return
        bound = self.experiment.init_iterations
        if self.exchange.loop_statistics is not None:  # a loop is solved there too, to its tolerance
            bound = max(bound, self.experiment.loop_iterations)
        self.exchange.settle(self.exchange.exchange_order, True, "initialization", self.t0, bound)

    def after_initialization(self) -> None:
        """Read the outputs as they are after fmi2ExitInitializationMode (an FMU may compute them
        there) and make the inputs consistent with them."""
        if not self.initial_exchange:  # the initial outputs, for the record; they reach no input
            for inst in self.exchange.slaves.values():
                inst.pull_outputs()
        else:
            self.exchange.consistent(self.t0)

    def after_events(self, touched: set[str], t: float) -> None:
        """Each touched slave gets its inputs before its outputs are read, whether or not it has
        connected inputs (an unconnected input may feed an output through). Only the slaves at
        a communication point of their own at t are read: a slow one inside its step keeps the
        outputs of its last point, and gets the inputs events set for its next step."""
        for name in touched:
            if not self.exchange.slaves[name].feedthrough or self.exchange.slaves[name] not in self.at_point:
                self.exchange.slaves[name].push_inputs()
        if self.all_single_rate:
            self.exchange.consistent(t)
        else:
            self._exchange_at_points(self.at_point, t)

    # -- stepping -------------------------------------------------------------------

    def span(self, inst: Slave, k: int) -> float:
        """Step size of a slave that starts a step at k: m*h, cut at the stop time."""
        m = self.multiple[inst.name]
        return m * self.h if k + m < self.steps else self.experiment.span(k, m)

    def completes(self, inst: Slave, k: int) -> bool:
        """Whether the slave reaches a communication point of its own at k + 1; a slow
        slave's outputs are read only there, not ahead of the master's time."""
        return not (k + 1) % self.multiple[inst.name] or k + 1 == self.steps

    def due(self, k: int) -> list[Slave]:
        return self.order if self.all_single_rate else [i for i in self.order if not k % self.multiple[i.name]]

    def step_due(self, k: int, due: list[Slave]) -> list[Slave]:
        """Set the inputs of the due slaves (those with feedthrough got them in the last exchange)
        and step them; the ones that asked to terminate."""
        t = self.t0 + k * self.h
        for inst in due:
            if not inst.feedthrough:
                inst.push_inputs()
        return [inst for inst in due if inst.do_step(t, self.span(inst, k)) is TERMINATE]

    def step(self, k: int) -> list[Slave]:
        terminated = self.step_due(k, self.due(k))
        if terminated:
            return terminated
        if self.all_single_rate:
            self.exchange.consistent(self.experiment.time(k + 1))
            return terminated
        # a slow slave takes part only at its own points: there its inputs are set and its outputs
        # read, feedthrough or not; in between its outputs hold (docs/wiring.md, step_multiple)
        self.at_point = [i for i in self.exchange.exchange_order if self.completes(i, k)]
        self._exchange_at_points(self.at_point, self.experiment.time(k + 1))
        return terminated

    def _exchange_at_points(self, read: list[Slave], t: float) -> None:
        """The consistent exchange among these slaves: one pass where the exchange order is exact,
        else passes until no input changes (feedthrough slaves that feed each other)."""
        if self.exchange.exact and self.exchange.loop_statistics is None:
            self.exchange.pass_(read, False)
        else:
            self.exchange.settle(read, False, "output exchange", t, self.experiment.loop_iterations)

    def final_point(self, terminated: list[Slave], k: int) -> float | None:
        """The last valid point after slaves asked to terminate in the step from t_k: the
        earliest fmi2LastSuccessfulTime they report within their step, with their outputs read
        there (FMI 2.0, 4.2.2); None if none reports a time after t_k. The other slaves keep
        the outputs last read from them (at t_k under Jacobi; Gauss-Seidel has read at t_k+1
        those stepped before the one that terminated)."""
        t, tolerance = self.t0 + k * self.h, 1e-9 * self.h
        times = []
        for inst in terminated:
            last = inst.last_successful_time()
            if last is not None and t + tolerance < last <= t + self.span(inst, k) + tolerance:
                inst.pull_outputs()
                self.exchange.propagate(inst)
                times.append(last)
        return min(times, default=None)


class PlainJacobi(Jacobi):
    """Jacobi at one rate with an exact exchange: the hot path, a step is lists of bound calls
    and makes no decision per slave."""

    def __init__(self, system: System, exchange: Exchange) -> None:
        super().__init__(system, exchange)
        self._pushes_before_step = [inst.push_inputs for inst in self.order if not inst.feedthrough]
        self._exchange_calls = exchange.exact_calls

    def step(self, k: int) -> list[Slave]:
        t = self.t0 + k * self.h
        for push in self._pushes_before_step:
            push()
        h = self.h if k + 1 < self.steps else self.experiment.span(k)
        terminated = [inst for inst in self.order if inst.do_step(t, h) is TERMINATE]
        if not terminated:
            for call in self._exchange_calls:
                call()
        return terminated


class DelayedJacobi(Jacobi):
    """Jacobi with the delayed exchange: after a step every output is read once, before any
    new input is set; an event's effect waits for the next step, as in the masters that
    convention comes from."""

    def after_initialization(self) -> None:
        """The outputs after initialization are passed on once, as after a step (libcosim)."""
        if not self.initial_exchange:
            super().after_initialization()
            return
        for inst in self.order:
            inst.pull_outputs()
            self.exchange.propagate(inst)

    def after_events(self, touched: set[str], t: float) -> None:
        pass

    def step(self, k: int) -> list[Slave]:
        t = self.t0 + k * self.h
        due = self.due(k)
        for inst in due:
            inst.push_inputs()
        terminated = [inst for inst in due if inst.do_step(t, self.span(inst, k)) is TERMINATE]
        if terminated:
            return terminated
        for inst in self.order:
            if self.completes(inst, k):
                inst.pull_outputs()
                self.exchange.propagate(inst)
        return terminated


class GaussSeidel(Jacobi):
    """Slaves step one after another in `System.order`, each from the outputs at t + h of those
    stepped before it. A feedthrough slave whose source steps after it is read again in a
    post-sweep, so that the outputs at t + h are consistent."""

    def __init__(self, system: System, exchange: Exchange) -> None:
        super().__init__(system, exchange)
        stepped = {n: i for i, n in enumerate(system.order)}
        again: set[str] = set()  # read again: a source stepped after it, or is itself read again
        while True:
            more = {n for n in system.feedthrough - again if any(
                l.target == n and (stepped[l.source] >= stepped[n] or l.source in again) for l in system.links)}
            if not more:
                break
            again |= more
        self.post_sweep = [exchange.slaves[n] for n in system.exchange_order if n in again]

    def step(self, k: int) -> list[Slave]:
        t = self.t0 + k * self.h
        if not self.all_single_rate:
            self.at_point = [i for i in self.exchange.exchange_order if self.completes(i, k)]
        for inst in self.order:
            if not k % self.multiple[inst.name]:
                inst.push_inputs()
                if inst.do_step(t, self.span(inst, k)) is TERMINATE:
                    return [inst]
            if self.completes(inst, k):
                inst.pull_outputs()
                self.exchange.propagate(inst)
        # only slaves at a communication point of their own are read again (see Jacobi.step)
        if self.exchange.loop_statistics is not None:
            self.exchange.settle([i for i in self.exchange.exchange_order if self.completes(i, k)], False,
                                 "output exchange", self.experiment.time(k + 1), self.experiment.loop_iterations)
        elif self.post_sweep:
            sweep = [i for i in self.post_sweep if self.completes(i, k)]
            if self.exchange.exact:
                self.exchange.pass_(sweep, False)
            else:  # feedthrough slaves that feed each other: passes until their inputs hold
                self.exchange.settle(sweep, False, "output exchange", self.experiment.time(k + 1),
                                     self.experiment.loop_iterations)
        return []


class IterativeCoupling(Jacobi):
    """Jacobi, each step repeated from the FMU states saved at t_k until the connected inputs it
    was taken with equal (to the loop tolerance) those the outputs give at t_k+1, the inputs
    relaxed between repetitions: the inputs held over the step are then those of its end, an
    implicit coupling. Every slave steps every step (system.py)."""

    def __init__(self, system: System, exchange: Exchange) -> None:
        super().__init__(system, exchange)
        self.relaxation = Relaxation(self.experiment.loop_relaxation)
        self.coupling_statistics = LoopStatistics("")
        self.real = [i for i, is_real in enumerate(exchange.input_is_real) if is_real]
        self.slots = [exchange.real_slot(*exchange.input_names[i]) for i in self.real]

    def step(self, k: int) -> list[Slave]:
        t = self.t0 + k * self.h
        saved = [(inst, inst.get_state()) for inst in self.order if inst.can_get_state]
        try:
            return self._repeat(k, t, saved)
        finally:
            for inst, state in saved:
                inst.free_state(state)

    def _repeat(self, k: int, t: float, saved: list[tuple[Slave, Any]]) -> list[Slave]:
        end, exchange = self.experiment.time(k + 1), self.exchange
        self.relaxation.restart()
        before = exchange.connected_inputs()
        for repetitions in range(1, self.experiment.loop_iterations + 1):
            for inst in self.order:
                inst.push_inputs()
            terminated = [inst for inst in self.order if inst.do_step(t, self.span(inst, k)) is TERMINATE]
            if terminated:
                return terminated
            exchange.consistent(end)
            after = exchange.connected_inputs()
            settled, largest, where = exchange.largest_change(before, after, self.experiment.loop_tolerance)
            if settled:
                self.coupling_statistics.record(repetitions, largest)
                return []
            relaxed = self.relaxation.next([before[i] for i in self.real], [after[i] for i in self.real])
            for i, (values, j), value in zip(self.real, self.slots, relaxed):
                values[j] = after[i] = value
            before = after
            for inst, state in saved:
                inst.set_state(state)
        component, name = exchange.input_names[where]
        raise SimulationError(
            f"iterative coupling did not converge in the step from t={t:g} s: residual {largest:.3g} at "
            f"{component}.{name} after {self.experiment.loop_iterations} repetitions (loop_tolerance "
            f"{self.experiment.loop_tolerance:g}); relax it (experiment.loop_relaxation = \"aitken\" or a factor "
            "below 1) or raise experiment.loop_iterations")


def choose(system: System, exchange: Exchange) -> Algorithm:
    """The algorithm the experiment's settings name (wiring.py checks their combinations)."""
    e = system.wiring.experiment
    if e.coupling is Coupling.ITERATIVE:
        return IterativeCoupling(system, exchange)
    if e.algorithm is MasterAlgorithm.GAUSS_SEIDEL:
        return GaussSeidel(system, exchange)
    if e.exchange is ExchangeKind.DELAYED:
        return DelayedJacobi(system, exchange)
    if exchange.exact and all(system.wiring.step_multiple(n) == 1 for n in exchange.slaves):
        return PlainJacobi(system, exchange)
    return Jacobi(system, exchange)
