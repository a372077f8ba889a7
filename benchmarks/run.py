"""Every benchmark of the performance issue in one run: `python benchmarks/run.py [--out FILE] [--no-peers]`.

One run on one machine measures, for the docking mission (300 s simulated at
a 0.05 s step, SMC laws, the default start of examples/docking.toml, every
output logged):

  (a) each component core stepped directly in Python, replaying the inputs
      the mission gave it;
  (b) each FMU stepped alone through fmpy (FMU2Slave, prepared value
      references, the orchestrator's Instance), replaying the same inputs;
  (c) the mission through the orchestrator: its stepping loop, the whole run
      in this process, and the whole `auv-cosim run examples/docking.toml`
      process to the docking (start-up, planning, CSV), without and with its
      figures;
  (d) the same FMUs in the peers: libcosim (libcosimpy, from the
      orchestrator's SSP export) and CoFmuPy (PyPI `cofmupy`, in a venv of its
      own, benchmarks/peers/);
  (e) each control law's core step, and the SDRE laws' Riccati solve alone
      and controller step in pitch and depth modes (benchmarks/sdre.py);
  (f) an FMU state save and restore (benchmarks/state.py);
  (g) crash isolation and the CSV flush policy (benchmarks/isolation.py);
  (h) a campaign's per-case fixed overhead and its 1- and 2-worker times
      against the measured cap (benchmarks/campaign.py).

Every ratio and every target of the performance issue (issue 16) is computed
from this run's numbers, with the load average and the CPU count noted. A
section that fails says so with its error line; the others are still written.
Timing belongs here, not in the tests: numbers vary with the machine's load.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import subprocess
import sys
import tempfile
import time
import traceback
from pathlib import Path
from typing import Callable

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # the SDRE laws' small Riccati solves; see docs/fmi-notes.md

import pandas as pd  # noqa: E402

from common import (FMUS, REPEATS, ROOT, STEP, STEPS, STOP, WIRING, LoopClock, best,  # noqa: E402,F401
                    controller_inputs, load_average, met, rows, table)

from auv_cosim.components.controller.controller import AuvController  # noqa: E402
from auv_cosim.components.controller.parameters import ControllerParameters  # noqa: E402
from auv_cosim.components.controller.table import cost_table  # noqa: E402
from auv_cosim.components.fmi.provenance import BUILT_FROM, stale_warning  # noqa: E402
from auv_cosim.components.guidance import Guidance  # noqa: E402
from auv_cosim.components.plant import AuvPlant, PlantParameters  # noqa: E402
from auv_cosim.components.slaves.guidance import guidance_parameters  # noqa: E402
from auv_cosim.orchestrator import load_wiring, run, with_overrides  # noqa: E402
from auv_cosim.orchestrator.slaves.fmi2 import Instance
from auv_cosim.orchestrator.slaves.archive import extract_fmu
from auv_cosim.orchestrator.slaves.description import read_fmu  # noqa: E402
from campaign import campaign_section, measure_campaign  # noqa: E402  (benchmarks/campaign.py, and so on)
from isolation import section as isolation_section  # noqa: E402
from sdre import HEADING as SDRE_HEADING, sdre_section  # noqa: E402
from state import state_section  # noqa: E402
from whole_run import one_run  # noqa: E402

BENCH = ROOT / "benchmarks"
COFMUPY_VENV = BENCH / ".venv-cofmupy"
PROCESS_REPEATS = 3  # whole `auv-cosim run` processes, each way


LOG: list[list[str]] = []  # (elapsed, section, load average) of each section's start, for the report


def progress(message: str, _start=time.perf_counter()) -> None:
    elapsed = time.perf_counter() - _start
    LOG.append([f"{elapsed // 60:02.0f}:{elapsed % 60:02.0f}", message, load_average()])
    print(f"[{LOG[-1][0]}] {message} (load {LOG[-1][2]})", file=sys.stderr, flush=True)


def error_line(error: BaseException) -> str:
    text = str(error).strip().splitlines()
    return f"{type(error).__name__}: {text[-1] if text else ''}"


def attempt(what: str, measure: Callable[[], object], failures: dict[str, str]) -> object | None:
    """measure(), or None with its error line in failures: one section's bug must not cost the others."""
    progress(what)
    try:
        return measure()
    except Exception as error:  # noqa: BLE001 - reported in the results file, with the traceback on stderr
        traceback.print_exc()
        failures[what] = error_line(error)
        return None


