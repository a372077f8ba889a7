"""Cost of saving and restoring an FMU state: `python benchmarks/state.py [--out benchmarks/results.md]`.

Each of our FMUs is brought to t = 20 s of the docking mission
(examples/docking.toml; its inputs replayed from a run of the mission, so the
guidance holds its plan and path progress), and then, through fmpy's FMU2Slave,
its state is
  - got and freed (fmi2GetFMUstate, fmi2FreeFMUstate),
  - set (fmi2SetFMUstate), and
  - serialized, deserialized and set (fmi2SerializedFMUstateSize, fmi2SerializeFMUstate,
    fmi2DeSerializeFMUstate, fmi2SetFMUstate, then freed: a deserialized state is
    unpickled when first set),
  - reset (fmi2Reset: a new instance of the slave class, what a campaign pays
    to reuse an FMU for its next case),
ROUNDS times each, best of REPEATS. Run alone, it replaces section (f) of the
results file; benchmarks/run.py writes the same section with everything else.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path
from typing import Callable

import pandas as pd

from auv_cosim.orchestrator import load_wiring, run, with_overrides
from auv_cosim.orchestrator.slaves.fmi2 import Instance
from auv_cosim.orchestrator.slaves.archive import extract_fmu
from auv_cosim.orchestrator.slaves.description import read_fmu

ROOT = Path(__file__).resolve().parents[1]
WIRING = ROOT / "examples" / "docking.toml"
T1 = 20.0
ROUNDS, REPEATS = 200, 3
HEADING = "## (f) FMU state save and restore"


def per_round(action: Callable[[], None]) -> float:
    """Microseconds per call of action, best of REPEATS batches of ROUNDS."""
    best = float("inf")
    for _ in range(REPEATS):
        start = time.perf_counter()
        for _ in range(ROUNDS):
            action()
        best = min(best, time.perf_counter() - start)
    return best / ROUNDS * 1e6


def replayed(wiring, name: str, data: pd.DataFrame) -> Instance:
    """The component's FMU stepped to T1 with the inputs the mission gave it."""
    component = wiring.components[name]
    info = read_fmu(component.fmu)
    links = [(c.target.split(".", 1)[1], c.source) for c in wiring.connections if c.target.split(".", 1)[0] == name]
    inst = Instance(name, info, extract_fmu(component.fmu), lambda *_: None, [info.variables[v] for v, _ in links], [])
    for key, value in component.parameters.items():
        inst.set_start(info.variables[key], value)
    h = wiring.experiment.step
    values = data[[source for _, source in links]].to_numpy()
    buffer = inst.inputs["Real"].values
    inst.setup(0.0, T1)
    inst.enter_initialization()
    buffer[:] = list(values[0])
    inst.push_inputs()
    inst.exit_initialization()
    for k in range(round(T1 / h)):
        buffer[:] = list(values[k])
        inst.push_inputs()
        inst.do_step(k * h, h)
    return inst


def costs(inst: Instance) -> list[str]:
    fmu = inst.fmu
    saved = fmu.getFMUstate()
    serialized = fmu.serializeFMUstate(saved)
    get = per_round(lambda: fmu.freeFMUstate(fmu.getFMUstate()))
    put = per_round(lambda: fmu.setFMUstate(saved))

    def through_bytes() -> None:
        copy = fmu.deSerializeFMUstate(fmu.serializeFMUstate(saved))
        fmu.setFMUstate(copy)
        fmu.freeFMUstate(copy)
    both = per_round(through_bytes)
    fmu.freeFMUstate(saved)
    reset = per_round(fmu.reset)
    return [inst.info.identifier, f"{get:,.0f}", f"{put:,.0f}", f"{get + put:,.0f}", f"{both:,.0f}",
            f"{len(serialized):,}", f"{reset:,.0f}"]


def state_section(work: Path) -> str:
    """Section (f) of benchmarks/results.md, measured now."""
    wiring = with_overrides(load_wiring(WIRING), stop=T1)
    result = run(wiring, work / "state", say=lambda _: None)
    assert result.status == "completed", result.message
    data = pd.read_csv(result.csv)
    load = os.getloadavg()
    rows = [costs(replayed(wiring, name, data)) for name in wiring.components]
    header = ["FMU", "get (us)", "set (us)", "get + set (us)", "serialize + deserialize + set (us)", "state (bytes)", "fmi2Reset (us)"]
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join([
        f"{HEADING}\n",
        f"Each FMU {T1:g} s into the docking mission, through fmpy's FMU2Slave, best of {REPEATS} x {ROUNDS} calls; "
        f"load average {load[0]:.2f} when measured. A state is the pickle of the slave instance, core included "
        "except the objects a core never changes in place, kept by reference (components/fmi/state.py); a set "
        "unpickles the rest; serializing pickles those objects too.\n",
        "\n".join(lines) + "\n",
    ])


def replace_section(report: str, section: str, heading: str = HEADING) -> str:
    """The report with its section under heading replaced by this one (appended if it has none)."""
    start = report.find(heading)
    if start < 0:
        return report.rstrip("\n") + "\n\n" + section
    end = report.find("\n## ", start + len(heading))
    return report[:start] + section + (report[end + 1:] if end >= 0 else "")


def section_main(description: str, measure: Callable[[Path], str], heading: str = HEADING) -> None:
    """A benchmark script's main: measure its section in a temporary folder and write it into the
    results file (--out) under its heading."""
    parser = argparse.ArgumentParser(description=description.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results.md", help="Markdown report")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="auvcosim_bench_") as tmp:
        section = measure(Path(tmp))
    report = args.out.read_text(encoding="utf-8") if args.out.is_file() else ""
    args.out.write_text(replace_section(report, section, heading), encoding="utf-8")
    print(section)
    print(f"written: {args.out}")


def main() -> None:
    section_main(__doc__, state_section)


if __name__ == "__main__":
    main()
