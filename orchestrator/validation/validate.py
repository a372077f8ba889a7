"""Validation of one FMU in isolation, by the FMI Cross-Check rules.

The FMU is driven with the inputs of ``<model>_in.csv`` (or, without one, its
inputs' start values) over the experiment of ``<model>_ref.opt``, and every
signal of ``<model>_ref.csv`` is compared with the result: a Real inside the
Cross-Check tolerance band (fmpy's `validate_signal`, the algorithm of the FMI
Cross-Check compliance checker: a band of 10 % of the signal's range, widened
over 20 of 1000 samples in time), an Integer, Boolean, Enumeration or String
exactly, against the reference's value held since its last row.

Two conventions say when an output is read (``exchange``, named as in a wiring
file). "consistent": at each t_k = start + k*h the inputs of t_k are set, the
outputs read, then the FMU steps to t_k+1, so an output that depends directly
on an input shows that input's value at the same time, as auv-cosim's master
does. "delayed": the outputs of t_k+1 are read right after the step from t_k,
before the inputs of t_k+1 are set, as fmpy's simulate_fmu, FMUComplianceChecker,
libcosim and CoFmuPy do; there a feedthrough output lags its input by a step.
Between rows a continuous Real input is interpolated linearly and any other
input held; at a time given twice, the later row holds from that time on.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import numpy as np

from ..errors import SimulationError, UserError
from ..slaves.description import FmuInfo, Variable, read_fmu
from ..slaves.fmi2 import Instance
from ..slaves.archive import extract_fmu
from ..slaves.isolation import IsolatedInstance
from ..results.tables import Table, describe, experiment_step, read_options, read_table

EXCHANGES = ("consistent", "delayed")


@dataclass(frozen=True)
class SignalCheck:
    name: str
    type: str
    passed: bool
    outliers: int  # Real: samples outside the band; other types: samples that differ
    max_error: float | None  # the largest |result - reference| (None for a String)
    first_difference: str = ""  # a non-Real signal's first differing sample, for the report


@dataclass(frozen=True)
class Stop:
    """Where an FMU that asked to terminate stopped (fmi2LastSuccessfulTime)."""

    time: float
    message: str


class SimulationFailed(UserError):
    """The FMU failed during the run (an error status, or a crash of a call)."""


@dataclass(frozen=True)
class Result:
    time: np.ndarray
    columns: dict[str, np.ndarray]
    stopped: Stop | None


@dataclass
class ValidationReport:
    fmu: Path
    checks: list[SignalCheck]
    experiment: dict[str, float]
    exchange: str
    result: Result
    variables: dict[str, Variable]  # the compared ones
    reference_end: float
    other_exchange_passes: bool = False  # the reference follows the other convention
    plots: list[Path] = field(default_factory=list)

    @property
    def stopped(self) -> Stop | None:
        return self.result.stopped

    @property
    def passed(self) -> bool:
        return bool(self.checks) and all(c.passed for c in self.checks)


def input_at(times: np.ndarray, values: np.ndarray, t: float, held: bool) -> object:
    """The input at t: the last row at or before t (the later of two at one time), linearly
    interpolated to the next row unless held."""
    i = int(np.searchsorted(times, t + 1e-9 * max(1.0, abs(t)), side="right")) - 1
    if i < 0:
        return values[0]
    if held or i + 1 >= len(times) or abs(times[i] - t) <= 1e-9 * max(1.0, abs(t)):
        return values[i]
    w = (t - times[i]) / (times[i + 1] - times[i])
    return float(values[i] + w * (values[i + 1] - values[i]))


def _held(variable: Variable) -> bool:
    return variable.type != "Real" or variable.variability in ("discrete", "tunable")


def simulate(info: FmuInfo, inputs: Table | None, names: list[str], start: float, stop: float, step: float,
             exchange: str = "consistent", call_timeout: float | None = None) -> Result:
    """The FMU alone on t_k = start + k*step, driven by the input table under the given exchange.
    With a call_timeout it runs in a worker process (orchestrator/slaves/isolation.py): a crash, or a call
    that takes longer, is a SimulationError."""
    in_vars = [info.variables[n] for n in (inputs.names if inputs else [])]
    out_vars = [info.variables[n] for n in names]
    said: list[str] = []  # the FMU's last message: why it asked to terminate

    def log(name: str, label: str, status: int, text: str) -> None:
        said[:] = [text]

    make = Instance if call_timeout is None else partial(IsolatedInstance, call_timeout=call_timeout)
    recorder = _Recorder(make(info.model_name, info, extract_fmu(info.path), log, in_vars, out_vars),
                         info, inputs, names)
    try:
        stopped = _steps(recorder, start, stop, step, exchange, said)
    finally:
        recorder.instance.close()
    return recorder.result(info, stopped)


class _Recorder:
    """One instance's inputs set from the table and its outputs recorded row by row."""

    def __init__(self, instance: Instance | IsolatedInstance, info: FmuInfo, inputs: Table | None,
                 names: list[str]) -> None:
        self.instance, self.inputs, self.names = instance, inputs, names
        self.columns = [(buf.values, i, inputs.column(info.variables[name]), _held(info.variables[name]))
                        for buf in instance.inputs.values() for i, name in enumerate(buf.names)] if inputs else []
        self.where = {name: (buf.values, i) for buf in instance.outputs.values() for i, name in enumerate(buf.names)}
        self.times: list[float] = []
        self.rows: list[list[object]] = []

    def set_inputs(self, t: float) -> None:
        for values, i, column, held in self.columns:
            values[i] = input_at(self.inputs.time, column, t, held)
        self.instance.push_inputs()

    def record(self, t: float) -> None:
        self.instance.pull_outputs()
        self.times.append(t)
        self.rows.append([self.where[n][0][self.where[n][1]] for n in self.names])

    def result(self, info: FmuInfo, stopped: Stop | None) -> Result:
        table = np.array(self.rows, dtype=object).reshape(len(self.rows), len(self.names))
        return Result(np.array(self.times),
                      {n: _typed(table[:, j], info.variables[n]) for j, n in enumerate(self.names)}, stopped)