# --- (c) the mission through the orchestrator ---

def mission(out: Path) -> dict:
    """The mission through the orchestrator, best of REPEATS: its results, the stepping loop's wall and CPU
    seconds, and the whole run's (set-up, initialization, planning, loop, CSV) in this process."""
    wiring = with_overrides(load_wiring(WIRING), stop=STOP)
    loop, loop_cpu, whole, whole_cpu, csv = [], [], [], [], None
    for i in range(REPEATS):
        clock = LoopClock()
        cpu = time.process_time()
        result = run(wiring, out / f"mission{i}", say=lambda _: None, observers=[clock])
        whole_cpu.append(time.process_time() - cpu)
        assert result.status == "completed", result.message
        loop.append(result.step_time)
        loop_cpu.append(clock.seconds)
        whole.append(result.wall_time)
        csv = result.csv
    return {"data": pd.read_csv(csv), "loop": min(loop), "loop_cpu": min(loop_cpu), "whole": min(whole),
            "whole_cpu": min(whole_cpu)}


def auv_cosim_processes(out: Path) -> dict[str, dict]:
    """The whole `auv-cosim run examples/docking.toml` process to the docking, without and with its figures,
    back to back, best of PROCESS_REPEATS (benchmarks/whole_run.py): wall and CPU seconds (the process and
    its children), simulated seconds, figures written."""
    kinds = {"process": ["--no-plots"], "process_plots": []}
    runs: dict[str, list[tuple[float, float, float]]] = {kind: [] for kind in kinds}
    for i in range(PROCESS_REPEATS):
        for kind, flags in kinds.items():
            runs[kind].append(one_run(ROOT, out / f"{kind}{i}", no_plots=bool(flags)))
    return {kind: {"wall": min(r[0] for r in runs[kind]), "cpu": min(r[1] for r in runs[kind]),
                   "end": runs[kind][0][2], "figures": len(list((out / f"{kind}0").rglob("*.png"))),
                   "command": " ".join(["auv-cosim run examples/docking.toml", *flags])}
            for kind, flags in kinds.items()}


# --- (a) the cores and (b) the FMUs alone ---

def clocks() -> tuple[float, float]:
    return time.perf_counter(), time.process_time()


def since(start: tuple[float, float]) -> tuple[float, float]:
    """Wall and CPU seconds since `clocks()` gave start."""
    return time.perf_counter() - start[0], time.process_time() - start[1]


def best_of_each(measure) -> tuple[float, float]:
    """The least wall and the least CPU time of REPEATS calls of measure."""
    times = [measure() for _ in range(REPEATS)]
    return min(t[0] for t in times), min(t[1] for t in times)


def plant_core(data: pd.DataFrame) -> tuple[float, float]:
    commands = rows(data, ("delta_r", "delta_s", "n"), "controller")
    first = data.iloc[0]

    def measure() -> tuple[float, float]:
        eta0 = tuple(first[f"plant.{n}"] for n in ("x", "y", "z", "phi", "theta", "psi"))
        plant = AuvPlant(PlantParameters(eta0=eta0,
                                         nu0=tuple(first[f"plant.{n}"] for n in ("u", "v", "w", "p", "q", "r"))))
        start = clocks()
        for k in range(STEPS):
            delta_r, delta_s, n = commands[k]
            plant.step(k * STEP, STEP, delta_r, delta_s, 0.0, n)
            plant.outputs()
        return since(start)
    return best_of_each(measure)


