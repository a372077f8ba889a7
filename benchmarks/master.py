"""The master's own cost, in CPU time: `python benchmarks/master.py [--repeats N]`.

Sections (b) and (c) of benchmarks/run.py alone, timed by time.process_time,
which the other jobs of a shared machine disturb less than wall time, for a
quick before/after: each FMU stepped alone through fmpy (the orchestrator's
Instance, the mission's inputs replayed); the three stepped in turn in one such
loop with no master (the floor of a lockstep master); the docking mission's
stepping loop through the orchestrator with every output logged, the CSV's last
write included. Prints us/step, best of N, the ratio (c)/sum(b) that the
performance issue bounds by 1.15, and the load average.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import pandas as pd

from common import STEPS, STOP, WIRING, LoopClock, load_average
from run import fmus_stepped, stepped_alone  # benchmarks/run.py, beside this script

from auv_cosim.orchestrator import load_wiring, run, with_overrides


def mission_loop(out: Path, repeats: int) -> tuple[Path, float]:
    """The mission's CSV and its stepping loop's CPU seconds, best of `repeats`."""
    wiring = with_overrides(load_wiring(WIRING), stop=STOP)
    seconds, csv = [], None
    for i in range(repeats):
        clock = LoopClock()
        result = run(wiring, out / f"mission{i}", say=lambda _: None, observers=[clock])
        assert result.status == "completed", result.message
        seconds.append(clock.seconds)
        csv = result.csv
    return csv, min(seconds)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=5, help="best of N (default 5)")
    args = parser.parse_args()
    before = load_average()
    with tempfile.TemporaryDirectory(prefix="auvcosim_master_") as tmp:
        csv, loop = mission_loop(Path(tmp), args.repeats)
        data = pd.read_csv(csv)
    fmus = stepped_alone(load_wiring(WIRING))
    alone = {name: fmus_stepped([how], data, time.process_time, args.repeats) for name, how in fmus.items()}
    in_turn = fmus_stepped(list(fmus.values()), data, time.process_time, args.repeats)
    us = 1e6 / STEPS
    for name, seconds in alone.items():
        print(f"(b) {name:24s} {seconds * us:7.1f} us/step")
    total = sum(alone.values())
    print(f"(b) sum                      {total * us:7.1f} us/step")
    print(f"    the three in turn        {in_turn * us:7.1f} us/step, no master: {in_turn / total:.3f} x sum(b)")
    print(f"(c) stepping loop            {loop * us:7.1f} us/step: {(loop - total) * us:.1f} over sum(b), "
          f"{(loop - in_turn) * us:.1f} over the three in turn")
    print(f"(c)/sum(b) = {loop / total:.3f} (target <= 1.15); CPU time, best of {args.repeats}; "
          f"load average {before} -> {load_average()}")


if __name__ == "__main__":
    main()
