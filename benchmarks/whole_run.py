"""The whole `auv-cosim run examples/docking.toml` process, as a user starts it:
`python benchmarks/whole_run.py [--repeats 3] [--no-plots-only] [--against CHECKOUT]`.

Each repeat runs the command in a fresh process, with `--no-plots` and with the
README's seven figures, back to back, and reads its wall time and its CPU time
(user + sys of the process and its children, from the kernel's accounting).
It prints the best of the repeats for each (the least disturbed by the rest of
a shared machine), the real-time factor over the simulated time the run
reports, and the load average before and after. The targets of the
performance issue: >= 300x without figures, >= 200x with them.

``--against CHECKOUT`` times another checkout too (its own `.venv` with the
FMUs built, e.g. `git archive REV | tar -x -C DIR`, then the README's set-up
there), each of its runs right after the same run of this one.
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CLI = Path(sys.executable).with_name("auv-cosim")
TARGETS = {"--no-plots": 300.0, "figures": 200.0}


def one_run(checkout: Path, out: Path, no_plots: bool) -> tuple[float, float, float]:
    """Wall s, CPU s (user + sys) and simulated s of one whole run of a checkout's docking mission."""
    cli = checkout / ".venv" / "bin" / "auv-cosim" if checkout != ROOT else CLI
    wiring = checkout / "examples" / "docking.toml"
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run([str(cli), "run", str(wiring), "-o", str(out), *(["--no-plots"] if no_plots else [])],
                          capture_output=True, text=True, check=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    simulated = float(re.search(r"steps to t=([0-9.e+-]+) s", done.stdout).group(1))
    return wall, cpu, simulated


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-plots-only", action="store_true", help="skip the runs with figures")
    parser.add_argument("--against", type=Path, metavar="CHECKOUT", help="also time this checkout, run for run")
    args = parser.parse_args()
    kinds = ("--no-plots",) if args.no_plots_only else ("--no-plots", "figures")
    checkouts = [ROOT] + ([args.against.resolve()] if args.against else [])
    load_before = os.getloadavg()
    results: dict[tuple[Path, str], list[tuple[float, float, float]]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeats):
            for kind in kinds:
                for checkout in checkouts:
                    results.setdefault((checkout, kind), []).append(one_run(checkout, Path(tmp) / "out",
                                                                            kind == "--no-plots"))
    load_after = os.getloadavg()
    print(f"load average before {load_before[0]:.2f}, after {load_after[0]:.2f} (1 min); "
          f"best of {args.repeats}, {os.cpu_count()} cores")
    print("| checkout | run | wall (s) | CPU (s) | simulated (s) | real-time factor | target |")
    print("|---|---|---|---|---|---|---|")
    for (checkout, kind), runs in results.items():
        wall = min(r[0] for r in runs)
        cpu = min(r[1] for r in runs)
        simulated = runs[0][2]
        print(f"| {checkout.name} | {kind} | {wall:.2f} | {cpu:.2f} | {simulated:.2f} | {simulated / wall:.0f}x "
              f"| >= {TARGETS[kind]:.0f}x |")


if __name__ == "__main__":
    main()
