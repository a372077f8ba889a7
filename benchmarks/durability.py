"""What a crash costs, and what durability costs: `python benchmarks/durability.py`.

Measures on this machine:

  (2) the cost of the durability on the docking mission (300 s at 0.05 s,
      every output logged, `auv-cosim run examples/docking.toml --no-plots`):
      (a) the whole run supervised (the run in a child process that notes
          every call into a component in a shared page, orchestrator/supervisor.py)
          against AUVCOSIM_SUPERVISE=0 (one process, no notes), best of
          REPEATS runs of each, alternated;
      (b) the CSV observer fed the mission's rows, each handed to the kernel
          by its own os.write (as it writes them), against the same text
          written by one write at the end (the least a CSV can cost), best of
          3 * REPEATS;
      (c) the supervisor's notes alone: an instance whose calls do nothing,
          stepped with its calls noted and not (best of 30 batches), times
          the mission's FMUs and steps (less noisy than (a) on a loaded machine);
      all as a share of the supervised run's wall time;
  (3) the rows an in-process crash loses: two C FMUs, not isolated, in an
      `auv-cosim run` process whose sink segfaults, aborts or exits in the step
      after the last completed point: the completed points minus the CSV's rows.

Section (g) of benchmarks/results.md (benchmarks/isolation.py) holds these
tables; run alone, this script prints them.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from auv_cosim.orchestrator.results.observers import CsvObserver, grid_text  # noqa: E402
from tests.support import FAULTS, build_c_fault, write_wiring  # noqa: E402

REPEATS = 7
DOCKING = ROOT / "examples" / "docking.toml"
CRASHES = (("segfault", 2000), ("abort", 2000), ("exit", 2000), ("segfault", 20000), ("segfault", 100000))


def _cli(args: list[str], supervised: bool = True) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "AUVCOSIM_SUPERVISE": "1" if supervised else "0"}
    return subprocess.run([sys.executable, "-m", "auv_cosim.orchestrator", *args], capture_output=True, text=True,
                          env=env, cwd=ROOT)


def whole_runs(work: Path) -> tuple[float, float]:
    """Best wall time (s) of the docking run supervised and in one process, runs alternated."""
    best = {True: float("inf"), False: float("inf")}
    for i in range(REPEATS):
        for supervised in (True, False):
            start = time.perf_counter()
            done = _cli(["run", str(DOCKING), "--stop", "300", "-o", str(work / f"dock_{supervised}"), "-q",
                         "--no-plots"], supervised)
            best[supervised] = min(best[supervised], time.perf_counter() - start)
            assert done.returncode == 0, done.stderr
    return best[True], best[False]


class _Instance:
    """An instance whose calls do nothing: what is left of a step is the notes' own cost."""

    name = "controller"

    def setup(self, start: float, stop: float) -> None: ...
    def push_inputs(self) -> None: ...
    def do_step(self, t: float, h: float) -> int:
        return 0
    def pull_outputs(self) -> None: ...


def notes_per_step() -> float:
    """The supervisor's notes per FMU per step (us): set inputs, doStep and get outputs, noted and not,
    best of 30 batches of 10,000 steps."""
    import mmap

    from auv_cosim.orchestrator import supervisor

    plain, noted = _Instance(), _Instance()
    supervisor._page = mmap.mmap(-1, 1 << 20)
    try:
        supervisor.trace(noted, "fmi2")
    finally:
        supervisor._page = None
    best = {}
    for inst in (plain, noted):
        best[inst] = float("inf")
        for _ in range(30):
            start = time.perf_counter()
            for k in range(10_000):
                inst.push_inputs()
                inst.do_step(0.05 * k, 0.05)
                inst.pull_outputs()
            best[inst] = min(best[inst], (time.perf_counter() - start) / 10_000)
    return 1e6 * (best[noted] - best[plain])


