"""Manipulators: scenario events that change inputs during a run.

An event sets unconnected inputs (or tunable parameters) at a given time,
e.g. a heading command stepping to 60 deg at t = 10 s. Events act at the
first communication point at or after their time, in time order and, at one
time, in the wiring's order: of several events on one input, the FMU gets
each value at its time, and the last one due at a point is the one it keeps.
An input is set through its buffer slot (core/system.py `Ports`), which is
what the instance is given and what the CSV logs; a tunable parameter is set
in the instance at once.
"""

from __future__ import annotations

from ..slaves.protocol import Slave
from .system import ScheduledEvent


class ScheduledEvents:
    def __init__(self, events: list[ScheduledEvent], slaves: dict[str, Slave], tolerance: float) -> None:
        self._pending = sorted(events, key=lambda e: e.time)
        self._slaves = slaves
        self._tolerance = tolerance  # a fraction of the step, so t0 + k*h round-off cannot skip an event

    def apply_due(self, t: float) -> set[str]:
        """Apply every event due at time t; returns the names of the components touched."""
        touched: set[str] = set()
        due = 0
        while due < len(self._pending) and self._pending[due].time <= t + self._tolerance:
            event = self._pending[due]
            due += 1
            slave, variable = self._slaves[event.component], event.variable
            buf = slave.inputs.get(variable.type)
            if variable.causality == "input" and buf is not None and variable.name in buf.slots:
                buf.values[buf.slots[variable.name]] = event.value
            else:
                slave.set_start(variable, event.value)
            touched.add(event.component)
        del self._pending[:due]
        return touched
