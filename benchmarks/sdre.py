"""Benchmark of the SDRE laws: `python benchmarks/sdre.py [--out benchmarks/sdre.md]`.

On controller inputs replayed from two closed loops, it measures

  (1) the Riccati solve alone, per fin loop (heading 3 states, depth 4, pitch 2):
      the warm-started solve of components/controller/sdre.py, each call
      warm-started from the previous one's solution, against scipy's
      solve_continuous_are at every call (the method before), both with the
      same health check (the first BASELINE calls); the SDC matrices are
      built beforehand;
  (2) the controller core step, outputs() + advance(), both fin loops on the
      law and the surge loop, for SDRE and SDRE-HOSMC, with either solver,
      and with ``--against REV`` also with the warm-started solver of
      components/controller/sdre.py at git revision REV, timed right after
      this tree's (a before/after of a change to the solver).

Inputs: the docking mission (examples/docking.toml, the first 300 s, SMC laws,
through the orchestrator as in benchmarks/run.py; depth_mode "pitch") and the
Case Study II depth step (study.py, SDRE-HOSMC, with the disturbance; depth
mode, so the depth loop has 4 states). Microseconds per call, best of 3
passes, as CPU time of this process (time.process_time) and as wall-clock
time, with the load average before and after: the machine is shared, and
waiting for a core inflates the wall-clock numbers. The SMC step is the
yardstick (7 us per step on a quiet machine).
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as in benchmarks/run.py, for the scipy baseline

import pandas as pd  # noqa: E402

from common import FMUS, ROOT, STOP, WIRING, best, controller_inputs, load_average, met, table  # noqa: E402

from auv_cosim.components.controller import loop as fin_loop  # noqa: E402
from auv_cosim.components.controller.controller import AuvController  # noqa: E402
from auv_cosim.components.controller.parameters import ControllerInputs, ControllerParameters  # noqa: E402
from auv_cosim.components.controller.sdre import SdreSolver  # noqa: E402
from auv_cosim.components.controller.study import Case, case_run  # noqa: E402
from auv_cosim.orchestrator import load_wiring, run, with_overrides  # noqa: E402

STEP = 0.05
CLOCK = time.process_time
BASELINE = 1000   # calls or steps timed with scipy at every call: it is slow, and its cost hardly varies
LAWS = {"sdre": "SDRE", "sdre_hosmc": "SDRE-HOSMC"}


def docking_inputs(out: Path) -> list[ControllerInputs]:
    result = run(with_overrides(load_wiring(WIRING), stop=STOP), out / "docking", say=lambda _: None)
    assert result.status == "completed", result.message
    return controller_inputs(pd.read_csv(result.csv))


def case_study_inputs() -> list[ControllerInputs]:
    frame = case_run(Case("depth", "sdre_hosmc", noise=True))
    names = ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "z", "psi_d", "theta_d", "z_d", "u_d")
    return [ControllerInputs(*row) for row in frame[list(names)].itertuples(index=False, name=None)]


WARM_STARTED = SdreSolver.solve


def scipy_every_call(self: SdreSolver, A, B, warm=None):
    """The solve before: scipy at every call, same health check."""
    return WARM_STARTED(self, A, B, None)


def solve_alone(loop, inputs: list[ControllerInputs]) -> dict[str, float]:
    """us per solve for one fin loop's SDC sequence, warm-started and scipy; and how often the former used scipy."""
    pairs = [loop._sdc.rows(x) for x in inputs]
    solver = loop._solver

    def warm() -> float:
        solution = None
        start = CLOCK()
        for A, B in pairs:
            solution = solver.solve(A, B, solution)
        return CLOCK() - start

    def cold() -> float:
        start = CLOCK()
        for A, B in pairs[:BASELINE]:
            solver.solve(A, B)
        return CLOCK() - start

    solution, scipy_calls = None, 0
    for A, B in pairs:
        solution = solver.solve(A, B, solution)
        scipy_calls += solution.scipy
    n = len(pairs)
    return {"warm": best(warm) / n * 1e6, "scipy": best(cold) / min(n, BASELINE) * 1e6, "scipy_calls": scipy_calls,
            "calls": n}


def solver_at(revision: str) -> type[SdreSolver]:
    """The SdreSolver class of components/controller/sdre.py at a git revision, its relative imports from this tree."""
    source = subprocess.run(["git", "-C", str(ROOT), "show", f"{revision}:components/controller/sdre.py"],
                            capture_output=True, text=True)
    if source.returncode != 0:
        sys.exit(f"benchmarks: --against {revision}: {source.stderr.strip()}")
    name = "auv_cosim.components.controller._sdre_at_revision"
    spec = importlib.util.spec_from_loader(name, loader=None)
    module = importlib.util.module_from_spec(spec)
    exec(compile(source.stdout, f"{revision}:components/controller/sdre.py", "exec"), module.__dict__)
    return module.SdreSolver


