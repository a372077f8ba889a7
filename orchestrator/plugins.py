"""Extension point: what an application adds to the generic master.

The master knows no application. An application (the AUV toolkit in
components/app/ is one) registers its additions as entry points of its
distribution, in three groups:

* ``auv_cosim.commands``: a CLI command, a function ``register(subparsers, common)``;
* ``auv_cosim.figures``: a figure set named by ``output.figures``, a function
  ``draw(csv, system, out_dir) -> list[Path]`` called after a run;
* ``auv_cosim.metrics``: a campaign metric named by a ``[metrics]`` key, an
  object with the `MetricKind` methods;
* ``auv_cosim.fmu_hints``: a function ``hint(path) -> str`` that says how to
  make an FMU the wiring names and that cannot be read (e.g. the command that
  builds it), or "" if the FMU is none of the application's.

Entry points are loaded by name and only when asked for, so a run that uses no
application feature imports no application code (docs/plugins.md).
"""

from __future__ import annotations

from functools import cache
from importlib.metadata import EntryPoint, entry_points
from typing import Any, Protocol

GROUPS = ("commands", "figures", "metrics", "fmu_hints")


class MetricKind(Protocol):
    """A campaign metric of an application: ``[metrics] NAME = VALUE`` in a campaign file."""

    def parse(self, fail: Any, value: Any, system: Any) -> Any:
        """The metric's settings from the campaign's VALUE (raise ``fail(message)`` if invalid)."""

    def columns(self, settings: Any) -> list[str]:
        """The summary columns it writes, e.g. ``docking.lateral``."""

    def main_columns(self, settings: Any) -> list[str]:
        """The columns worth a panel each in summary.png."""

    def units(self, settings: Any) -> dict[str, str]:
        """The unit of each column."""

    def signals(self, settings: Any, system: Any) -> list[str]:
        """The results columns it reads."""

    def measure(self, settings: Any, data: Any, system: Any) -> dict[str, float]:
        """Its columns' values for one run's results."""


@cache
def _registered(group: str) -> dict[str, EntryPoint]:
    return {ep.name: ep for ep in entry_points(group=f"auv_cosim.{group}")}


def names(group: str) -> tuple[str, ...]:
    """The names registered in a group, without importing anything."""
    return tuple(sorted(_registered(group)))


def load(group: str, name: str) -> Any:
    """The object registered under a name; KeyError if there is none."""
    return _registered(group)[name].load()


def fmu_hint(path: Any) -> str:
    """What the applications say about an unreadable FMU at path: the first hint given, or ""."""
    for name in names("fmu_hints"):
        hint = load("fmu_hints", name)(path)
        if hint:
            return hint
    return ""