def _steps(run: _Recorder, start: float, stop: float, step: float, exchange: str, said: list[str]) -> Stop | None:
    """Initialise, then step to the stop time under the exchange; where the FMU stopped, if it asked to."""
    instance = run.instance
    steps = max(0, round((stop - start) / step))
    consistent = exchange == "consistent"
    instance.setup(start, stop)
    if run.columns:
        run.set_inputs(start)
    instance.exit_initialization()
    for k in range(steps + 1):
        t = start + k * step
        if run.columns and (consistent or k < steps):
            run.set_inputs(t)
        if consistent or k == 0:
            run.record(t)
        if k == steps:
            break
        if instance.do_step(t, step) == 2:
            return _stopped(run, t, said)
        if not consistent:
            run.record(start + (k + 1) * step)
    return None


def _stopped(run: _Recorder, t: float, said: list[str]) -> Stop:
    """The FMU asked to terminate in the step from t: its last successful time, with its outputs there."""
    last = run.instance.last_successful_time()
    if last is not None and last > t + 1e-9 * max(1.0, abs(t)):
        run.record(last)
    return Stop(t if last is None else last, said[0] if said else "")


def _typed(values: np.ndarray, variable: Variable) -> np.ndarray:
    if variable.type == "String":
        return values
    return values.astype(float if variable.type == "Real" else np.int64)


def check_signal(variable: Variable, t: np.ndarray, y: np.ndarray, reference: Table,
                 until: float | None = None) -> tuple[SignalCheck, tuple | None]:
    """Compare one result signal with its reference column (up to `until`); a Real by the
    band (returned for plotting), any other type exactly."""
    from fmpy.util import validate_signal

    t_ref, y_ref = reference.time, reference.column(variable)
    if until is not None:
        keep = t_ref <= until + 1e-9 * max(1.0, abs(until))
        t_ref, y_ref = t_ref[keep], y_ref[keep]
    if variable.type == "Real":
        band = validate_signal(t=t, y=y, t_ref=t_ref.astype(float), y_ref=y_ref)
        outliers = int(np.count_nonzero(band[3]))
        same_grid = len(t) == len(t_ref) and np.allclose(t, t_ref, rtol=0, atol=1e-9)
        error = float(np.max(np.abs((y if same_grid else np.interp(t_ref, t, y)) - y_ref)))
        return SignalCheck(variable.name, variable.type, outliers == 0, outliers, error), band
    inside = (t >= t_ref[0] - 1e-9) & (t <= t_ref[-1] + 1e-9)
    expected = np.array([input_at(t_ref, y_ref, float(ti), held=True) for ti in t[inside]], dtype=y.dtype)
    differ = np.flatnonzero(expected != y[inside])
    error = None if variable.type == "String" else float(np.max(np.abs(expected - y[inside]), initial=0))
    first = ""
    if len(differ):
        i = differ[0]
        first = (f"first at t={t[inside][i]:g} s: {describe(variable, y[inside][i])}, "
                 f"reference {describe(variable, expected[i])}")
    return SignalCheck(variable.name, variable.type, not len(differ), len(differ), error, first), None


