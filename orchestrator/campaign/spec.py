"""Campaign files: one wiring file, the settings to vary and the metrics to compute (schema in docs/campaigns.md).

`load_campaign` turns a file into its cases: the [[cases]] list, times the
[grid] points, times the [random] draws, each factor a single empty point
when absent. Every name is checked against the FMUs here, so that a typo
fails before anything runs, naming the file and the key; a bad value fails
only its own case, when it runs.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import WiringError, did_you_mean, missing_file
from ..paths import plain_name
from ..core.system import System, load_infos, resolve
from ..wiring import FMI_INTEGER, TableReader, Value, Wiring, load_wiring, read_toml, with_overrides
from .metrics import MetricSpec, parse_metrics

TOP_LEVEL = {"name", "wiring", "stop", "step", "set", "grid", "random", "cases", "metrics"}
DISTRIBUTIONS = ("uniform", "integers", "choice")
MAX_DRAWS = 1_000_000  # random draws per grid point: more would not fit in memory as cases
MAX_CASES = 1_000_000  # cases of one campaign, refused before they are built (docs/campaigns.md)
ZIP = "+"  # "plant.x0+plant.y0" = [[x, y], ...] varies the two together

Settings = dict[str, Value]


@dataclass(frozen=True)
class Case:
    id: str  # digest of everything that decides the run, so a result is reused only for the very same run
    name: str
    settings: Settings  # "component.name" -> value, the campaign's fixed [set] included
    varied: Settings  # the settings that come from [[cases]], [grid] or [random]
    # "component.name" -> (campaign file, key): where each setting was given, for its errors
    origins: dict[str, tuple[str, str]] = field(default_factory=dict, compare=False)

    @property
    def overrides(self) -> list[str]:
        """The settings as `auv-cosim run --set` takes them."""
        return [f"{key}={value}" for key, value in self.settings.items()]


@dataclass(frozen=True)
class Campaign:
    source: Path
    name: str
    wiring: Wiring  # with the campaign's stop and step applied
    cases: tuple[Case, ...]
    parameters: tuple[str, ...]  # the varied settings, in the order the file names them
    metrics: MetricSpec
    units: dict[str, str]  # of each metric column


def load_campaign(path: Path) -> Campaign:
    """Parse and check a campaign file and its wiring; raises WiringError naming file and key."""
    source = str(path)
    data = read_toml(path, "campaign")
    r = TableReader(source)
    r.keys("", data, TOP_LEVEL)
    if "wiring" not in data:
        raise r.fail("wiring", "missing", 'name the wiring file relative to this one, e.g. wiring = "../docking.toml"')
    wiring = _wiring(r, path, data)
    system = resolve(wiring, load_infos(wiring))
    target = _TargetCheck(r, system)

    name = r.string("name", data["name"]) if "name" in data else path.stem
    if plain_name(name):
        raise r.fail("name", f"{name!r} {plain_name(name)}: the campaign's name is its output folder's",
                     'give a plain name, e.g. name = "docking_matrix", or choose the folder with --out')
    fixed = _scalars(r, "set", _flatten(r.table("set", data.get("set", {}))), target)
    listed = _listed_cases(r, data.get("cases", []), target)
    axes = _grid_axes(r, r.table("grid", data.get("grid", {})), target)
    _check_size(r, len(listed), [len(axis) for axis in axes], _draw_count(r, data))
    grid = _grid(axes)
    draws = _random(r, r.table("random", data["random"]), target) if "random" in data else []
    parameters = _parameters(r, fixed, listed, grid, draws)
    cases = _combine(r, _fingerprint(wiring, system), fixed, listed, grid, draws, path.stem)
    metrics = parse_metrics(r, r.table("metrics", data.get("metrics", {})), system)
    return Campaign(path, name, wiring, cases, parameters, metrics, metrics.units(system))


def _combine(r: TableReader, fingerprint: dict[str, Any], fixed: Settings, listed: list[tuple[str, Settings]],
             grid: list[tuple[str, Settings]], draws: list[Settings], default_name: str) -> tuple[Case, ...]:
    """[[cases]] x [grid] x [random], an absent factor counting as one empty point."""
    cases: list[Case] = []
    by_id: dict[str, str] = {}
    keys = {name: f"set.{name}" for name in fixed}
    keys.update({name: f"grid.{name}" for _, settings in grid[:1] for name in settings})
    keys.update({name: f"random.{name}" for settings in draws[:1] for name in settings})
    for (index, (case_name, case_set)), (grid_label, grid_set), (draw, draw_set) in itertools.product(
            list(enumerate(listed)) or [(0, ("", {}))], grid or [("", {})], list(enumerate(draws, 1)) or [(0, {})]):
        varied = {**case_set, **grid_set, **draw_set}
        settings = {**fixed, **varied}
        name = " ".join(part for part in (case_name, grid_label, f"draw{draw}" if draw else "") if part)
        origins = {setting: (r.source, keys.get(setting, f"cases[{index}].set.{setting}")) for setting in settings}
        case = Case(_case_id(fingerprint, settings), name or default_name, settings, varied, origins)
        if case.id in by_id:
            raise r.fail("", f"cases {by_id[case.id]!r} and {case.name!r} run the same settings", "remove one")
        by_id[case.id] = case.name
        cases.append(case)
    return tuple(cases)


def _wiring(r: TableReader, path: Path, data: dict[str, Any]) -> Wiring:
    wiring_path = r.path("wiring", data["wiring"], path.parent)
    if missing_file(wiring_path, "wiring"):
        raise r.fail("wiring", f"no such wiring file: {wiring_path}", "give its path relative to the campaign file")
    wiring = load_wiring(wiring_path)
    stop = r.number("stop", data["stop"]) if "stop" in data else None
    step = r.number("step", data["step"]) if "step" in data else None
    try:
        return with_overrides(wiring, stop, step)
    except WiringError as exc:  # the message names stop or step; the key says where they were set
        raise r.fail("step" if exc.message.startswith("step") else "stop", exc.message) from None


class _TargetCheck:
    """Checks that "component.name" is a parameter or input of the system."""

    def __init__(self, r: TableReader, system: System) -> None:
        self.r, self.system = r, system

    def __call__(self, key: str, target: str) -> None:
        component, dot, name = target.partition(".")
        if not dot or not name:
            hint = (f"in TOML a key after a [table] header belongs to that table; move {target} above the first "
                    "[table] header" if target in TOP_LEVEL else 'e.g. "plant.x0" = -460.45')
            raise self.r.fail(key, f"{target!r} is not COMPONENT.NAME", hint)
        if component not in self.system.infos:
            raise self.r.fail(key, f"unknown component {component!r}", did_you_mean(component, self.system.infos))
        info = self.system.infos[component]
        settable = [v.name for v in info.variables.values() if v.causality in ("parameter", "input")]
        if name not in settable:
            raise self.r.fail(key, f"{component} ({info.path.name}) has no parameter or input {name!r}",
                              did_you_mean(name, settable))


def _flatten(table: dict[str, Any], tables_below_names: bool = False, prefix: str = "") -> dict[str, Any]:
    """TOML reads an unquoted plant.x0 as a table plant holding x0: both spellings mean "plant.x0".
    With tables_below_names, a table under a full "component.name" is its value ([random]'s distributions)."""
    flat: dict[str, Any] = {}
    for key, value in table.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict) and not (tables_below_names and "." in name):
            flat.update(_flatten(value, tables_below_names, f"{name}."))
        else:
            flat[name] = value
    return flat