def controller_step(parameters: ControllerParameters, inputs: list[ControllerInputs]) -> tuple[float, float]:
    """us per step: CPU time, wall-clock time (each the best of 3)."""
    def measure(clock) -> float:
        controller = AuvController(parameters)
        start = clock()
        for k, x in enumerate(inputs):
            controller.outputs(x)
            controller.advance(k * STEP, STEP, x)
        return clock() - start
    return tuple(best(lambda: measure(clock)) / len(inputs) * 1e6 for clock in (CLOCK, time.perf_counter))


HEADING = "## (e2) The SDRE laws: the Riccati solve alone and the controller step"


def sdre_section(work: Path, other: type[SdreSolver] | None = None,
                 against: str = "") -> tuple[str, dict[tuple[str, str], float]]:
    """The two tables (with `other`, the solver at revision `against`, timed beside this tree's), and the
    controller step's CPU us by (depth mode, law name)."""
    load_before = load_average()
    sources = {"docking, pitch mode": (docking_inputs(work), "pitch"),
               "Case Study II depth step, depth mode": (case_study_inputs(), "depth")}
    solves, steps, step_cpu = [], [], {}
    for source, (inputs, mode) in sources.items():
        controller = AuvController(ControllerParameters(heading_law="sdre", depth_law="sdre", depth_mode=mode))
        for loop in (controller.heading, controller.depth):
            r = solve_alone(loop, inputs)
            solves.append([source, f"{loop.subsystem.name} ({len(loop.subsystem.states)})", f"{r['scipy']:.0f}",
                           f"{r['warm']:.1f}", f"{r['scipy'] / r['warm']:.0f}x", f"{r['scipy_calls']} of {r['calls']}"])
        smc = controller_step(ControllerParameters(depth_mode=mode), inputs)
        steps.append([source, "SMC (yardstick)", "-", *(["-"] if other else []), f"{smc[0]:.1f} / {smc[1]:.1f}", "-",
                      "-"])
        for law, name in LAWS.items():
            parameters = ControllerParameters(heading_law=law, depth_law=law, depth_mode=mode)
            fast = controller_step(parameters, inputs)
            step_cpu[(mode, name)] = fast[0]
            at_revision = []
            if other is not None:
                fin_loop.SdreSolver = other
                try:
                    at = controller_step(parameters, inputs)
                finally:
                    fin_loop.SdreSolver = SdreSolver
                at_revision = [f"{at[0]:.1f} / {at[1]:.1f}"]
            SdreSolver.solve = scipy_every_call
            try:
                before = controller_step(parameters, inputs[:BASELINE])
            finally:
                SdreSolver.solve = WARM_STARTED
            steps.append([source, name, f"{before[0]:.0f} / {before[1]:.0f}", *at_revision,
                          f"{fast[0]:.1f} / {fast[1]:.1f}", f"{before[0] / fast[0]:.0f}x", met(fast[0] <= 100.0)])
    text = "\n".join([
        f"Load average (1, 5, 15 min) {load_before} before, {load_average()} after. Alone: `python benchmarks/sdre.py"
        f"{' --against ' + against if against else ''}`.\n",
        "(1) The Riccati solve alone, per fin loop (CPU us per call):\n",
        table(["inputs", "loop (states)", "scipy every call", "warm-started", "speed-up", "calls that needed scipy"],
              solves),
        "(2) The controller core step, outputs + advance (us per step, CPU / wall clock):\n",
        table(["inputs", "law", "scipy every step", *([f"warm-started at {against}"] if other else []),
               "warm-started", "speed-up (CPU)", "<= 100 us (CPU)"], steps),
    ])
    return text, step_cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "sdre.md", help="Markdown report")
    parser.add_argument("--against", metavar="REV", help="also time the step with sdre.py at this git revision")
    args = parser.parse_args()
    other = solver_at(args.against) if args.against else None
    if not (FMUS / "AuvController.fmu").is_file():
        sys.exit("benchmarks: build the FMUs first: auv-cosim build")
    with tempfile.TemporaryDirectory(prefix="auvcosim_bench_") as tmp:
        text, _ = sdre_section(Path(tmp), other, args.against or "")
    report = (f"# Benchmark: the SDRE laws, best of 3\n\nMachine: {os.cpu_count()} cores, Python "
              f"{sys.version.split()[0]}.\n\n{text}")
    args.out.write_text(report, encoding="utf-8")
    print(report)
    print(f"written: {args.out}")
    sys.stdout.flush()
    os._exit(0)  # pythonfmu's finalizer can crash an exiting interpreter with FMUs loaded (docs/fmi-notes.md)


if __name__ == "__main__":
    main()
