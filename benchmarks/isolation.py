"""Cost of crash isolation and of durability: `python benchmarks/isolation.py [--out benchmarks/results.md]`.

Measures, best of REPEATS, on this machine:

  (1) isolation's cost per FMU per step, two ways:
      (a) one FMU alone, stepped as the master steps it (set inputs, doStep,
          get outputs) in-process (`Instance`) and isolated (`IsolatedInstance`):
          the best of BATCHES batches of BATCH steps, which leaves out the time
          spent waiting for a core on a loaded machine; for a C FMU
          (tests/fmus/c/fault.c without a fault) and for our AuvController;
      (b) whole runs in-process and with every component isolated
          (`run(..., isolate=True)`, as `auv-cosim run --isolate`): two C FMUs
          and the docking mission (300 s, three pythonfmu FMUs), wall and CPU
          time (master and workers), and the workers' start-up;
  (2), (3) the cost of durability on the docking mission and the rows an
      in-process crash loses (benchmarks/durability.py).

Run alone, it replaces section (g) of the results file.
"""

from __future__ import annotations

import os
import resource
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from auv_cosim.orchestrator import load_wiring, run, with_overrides  # noqa: E402
from auv_cosim.orchestrator.slaves.fmi2 import Instance
from auv_cosim.orchestrator.slaves.archive import extract_fmu
from auv_cosim.orchestrator.slaves.description import read_fmu  # noqa: E402
from auv_cosim.orchestrator.slaves.isolation import IsolatedInstance  # noqa: E402
from durability import tables as durability_tables  # noqa: E402  (benchmarks/durability.py)
from state import section_main  # noqa: E402  (benchmarks/state.py, beside this script)
from tests.support import FAULTS, build_c_fault, write_wiring  # noqa: E402

REPEATS = 5
BATCH, BATCHES = 200, 50
DOCKING = ROOT / "examples" / "docking.toml"
FMUS = ROOT / "fmus"
HEADING = "## (g) Crash isolation and CSV durability"
C_STEPS = 20000


def c_system(work: Path, fmu: Path, steps: int, fault: str = "", at: float = -1.0) -> Path:
    return write_wiring(work / f"c_{steps}_{fault or 'none'}.toml", f"""
        connections = ["source.y -> sink.u"]
        [experiment]
        stop = {steps * 0.1}
        step = 0.1
        [components.source]
        fmu = "{fmu}"
        [components.sink]
        fmu = "{fmu}"
        parameters = {{ fault = {FAULTS[fault] if fault else 0}, at = {at} }}
        """)


def cpu_seconds() -> float:
    """CPU time of this process and of its waited-for children (the isolated workers), user + system."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def best_run(wiring, out: Path, **options) -> tuple[float, float, float]:
    """Best loop time, whole-run time and whole-run CPU time (s) of REPEATS runs. CPU time counts
    the work only, so it varies less than wall time on a loaded machine."""
    loops, walls, cpus = [], [], []
    for i in range(REPEATS):
        cpu = cpu_seconds()
        result = run(wiring, out / str(i), say=lambda _: None, **options)
        cpus.append(cpu_seconds() - cpu)
        assert result.status in ("completed", "stopped"), result.message
        loops.append(result.step_time)
        walls.append(result.wall_time)
    return min(loops), min(walls), min(cpus)


def isolation_rows(work: Path, fmu: Path) -> list[tuple[str, int, int, float, float, float, float, float]]:
    """Per system: in-process and isolated loop us/step, the wall and CPU cost per FMU per step (us),
    and the workers' start-up (wall and CPU, s), measured by a one-step run."""
    rows = []
    docking = with_overrides(load_wiring(DOCKING), stop=300.0)
    systems = [("two C FMUs (fault.c, no fault)", load_wiring(c_system(work, fmu, C_STEPS)),
                load_wiring(c_system(work, fmu, 1)), 2, C_STEPS),
               ("docking mission, 300 s (3 pythonfmu FMUs)", docking, with_overrides(docking, stop=0.05), 3, 6000)]
    for label, wiring, one_step, fmus, steps in systems:
        loop_in, wall_in, cpu_in = best_run(wiring, work / "in")
        loop_iso, wall_iso, cpu_iso = best_run(wiring, work / "iso", isolate=True)
        _, start_wall_in, start_cpu_in = best_run(one_step, work / "in1")
        _, start_wall_iso, start_cpu_iso = best_run(one_step, work / "iso1", isolate=True)
        cpu_cost = ((cpu_iso - start_cpu_iso) - (cpu_in - start_cpu_in)) / (fmus * steps)
        rows.append((label, fmus, steps, 1e6 * loop_in / steps, 1e6 * loop_iso / steps,
                     1e6 * (loop_iso - loop_in) / (fmus * steps), 1e6 * cpu_cost, start_wall_iso - start_wall_in))
    return rows