def controller_core(data: pd.DataFrame, law: str = "smc") -> tuple[float, float]:
    inputs = controller_inputs(data)
    parameters = ControllerParameters(heading_law=law, depth_law=law, depth_mode="pitch")

    def measure() -> tuple[float, float]:
        controller = AuvController(parameters)
        start = clocks()
        for k in range(STEPS):
            controller.outputs(inputs[k])
            controller.advance(k * STEP, STEP, inputs[k])
        return since(start)
    return best_of_each(measure)


def guidance_core(data: pd.DataFrame, params) -> tuple[float, float]:
    positions = rows(data, ("x", "y", "z", "psi", "theta", "u"), "plant")

    def measure() -> tuple[float, float]:
        guidance = Guidance(params)
        guidance.plan(*positions[0][:3])  # planning once is set-up, not a step
        start = clocks()
        for k in range(STEPS):
            guidance.update(k * STEP, *positions[k])
            guidance.advance(STEP)
        return since(start)
    return best_of_each(measure)


def replaying(identifier: str, inputs: dict[str, str], starts: dict[str, float], data: pd.DataFrame
              ) -> Callable[[], tuple[Instance, Callable[[int], None]]]:
    """An FMU of the mission through fmpy, its inputs replayed: a function that instantiates and
    initializes it and returns it with its step k. A step sets the inputs, gets the outputs and
    calls doStep: the order in which a master reads feedthrough outputs at a time point."""
    path = FMUS / f"{identifier}.fmu"
    info = read_fmu(path)
    folder = extract_fmu(path)
    in_vars = [info.variables[name] for name in inputs]
    out_vars = [info.variables[name] for name in info.names("output")]
    values = data[list(inputs.values())].to_numpy()

    def start() -> tuple[Instance, Callable[[int], None]]:
        inst = Instance(identifier.lower(), info, folder, lambda *_: None, in_vars, out_vars)
        for name, value in starts.items():
            inst.set_start(info.variables[name], value)
        inst.setup(0.0, STOP)
        inst.enter_initialization()
        buffer = inst.inputs["Real"].values
        buffer[:] = list(values[0])
        inst.push_inputs()
        inst.exit_initialization()

        def step(k: int) -> None:
            buffer[:] = list(values[k])
            inst.push_inputs()
            inst.pull_outputs()
            inst.do_step(k * STEP, STEP)
        return inst, step
    return start


def fmus_stepped(fmus: list[tuple[str, dict[str, str], dict[str, float]]], data: pd.DataFrame,
                 clock=time.perf_counter, repeats: int = REPEATS) -> float:
    """These FMUs stepped in turn in one loop through fmpy (`replaying`), with no master; one FMU alone
    is (b). The three of the mission in turn cost more than the sum of each alone: at every step each
    evicts the others' code and data from the caches, the least a lockstep master pays."""
    starts = [replaying(*how, data) for how in fmus]

    def measure() -> float:
        started = [start() for start in starts]
        steps = [step for _, step in started]
        begun = clock()
        for k in range(STEPS):
            for step in steps:
                step(k)
        elapsed = clock() - begun
        for inst, _ in started:
            inst.close()
        return elapsed
    return best(measure, repeats)


def fmu_stepped(identifier: str, inputs: dict[str, str], starts: dict[str, float], data: pd.DataFrame,
                clock=time.perf_counter, repeats: int = REPEATS) -> float:
    """One FMU alone through fmpy, its inputs replayed from the mission."""
    return fmus_stepped([(identifier, inputs, starts)], data, clock, repeats)


