"""What an execution checks or does at each communication point, as observers (execution.py).

Each `PointObserver` is called with the time of a completed point, after
its row is logged, in this order: the NaN check, the fail condition, the
real-time pacing, the stop condition. It returns the message of a stop, or
None to go on, and raises SimulationError to fail the run.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Protocol

from ..errors import SimulationError
from ..slaves.buffers import fast_view
from ..slaves.protocol import Slave
from ..wiring import Experiment, NanPolicy
from .realtime import Lateness, Pacer
from .system import System


class PointObserver(Protocol):
    def at(self, t: float) -> str | None:
        """Check or act at the completed point t: a stop's message, or None; raises to fail."""


def _flag(output: tuple[str, object] | None, slaves: dict[str, Slave]) -> Callable[[], bool] | None:
    """Reads a Boolean output from the exchanged values."""
    if output is None:
        return None
    component, variable = output
    buf = slaves[component].outputs["Boolean"]
    values, i = buf.values, buf.slots[variable.name]
    return lambda: bool(values[i])


class StopCondition:
    """experiment.stop_when: the run stops, completed, when the Boolean output becomes true."""

    def __init__(self, name: str, flag: Callable[[], bool]) -> None:
        self.name, self.triggered = name, flag

    @classmethod
    def of(cls, system: System, slaves: dict[str, Slave]) -> StopCondition | None:
        flag = _flag(system.stop_when, slaves)
        return None if flag is None else cls(system.wiring.experiment.stop_when, flag)

    def at(self, t: float) -> str | None:
        return f"{self.name} became true at t={t:g} s" if self.triggered() else None


class FailCondition:
    """experiment.fail_when: the run fails when the Boolean output becomes true. The error names
    it and quotes the component's last warning or error, which says why (e.g. the guidance's
    reason for having no path)."""

    def __init__(self, name: str, slave: Slave, flag: Callable[[], bool]) -> None:
        self.name, self.slave, self.triggered = name, slave, flag

    @classmethod
    def of(cls, system: System, slaves: dict[str, Slave]) -> FailCondition | None:
        flag = _flag(system.fail_when, slaves)
        if flag is None:
            return None
        return cls(system.wiring.experiment.fail_when, slaves[system.fail_when[0]], flag)

    def at(self, t: float) -> str | None:
        if not self.triggered():
            return None
        said = [text for status, text in self.slave.messages if status >= 1]
        why = f" -- {self.slave.name} says: {' '.join(said[-1].split())}" if said else ""
        raise SimulationError(f"{self.name} became true at t={t:g} s{why}", self.slave.name, t)


class NanCheck:
    """experiment.nan: a NaN or Inf among the exchanged Real outputs fails the run ("error"), or
    is reported once per variable ("warn")."""

    def __init__(self, slaves: dict[str, Slave], fail: bool, say: Callable[[str], None]) -> None:
        self.outputs = [(inst.name, inst.outputs["Real"].names, fast_view(inst.outputs["Real"].values))
                        for inst in slaves.values() if "Real" in inst.outputs]
        self.fail, self.say = fail, say
        self.reported: set[str] = set()

    @classmethod
    def of(cls, system: System, slaves: dict[str, Slave], say: Callable[[str], None]) -> NanCheck | None:
        policy = system.wiring.experiment.nan
        return None if policy is NanPolicy.IGNORE else cls(slaves, policy is NanPolicy.ERROR, say)

    def first_non_finite(self) -> str | None:
        """Name of the first NaN/Inf among the exchanged Real outputs, if any."""
        for component, names, values in self.outputs:
            if not math.isfinite(sum(values)):
                for name, value in zip(names, values):
                    if not math.isfinite(value):
                        return f"{component}.{name}"
        return None

    def at(self, t: float) -> str | None:
        bad = self.first_non_finite()
        if bad is None or bad in self.reported:
            return None
        if self.fail:
            raise SimulationError(f"{bad} is not finite at t={t:g} s (set experiment.nan = \"warn\" to go on)",
                                  bad.split(".")[0], t)
        self.reported.add(bad)
        self.say(f"warning: {bad} is not finite at t={t:g} s")
        return None


class Pacing:
    """experiment.real_time: each point waits for its deadline on the wall clock (realtime.py)."""

    def __init__(self, pacer: Pacer) -> None:
        self.pacer = pacer

    @classmethod
    def of(cls, experiment: Experiment) -> Pacing | None:
        return None if experiment.real_time is None else cls(Pacer(experiment.start, experiment.real_time))

    def start(self) -> None:
        self.pacer.start()

    def at(self, t: float) -> str | None:
        self.pacer.wait(t)
        return None

    def lateness(self) -> Lateness:
        return self.pacer.lateness()
