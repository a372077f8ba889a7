"""The master's own cost, in CPU time: `python benchmarks/master.py [--repeats N]`.

Sections (b) and (c) of benchmarks/run.py timed by time.process_time, which the
other jobs of a shared machine disturb less than wall time: each FMU stepped
alone through fmpy (the orchestrator's Instance, the mission's inputs replayed),
then the docking mission's stepping loop through the orchestrator with every
output logged, the CSV's last write included. Prints us/step, best of N, the
ratio (c)/sum(b) that the performance issue bounds by 1.15, and the load average.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import pandas as pd

import run as bench  # benchmarks/run.py, beside this script
from common import LoopClock
from auv_cosim.orchestrator import load_wiring, run, with_overrides


def mission_loop(out: Path, repeats: int) -> tuple[pd.DataFrame, float]:
    """The mission's results and its stepping loop's CPU seconds, best of `repeats`."""
    wiring = with_overrides(load_wiring(bench.WIRING), stop=bench.STOP)
    seconds, csv = [], None
    for i in range(repeats):
        clock = LoopClock()
        result = run(wiring, out / f"mission{i}", say=lambda _: None, observers=[clock])
        assert result.status == "completed", result.message
        seconds.append(clock.seconds)
        csv = result.csv
    return pd.read_csv(csv), min(seconds)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=5, help="best of N (default 5)")
    args = parser.parse_args()
    load = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="auvcosim_master_") as tmp:
        data, loop = mission_loop(Path(tmp), args.repeats)
    alone = {name: bench.fmu_stepped(*how, data, clock=time.process_time, repeats=args.repeats)
             for name, how in bench.stepped_alone(load_wiring(bench.WIRING)).items()}
    us = 1e6 / bench.STEPS
    for name, seconds in alone.items():
        print(f"(b) {name:18s} {seconds * us:7.1f} us/step")
    total = sum(alone.values())
    print(f"(b) sum                {total * us:7.1f} us/step")
    print(f"(c) stepping loop      {loop * us:7.1f} us/step; master's own {(loop - total) * us:.1f} us/step")
    print(f"(c)/sum(b) = {loop / total:.3f} (target <= 1.15); CPU time, best of {args.repeats}; "
          f"load average {load:.2f} -> {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
