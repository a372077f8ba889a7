"""One run of a system: setup -> initialize -> step, with observers and events.

Whatever happens (an FMU failing, NaN, Ctrl-C), the observers finish and the
instances are freed (or given back to the run's pool, orchestrator/core/pool.py), so
the CSV holds every completed communication point.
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

from .algorithm import Master
from . import stopping as stop_signals
from ..errors import SimulationError
from ..slaves.fmi3 import Instance3
from ..slaves.fmi2 import Instance
from ..slaves.description import Variable
from ..slaves.archive import extract_fmu
from ..slaves.buffers import fast_view
from ..slaves.isolation import IsolatedInstance
from .loops import LoopStatistics
from .manipulators import ScheduledEvents
from ..results.metadata import write_metadata
from ..results.observers import CsvObserver, Observer, ProgressObserver, WriteError, output_folder
from .pool import InstancePool
from .realtime import Lateness, Pacer
from ..slaves.python_component import PythonInstance, load_class
from ..slaves.sources import SourceInstance, read_source
from .system import System, load_infos, parse_value, resolve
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
    recorders: list[Observer] = [CsvObserver(csv), *observers]
    if progress:
        recorders.append(ProgressObserver(e.start, e.stop, e.steps + 1))
    wall = time.perf_counter()
    steps, t_end, status, message, step_time, signum = 0, e.start, "failed", "", 0.0, 0
    pacer = Pacer(e.start, e.real_time) if e.real_time is not None else None
    nan_reported: set[str] = set()
    instances: dict[str, Instance] = {}
    reusable: set[str] = set()  # components whose instances may serve the pool's next run
    started: list[Observer] = []
    master: Master | None = None

    def check_finite(t: float) -> None:
        bad = master.first_non_finite()
        if bad is None or bad in nan_reported:
            return
        if e.nan == "error":
            raise SimulationError(f"{bad} is not finite at t={t:g} s (set experiment.nan = \"warn\" to go on)",
                                  bad.split(".")[0], t)
        nan_reported.add(bad)
        say(f"warning: {bad} is not finite at t={t:g} s")

    def end_stuck_run(signum: int) -> None:
        """A stop signal the run could not act on (an FMU call that does not return): save the
        CSV, say so in one line and leave the process now (orchestrator/core/stopping.py)."""
        for observer in started:
            observer.finish()
        stop_signals.remove_marked_folders()
        print(f"auv-cosim: {stop_signals.describe(signum)} after t={t_end:g} s while an FMU call did not return; "
              f"results up to t={t_end:g} s in {csv}", file=sys.stderr, flush=True)
        os._exit(128 + signum)

    with stop_signals.StopSignals(end_stuck_run) as interrupted:
        try:
            _instantiate(system, say, verbose, isolate, instances, pool)
            master = Master(system, instances)
            events = ScheduledEvents(system.events, instances, 1e-6 * e.step)
            for name, inst in instances.items():
                inst.setup(e.start, master.stop_time(inst))
                inst.enter_initialization()
            events.apply_due(e.start)
            master.initialize()
            for inst in instances.values():
                inst.exit_initialization()
            master.after_initialization()
            sample = _sampler(system, instances)
            stop_flag = _flag(system.stop_when, instances)
            fail_flag = _flag(system.fail_when, instances)
            for observer in recorders:
                observer.start([f"{c}.{v.name}" for c, v in system.logged])
                started.append(observer)
            write_metadata(csv, system)
            row = sample()
            for observer in recorders:
                observer.observe(e.start, row)
            if e.nan != "ignore":
                check_finite(e.start)
            if fail_flag is not None and fail_flag():
                raise _failure(system, instances, e.start)
            status = "completed"
            loop_start = time.perf_counter()
            if pacer is not None:
                pacer.start()
            for k in range(e.steps):
                if interrupted.is_set():
                    raise KeyboardInterrupt
                terminated = master.step(k)
                t = e.time(k + 1)
                if terminated:
                    last = master.final_point(terminated, k)
                    if last is not None:  # the final valid point, at the time the FMU reached
                        steps, t_end = k + 1, last
                    if last is not None or k % system.log_every:  # else t_end's row is logged already
                        row = sample()
                        for observer in recorders:
                            observer.observe(t_end, row)
                    names = ", ".join(inst.name for inst in terminated)
                    when = f"at t={last:g} s" if last is not None else f"in the step from t={t_end:g} s"
                    status, message = "stopped", f"{names} requested termination {when}"
                    break
                touched = events.apply_due(t)
                if touched:
                    master.after_events(touched, t)
                steps, t_end = k + 1, t
                failing = fail_flag is not None and fail_flag()
                stopping = stop_flag is not None and stop_flag()
                if not (k + 1) % system.log_every or stopping or failing or k + 1 == e.steps:
                    row = sample()
                    for observer in recorders:
                        observer.observe(t, row)
                if e.nan != "ignore":
                    check_finite(t)
                if failing:
                    raise _failure(system, instances, t)
                if pacer is not None:
                    pacer.wait(t)
                if stopping:
                    status, message = "stopped", f"{wiring.experiment.stop_when} became true at t={t:g} s"
                    break
            step_time = time.perf_counter() - loop_start
            reusable = set(instances)
        except WriteError as exc:  # the results file ends before the run did
            status, message, t_end = "failed", str(exc), exc.time if exc.time is not None else e.start
            reusable = set(instances)
        except SimulationError as exc:
            status, message = "failed", str(exc)
            reusable = set(instances) - {exc.component}
        except KeyboardInterrupt as exc:
            signum = getattr(exc, "signum", interrupted.signum or signal.SIGINT)
            status, message = "interrupted", f"{stop_signals.describe(signum)} after t={t_end:g} s"
        finally:
            for observer in started:
                try:
                    observer.finish()
                except WriteError as exc:  # the last rows did not fit on the disk
                    status, message, t_end = "failed", str(exc), exc.time if exc.time is not None else e.start
            for name, inst in instances.items():
                if pool is not None and name in reusable:
                    pool.give(inst)
                else:
                    inst.close()
    return RunResult(status, message, out_dir, csv, steps, t_end, time.perf_counter() - wall, system, step_time,
                     system.warnings, signum, pacer.lateness() if pacer is not None else None,
                     master.loop_statistics if master is not None else None,
                     master.coupling_statistics if master is not None else None)


def _instantiate(system: System, say: Callable[[str], None], verbose: bool, isolate_all: bool,
                 instances: dict[str, Instance], pool: InstancePool | None) -> None:
    """Every instance (into `instances`, to be closed whatever happens), then their start
    values: isolated workers start up in parallel; in-process instances come from the pool if any."""
    unzipped: dict[Path, Path] = {}
    timeout = system.wiring.experiment.call_timeout
    for name, component in system.wiring.components.items():
        if component.python_class:  # in process, whatever the isolation (python_component.py)
            cls = load_class(component.fmu, component.python_class)
            instances[name] = PythonInstance(name, system.infos[name], cls, _logger(say, verbose),
                                             *_exchanged_variables(system, name))
            continue
        inputs, outputs = _exchanged_variables(system, name)
        isolated = isolate_all or (component.isolate if component.isolate is not None else timeout is not None)
        fmi3 = system.infos[name].fmi_version == "3.0"
        if fmi3 and isolated:
            raise SimulationError(f"{name}: FMI 3.0 FMUs run in the master's process only; leave out --isolate "
                                  f"and components.{name}.isolate", name)
        kind = Instance3 if fmi3 else partial(IsolatedInstance, call_timeout=timeout) if isolated else Instance
        on_log = _logger(say, verbose)

        def make() -> Instance:  # called at once, in this iteration
            if component.fmu not in unzipped:
                unzipped[component.fmu] = extract_fmu(component.fmu)
            return kind(name, system.infos[name], unzipped[component.fmu], on_log, inputs, outputs)

        if pool is None or isolated or fmi3:
            instances[name] = make()
        else:
            instances[name] = pool.instance(pool.key(name, component.fmu, inputs, outputs), on_log, make)
    for name, source in system.wiring.sources.items():
        info, signals = read_source(source, system.wiring.source)
        instances[name] = SourceInstance(name, info, signals, source, _exchanged_variables(system, name)[1])
    for name, inst in instances.items():
        info = system.infos[name]
        starts = dict((v.name, value) for v, value in system.starts.get(name, []))
        for variable, value in system.starts.get(name, []):
            inst.set_start(variable, value)
        for kind, buf in inst.inputs.items():  # buffers start where the FMU's inputs start
            for i, input_name in enumerate(buf.names):
                variable = info.variables[input_name]
                start = starts.get(input_name, variable.start)
                if start is not None:
                    buf.values[i] = parse_value(variable, start, f"{name}.{input_name} start", str(info.path))


def _exchanged_variables(system: System, name: str) -> tuple[list[Variable], list[Variable]]:
    inputs = [l.input for l in system.links if l.target == name]
    for _, c, v, _, _ in system.events:  # several events on one input share its one slot
        if c == name and v.causality == "input" and v not in inputs:
            inputs.append(v)
    outputs: list[Variable] = []
    wanted = [l.output for l in system.links if l.source == name]
    wanted += [v for c, v in system.logged if c == name and v.causality == "output"]
    wanted += [flag[1] for flag in (system.stop_when, system.fail_when) if flag is not None and flag[0] == name]
    for v in wanted:
        if v not in outputs:
            outputs.append(v)
    for v in (v for c, v in system.logged if c == name and v.causality == "input"):
        if v not in inputs:
            inputs.append(v)
    return inputs, outputs


def _sampler(system: System, instances: dict[str, Instance]) -> Callable[[], list[Any]]:
    sources = []
    for component, variable in system.logged:
        inst = instances[component]
        buffers = inst.outputs if variable.causality == "output" else inst.inputs
        buf = buffers[variable.type]
        sources.append((fast_view(buf.values), buf.names.index(variable.name)))
    return lambda: [values[i] for values, i in sources]


def _flag(output: tuple[str, Variable] | None, instances: dict[str, Instance]) -> Callable[[], bool] | None:
    """Reads a Boolean output (experiment.stop_when, .fail_when) from the exchanged values."""
    if output is None:
        return None
    component, variable = output
    buf = instances[component].outputs["Boolean"]
    values, i = buf.values, buf.names.index(variable.name)
    return lambda: bool(values[i])


def _failure(system: System, instances: dict[str, Instance], t: float) -> SimulationError:
    """experiment.fail_when became true: the error names it and quotes the component's last warning
    or error, which says why (e.g. the guidance's reason for having no path)."""
    component, _ = system.fail_when
    said = [text for status, text in instances[component].messages if status >= 1]
    why = f" -- {component} says: {' '.join(said[-1].split())}" if said else ""
    return SimulationError(f"{system.wiring.experiment.fail_when} became true at t={t:g} s{why}", component, t)


def _logger(say: Callable[[str], None], verbose: bool) -> Callable[[str, str, int, str], None]:
    shown = (0, 1) if verbose else (1,)  # errors and worse end the run and are quoted in its message

    def on_log(instance: str, label: str, status: int, message: str) -> None:
        if status in shown:
            say(f"{label}: {instance}: {message}")

    return on_log