def stepped_alone(wiring) -> dict[str, tuple[str, dict[str, str], dict[str, float]]]:
    """Each FMU of the mission for `fmu_stepped`: (identifier, its inputs' mission columns, its start values)."""
    plant_params = {k: float(v) for k, v in wiring.components["plant"].parameters.items()}
    plant_inputs = {n: f"controller.{n}" for n in ("delta_r", "delta_s", "n")}
    controller_in = {n: f"plant.{n}" for n in ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "z")}
    controller_in.update({n: f"guidance.{n}" for n in ("psi_d", "theta_d", "z_d", "u_d")})
    guidance_in = {n: f"plant.{n}" for n in ("x", "y", "z", "psi", "theta", "u")}
    return {"plant": ("AuvPlant", plant_inputs, plant_params),
            "controller (SMC)": ("AuvController", controller_in, {"depth_mode": "pitch"}),
            "guidance": ("AuvGuidance", guidance_in,
                         {"obstacles_json": wiring.components["guidance"].parameters["obstacles_json"]})}


# --- (d) the peers ---

def libcosim(out: Path) -> dict:
    """The mission exported as SSP and run by libcosim: wall and CPU seconds of simulate_until alone."""
    try:
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    except ImportError as error:
        raise RuntimeError(f"libcosimpy is not installed in this venv ({error}); pip install -e '.[test]'") from None
    from auv_cosim.orchestrator.ssp import export_ssp

    ssp = export_ssp(with_overrides(load_wiring(WIRING), stop=STOP), out / "docking.ssp")
    log_output_level(CosimLogLevel.ERROR)
    walls, cpus = [], []
    for _ in range(REPEATS):
        execution = CosimExecution.from_ssp_file(str(ssp))
        wall, cpu = time.perf_counter(), time.process_time()
        assert execution.simulate_until(round(STOP * 1e9))
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    from importlib.metadata import version
    return {"loop": min(walls), "loop_cpu": min(cpus), "version": version("libcosimpy")}


def cofmupy_config(wiring, path: Path) -> Path:
    """The docking system as a CoFmuPy JSON configuration: our FMUs, connections and parameters."""
    def end(name: str) -> dict:
        component, variable = name.split(".", 1)
        return {"id": component, "variable": variable, "type": "fmu"}
    config = {"fmus": [{"id": name, "path": str(c.fmu), "initialization": dict(c.parameters)}
                       for name, c in wiring.components.items()],
              "connections": [{"source": end(c.source), "target": [end(c.target)]} for c in wiring.connections],
              "cosim_method": "jacobi"}
    path.write_text(json.dumps(config, indent=1), encoding="utf-8")
    return path


def cofmupy_venv() -> Path:
    """CoFmuPy's python, its venv made first by benchmarks/peers/setup_cofmupy.sh if missing."""
    python = COFMUPY_VENV / "bin" / "python"
    if not python.is_file():
        done = subprocess.run(["sh", str(BENCH / "peers" / "setup_cofmupy.sh")], capture_output=True, text=True,
                              env={**os.environ, "PYTHON": sys._base_executable})
        if done.returncode != 0:
            raise RuntimeError(f"benchmarks/peers/setup_cofmupy.sh failed: {(done.stdout + done.stderr).strip()}")
    return python


def cofmupy(out: Path, data: pd.DataFrame) -> dict:
    """The docking system in CoFmuPy (its own venv, made by benchmarks/peers/setup_cofmupy.sh if missing),
    one process per repeat: best wall and CPU seconds of its stepping loop and of its start."""
    python = cofmupy_venv()
    config = cofmupy_config(with_overrides(load_wiring(WIRING), stop=STOP), out / "cofmupy.json")
    runs = []
    for _ in range(REPEATS):
        done = subprocess.run([str(python), str(BENCH / "peers" / "cofmupy_docking.py"), str(config), repr(STOP),
                               repr(STEP)], capture_output=True, text=True, cwd=out)
        if done.returncode != 0 or not done.stdout.strip():
            raise RuntimeError(f"CoFmuPy exited {done.returncode}: {done.stderr.strip()}")
        runs.append(json.loads(done.stdout.strip().splitlines()[-1]))
    last = runs[0]["last"]
    # its last recorded outputs are those after the last step, at t = STOP: our CSV's last row
    miss = sum((last[f"plant.{n}"] - data[f"plant.{n}"].iloc[-1]) ** 2 for n in ("x", "y", "z")) ** 0.5
    return {"loop": min(r["loop_wall"] for r in runs), "loop_cpu": min(r["loop_cpu"] for r in runs),
            "start": min(r["start_wall"] for r in runs), "start_cpu": min(r["start_cpu"] for r in runs),
            "version": runs[0]["cofmupy"], "fmpy": runs[0]["fmpy"], "steps": runs[0]["steps"], "miss": miss}


