"""One run of a system: an `Execution` with a fixed life cycle, setup -> initialize -> step -> finish.

* setup: instantiate every slave, fmi2SetupExperiment and
  fmi2EnterInitializationMode, each start value set in the phase the FMI state
  machines allow for its kind of variable (slaves/protocol.py, `start_phases`):
  initial = "exact" (every parameter) before and in initialization mode,
  "approx" before it, inputs in it (where libcosim sets them all);
* initialize: the events due at the start, the algorithm's initial exchange,
  fmi2ExitInitializationMode, the first row;
* step: the algorithm's step, the events due, then the point's observers;
* finish: the recorders finish and the slaves are freed (or given back to the
  run's pool, orchestrator/core/pool.py), whatever happened, so the CSV holds
  every completed communication point.

What is checked or done at each communication point is an observer
(point.py): the stop and fail conditions, the NaN check and real-time pacing;
the recorders (the CSV, the progress bar) get the logged row.
"""

from __future__ import annotations

import os
import signal
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any

from . import stopping as stop_signals
from .algorithm import Algorithm, choose
from .exchange import Exchange
from .loops import LoopStatistics
from .manipulators import ScheduledEvents
from .point import FailCondition, NanCheck, Pacing, PointObserver, StopCondition
from .pool import InstancePool
from .realtime import Lateness
from .system import System, load_infos, parse_value, resolve
from .. import supervisor
from ..errors import SimulationError
from ..results.metadata import write_metadata
from ..results.observers import CsvObserver, Observer, ProgressObserver, WriteError, output_folder
from ..slaves.archive import extract_fmu
from ..slaves.buffers import fast_view
from ..slaves.fmi2 import Instance
from ..slaves.fmi3 import Instance3
from ..slaves.isolation import IsolatedInstance
from ..slaves.protocol import Slave, StartPhase, start_phases
from ..slaves.python_component import PythonInstance, load_class, timeout_applies
from ..slaves.sources import SourceInstance, read_source
from ..wiring import Wiring


@dataclass
class RunResult:
    status: str  # completed | stopped | failed | interrupted
    message: str
    out_dir: Path
    csv: Path
    steps: int
    end_time: float
    wall_time: float
    system: System | None = None
    step_time: float = 0.0  # s of wall time in the stepping loop alone (set-up and initialization excluded)
    warnings: list[str] = field(default_factory=list)
    signal: int = 0  # the signal that interrupted the run
    lateness: Lateness | None = None  # of a paced run (experiment.real_time)
    loops: LoopStatistics | None = None  # passes and residuals of the algebraic loop solves
    coupling: LoopStatistics | None = None  # repetitions of the steps under iterative coupling
    written_until: float | None = None  # the time of the CSV's last row; None: no row was written

    @property
    def ok(self) -> bool:
        return self.status in ("completed", "stopped")

    @property
    def real_time_factor(self) -> float:
        return self.end_time / self.wall_time if self.wall_time > 0 else float("inf")


def prepare(wiring: Wiring) -> System:
    """Read the FMUs and check the wiring against them (raises WiringError)."""
    return resolve(wiring, load_infos(wiring))


def run(wiring: Wiring, out_dir: Path, progress: bool = False, say: Callable[[str], None] = print,
        observers: list[Observer] = (), verbose: bool = False, isolate: bool = False,
        pool: InstancePool | None = None) -> RunResult:
    """Run the wiring's system into out_dir; `say` gets warnings (and, if verbose, the FMUs'
    informational messages); `isolate` puts every component in a worker process of its own;
    `pool` lends the FMU instances of earlier runs, reset, and gets this run's back."""
    output_folder(out_dir)  # before any FMU is loaded: a bad folder costs no set-up
    system = prepare(wiring)
    for warning in system.warnings:
        say(f"warning: {warning}")
    e = wiring.experiment
    csv = out_dir / "results.csv"
    supervisor.note_results(csv)
    recorders: list[Observer] = [CsvObserver(csv), *observers]
    if progress:
        recorders.append(ProgressObserver(e.start, e.stop, e.steps + 1))
    wall = time.perf_counter()
    execution = Execution(system, recorders, csv, say, pool)
    with stop_signals.StopSignals(execution.end_stuck_run) as interrupted:
        execution.run(partial(instantiate, system, say, verbose, isolate, pool=pool), interrupted)
    return execution.result(out_dir, time.perf_counter() - wall)