def _scalars(r: TableReader, where: str, table: dict[str, Any], target: _TargetCheck) -> Settings:
    settings = {}
    for name, value in table.items():
        key = f"{where}.{name}"
        target(key, name)
        settings[name] = r.scalar(key, value)
    return settings


def _listed_cases(r: TableReader, value: Any, target: _TargetCheck) -> list[tuple[str, Settings]]:
    if not isinstance(value, list):
        raise r.fail("cases", "expected a list of [[cases]] tables with name and set")
    cases: list[tuple[str, Settings]] = []
    for i, item in enumerate(value):
        key = f"cases[{i}]"
        item = r.table(key, item)
        r.keys(key, item, {"name", "set"})
        if "name" not in item or "set" not in item:
            raise r.fail(key, "a case needs name and set", 'e.g. name = "test1", set = { "plant.x0" = -460.45 }')
        name = r.string(f"{key}.name", item["name"]).strip()
        if not name or any(name == other for other, _ in cases):
            raise r.fail(f"{key}.name", f"{name!r} is empty or names another case too", "give each case its own name")
        cases.append((name, _scalars(r, f"{key}.set", _flatten(r.table(f"{key}.set", item["set"])), target)))
    return cases


def _draw_count(r: TableReader, data: dict[str, Any]) -> int:
    """[random]'s count, 1 without one (its absence is _random's error)."""
    flat = _flatten(r.table("random", data.get("random", {})), tables_below_names=True)
    return r.integer("random.count", flat["count"], 1, MAX_DRAWS) if "count" in flat else 1


def _check_size(r: TableReader, listed: int, axes: list[int], draws: int) -> None:
    """Refuse a campaign of more than MAX_CASES cases before its cases are built."""
    factors = [n for n in (listed, *axes, draws) if n > 1]
    total = math.prod(factors)
    if total > MAX_CASES:
        key = "grid" if axes else "random.count" if draws > 1 else "cases"
        raise r.fail(key, f"{total:,} cases ({' x '.join(f'{n:,}' for n in factors)}), more than {MAX_CASES:,}",
                     "split the campaign into several files, or sample the space with [random] draws")


def _grid_axes(r: TableReader, table: dict[str, Any], target: _TargetCheck) -> list[list[tuple[str, Settings]]]:
    """The points of each [grid] key, each with a short label of its values."""
    axes = []
    for key, values in _flatten(table).items():
        where = f"grid.{key}"
        names = [name.strip() for name in key.split(ZIP)]
        for name in names:
            target(where, name)
        if not isinstance(values, list) or not values:
            raise r.fail(where, f"expected a non-empty list of values, got {values!r}")
        points = []
        for i, value in enumerate(values):
            row = value if len(names) > 1 else [value]
            if not isinstance(row, list) or len(row) != len(names):
                raise r.fail(f"{where}[{i}]", f"expected a list of {len(names)} values, one for each of "
                                              f"{', '.join(names)}, got {value!r}")
            row = [r.scalar(f"{where}[{i}]", v) for v in row]
            points.append((",".join(_label(v) for v in row), dict(zip(names, row))))
        axes.append(points)
    return axes