# --- the report ---

def line(name: str, seconds: float, cpu: float | None = None, simulated: float = STOP, steps: int = STEPS) -> list[str]:
    return [name, f"{steps / seconds:,.0f}", f"{seconds / steps * 1e6:,.1f}",
            "-" if cpu is None else f"{cpu / steps * 1e6:,.1f}", f"{simulated / seconds:,.0f}x"]


HEADER = ["what", "steps/s", "us/step (wall)", "us/step (CPU)", "real-time factor (wall)"]


def not_measured(what: str, failures: dict[str, str]) -> str:
    return f"Not measured: {failures.get(what, 'an earlier section it needs failed')}\n"


def targets(m: dict) -> list[list[str]]:
    """The targets of issue 16, each with its measured value from this run."""
    out = []

    def target(name: str, value: Callable[[], tuple[str, bool]], bound: str) -> None:
        try:
            shown, ok = value()
        except (KeyError, TypeError, ZeroDivisionError):
            shown, ok = "not measured", None
        out.append([name, shown, bound, "not judged" if ok is None else met(ok)])

    fmu_cpu = lambda: sum(m["fmu_cpu"].values())  # noqa: E731
    fmu_wall = lambda: sum(m["fmu"].values())  # noqa: E731
    target("stepping loop / sum of the three FMUs alone through fmpy, CPU time",
           lambda: (f"{m['mission']['loop_cpu'] / fmu_cpu():.2f}x", m["mission"]["loop_cpu"] / fmu_cpu() <= 1.15),
           "<= 1.15x")
    target("the same, wall time",
           lambda: (f"{m['mission']['loop'] / fmu_wall():.2f}x", m["mission"]["loop"] / fmu_wall() <= 1.15), "<= 1.15x")
    for key, bound, flags in (("process", 300, " --no-plots"), ("process_plots", 200, "")):
        target(f"`auv-cosim run examples/docking.toml{flags}`, whole process, real-time factor",
               lambda key=key, bound=bound: (f"{m[key]['end'] / m[key]['wall']:.0f}x",
                                             m[key]["end"] / m[key]["wall"] >= bound), f">= {bound}x")
    for mode in ("pitch", "depth"):
        for law in ("SDRE", "SDRE-HOSMC"):
            target(f"{law} controller step, {mode} mode, CPU",
                   lambda mode=mode, law=law: (f"{m['sdre'][(mode, law)]:.0f} us", m["sdre"][(mode, law)] <= 100),
                   "<= 100 us")
    target("campaign per-case fixed overhead (reused instances, median of the later cases, CPU)",
           lambda: (f"{m['campaign'].overhead:.3f} s", m["campaign"].overhead <= 0.1), "<= 0.1 s")
    target("2-worker speedup on the 18-run docking matrix (cap beside it)", lambda: speedup(m["campaign"]),
           ">= 1.72x and >= 96 % of the cap")
    return out


def speedup(c) -> tuple[str, bool | None]:
    """The speedup against its cap; not judged when it beats the cap by more than the 4 % the target allows
    below it, which only a change of the machine's load between the two measurements can do."""
    shown = f"{c.speedup:.2f}x (cap {c.cap:.2f}x, {c.speedup / c.cap:.1%} of it)"
    if c.speedup > 1.04 * c.cap:
        return shown + ": above the cap, so the load changed between them; rerun on a quiet machine", None
    return shown, c.speedup >= 1.72 and c.speedup >= 0.96 * c.cap