class Execution:
    """One run's life cycle over a resolved system."""

    def __init__(self, system: System, recorders: list[Observer], csv: Path, say: Callable[[str], None],
                 pool: InstancePool | None = None) -> None:
        self.system, self.recorders, self.csv, self.say, self.pool = system, recorders, csv, say, pool
        self.experiment = system.wiring.experiment
        self.slaves: dict[str, Slave] = {}
        self.started: list[Observer] = []  # the recorders to finish
        self.reusable: set[str] = set()  # slaves that may serve the pool's next run
        self.algorithm: Algorithm | None = None
        self.pacing: Pacing | None = None
        self.steps, self.t_end, self.step_time, self.signal = 0, self.experiment.start, 0.0, 0
        self.status, self.message = "failed", ""

    # -- the life cycle ---------------------------------------------------------------

    def run(self, make: Callable[[dict[str, Slave]], None], interrupted: Any) -> None:
        """setup -> initialize -> step ... -> finish; every outcome becomes the status and message."""
        try:
            self.setup(make)
            self.initialize()
            self.status = "completed"
            self.step_all(interrupted)
            self.reusable = set(self.slaves)
        except WriteError as exc:  # the results file ends before the run did
            self.status, self.message = "failed", str(exc)
            self.t_end = exc.time if exc.time is not None else self.experiment.start
            self.reusable = set(self.slaves)
        except SimulationError as exc:
            self.status, self.message = "failed", str(exc)
            self.reusable = set(self.slaves) - {exc.component}
        except KeyboardInterrupt as exc:
            self.signal = getattr(exc, "signum", interrupted.signum or signal.SIGINT)
            self.status, self.message = "interrupted", f"{stop_signals.describe(self.signal)} after t={self.t_end:g} s"
        finally:
            self.finish()

    def setup(self, make: Callable[[dict[str, Slave]], None]) -> None:
        """Instantiate the slaves (into self.slaves, to be freed whatever happens), then take them
        through the FMI states to initialization mode, each start value set where its phase allows."""
        make(self.slaves)
        system, e = self.system, self.experiment
        for slave in self.slaves.values():
            self._set_starts(slave, StartPhase.INSTANTIATED)
            _start_buffers(system, slave)
        self.algorithm = choose(system, Exchange(system, self.slaves))
        self.events = ScheduledEvents(system.events, self.slaves, 1e-6 * e.step)
        for name, slave in self.slaves.items():
            slave.setup(e.start, e.stop_time(system.wiring.step_multiple(name)))
            slave.enter_initialization()
            self._set_starts(slave, StartPhase.INITIALIZATION)

    def _set_starts(self, slave: Slave, phase: StartPhase) -> None:
        """The wiring's start values that FMI allows to be set in this phase (slaves/protocol.py)."""
        for variable, value in self.system.starts.get(slave.name, []):
            if phase in start_phases(variable):
                slave.set_start(variable, value)

    def initialize(self) -> None:
        """The events at the start, the initial exchange, fmi2ExitInitializationMode, the first row."""
        system, e, algorithm = self.system, self.experiment, self.algorithm
        algorithm.initialize(self.events.apply_due(e.start))
        for slave in self.slaves.values():
            slave.exit_initialization()
        algorithm.after_initialization()
        self.sample = _sampler(system, self.slaves)
        self.stop = StopCondition.of(system, self.slaves)
        self.fail = FailCondition.of(system, self.slaves)
        self.nan = NanCheck.of(system, self.slaves, self.say)
        self.pacing = Pacing.of(e)
        self.checks: list[PointObserver] = [c for c in (self.nan, self.fail, self.pacing, self.stop) if c is not None]
        self.conditions = [c for c in (self.stop, self.fail) if c is not None]
        for recorder in self.recorders:
            recorder.start([f"{c}.{v.name}" for c, v in system.logged])
            self.started.append(recorder)
        write_metadata(self.csv, system)
        self.record(e.start)
        for check in (self.nan, self.fail):
            if check is not None:
                check.at(e.start)

    def step_all(self, interrupted: Any) -> None:
        loop_start = time.perf_counter()
        if self.pacing is not None:
            self.pacing.start()
        for k in range(self.experiment.steps):
            if interrupted.is_set():
                raise KeyboardInterrupt
            if not self.step(k):
                break
        self.step_time = time.perf_counter() - loop_start

    def step(self, k: int) -> bool:
        """One communication step from t_k; whether the run goes on."""
        terminated = self.algorithm.step(k)
        if terminated:
            self._terminated(terminated, k)
            return False
        t = self.experiment.time(k + 1)
        touched = self.events.apply_due(t)
        if touched:
            self.algorithm.after_events(touched, t)
        self.steps, self.t_end = k + 1, t
        ending = any(condition.triggered() for condition in self.conditions)
        if not (k + 1) % self.system.log_every or ending or k + 1 == self.experiment.steps:
            self.record(t)
        for check in self.checks:
            stop = check.at(t)
            if stop:
                self.status, self.message = "stopped", stop
                return False
        return True

    def _terminated(self, terminated: list[Slave], k: int) -> None:
        """Slaves asked to terminate in the step from t_k: the last row at the time they reached."""
        last = self.algorithm.final_point(terminated, k)
        if last is not None:  # the final valid point, at the time the FMU reached
            self.steps, self.t_end = k + 1, last
        if last is not None or k % self.system.log_every:  # else t_end's row is logged already
            self.record(self.t_end)
        names = ", ".join(inst.name for inst in terminated)
        when = f"at t={last:g} s" if last is not None else f"in the step from t={self.t_end:g} s"
        self.status, self.message = "stopped", f"{names} requested termination {when}"

    def record(self, t: float) -> None:
        row = self.sample()
        for recorder in self.recorders:
            recorder.observe(t, row)

    def finish(self) -> None:
        for recorder in self.started:
            try:
                recorder.finish()
            except WriteError as exc:  # the last rows did not fit on the disk
                self.status, self.message = "failed", str(exc)
                self.t_end = exc.time if exc.time is not None else self.experiment.start
        for name, slave in self.slaves.items():
            if self.pool is not None and name in self.reusable:
                self.pool.give(slave)
            else:
                slave.close()

    def end_stuck_run(self, signum: int) -> None:
        """A stop signal the run could not act on (an FMU call that does not return): save the
        CSV, say so in one line and leave the process now (orchestrator/core/stopping.py)."""
        for recorder in self.started:
            recorder.finish()
        stop_signals.remove_marked_folders()
        supervisor.finished(128 + signum)
        print(f"auv-cosim: {stop_signals.describe(signum)} after t={self.t_end:g} s while an FMU call did not "
              f"return; results up to t={self.t_end:g} s in {self.csv}", file=sys.stderr, flush=True)
        os._exit(128 + signum)

    def result(self, out_dir: Path, wall_time: float) -> RunResult:
        algorithm = self.algorithm
        return RunResult(self.status, self.message, out_dir, self.csv, self.steps, self.t_end, wall_time,
                         self.system, self.step_time, self.system.warnings, self.signal,
                         self.pacing.lateness() if self.pacing is not None else None,
                         algorithm.exchange.loop_statistics if algorithm is not None else None,
                         algorithm.coupling_statistics if algorithm is not None else None,
                         self.recorders[0].written_until)  # the CsvObserver's


