"""A campaign's per-case fixed cost and its 2-worker speedup: `python benchmarks/campaign.py [--out FILE] [--speedup]`.

On the 18-run docking matrix of the performance issue: examples/campaigns/docking_matrix.toml with
the guidance profile `tuned` alone (the file has 36 runs since its guidance-profile axis; MATRIX);
--campaign for another file (its cases with that profile, or all of them if it has no such setting):

- **Per-case fixed overhead**, in CPU time of this process (time.process_time, so
  that other processes' load does not count): a case's run_case minus its
  model work, the master's initialization (the guidance plans its path there)
  and its stepping loop. What remains is reading and checking the FMUs,
  instantiating or resetting them, the CSV's header and metadata, the metrics
  read back from the CSV and the case record. The first CASES cases run in a
  new process, once on reused instances (orchestrator/core/pool.py) and once on
  fresh ones; the first case, with the imports and first loads, is shown apart.
- **1- and 2-worker wall times** of `run_campaign` (embedded Dask cluster,
  start-up included, no summary plot), and **the cap** from two plain Python
  processes: the time of SIDE cases run serially by one process alone, against
  two such processes side by side, cap = 2 x alone / the slower of the pair.
  Wall times need a quiet machine: they are measured only with --speedup, or
  when the load average is below QUIET; the load average is printed with
  every number.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from state import ROOT, replace_section  # noqa: E402  (benchmarks/state.py, beside this script)

from auv_cosim.orchestrator.core.execution import Execution  # noqa: E402
from auv_cosim.orchestrator.campaign import Campaign, load_campaign, run_campaign  # noqa: E402
from auv_cosim.orchestrator.campaign.case import CaseTask, run_case  # noqa: E402
from auv_cosim.orchestrator.results.observers import CsvObserver  # noqa: E402
from auv_cosim.orchestrator.core.pool import InstancePool  # noqa: E402

CAMPAIGN = ROOT / "examples" / "campaigns" / "docking_matrix.toml"
HEADING = "## (h) Campaign: per-case overhead, 1 and 2 workers"
CASES = 5  # per mode, the first of them apart
SIDE = 6  # cases per process for the cap
QUIET = 1.0  # load average below which wall times are measured without --speedup
MATRIX = {"guidance.profile": "tuned"}  # the cases kept: the matrix the performance issue measured


class ModelClock:
    """CPU seconds of each run's initialization and stepping loop, by wrapping the execution's calls."""

    def __init__(self) -> None:
        self.model = 0.0
        self._loop_start: float | None = None
        initialize, step, finish = Execution.initialize, Execution.step, CsvObserver.finish
        clock = self

        def timed_initialize(execution: Execution) -> None:
            start = time.process_time()
            initialize(execution)
            clock.model += time.process_time() - start

        def first_step(execution: Execution, k: int) -> object:
            clock._loop_start = time.process_time()
            execution.step = step.__get__(execution)  # the later steps run unwrapped
            return step(execution, k)

        def timed_finish(observer: CsvObserver) -> None:  # the first call after the loop
            if clock._loop_start is not None:
                clock.model += time.process_time() - clock._loop_start
                clock._loop_start = None
            finish(observer)

        Execution.initialize, Execution.step, CsvObserver.finish = timed_initialize, first_step, timed_finish


def matrix() -> Campaign:
    """The campaign file's cases that have MATRIX's settings (or do not set them)."""
    campaign = load_campaign(CAMPAIGN)
    kept = tuple(c for c in campaign.cases if all(c.settings.get(k, v) == v for k, v in MATRIX.items()))
    return dataclasses.replace(campaign, cases=kept)


def overheads(work: Path, reuse: bool) -> list[float]:
    """CPU seconds of each case outside its model work, in campaign order, in this process."""
    clock = ModelClock()
    campaign = matrix()
    pool = InstancePool() if reuse else None
    spent = []
    try:
        for case in campaign.cases[:CASES]:
            task = CaseTask(campaign.wiring, case, campaign.metrics, work / ("reused" if reuse else "fresh") / case.id)
            clock.model = 0.0
            start = time.process_time()
            record = run_case(task, pool)
            total = time.process_time() - start
            assert record.ok, record.error
            spent.append(total - clock.model)
    finally:
        if pool is not None:
            pool.close()
    return spent


def sweep_time(work: Path, workers: int) -> float:
    start = time.perf_counter()
    result = run_campaign(matrix(), work / f"workers{workers}", workers=workers, plot=False,
                          say=lambda _: None)
    assert result.ok, result.failed
    return time.perf_counter() - start


def serial_part(out: Path) -> None:
    """The first SIDE cases, serially in this process (the cap's plain Python process)."""
    campaign = matrix()
    run_campaign(dataclasses.replace(campaign, cases=campaign.cases[:SIDE]), out, serial=True, plot=False,
                 say=lambda _: None)


def overheads_apart(work: Path, reuse: bool) -> list[float]:
    """overheads() in a new process, whose first case pays the imports and first loads."""
    mode = "reused" if reuse else "fresh"
    command = [sys.executable, __file__, "--campaign", str(CAMPAIGN), "--overheads", mode, str(work)]
    done = subprocess.run(command, check=True, capture_output=True, text=True)
    return json.loads(done.stdout)


def plain_processes(work: Path, label: str, count: int) -> float:
    """Wall time of `count` processes side by side, each running serial_part."""
    start = time.perf_counter()
    processes = [subprocess.Popen([sys.executable, __file__, "--campaign", str(CAMPAIGN), "--serial-part",
                                   str(work / f"{label}{i}")])
                 for i in range(count)]
    for process in processes:
        if process.wait() != 0:
            raise SystemExit(f"the serial part in {work} failed")
    return time.perf_counter() - start


def load() -> str:
    return f"{os.getloadavg()[0]:.2f}"


@dataclasses.dataclass
class CampaignNumbers:
    """Per-case overheads (s CPU, in campaign order) by mode, and the wall times (s) if measured."""
    overheads: dict[str, list[float]]
    loads: dict[str, str]
    cases: int  # in the sweeps
    walls: dict[str, float] | None = None
    wall_loads: str = ""
    skipped: str = ""

    @property
    def overhead(self) -> float:
        """The target's measure: reused instances, median of the later cases."""
        return statistics.median(self.overheads["reused (fmi2Reset)"][1:])

    @property
    def speedup(self) -> float:
        return self.walls["one"] / self.walls["two"]

    @property
    def cap(self) -> float:
        return 2 * self.walls["alone"] / self.walls["pair"]


def measure_campaign(work: Path, speedup: bool) -> CampaignNumbers:
    overheads, loads = {}, {}
    for reuse in (False, True):
        mode = "reused (fmi2Reset)" if reuse else "fresh each case"
        before = load()
        overheads[mode] = overheads_apart(work, reuse)
        loads[mode] = f"{before} -> {load()}"
    numbers = CampaignNumbers(overheads, loads, len(matrix().cases))
    if not speedup and os.getloadavg()[0] >= QUIET:
        numbers.skipped = (f"Wall times not measured: load average {load()} (>= {QUIET}); rerun with --speedup on a "
                           "quiet machine.\n")
        return numbers
    before = load()
    numbers.walls = {"alone": plain_processes(work, "alone", 1), "pair": plain_processes(work, "pair", 2),
                     "one": sweep_time(work, 1), "two": sweep_time(work, 2)}
    numbers.wall_loads = f"{before} before, {load()} after"
    return numbers


def campaign_section(numbers: CampaignNumbers) -> str:
    shown = CAMPAIGN.relative_to(ROOT) if CAMPAIGN.is_relative_to(ROOT) else CAMPAIGN
    kept = ", ".join(f"{k} = {v}" for k, v in MATRIX.items())
    lines = [f"{HEADING}\n", f"`python benchmarks/campaign.py`, on {shown}, its {numbers.cases} cases with {kept} "
             f"(this machine: {os.cpu_count()} cores). Per-case fixed overhead: CPU time of run_case minus the master's "
             "initialization and stepping loop, in one process, the first case apart.\n",
             "| instances | first case (s CPU) | later cases, median (s CPU) | later cases, max | load average |",
             "|---|---|---|---|---|"]
    for mode, spent in numbers.overheads.items():
        lines.append(f"| {mode} | {spent[0]:.3f} | {statistics.median(spent[1:]):.3f} | {max(spent[1:]):.3f} | "
                     f"{numbers.loads[mode]} |")
    lines.append("")
    if numbers.walls is None:
        return "\n".join(lines + [numbers.skipped])
    walls = numbers.walls
    lines += ["| | wall time (s) |", "|---|---|",
              f"| {SIDE} cases, one plain process alone | {walls['alone']:.2f} |",
              f"| the same, two processes side by side | {walls['pair']:.2f} |",
              f"| sweep of the {numbers.cases} cases, --workers 1 | {walls['one']:.2f} |",
              f"| the same, --workers 2 | {walls['two']:.2f} |", "",
              f"Speedup {numbers.speedup:.2f}x against a cap of {numbers.cap:.2f}x "
              f"({numbers.speedup / numbers.cap:.1%} of it); load average {numbers.wall_loads}.\n"]
    return "\n".join(lines)


def main() -> None:
    global CAMPAIGN
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results.md", help="Markdown report")
    parser.add_argument("--campaign", type=Path, default=CAMPAIGN, help="campaign file (default: the docking matrix)")
    parser.add_argument("--speedup", action="store_true", help="measure the wall times whatever the load")
    parser.add_argument("--serial-part", type=Path, help=argparse.SUPPRESS)
    parser.add_argument("--overheads", nargs=2, metavar=("MODE", "FOLDER"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    CAMPAIGN = args.campaign.resolve()
    if args.serial_part:
        serial_part(args.serial_part)
        return
    if args.overheads:
        print(json.dumps(overheads(Path(args.overheads[1]), args.overheads[0] == "reused")))
        return
    import tempfile

    with tempfile.TemporaryDirectory(prefix="auvcosim_bench_") as tmp:
        section = campaign_section(measure_campaign(Path(tmp), args.speedup))
    report = args.out.read_text(encoding="utf-8") if args.out.is_file() else ""
    args.out.write_text(replace_section(report, section, HEADING), encoding="utf-8")
    print(section)
    print(f"written: {args.out}")


if __name__ == "__main__":
    main()
