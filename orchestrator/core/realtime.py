"""Real-time pacing: a run that keeps step with the wall clock, for hardware and people in the loop.

With ``experiment.real_time = FACTOR`` (or ``run --real-time [FACTOR]``) the
master lets the communication point t_k happen no earlier than
``wall_0 + (t_k - t0) / FACTOR``: FACTOR 1 is real time, 2 twice as fast.
After each step it sleeps until that deadline, or notes how late it is: a
step whose computation ended after its deadline missed it. The summary gives
the lateness over the steps (mean, 99th percentile, worst) and the misses,
as libcosim's real-time mode reports its own (cosim-cli ``--real-time``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass


@dataclass(frozen=True)
class Lateness:
    """How late the steps ended against their deadlines, in s (0 for a step on time)."""

    factor: float
    steps: int
    mean: float
    p99: float
    worst: float
    missed: int

    def __str__(self) -> str:
        return (f"real time x{self.factor:g}: {self.missed} of {self.steps} steps missed their deadline; "
                f"lateness mean {self.mean * 1e3:.2f} ms, 99th percentile {self.p99 * 1e3:.2f} ms, "
                f"worst {self.worst * 1e3:.2f} ms")


class Pacer:
    def __init__(self, t0: float, factor: float) -> None:
        self.t0, self.factor = t0, factor
        self.late: list[float] = []
        self.wall0 = 0.0

    def start(self) -> None:
        self.wall0 = time.perf_counter()

    def wait(self, t: float) -> None:
        """Called when the point t has been computed: sleep until its deadline, or record the miss."""
        delay = self.wall0 + (t - self.t0) / self.factor - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        self.late.append(max(0.0, -delay))

    def lateness(self) -> Lateness:
        late = sorted(self.late)
        if not late:
            return Lateness(self.factor, 0, 0.0, 0.0, 0.0, 0)
        p99 = late[min(len(late) - 1, math.ceil(0.99 * len(late)) - 1)]
        return Lateness(self.factor, len(late), sum(late) / len(late), p99, late[-1], sum(x > 0 for x in late))