def commit() -> str:
    def git(*args: str) -> str:
        return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True, text=True).stdout.strip()
    head = git("rev-parse", "--short", "HEAD") or "unknown"
    return head + (" (with uncommitted changes)" if git("status", "--porcelain", "--untracked-files=no") else "")


def busiest_load(started: dict[str, str], m: dict) -> float:
    """The highest 1-minute load average seen: before, at each section's start, after."""
    return max(float(load.split(",")[0]) for load in [started["load"], m["load_after"]] + [r[2] for r in LOG])


def report(m: dict, failures: dict[str, str], started: dict[str, str]) -> str:
    core, fmu, fmu_cpu, mission_ = m.get("core"), m.get("fmu"), m.get("fmu_cpu"), m.get("mission")
    busiest = busiest_load(started, m)
    parts = [
        f"# Benchmark: docking mission, {STOP:g} s at {STEP:g} s ({STEPS} steps), best of {REPEATS}\n",
        f"Run: `python benchmarks/run.py`, started {started['at']} on commit {started['commit']}, "
        f"{m['minutes']:.1f} min. Machine: {os.cpu_count()} CPUs (os.cpu_count), Python {sys.version.split()[0]}. "
        f"Load average (1, 5, 15 min): {started['load']} before, {m['load_after']} after; the benchmark's own "
        "processes count in it. Wall times include waiting for a core; CPU times (user + system of this process, "
        "or of the processes it waited for) leave that out.\n",
        *([f"**Measured on a loaded machine**: the load average reached {busiest:.1f} on {os.cpu_count()} CPUs during "
           "the run (run log at the end), so the wall times and the ratios built on them are not quiet-machine "
           "numbers.\n"] if busiest >= (os.cpu_count() or 1) else []),
        "## Targets of the performance issue (issue 16), from this run\n",
        table(["target", "measured", "bound", "met"], targets(m)),
    ]
    if failures:
        parts += ["Sections that failed, each with its error line:\n",
                  "\n".join(f"- {what}: `{error}`" for what, error in failures.items()) + "\n"]
    parts.append("## (a) component cores, direct\n")
    if core:
        core_cpu = m["core_cpu"]
        parts.append(table(HEADER, [line(n, s, core_cpu[n]) for n, s in core.items()]
                           + [line("sum", sum(core.values()), sum(core_cpu.values()))]))
    else:
        parts.append(not_measured("(a) cores", failures))
    parts.append("## (b) FMUs through fmpy, alone\n")
    if fmu and fmu_cpu:
        body = [line(n, s, fmu_cpu[n]) + ([f"{fmu_cpu[n] / m['core_cpu'][n]:.2f}"] if core else ["-"])
                for n, s in fmu.items()]
        body.append(line("sum", sum(fmu.values()), sum(fmu_cpu.values())) + ["-"])
        in_turn = m.get("in_turn")
        if in_turn:
            body.append(line("the three in turn in one loop, no master (the floor of a lockstep master)",
                             in_turn["perf_counter"], in_turn["process_time"]) + ["-"])
        parts.append(table(HEADER + ["(b)/(a), CPU"], body))
    else:
        parts.append(not_measured("(b) FMUs alone", failures))
    parts.append("## (c) the mission through the orchestrator\n")
    body = []
    if mission_:
        body += [line("stepping loop (every output logged, CSV included)", mission_["loop"], mission_["loop_cpu"]),
                 line("whole run in this process (set-up, initialization, planning, loop, CSV)", mission_["whole"],
                      mission_["whole_cpu"])]
    for key in ("process", "process_plots"):
        p = m.get(key)
        if p:
            steps = round(p["end"] / STEP)
            body.append(line(f"`{p['command']}`: the whole process to the docking, t = {p['end']:g} s, "
                             f"{p['figures']} figures", p["wall"], p["cpu"], p["end"], steps))
    if body:
        parts.append(table(HEADER, body))
    parts += [f"{what}: {not_measured(what, failures)}" for what in failures if what.startswith("(c)")]
    parts.append(f"The whole processes: best of {PROCESS_REPEATS} each, real-time factor = simulated time / wall "
                 "time; CPU per step over the steps to the docking.\n")
    parts.append("## (d) the same FMUs in the peers\n")
    body, notes = [], []
    if m.get("libcosim"):
        lc = m["libcosim"]
        body.append(line(f"libcosim (libcosimpy {lc['version']}), simulate_until", lc["loop"], lc["loop_cpu"]))
    else:
        notes.append(f"libcosim: not measured: {failures.get('(d) libcosim', '-')}")
    if m.get("cofmupy"):
        cf = m["cofmupy"]
        body.append(line(f"CoFmuPy {cf['version']} (fmpy {cf['fmpy']}), {cf['steps']} calls of Coordinator.do_step",
                         cf["loop"], cf["loop_cpu"]))
        notes.append(f"CoFmuPy: its own venv (benchmarks/peers/setup_cofmupy.sh), Jacobi, every output recorded in "
                     f"memory (its default); its start (extraction, instantiation, initialization) {cf['start']:.2f} s "
                     f"wall, {cf['start_cpu']:.2f} s CPU, not in the loop. Its setReal/getReal for every type are "
                     "replaced by the typed calls (benchmarks/peers/cofmupy_docking.py), since the guidance has String "
                     "parameters and Integer and Boolean outputs. Its convention (outputs read after the step, inputs "
                     f"starting at 0) is our `exchange = \"delayed\"`; its position at {STOP:g} s is "
                     f"{cf['miss']:.3f} m from ours.")
    else:
        notes.append(f"CoFmuPy: not measured: {failures.get('(d) CoFmuPy', '-')}")
    if body:
        parts.append(table(HEADER, body))
    if mission_:
        ratios = [[f"orchestrator loop / {name}", f"{mission_['loop'] / m[key]['loop']:.2f}",
                   f"{mission_['loop_cpu'] / m[key]['loop_cpu']:.2f}"]
                  for key, name in (("libcosim", "libcosim"), ("cofmupy", "CoFmuPy")) if m.get(key)]
        if ratios:
            parts.append(table(["ratio (same 6000 steps)", "wall", "CPU"], ratios))
    parts.append("\n".join(f"- {n}" for n in notes) + "\n")
    parts.append("## (e) controller core per step, by law (outputs + advance, both fin loops on the law; "
                 "CPU time)\n")
    parts.append(cost_table({law: s / STEPS * 1e6 for law, s in m["laws"].items()}) if m.get("laws")
                 else not_measured("(e) laws", failures))
    parts.append(f"{SDRE_HEADING}\n")
    parts.append(m["sdre_text"] if m.get("sdre_text") else not_measured("(e2) SDRE", failures))
    for key, what, heading in (("state", "(f) state", "## (f) FMU state save and restore"),
                               ("isolation", "(g) isolation", "## (g) Crash isolation and CSV durability")):
        parts.append(m[key] if m.get(key) else f"{heading}\n\n" + not_measured(what, failures))
    parts.append(campaign_section(m["campaign"]) if m.get("campaign") else
                 "## (h) Campaign: per-case overhead, 1 and 2 workers\n\n" + not_measured("(h) campaign", failures))
    parts += ["## Run log: when each section started, and the load average then\n",
              table(["elapsed (min:s)", "section", "load average (1, 5, 15 min)"], LOG)]
    return "\n".join(parts)


