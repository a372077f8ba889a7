"""Benchmark of the co-simulation loop: `python benchmarks/run.py [--out benchmarks/results.md]`.

One run on one machine measures, for the docking mission (300 s simulated at
a 0.05 s step, SMC laws, the default start of examples/docking.toml):

  (a) each component core stepped directly in Python, replaying the inputs
      the mission gave it;
  (b) each FMU stepped through fmpy (FMU2Slave, prepared value references,
      the orchestrator's Instance), replaying the same inputs;
  (c) the full mission through the orchestrator (stepping loop only, and
      with set-up, initialization and path planning);
  (d) the same system, with the same FMUs, through libcosim (libcosimpy),
      from the orchestrator's SSP export;
  (e) the per-step cost of each control law's core;
  (f) the cost of an FMU state save and restore (benchmarks/state.py);
  (h) a campaign's per-case fixed overhead and its 1- and 2-worker times
      (benchmarks/campaign.py; the wall times only on a quiet machine).

It reports steps/s, microseconds per step and real-time factor, the ratios
(b)/(a), (c)/sum(a) and (c)/(d), and the targets of the performance issue.
Timing belongs here, not in the tests: numbers vary with the machine's load.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # the SDRE laws' small Riccati solves; see docs/fmi-notes.md

import pandas as pd  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]

from auv_cosim.components.controller.controller import AuvController  # noqa: E402
from auv_cosim.components.controller.parameters import ControllerInputs, ControllerParameters  # noqa: E402
from auv_cosim.components.controller.table import cost_table  # noqa: E402
from auv_cosim.components.guidance import Guidance  # noqa: E402
from auv_cosim.components.plant import AuvPlant, PlantParameters  # noqa: E402
from auv_cosim.components.slaves.guidance import guidance_parameters  # noqa: E402
from auv_cosim.orchestrator import load_wiring, run, with_overrides  # noqa: E402
from auv_cosim.orchestrator.fmu_import import Instance, extract_fmu, read_fmu  # noqa: E402
from state import state_section  # noqa: E402  (benchmarks/state.py, beside this script)
from campaign import campaign_section  # noqa: E402  (benchmarks/campaign.py)

STOP, STEP = 300.0, 0.05
STEPS = round(STOP / STEP)
WIRING = ROOT / "examples" / "docking.toml"
FMUS = ROOT / "fmus"
REPEATS = 3  # best of: the least disturbed by the rest of the machine


def best(measure, repeats: int = REPEATS) -> float:
    return min(measure() for _ in range(repeats))


def mission(out: Path) -> tuple[pd.DataFrame, float, float]:
    """The mission through the orchestrator: its results, loop time and whole-run time (best of REPEATS)."""
    wiring = with_overrides(load_wiring(WIRING), stop=STOP)
    runs = [run(wiring, out / f"mission{i}", say=lambda _: None) for i in range(REPEATS)]
    for result in runs:
        assert result.status == "completed", result.message
    return pd.read_csv(runs[0].csv), min(r.step_time for r in runs), min(r.wall_time for r in runs)


def rows(data: pd.DataFrame, names: tuple[str, ...], prefix: str) -> list[tuple[float, ...]]:
    return list(data[[f"{prefix}.{n}" for n in names]].itertuples(index=False, name=None))


def plant_core(data: pd.DataFrame) -> float:
    commands = rows(data, ("delta_r", "delta_s", "n"), "controller")
    first = data.iloc[0]

    def measure() -> float:
        plant = AuvPlant(PlantParameters(eta0=tuple(first[f"plant.{n}"] for n in ("x", "y", "z", "phi", "theta", "psi")),
                                         nu0=tuple(first[f"plant.{n}"] for n in ("u", "v", "w", "p", "q", "r"))))
        start = time.perf_counter()
        for k in range(STEPS):
            delta_r, delta_s, n = commands[k]
            plant.step(k * STEP, STEP, delta_r, delta_s, 0.0, n)
            plant.outputs()
        return time.perf_counter() - start
    return best(measure)


def controller_inputs(data: pd.DataFrame) -> list[ControllerInputs]:
    plant = rows(data, ("u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "z"), "plant")
    commands = rows(data, ("psi_d", "theta_d", "z_d", "u_d"), "guidance")
    return [ControllerInputs(*p, *c) for p, c in zip(plant, commands)]


def controller_core(data: pd.DataFrame, law: str = "smc") -> float:
    inputs = controller_inputs(data)
    parameters = ControllerParameters(heading_law=law, depth_law=law, depth_mode="pitch")

    def measure() -> float:
        controller = AuvController(parameters)
        start = time.perf_counter()
        for k in range(STEPS):
            controller.outputs(inputs[k])
            controller.advance(k * STEP, STEP, inputs[k])
        return time.perf_counter() - start
    return best(measure)


def guidance_core(data: pd.DataFrame, params) -> float:
    positions = rows(data, ("x", "y", "z", "psi", "theta", "u"), "plant")

    def measure() -> float:
        guidance = Guidance(params)
        guidance.plan(*positions[0][:3])  # planning once is set-up, not a step
        start = time.perf_counter()
        for k in range(STEPS):
            guidance.update(k * STEP, *positions[k])
            guidance.advance(STEP)
        return time.perf_counter() - start
    return best(measure)


def fmu_stepped(identifier: str, inputs: dict[str, str], starts: dict[str, float], data: pd.DataFrame,
                clock=time.perf_counter, repeats: int = REPEATS) -> float:
    """One FMU alone through fmpy, its inputs replayed from the mission. Per step: set the inputs, get
    the outputs, doStep: the order in which a master reads feedthrough outputs at a time point."""
    path = FMUS / f"{identifier}.fmu"
    info = read_fmu(path)
    folder = extract_fmu(path)
    in_vars = [info.variables[name] for name in inputs]
    out_vars = [info.variables[name] for name in info.names("output")]
    values = data[list(inputs.values())].to_numpy()

    def measure() -> float:
        inst = Instance(identifier.lower(), info, folder, lambda *_: None, in_vars, out_vars)
        for name, value in starts.items():
            inst.set_start(info.variables[name], value)
        inst.setup(0.0, STOP)
        buffer = inst.inputs["Real"].values
        buffer[:] = list(values[0])
        inst.push_inputs()
        inst.exit_initialization()
        start = clock()
        for k in range(STEPS):
            buffer[:] = list(values[k])
            inst.push_inputs()
            inst.pull_outputs()
            inst.do_step(k * STEP, STEP)
        elapsed = clock() - start
        inst.close()
        return elapsed
    return best(measure, repeats)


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


def libcosim(out: Path) -> float | None:
    """The mission exported as SSP and run by libcosim; wall time of simulate_until alone."""
    try:
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    except ImportError:
        return None
    from auv_cosim.orchestrator.ssp import export_ssp

    ssp = export_ssp(with_overrides(load_wiring(WIRING), stop=STOP), out / "docking.ssp")
    log_output_level(CosimLogLevel.ERROR)

    def measure() -> float:
        execution = CosimExecution.from_ssp_file(str(ssp))
        start = time.perf_counter()
        assert execution.simulate_until(round(STOP * 1e9))
        return time.perf_counter() - start
    return best(measure)


def line(name: str, seconds: float) -> list[str]:
    per_step = seconds / STEPS * 1e6
    return [name, f"{STEPS / seconds:,.0f}", f"{per_step:,.1f}", f"{STOP / seconds:,.0f}x"]


def table(header: list[str], body: list[list[str]]) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    return "\n".join(out + ["| " + " | ".join(row) + " |" for row in body]) + "\n"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results.md", help="Markdown report")
    args = parser.parse_args()
    if not all((FMUS / f"{n}.fmu").is_file() for n in ("AuvPlant", "AuvController", "AuvGuidance")):
        sys.exit("benchmarks: build the FMUs first: auv-cosim build")
    with tempfile.TemporaryDirectory(prefix="auvcosim_bench_") as tmp:
        work = Path(tmp)
        data, loop, whole = mission(work)
        wiring = load_wiring(WIRING)
        params = guidance_parameters(wiring.components["guidance"].parameters)
        core = {"plant": plant_core(data), "controller (SMC)": controller_core(data), "guidance": guidance_core(data, params)}
        fmu = {name: fmu_stepped(*how, data) for name, how in stepped_alone(wiring).items()}
        peer = libcosim(work)
        laws = {law: controller_core(data, law) for law in ("smc", "hosmc", "sdre", "sdre_hosmc")}
        states = state_section(work)
        campaign = campaign_section(work, speedup=False)
    header = ["what", "steps/s", "us/step", "real-time factor"]
    core_sum = sum(core.values())
    report = [
        f"# Benchmark: docking mission, {STOP:g} s at {STEP:g} s ({STEPS} steps), best of {REPEATS}\n",
        f"Machine: {os.cpu_count()} cores, Python {sys.version.split()[0]}. Run: `python benchmarks/run.py`.\n",
        "## (a) component cores, direct\n", table(header, [line(n, s) for n, s in core.items()]
                                                   + [line("sum", core_sum)]),
        "## (b) FMUs through fmpy, alone\n", table(header + ["(b)/(a)"], [line(n, s) + [f"{s / core[n]:.2f}"]
                                                                          for n, s in fmu.items()]),
        "## (c) the mission through the orchestrator, (d) through libcosim\n",
        table(header, [line("(c) orchestrator, stepping loop", loop),
                       line("(c) orchestrator, whole run (set-up, planning, CSV)", whole)]
              + ([line("(d) libcosim, simulate_until", peer)] if peer else [])),
        "## Ratios and targets\n",
        table(["ratio", "measured", "target", "met"], [
            ["(c)/sum(a): orchestrator overhead", f"{loop / core_sum:.2f}", "<= 1.2", _met(loop / core_sum <= 1.2)],
            ["real-time factor of the mission (loop)", f"{STOP / loop:.0f}x", ">= 300x", _met(STOP / loop >= 300)],
            ["(c)/(d): orchestrator vs libcosim", f"{loop / peer:.2f}" if peer else "-", "<= 1", _met(bool(peer) and loop <= peer)],
        ]),
        "## (e) controller core per step, by law (outputs + advance, both fin loops on the law)\n",
        cost_table({law: s / STEPS * 1e6 for law, s in laws.items()}),
        states,
        campaign,
    ]
    args.out.write_text("\n".join(report), encoding="utf-8")
    print("\n".join(report))
    print(f"written: {args.out}")


def _met(ok: bool) -> str:
    return "yes" if ok else "**no**"


if __name__ == "__main__":
    main()
