"""The docking mission's figure set and campaign metric, found by the roles' outputs.

A wiring's plant and guidance may have any component names: the plant is the
component with the outputs `PLANT_OUTPUTS`, the guidance the one with
`GUIDANCE_OUTPUTS`. The docking geometry comes from the guidance parameters
of the run, so a case may move the dock too.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

from auv_cosim.orchestrator.errors import UserError
from auv_cosim.orchestrator.core.system import System, find_component, parameter_values

from ..mission.arrival import UPSTREAM_PLANES, Arrival

PLANT_OUTPUTS = ("x", "y", "z", "psi", "theta", "u")
GUIDANCE_OUTPUTS = ("psi_d", "theta_d", "u_d", "cross_track_error")
# what the RMS track error reads, in rms_track_error's order; a guidance without them all gets NaN
TRACK_OUTPUTS = ("phase", "cross_track_error", "vertical_track_error")
ARRIVAL_FIELDS = tuple(f.name for f in dataclasses.fields(Arrival))  # time, dx, ..., speed
UPSTREAM_FIELDS = ("lateral", "vertical", "dpsi", "dtheta")
_UNITS = {"time": "s", "dpsi": "rad", "dtheta": "rad", "speed": "m/s"}


def roles(system: System) -> tuple[str, str] | None:
    """The names of the plant and the guidance components, found by their outputs."""
    plant, guidance = find_component(system, PLANT_OUTPUTS), find_component(system, GUIDANCE_OUTPUTS)
    return (plant, guidance) if plant and guidance else None


def _requirement() -> str:
    return (f"a plant component with outputs {', '.join(PLANT_OUTPUTS)} and a guidance component with outputs "
            f"{', '.join(GUIDANCE_OUTPUTS)}")


def _guidance_parameters(system: System, guidance: str) -> Any:
    from ..slaves.guidance import guidance_parameters

    return guidance_parameters(parameter_values(system, guidance))


def draw_figures(csv: Path, system: System, out_dir: Path) -> list[Path]:
    """`output.figures = "docking"`: the figures of thesis section 5.7 for a finished run."""
    import pandas as pd

    from ..mission.figures import DOCKING_COLUMNS, draw_docking

    found = roles(system)
    if found is None:
        raise UserError(f"{system.wiring.source}: output.figures = \"docking\" needs {_requirement()}")
    plant, guidance = found
    data = pd.read_csv(csv)
    names = {"plant": plant, "guidance": guidance}
    missing = [f"{names[role]}.{v}" for role, variables in DOCKING_COLUMNS.items() for v in variables
               if f"{names[role]}.{v}" not in data.columns]
    if missing:
        raise UserError(f"{system.wiring.source}: output.figures = \"docking\" needs {', '.join(missing)} in the "
                        "results; add them to output.log")
    return draw_docking(data, _guidance_parameters(system, guidance), out_dir, plant, guidance)


def upstream_column(before: float, name: str) -> str:
    """The summary column of an error at the plane ``before`` m short of the dock, e.g. docking.at100.lateral."""
    return f"docking.at{before:g}.{name}"


class DockingMetric:
    """`[metrics] docking = true`: the errors where the vehicle crosses the docking plane, how far past
    the dock the run stopped, the errors at the upstream planes and the RMS track error over docking
    preparation (components/mission/arrival.py); NaN where the vehicle never got there.

    Its settings name the upstream planes, so that a sweep's stored cases measured with others are
    measured again."""

    def parse(self, fail: Any, value: Any, system: System) -> dict[str, list[float]] | bool:
        if not isinstance(value, bool):
            raise fail(f"expected true or false, got {value!r}")
        if value and roles(system) is None:
            raise fail(f"needs {_requirement()}")
        return {"upstream": list(UPSTREAM_PLANES)} if value else False

    def columns(self, settings: Any) -> list[str]:
        if not settings:
            return []
        return ([f"docking.{name}" for name in ARRIVAL_FIELDS] + ["docking.along", "docking.rms_track"]
                + [upstream_column(d, name) for d in _planes(settings) for name in UPSTREAM_FIELDS])

    def main_columns(self, settings: Any) -> list[str]:
        """The miss as lateral, along-track and vertical, not again in NED, and the track error."""
        return [f"docking.{name}" for name in ("lateral", "along", "vertical", "dpsi", "dtheta", "rms_track")
                ] if settings else []

    def units(self, settings: Any) -> dict[str, str]:
        return {c: _UNITS.get(c.rsplit(".", 1)[1], "m") for c in self.columns(settings)}

    def signals(self, settings: Any, system: System) -> list[str]:
        if not settings:
            return []
        plant, guidance = roles(system)
        return [f"{plant}.{v}" for v in PLANT_OUTPUTS] + [f"{guidance}.{v}" for v in _track_outputs(system, guidance)]

    def measure(self, settings: Any, data: Any, system: System) -> dict[str, float]:
        if not settings:
            return {}
        from ..guidance.mission import Phase
        from ..mission.arrival import along_axis, rms_track_error
        from ..mission.figures import arrival_of, docking_target

        plant, guidance = roles(system)
        start = tuple(float(data[f"{plant}.{v}"].iloc[0]) for v in "xyz")
        target = docking_target(_guidance_parameters(system, guidance), start)
        dock, axis = tuple(target.dock), tuple(target.axis)
        arrival = arrival_of(data, target, plant)
        metrics = {f"docking.{name}": float(getattr(arrival, name)) if arrival else math.nan
                   for name in ARRIVAL_FIELDS}
        last = data.iloc[-1]
        metrics["docking.along"] = along_axis(*(float(last[f"{plant}.{v}"]) for v in "xyz"), dock, axis)
        track = _track_outputs(system, guidance)
        metrics["docking.rms_track"] = rms_track_error(
            *(data[f"{guidance}.{v}"].to_numpy() for v in track), stage=Phase.DOCKING_PREPARATION) \
            if track else math.nan
        for before in _planes(settings):
            upstream = arrival_of(data, target, plant, before)
            metrics.update({upstream_column(before, name): float(getattr(upstream, name)) if upstream else math.nan
                            for name in UPSTREAM_FIELDS})
        return metrics


def _planes(settings: Any) -> list[float]:
    return settings["upstream"] if isinstance(settings, dict) else list(UPSTREAM_PLANES)


def _track_outputs(system: System, guidance: str) -> tuple[str, ...]:
    """TRACK_OUTPUTS if the guidance has them all, else ()."""
    outputs = set(system.infos[guidance].names("output"))
    return TRACK_OUTPUTS if set(TRACK_OUTPUTS) <= outputs else ()


DOCKING_METRIC = DockingMetric()