def measure(work: Path, peers: bool) -> tuple[dict, dict[str, str]]:
    m, failures = {}, {}
    if peers and not (COFMUPY_VENV / "bin" / "python").is_file():  # installed before any timing, not between
        progress("creating CoFmuPy's venv, benchmarks/.venv-cofmupy (benchmarks/peers/setup_cofmupy.sh)")
        attempt("(d) CoFmuPy", cofmupy_venv, failures)
    m["mission"] = attempt("(c) the mission, stepping loop and whole run", lambda: mission(work), failures)
    data = m["mission"]["data"] if m["mission"] else None
    wiring = load_wiring(WIRING)
    if data is not None:
        params = guidance_parameters(wiring.components["guidance"].parameters)
        cores = attempt("(a) cores", lambda: {"plant": plant_core(data), "controller (SMC)": controller_core(data),
                                              "guidance": guidance_core(data, params)}, failures)
        if cores:
            m["core"], m["core_cpu"] = ({n: t[i] for n, t in cores.items()} for i in (0, 1))
        alone = stepped_alone(wiring)
        m["fmu"] = attempt("(b) FMUs alone", lambda: {n: fmu_stepped(*how, data) for n, how in alone.items()},
                           failures)
        m["fmu_cpu"] = attempt("(b) FMUs alone, CPU time", lambda: {
            n: fmu_stepped(*how, data, clock=time.process_time) for n, how in alone.items()}, failures)
        m["in_turn"] = attempt("(b) the three FMUs in turn, no master", lambda: {
            clock.__name__: fmus_stepped(list(alone.values()), data, clock) for clock in (time.perf_counter,
                                                                                       time.process_time)}, failures)
        m["laws"] = attempt("(e) laws", lambda: {law: controller_core(data, law)[1]
                                                 for law in ("smc", "hosmc", "sdre", "sdre_hosmc")}, failures)
    m.update(attempt("(c) auv-cosim run, without and with figures", lambda: auv_cosim_processes(work), failures)
             or {})
    m["libcosim"] = attempt("(d) libcosim", lambda: libcosim(work), failures)
    if not peers:
        failures["(d) CoFmuPy"] = "skipped (--no-peers)"
    elif data is not None and "(d) CoFmuPy" not in failures:
        m["cofmupy"] = attempt("(d) CoFmuPy", lambda: cofmupy(work, data), failures)
    sdre = attempt("(e2) SDRE", lambda: sdre_section(work), failures)
    if sdre:
        m["sdre_text"], m["sdre"] = sdre
    m["state"] = attempt("(f) state", lambda: state_section(work), failures)
    m["isolation"] = attempt("(g) isolation", lambda: isolation_section(work), failures)
    m["campaign"] = attempt("(h) campaign", lambda: measure_campaign(work, speedup=True), failures)
    return m, failures


