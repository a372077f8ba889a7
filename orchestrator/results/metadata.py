"""results.meta.json: what each CSV column is, and where the run came from.

The CSV header stays ``time, component.variable, ...`` so that pandas and
fmpy read it as they always did; this sidecar carries the rest: for each
column its unit and display unit (from the FMU's modelDescription), type,
causality and description, and the run's provenance: the wiring as resolved,
each FMU's path, GUID and SHA-256, the versions of auv-cosim, fmpy and
pythonfmu, the command line and the start time. The plots read it.
"""

from __future__ import annotations

import dataclasses
import datetime
import hashlib
import json
import sys
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

from ..errors import UserError, printable
from ..readers import json_document
from ..slaves.description import FmuInfo, Variable
from ..core.system import System

SUFFIX = ".meta.json"


@dataclasses.dataclass(frozen=True)
class DisplayUnit:
    """How a value is shown: display = factor * value + offset (FMI 2.0, section 2.2.2)."""

    name: str
    factor: float = 1.0
    offset: float = 0.0


def display_unit(info: FmuInfo, variable: Variable) -> DisplayUnit | None:
    """The variable's display unit as its FMU declares it, or None to show the unit itself."""
    if info.model_description is None or not variable.unit:
        return None
    declared = next((v for v in info.model_description.modelVariables if v.name == variable.name), None)
    wanted = declared.displayUnit if declared is not None else None
    if not wanted or wanted == variable.unit:
        return None
    unit = next((u for u in info.model_description.unitDefinitions if u.name == variable.unit), None)
    shown = next((d for d in unit.displayUnits if d.name == wanted), None) if unit is not None else None
    return DisplayUnit(shown.name, shown.factor, shown.offset) if shown is not None else None


def column_metadata(system: System) -> dict[str, dict[str, Any]]:
    """time and every logged column: unit, display unit, type, causality, description."""
    columns: dict[str, dict[str, Any]] = {
        "time": {"unit": "s", "type": "Real", "causality": "independent", "description": "simulated time"}}
    for component, variable in system.logged:
        info = system.infos[component]
        shown = display_unit(info, variable)
        columns[f"{component}.{variable.name}"] = {
            "unit": variable.unit, "display_unit": dataclasses.asdict(shown) if shown else None,
            "type": variable.type, "causality": variable.causality, "description": variable.description}
    return columns


def write_metadata(csv: Path, system: System) -> Path:
    """Write the sidecar of results CSV `csv` (results.csv -> results.meta.json)."""
    path = sidecar(csv)
    document = {
        "columns": column_metadata(system),
        "fmus": {name: {"path": str(info.path), "guid": info.guid, "sha256": _sha256(info.path),
                        "model_name": info.model_name, "generation_tool": info.generation_tool}
                 for name, info in system.infos.items()},
        "wiring": _plain(dataclasses.asdict(system.wiring)),
        "versions": {name: _version(name) for name in ("auv-cosim", "fmpy", "pythonfmu")}
        | {"python": sys.version.split()[0]},
        "command": sys.argv,
        "started": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    }
    path.write_text(json.dumps(document, indent=1), encoding="utf-8")
    return path


def read_metadata(csv: Path) -> dict[str, Any] | None:
    """The sidecar of a results CSV, if there is one."""
    path = sidecar(csv)
    if not path.is_file():
        return None
    document = json_document(path, "metadata")
    if not isinstance(document, dict):
        raise UserError(f"{printable(path)}: not a results.meta.json (a JSON object); run the system again")
    return document


def sidecar(csv: Path) -> Path:
    return csv.with_name(csv.stem + SUFFIX)


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _version(distribution: str) -> str | None:
    try:
        return version(distribution)
    except PackageNotFoundError:
        return None


def _plain(value: Any) -> Any:
    """JSON-ready: paths as strings, tuples as lists."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    return value