# -- set-up -------------------------------------------------------------------------


def instantiate(system: System, say: Callable[[str], None], verbose: bool, isolate_all: bool,
                slaves: dict[str, Slave], pool: InstancePool | None = None) -> None:
    """Every slave, into `slaves` as soon as it exists (to be closed whatever happens): isolated
    workers start up in parallel; in-process FMU instances come from the pool if any."""
    unzipped: dict[Path, Path] = {}
    on_log = _logger(say, verbose)
    for name, component in system.wiring.components.items():
        ports = system.ports[name]
        if component.python_class:  # in process, whatever the isolation (python_component.py)
            cls = load_class(component.fmu, component.python_class)
            supervisor.note(name, "instantiating it")
            timeout = system.wiring.experiment.call_timeout
            if timeout is not None and not timeout_applies():
                say(f"warning: {name}: experiment.call_timeout does not apply to a Python component in a run "
                    "outside the main thread (a campaign's); build it into an FMU and isolate it to limit its calls")
            slaves[name] = PythonInstance(name, system.infos[name], cls, on_log, ports.inputs, ports.outputs,
                                          call_timeout=timeout)
            supervisor.trace(slaves[name], "python")
            continue
        kind, pooled = _fmu_kind(system, name, isolate_all)

        def make(kind: Callable[..., Slave] = kind, name: str = name, fmu: Path = component.fmu) -> Slave:
            if fmu not in unzipped:  # only if made: a pooled instance needs no extraction
                unzipped[fmu] = extract_fmu(fmu)
            return kind(name, system.infos[name], unzipped[fmu], on_log, system.ports[name].inputs,
                        system.ports[name].outputs)

        in_process = kind is Instance or kind is Instance3  # an isolated one's death is its worker's, survived
        if in_process:
            supervisor.note(name, "fmi3InstantiateCoSimulation" if kind is Instance3 else "fmi2Instantiate")
        if pool is None or not pooled:
            slaves[name] = make()
        else:
            slaves[name] = pool.instance(pool.key(name, component.fmu, ports.inputs, ports.outputs), on_log, make)
        if in_process:
            supervisor.trace(slaves[name], "fmi3" if kind is Instance3 else "fmi2")
    for name, source in system.wiring.sources.items():
        info, signals = read_source(source, system.wiring.source)
        slaves[name] = SourceInstance(name, info, signals, source, system.ports[name].outputs)


