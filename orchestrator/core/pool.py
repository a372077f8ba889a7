"""FMU instances kept from one run for the next in the same process (a campaign worker's cases).

A run given a pool (``execution.run(..., pool=pool)``) takes each component's
instance from it instead of instantiating the FMU again, and gives its
instances back at its end instead of freeing them. A taken instance is reset
first (fmi2Reset: the FMU as right after instantiation, FMI 2.0 section
2.1.6), and the run then sets its start values and initializes it as it
would a new one. What a pool saves per case and FMU: loading and checking
the shared library, fmi2Instantiate (for a pythonfmu FMU, importing and
building its slave) and the digest of the FMU file for its extraction.

An instance is given back only if the run ended without it failing: the
component named by the run's error, an instance that returned fatal, and
every instance of an interrupted run or of a run that raised a bug are
freed (or, after fatal, left alone) as without a pool. An instance whose
fmi2Terminate or fmi2Reset fails is freed and the next run instantiates the
FMU anew from the same extraction. Only FMI 2.0 FMUs in the master's process
are pooled: an isolated component's worker process ends with the run
(orchestrator/slaves/isolation.py), and FMI 3.0 FMUs and Python components are made
anew each run.

Instances are matched by component name (the FMU's instance name), the FMU
file (its path, size and modification time: a rebuilt FMU is loaded anew)
and the variables the run exchanges with it (they fix its buffers).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from ..errors import SimulationError
from ..slaves.fmi2 import Instance
from ..slaves.description import Variable

Key = tuple


class InstancePool:
    """Idle instances by key; those lent to a running run, by identity."""

    def __init__(self) -> None:
        self._idle: dict[Key, Instance] = {}
        self._lent: dict[int, Key] = {}
        self.reused = 0  # instances taken reset rather than instantiated
        self.created = 0

    @staticmethod
    def key(name: str, fmu: Path, inputs: list[Variable], outputs: list[Variable]) -> Key:
        stat = fmu.stat()
        return (name, str(fmu.resolve()), stat.st_size, stat.st_mtime_ns,
                tuple(v.name for v in inputs), tuple(v.name for v in outputs))

    def instance(self, key: Key, on_log: Callable[[str, str, int, str], None],
                 make: Callable[[], Instance]) -> Instance:
        """The idle instance of this key, reset, or else a new one from make()."""
        inst = self._idle.pop(key, None)
        if inst is not None:
            try:
                inst.reset(on_log)
                self.reused += 1
            except SimulationError:
                inst.close()
                inst = None
        if inst is None:
            inst = make()
            self.created += 1
        self._lent[id(inst)] = key
        return inst

    def give(self, inst: object) -> None:
        """Keep a lent instance, terminated, for the next run; free anything else."""
        key = self._lent.pop(id(inst), None)
        if key is None or not isinstance(inst, Instance) or inst.failed_fatally:
            inst.close()
            return
        try:
            inst.terminate()
        except SimulationError:
            inst.close()
            return
        replaced = self._idle.pop(key, None)
        if replaced is not None:
            replaced.close()
        self._idle[key] = inst

    def close(self) -> None:
        """Free every idle instance (at the end of a sweep, or of the worker process)."""
        idle, self._idle = list(self._idle.values()), {}
        for inst in idle:
            inst.close()
