"""Validation of one FMU in isolation, by the FMI Cross-Check rules.

The FMU is driven with the inputs of ``<model>_in.csv`` over the experiment of
``<model>_ref.opt`` and every signal of ``<model>_ref.csv`` is compared with
the result inside the Cross-Check tolerance band (fmpy's `validate_signal`,
the algorithm of the FMI Cross-Check compliance checker: a band of 10 % of
the signal's range, widened over 20 of 1000 samples in time).

At each t_k = start + k*h the inputs of t_k are set, the outputs read, then
the FMU steps to t_k+1: an output that depends directly on an input shows
that input's value at the same time, as in auv-cosim's master. (fmpy's
simulate_fmu reads the outputs at t_k+1 before it sets the inputs of t_k+1,
so a feedthrough output there lags its input by a step.) Between rows a Real
input is interpolated linearly and an Integer or Boolean one held; at a time
given twice, the later row holds from that time on.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import SimulationError, UserError
from .fmu_import import FmuInfo, Instance, extract_fmu, read_fmu


@dataclass(frozen=True)
class SignalCheck:
    name: str
    passed: bool
    outliers: int
    max_error: float


@dataclass
class ValidationReport:
    fmu: Path
    checks: list[SignalCheck]
    experiment: dict[str, float]
    plots: list[Path] = field(default_factory=list)

    @property
    def passed(self) -> bool:
        return bool(self.checks) and all(c.passed for c in self.checks)


def read_table(path: Path, what: str) -> np.ndarray:
    from fmpy.util import read_csv

    if not path.is_file():
        raise UserError(f"{path}: no such {what} file")
    try:
        table = read_csv(str(path))
    except Exception as exc:
        raise UserError(f"{path}: not a Cross-Check CSV (header \"time\",names...; one row per time): {exc}") from None
    if "time" not in (table.dtype.names or ()):
        raise UserError(f"{path}: the first column must be \"time\"")
    if len(table) < 2 or np.any(np.diff(table["time"]) < 0):
        raise UserError(f"{path}: needs at least two rows with non-decreasing time")
    return table


def read_options(path: Path | None, reference: np.ndarray) -> dict[str, float]:
    """StartTime, StopTime, StepSize and RelTol from the .opt file, else from the reference."""
    from fmpy.util import read_ref_opt_file

    if path is None:
        t = reference["time"]
        return {"StartTime": float(t[0]), "StopTime": float(t[-1]), "StepSize": float(t[1] - t[0]), "RelTol": 1e-6}
    if not path.is_file():
        raise UserError(f"{path}: no such options file")
    try:
        return read_ref_opt_file(str(path))
    except Exception as exc:
        raise UserError(f"{path}: {exc} (lines like StartTime,0.0 / StopTime,10.0 / StepSize,0.1 / RelTol,1e-6)") from None


def input_at(times: np.ndarray, values: np.ndarray, t: float, held: bool) -> float:
    """The input at t: the last row at or before t (the later of two at one time), linearly
    interpolated to the next row unless held."""
    i = int(np.searchsorted(times, t + 1e-9 * max(1.0, abs(t)), side="right")) - 1
    if i < 0:
        return float(values[0])
    if held or i + 1 >= len(times) or abs(times[i] - t) <= 1e-9 * max(1.0, abs(t)):
        return float(values[i])
    w = (t - times[i]) / (times[i + 1] - times[i])
    return float(values[i] + w * (values[i + 1] - values[i]))


def simulate(info: FmuInfo, inputs: np.ndarray, names: list[str], start: float, stop: float,
             step: float) -> dict[str, np.ndarray]:
    """The FMU alone, driven by the input table on t_k = start + k*step; {"time": ..., name: ...}."""
    in_vars = [info.variables[n] for n in inputs.dtype.names[1:]]
    out_vars = [info.variables[n] for n in names]
    times = inputs["time"].astype(float)
    instance = Instance(info.model_name, info, extract_fmu(info.path), lambda *_: None, in_vars, out_vars)
    columns = [(buf.values, i, inputs[name].astype(float), kind != "Real")
               for kind, buf in instance.inputs.items() for i, name in enumerate(buf.names)]
    steps = max(0, round((stop - start) / step))
    rows = np.empty((steps + 1, len(names)))
    where = {name: (kind, buf.names.index(name)) for kind, buf in instance.outputs.items() for name in buf.names}

    def set_inputs(t: float) -> None:
        for values, i, column, held in columns:
            values[i] = input_at(times, column, t, held)
        instance.push_inputs()

    try:
        instance.setup(start, stop)
        set_inputs(start)
        instance.exit_initialization()
        for k in range(steps + 1):
            t = start + k * step
            set_inputs(t)
            instance.pull_outputs()
            rows[k] = [instance.outputs[kind].values[i] for kind, i in (where[n] for n in names)]
            if k < steps and instance.do_step(t, step) == 2:
                raise SimulationError(f"the FMU asked to terminate at t={t + step:g} s", info.model_name, t)
    finally:
        instance.close()
    return {"time": start + step * np.arange(steps + 1), **{n: rows[:, j] for j, n in enumerate(names)}}


def validate(fmu: Path, inputs_csv: Path, reference_csv: Path, options: Path | None = None,
             plot_dir: Path | None = None) -> ValidationReport:
    from fmpy.util import validate_signal

    info = read_fmu(fmu)
    inputs = read_table(inputs_csv, "input")
    reference = read_table(reference_csv, "reference")
    opts = read_options(options, reference)
    known = info.variables
    for name in inputs.dtype.names[1:]:
        if name not in known or known[name].causality != "input":
            raise UserError(f"{inputs_csv}: column {name!r} is not an input of {fmu.name}")
    names = list(reference.dtype.names[1:])
    missing = [n for n in names if n not in known]
    if missing:
        raise UserError(f"{reference_csv}: {fmu.name} has no variable {missing[0]!r}")
    for path, name in [(inputs_csv, n) for n in inputs.dtype.names[1:]] + [(reference_csv, n) for n in names]:
        if known[name].type == "String":
            raise UserError(f"{path}: column {name!r} is a String variable; Cross-Check tables hold numbers")
    try:
        result = simulate(info, inputs, names, opts["StartTime"], opts["StopTime"], opts["StepSize"])
    except SimulationError as exc:
        raise UserError(f"{fmu}: simulation failed: {exc}") from None
    checks = []
    failing = []
    for name in names:
        t_ref, y_ref = reference["time"].astype(float), reference[name].astype(float)
        t, y = result["time"].astype(float), result[name].astype(float)
        band = validate_signal(t=t, y=y, t_ref=t_ref.copy(), y_ref=y_ref)
        outliers = int(np.count_nonzero(band[3]))
        same_grid = len(t) == len(t_ref) and np.allclose(t, t_ref, rtol=0, atol=1e-9)
        error = float(np.max(np.abs((y if same_grid else np.interp(t_ref, t, y)) - y_ref)))
        checks.append(SignalCheck(name, outliers == 0, outliers, error))
        if outliers:
            failing.append((name, t, y, t_ref, y_ref, band))
    report = ValidationReport(fmu, checks, opts)
    if failing and plot_dir is not None:
        report.plots = _plot_failures(failing, plot_dir, fmu.stem)
    return report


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