def observer_costs(csv: Path, work: Path) -> tuple[float, float, int]:
    """The CSV observer's time (s) for the rows of `csv`, and that of one write of the same text at the end."""
    with csv.open() as f:
        columns = f.readline().strip().split(",")[1:]
        data = [[float(v) for v in line.split(",")] for line in f]
    per_row = at_end = float("inf")
    row_format = ",".join(["%s"] + ["%r"] * len(columns)) + "\n"
    for _ in range(3 * REPEATS):
        observer = CsvObserver(work / "observer.csv")
        start = time.perf_counter()
        observer.start(columns)
        for row in data:
            observer.observe(row[0], row[1:])
        observer.finish()
        per_row = min(per_row, time.perf_counter() - start)
        start = time.perf_counter()
        text = ",".join(["time", *columns]) + "\n" + "".join(row_format % (grid_text(r[0]), *r[1:]) for r in data)
        fd = os.open(work / "once.csv", os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666)
        os.write(fd, text.encode())
        os.close(fd)
        at_end = min(at_end, time.perf_counter() - start)
    assert (work / "observer.csv").read_bytes() == (work / "once.csv").read_bytes()
    return per_row, at_end, len(data)


def crash_rows(work: Path, fmu: Path) -> list[tuple[str, int, int, int, int, str]]:
    """(fault, completed points, rows in the CSV, rows lost, exit status, the line on stderr)."""
    rows = []
    for fault, steps in CRASHES:
        wiring = write_wiring(work / f"crash_{fault}_{steps}.toml", f"""
            connections = ["source.y -> sink.u"]
            [experiment]
            stop = {2 * steps * 0.1}
            step = 0.1
            [components.source]
            fmu = "{fmu}"
            [components.sink]
            fmu = "{fmu}"
            parameters = {{ fault = {FAULTS[fault]}, at = {steps * 0.1} }}
            """)
        out = work / f"crash_{fault}_{steps}"
        done = _cli(["run", str(wiring), "-o", str(out), "-q", "--no-plots"])
        lines = (out / "results.csv").read_text().splitlines()
        assert all(line.count(",") == 2 for line in lines)
        kept, completed = len(lines) - 1, steps + 1  # t = 0 ... steps*h; the step from there crashes
        rows.append((fault, completed, kept, completed - kept, done.returncode,
                     done.stderr.strip().replace(str(work), "WORK")))
    return rows


def tables(work: Path) -> list[str]:
    supervised, alone = whole_runs(work)
    notes = notes_per_step()
    per_row, at_end, n = observer_costs(work / "dock_True" / "results.csv", work)
    crash = crash_rows(work, build_c_fault(work))
    lines = [f"(2) Durability's cost on the docking mission (300 s, {n} rows; load average "
             f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} cores):", "",
             "| what | time (s) | cost, % of the supervised run |", "|---|---|---|",
             f"| whole run, supervised (best of {REPEATS}) | {supervised:.3f} | |",
             f"| whole run, one process (AUVCOSIM_SUPERVISE=0) | {alone:.3f} | {100 * (supervised - alone) / supervised:+.2f} % |",
             f"| the supervisor's notes: {notes:.2f} us per FMU per step x 3 FMUs x {n - 1} steps | "
             f"{3 * (n - 1) * notes * 1e-6:.4f} | {100 * 3 * (n - 1) * notes * 1e-6 / supervised:+.2f} % |",
             f"| CSV observer, one os.write per row (best of {3 * REPEATS}) | {per_row:.4f} | |",
             f"| the same text, one write at the end | {at_end:.4f} | {100 * (per_row - at_end) / supervised:+.2f} % |",
             "", "(3) In-process crash (two C FMUs, not isolated, the sink fails in the step after the last completed "
             "point):", "",
             "| fault | completed points | rows in the CSV | rows lost | exit status | stderr |", "|---|---|---|---|---|---|"]
    lines += [f"| {fault} | {completed} | {kept} | {lost} | {status} | `{said}` |"
              for fault, completed, kept, lost, status, said in crash]
    return lines


def main() -> None:
    with tempfile.TemporaryDirectory(prefix="auvcosim_bench_") as tmp:
        print("\n".join(tables(Path(tmp))))


if __name__ == "__main__":
    main()