def stepped_alone(fmu: Path, make) -> float:
    """Microseconds per step of one FMU alone, inputs set, stepped, outputs read: best batch."""
    info = read_fmu(fmu)
    inputs = [v for v in info.variables.values() if v.causality == "input" and v.type == "Real"]
    outputs = [v for v in info.variables.values() if v.causality == "output"]
    inst = make("alone", info, extract_fmu(fmu), lambda *_: None, inputs, outputs)
    try:
        inst.setup(0.0, 1e9)
        inst.enter_initialization()
        inst.exit_initialization()
        k, best = 0, float("inf")
        for batch in range(BATCHES + 5):  # the first five warm up
            if batch == 5:
                best = float("inf")
            start = time.perf_counter()
            for _ in range(BATCH):
                inst.push_inputs()
                inst.do_step(k * 0.05, 0.05)
                inst.pull_outputs()
                k += 1
            best = min(best, time.perf_counter() - start)
        return 1e6 * best / BATCH
    finally:
        inst.close()


def alone_rows(fmu: Path) -> list[tuple[str, float, float]]:
    rows = []
    for label, path in (("C FMU (fault.c, no fault)", fmu), ("AuvController (pythonfmu)", FMUS / "AuvController.fmu")):
        rows.append((label, stepped_alone(path, Instance), stepped_alone(path, IsolatedInstance)))
    return rows


def section(work: Path) -> str:
    fmu = build_c_fault(work)
    alone = alone_rows(fmu)
    iso = isolation_rows(work, fmu)
    lines = [HEADING, "",
             f"`python benchmarks/isolation.py`. Isolation: an FMU in a worker process (`isolate = true`, "
             "`--isolate`), one pipe round trip per step, values through a shared block. Load average while "
             f"measuring: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores.", "",
             f"(1a) One FMU alone (set inputs, doStep, get outputs), best batch of {BATCH} steps of {BATCHES}:", "",
             "| FMU | in-process us/step | isolated us/step | isolation cost per step (us) |", "|---|---|---|---|"]
    lines += [f"| {label} | {a:.1f} | {b:.1f} | {b - a:.1f} |" for label, a, b in alone]
    lines += ["", f"(1b) Whole runs, best of {REPEATS} (wall times include waiting for a core; CPU times count "
              "the work of the master and its workers):", "",
              "| system | FMUs | steps | in-process us/step | isolated us/step | cost per FMU per step, wall (us) "
              "| cost per FMU per step, CPU (us) | worker start-up, wall (s) |", "|---|---|---|---|---|---|---|---|"]
    lines += [f"| {label} | {n} | {steps} | {a:.1f} | {b:.1f} | {wall:.1f} | {cpu:.1f} | {start:.2f} |"
              for label, n, steps, a, b, wall, cpu, start in iso]
    lines += ["", *durability_tables(work)]
    return "\n".join(lines) + "\n"


def main() -> None:
    section_main(__doc__, section, HEADING)


if __name__ == "__main__":
    main()