def _grid(axes: list[list[tuple[str, Settings]]]) -> list[tuple[str, Settings]]:
    """The cartesian product of the [grid] axes, each point labelled by its values."""
    if not axes:
        return []
    return [(" ".join(label for label, _ in point), {k: v for _, settings in point for k, v in settings.items()})
            for point in itertools.product(*axes)]


def _label(value: Value) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def _random(r: TableReader, table: dict[str, Any], target: _TargetCheck) -> list[Settings]:
    """`count` draws of every [random] key, drawn key by key in file order from one generator seeded by
    `seed`: the same file gives the same cases, and appending a key keeps the earlier keys' draws."""
    import numpy as np

    flat = _flatten(table, tables_below_names=True)
    if "count" not in flat:
        raise r.fail("random.count", "missing", "the number of draws for every grid point, e.g. count = 20")
    count = r.integer("random.count", flat.pop("count"), 1, MAX_DRAWS)
    rng = np.random.default_rng(r.integer("random.seed", flat.pop("seed", 0), 0))
    columns = {}
    for name, spec in flat.items():
        key = f"random.{name}"
        target(key, name)
        columns[name] = _draw(r, key, spec, rng, count)
    if not columns:
        raise r.fail("random", "draws no setting", 'add e.g. "plant.u0" = { uniform = [1.0, 1.5] }')
    return [{name: values[i] for name, values in columns.items()} for i in range(count)]


def _draw(r: TableReader, key: str, spec: Any, rng: Any, count: int) -> list[Value]:
    kinds = "{ uniform = [lo, hi] }, { integers = [lo, hi] } or { choice = [a, b, ...] }"
    if not isinstance(spec, dict) or len(spec) != 1:
        raise r.fail(key, f"expected one distribution, {kinds}, got {spec!r}")
    kind, args = next(iter(spec.items()))
    if kind not in DISTRIBUTIONS:
        raise r.fail(f"{key}.{kind}", "unknown distribution", f"use {kinds}")
    if kind == "choice":
        if not isinstance(args, list) or not args:
            raise r.fail(f"{key}.choice", f"expected a non-empty list of values, got {args!r}")
        options = [r.scalar(f"{key}.choice", v) for v in args]
        return [options[i] for i in rng.integers(0, len(options), size=count)]
    if not isinstance(args, list) or len(args) != 2:
        raise r.fail(f"{key}.{kind}", f"expected [lo, hi], got {args!r}")
    if kind == "integers":
        lo, hi = (r.integer(f"{key}.integers", a, FMI_INTEGER[0]) for a in args)
        if lo > hi:
            raise r.fail(f"{key}.integers", f"lo ({lo}) must not exceed hi ({hi})")
        return [int(v) for v in rng.integers(lo, hi, endpoint=True, size=count)]  # both ends included
    lo, hi = (r.number(f"{key}.uniform", a) for a in args)
    if not lo < hi:
        raise r.fail(f"{key}.uniform", f"lo ({lo:g}) must be below hi ({hi:g})")
    return [float(v) for v in rng.uniform(lo, hi, size=count)]


def _parameters(r: TableReader, fixed: Settings, listed: list[tuple[str, Settings]],
                grid: list[tuple[str, Settings]], draws: list[Settings]) -> tuple[str, ...]:
    """The varied settings in file order; a setting has one source, or which one wins would be a guess."""
    sources = {"[[cases]]": [k for _, s in listed for k in s], "[grid]": list(grid[0][1]) if grid else [],
               "[random]": list(draws[0]) if draws else []}
    owner: dict[str, str] = {name: "[set]" for name in fixed}
    for source, names in sources.items():
        for name in names:
            if owner.setdefault(name, source) != source:
                raise r.fail(f"{source.strip('[]')}.{name}", f"also set in {owner[name]}",
                             "give each setting in one place: fixed in [set], or varied in one of "
                             "[[cases]], [grid] and [random]")
    return tuple(dict.fromkeys(name for names in sources.values() for name in names))


def _fingerprint(wiring: Wiring, system: System) -> dict[str, Any]:
    """What decides every case's run besides its settings: the wiring file, the FMUs' builds and the times.
    Our FMUs' guids change with their sources (components/fmi/slave.py)."""
    e = wiring.experiment
    return {"wiring": hashlib.sha256(wiring.source.read_bytes()).hexdigest(),
            "fmus": {name: info.guid for name, info in system.infos.items()},
            "experiment": [e.start, e.stop, e.step]}


def _case_id(fingerprint: dict[str, Any], settings: Settings) -> str:
    text = json.dumps({**fingerprint, "settings": sorted(f"{k}={v}" for k, v in settings.items())}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:12]
