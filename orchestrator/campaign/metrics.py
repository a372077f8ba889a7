"""The [metrics] of a campaign: what each case's run is reduced to for the summary.

Column names say the kind and the signal: ``rms.controller.delta_r``,
``final.guidance.done``, ``settling.plant.psi``. Values are in the FMUs'
units, so they compare with the results CSVs. An application may add kinds of
its own, registered as `auv_cosim.metrics` entry points (orchestrator/plugins.py):
the AUV toolkit's ``docking = true`` gives ``docking.lateral`` and the like.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import plugins
from ..errors import did_you_mean
from ..core.system import System
from ..wiring import TableReader

GENERIC = ("rms", "final", "settling")


@dataclass(frozen=True)
class Settling:
    signal: str
    target: float
    band: float


@dataclass(frozen=True)
class MetricSpec:
    rms: tuple[str, ...] = ()
    final: tuple[str, ...] = ()
    settling: tuple[Settling, ...] = ()
    extra: dict[str, Any] = field(default_factory=dict)  # an application's kind -> its parsed settings

    def _kinds(self) -> list[tuple[Any, Any]]:
        return [(plugins.load("metrics", name), settings) for name, settings in self.extra.items()]

    def columns(self) -> list[str]:
        return [c for kind, s in self._kinds() for c in kind.columns(s)] + self._generic_columns()

    def _generic_columns(self) -> list[str]:
        return [f"rms.{s}" for s in self.rms] + [f"final.{s}" for s in self.final] \
            + [f"settling.{s.signal}" for s in self.settling]

    def main_columns(self) -> list[str]:
        """The columns worth a panel each in summary.png."""
        return [c for kind, s in self._kinds() for c in kind.main_columns(s)] + self._generic_columns()

    def units(self, system: System) -> dict[str, str]:
        """Each column's unit: the signal's own for rms and final, s for settling times."""
        logged = {f"{c}.{v.name}": v.unit or "" for c, v in system.logged}
        units = {c: u for kind, s in self._kinds() for c, u in kind.units(s).items()}
        units.update({f"rms.{s}": logged[s] for s in self.rms})
        units.update({f"final.{s}": logged[s] for s in self.final})
        units.update({f"settling.{s.signal}": "s" for s in self.settling})
        return units

    def as_dict(self) -> dict[str, Any]:
        """As stored in a case's record (JSON), to tell whether a rerun asks for the same metrics."""
        return json.loads(json.dumps(dataclasses.asdict(self)))


def parse_metrics(r: TableReader, table: dict[str, Any], system: System) -> MetricSpec:
    r.keys("metrics", table, {*GENERIC, *plugins.names("metrics")})
    extra = {}
    for name in (n for n in table if n not in GENERIC):
        def fail(message: str, key: str = f"metrics.{name}") -> Exception:
            return r.fail(key, message)

        extra[name] = plugins.load("metrics", name).parse(fail, table[name], system)
    logged = [f"{c}.{v.name}" for c, v in system.logged]

    def signal(key: str, name: str) -> str:
        if name not in logged:
            raise r.fail(key, f"{name!r} is not among the signals the wiring logs (its output.log)",
                         did_you_mean(name, logged))
        return name

    rms = tuple(signal(f"metrics.rms[{i}]", s) for i, s in enumerate(r.strings("metrics.rms", table.get("rms", []))))
    final = tuple(signal(f"metrics.final[{i}]", s)
                  for i, s in enumerate(r.strings("metrics.final", table.get("final", []))))
    settling = []
    items = table.get("settling", [])
    if not isinstance(items, list):
        raise r.fail("metrics.settling", "expected a list of { signal, target, band } tables")
    for i, item in enumerate(items):
        key = f"metrics.settling[{i}]"
        item = r.table(key, item)
        r.keys(key, item, {"signal", "target", "band"})
        for required in ("signal", "target", "band"):
            if required not in item:
                raise r.fail(f"{key}.{required}", "missing", 'e.g. { signal = "plant.psi", target = 1.0472, band = 0.0087 }')
        band = r.number(f"{key}.band", item["band"])
        if band <= 0:
            raise r.fail(f"{key}.band", f"must be > 0, got {band:g}")
        settling.append(Settling(signal(f"{key}.signal", r.string(f"{key}.signal", item["signal"])),
                                 r.number(f"{key}.target", item["target"]), band))
    spec = MetricSpec(rms, final, tuple(settling), extra)
    columns = spec.columns()
    repeated = sorted({c for c in columns if columns.count(c) > 1})
    if repeated:
        raise r.fail("metrics", f"{repeated[0]} is asked for twice", "each signal once per kind of metric")
    return spec


def signals(spec: MetricSpec, system: System) -> list[str]:
    """The results columns the metrics read."""
    names = ["time", *spec.rms, *spec.final, *(s.signal for s in spec.settling)]
    names += [n for kind, s in spec._kinds() for n in kind.signals(s, system)]
    return list(dict.fromkeys(names))


def measure(data: Any, system: System, spec: MetricSpec) -> dict[str, float]:
    """The metrics of one run's results (a DataFrame with ``signals(spec, system)``)."""
    metrics: dict[str, float] = {}
    for kind, settings in spec._kinds():
        metrics.update(kind.measure(settings, data, system))
    for name in spec.rms:
        metrics[f"rms.{name}"] = rms(data[name])
    for name in spec.final:
        metrics[f"final.{name}"] = float(data[name].iloc[-1])
    for s in spec.settling:
        metrics[f"settling.{s.signal}"] = settling_time(data["time"], data[s.signal], s.target, s.band)
    return metrics


# The master stands alone, so it keeps its own two measures; the AUV studies have theirs
# (components/controller/metrics.py), with the same definitions.

def rms(x: Any) -> float:
    """Root mean square of the samples."""
    a = np.asarray(x, dtype=float)
    return float(np.sqrt(np.mean(a * a)))


def settling_time(t: Any, y: Any, target: float, band: float) -> float:
    """First time after which |y - target| <= band for good; NaN if the last sample is outside the band."""
    time = np.asarray(t, dtype=float)
    outside = np.flatnonzero(np.abs(np.asarray(y, dtype=float) - target) > band)
    if outside.size == 0:
        return float(time[0])
    if outside[-1] == time.size - 1:
        return math.nan
    return float(time[outside[-1] + 1])