def fmus_problem() -> str | None:
    """Why the built FMUs cannot be measured (missing, or older than the sources they bundle), or None."""
    for name in ("AuvPlant", "AuvController", "AuvGuidance"):
        path = FMUS / f"{name}.fmu"
        if not path.is_file():
            return f"{path} is missing; build the FMUs first: auv-cosim build"
        for record in Path(extract_fmu(path)).glob(f"resources/*/{BUILT_FROM}"):
            stale = stale_warning(record.parent)
            if stale:
                return f"{path}: {stale}"
    return None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=BENCH / "results.md", help="Markdown report")
    parser.add_argument("--no-peers", action="store_true", help="leave CoFmuPy out (no venv of its own)")
    args = parser.parse_args()
    problem = fmus_problem()
    if problem:
        sys.exit(f"benchmarks: {problem}")
    started = {"at": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
               "commit": commit(), "load": load_average()}
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="auvcosim_bench_") as tmp:
        m, failures = measure(Path(tmp), peers=not args.no_peers)
    m["minutes"], m["load_after"] = (time.perf_counter() - start) / 60, load_average()
    text = report(m, failures, started)
    args.out.write_text(text, encoding="utf-8")
    print(text)
    print(f"written: {args.out}")
    sys.stdout.flush()
    ours_failed = set(failures) - {"(d) CoFmuPy"}  # a peer we do not ship may fail; our own sections may not
    os._exit(1 if ours_failed else 0)  # pythonfmu's finalizer at exit (docs/fmi-notes.md)


if __name__ == "__main__":
    main()