def _fmu_kind(system: System, name: str, isolate_all: bool) -> tuple[Callable[..., Slave], bool]:
    """The slave class of an FMU component, and whether a pool may lend it (FMI 2.0, in process)."""
    component, timeout = system.wiring.components[name], system.wiring.experiment.call_timeout
    isolated = isolate_all or (component.isolate if component.isolate is not None else timeout is not None)
    if system.infos[name].fmi_version == "3.0":
        if isolated:
            raise SimulationError(f"{name}: FMI 3.0 FMUs run in the master's process only; leave out --isolate "
                                  f"and components.{name}.isolate", name)
        return Instance3, False
    if isolated:
        return partial(IsolatedInstance, call_timeout=timeout), False
    return Instance, True


def _start_buffers(system: System, slave: Slave) -> None:
    """Input buffers start where the FMU's inputs start: the wiring's start value, else the FMU's."""
    info = system.infos[slave.name]
    starts = {v.name: value for v, value in system.starts.get(slave.name, [])}
    for buf in slave.inputs.values():
        for i, input_name in enumerate(buf.names):
            variable = info.variables[input_name]
            start = starts.get(input_name, variable.start)
            if start is not None:
                buf.values[i] = parse_value(variable, start, f"{slave.name}.{input_name} start", str(info.path))


def _sampler(system: System, slaves: dict[str, Slave]) -> Callable[[], list[Any]]:
    """The logged row: each logged variable's value in the buffer the FMU exchanges it through."""
    sources = []
    for component, variable in system.logged:
        slave = slaves[component]
        buf = (slave.outputs if variable.causality == "output" else slave.inputs)[variable.type]
        sources.append((fast_view(buf.values), buf.slots[variable.name]))
    return lambda: [values[i] for values, i in sources]


def _logger(say: Callable[[str], None], verbose: bool) -> Callable[[str, str, int, str], None]:
    shown = (0, 1) if verbose else (1,)  # errors and worse end the run and are quoted in its message

    def on_log(instance: str, label: str, status: int, message: str) -> None:
        if status in shown:
            say(f"{label}: {instance}: {message}")

    return on_log
