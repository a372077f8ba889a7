"""Manipulators: scenario events that change inputs during a run.

An event sets unconnected inputs (or tunable parameters) at a given time,
e.g. a heading command stepping to 60 deg at t = 10 s. Events act at the
first communication point at or after their time.
"""

from __future__ import annotations

from typing import Any

from ..slaves.fmi2 import Instance
from ..slaves.description import Variable


class ScheduledEvents:
    def __init__(self, events: list[tuple[float, str, Variable, Any, str]], instances: dict[str, Instance],
                 tolerance: float) -> None:
        self._pending = sorted(events, key=lambda e: e[0])
        self._instances = instances
        self._tolerance = tolerance  # a fraction of the step, so t0 + k*h round-off cannot skip an event

    def apply_due(self, t: float) -> set[str]:
        """Apply every event due at time t; returns the names of the components touched."""
        touched: set[str] = set()
        while self._pending and self._pending[0][0] <= t + self._tolerance:
            _, component, variable, value, _ = self._pending.pop(0)
            inst = self._instances[component]
            buf = inst.inputs.get(variable.type)
            if variable.causality == "input" and buf is not None and variable.name in buf.names:
                buf.values[buf.names.index(variable.name)] = value
            else:
                inst.set_start(variable, value)
            touched.add(component)
        return touched