def validate(fmu: Path, inputs_csv: Path | None, reference_csv: Path, options: Path | None = None,
             plot_dir: Path | None = None, exchange: str = "consistent",
             call_timeout: float | None = None) -> ValidationReport:
    """Validate an FMU against a reference (in a worker process when given a call_timeout)."""
    info = read_fmu(fmu)
    inputs = read_table(inputs_csv, "input") if inputs_csv is not None else None
    reference = read_table(reference_csv, "reference", min_rows=2)
    opts = read_options(options, reference)
    _check_tables(info, fmu, inputs, reference)
    opts = {**opts, "StepSize": experiment_step(opts)}  # the step that runs, for a StepSize of 0 too
    known, names = info.variables, reference.names

    def run(convention: str) -> tuple[Result, list[tuple[SignalCheck, tuple | None]]]:
        return _run(info, fmu, inputs, reference, opts, convention, call_timeout)

    result, compared = run(exchange)
    report = ValidationReport(fmu, [c for c, _ in compared], opts, exchange, result, {n: known[n] for n in names},
                              float(reference.time[-1]))
    # a reference made under the other convention differs only where an output follows an input at once
    if not report.passed and any(set(info.feedthrough.get(n, ())) for n in names):
        other = EXCHANGES[1 - EXCHANGES.index(exchange)]
        report.other_exchange_passes = all(c.passed for c, _ in run(other)[1])
    failing = [(c.name, result.time, result.columns[c.name], reference.time, reference.column(known[c.name]), band)
               for c, band in compared if not c.passed and band is not None]
    if failing and plot_dir is not None:
        report.plots = _plot_failures(failing, plot_dir, fmu.stem)
    return report


def _check_tables(info: FmuInfo, fmu: Path, inputs: Table | None, reference: Table) -> None:
    """Every input column an input of the FMU, every reference column a variable, every cell readable,
    before the FMU runs."""
    known = info.variables
    for name in inputs.names if inputs else ():
        if name not in known or known[name].causality != "input":
            raise UserError(f"{inputs.path}: column {name!r} is not an input of {fmu.name}"
                            f" (its inputs: {', '.join(info.names('input')) or 'none'})")
    missing = [n for n in reference.names if n not in known]
    if missing:
        raise UserError(f"{reference.path}: {fmu.name} has no variable {missing[0]!r}")
    for table in (t for t in (inputs, reference) if t is not None):
        for name in table.names:
            table.column(known[name])


def _run(info: FmuInfo, fmu: Path, inputs: Table | None, reference: Table, opts: dict[str, float],
         convention: str, call_timeout: float | None) -> tuple[Result, list[tuple[SignalCheck, tuple | None]]]:
    """One run under a convention, and each reference signal checked against it."""
    names = reference.names
    try:
        result = simulate(info, inputs, names, opts["StartTime"], opts["StopTime"], opts["StepSize"], convention,
                          call_timeout)
    except SimulationError as exc:
        raise SimulationFailed(f"{fmu}: simulation failed: {exc}") from None
    until = result.stopped.time if result.stopped else None
    return result, [check_signal(info.variables[n], result.time, result.columns[n], reference, until)
                    for n in names]


def format_report(report: ValidationReport, reference: Path) -> list[str]:
    """The report's lines, as `auv-cosim validate` prints them."""
    e = report.experiment
    convention = "" if report.exchange == "consistent" else f", {report.exchange} exchange"
    lines = [f"{report.fmu.name} against {reference} ({e['StartTime']:g} s to {e['StopTime']:g} s, "
             f"step {e['StepSize']:g} s{convention})"]
    if report.stopped:
        lines.append(f"  stopped at t={report.stopped.time:g} s: the FMU asked to terminate"
                     f"{' (' + report.stopped.message + ')' if report.stopped.message else ''}; "
                     f"compared up to there")
    width = max(len(c.name) for c in report.checks)
    for c in report.checks:
        if c.type == "Real":
            verdict = "pass" if c.passed else f"FAIL ({c.outliers} samples outside the band)"
            lines.append(f"  {c.name.ljust(width)}  {verdict}  max |error| {c.max_error:.3g}")
        else:
            verdict = "pass  exact" if c.passed else f"FAIL ({c.outliers} samples differ, {c.first_difference})"
            lines.append(f"  {c.name.ljust(width)}  {verdict}")
    passed = sum(c.passed for c in report.checks)
    lines.append(f"{'PASS' if report.passed else 'FAIL'}: {passed} of {len(report.checks)} signals match the "
                 "reference (Reals inside the Cross-Check band, other types exactly)")
    if report.other_exchange_passes:
        other = EXCHANGES[1 - EXCHANGES.index(report.exchange)]
        lines.append(f"note: with --exchange {other} every signal passes: the reference reads outputs "
                     + ("right after each step (fmpy's simulate_fmu, FMUComplianceChecker)" if other == "delayed"
                        else "with the inputs of the same time"))
    lines += [f"plot: {plot}" for plot in report.plots]
    return lines


def _plot_failures(failing: list, out_dir: Path, model: str) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, t, y, t_ref, y_ref, (t_band, y_min, y_max, i_out) in failing:
        fig, ax = plt.subplots(figsize=(8, 3.5))
        ax.fill_between(t_band, y_min, y_max, color="tab:green", alpha=0.2, label="tolerance band")
        ax.plot(t_ref, y_ref, color="tab:green", lw=1, label="reference")
        ax.plot(t, y, color="tab:blue", lw=1, label="result")
        ax.plot(t[i_out], y[i_out], "r.", ms=3, label=f"outside ({int(np.count_nonzero(i_out))})")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(name)
        ax.set_title(f"{model}: {name} fails the Cross-Check band")
        ax.legend(loc="best", fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        path = out_dir / f"{model}_{name}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        paths.append(path)
    return paths
