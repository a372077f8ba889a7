"""One case of a campaign: its run, its metrics and its record, cases/<id>/results.csv and case.json.

`run_case` is what a worker process executes, on the embedded pool, a Dask
cluster or in this process. Whatever goes wrong inside the case (an FMU
error, a bad value, a bug) ends as that case's record; only the death of
the process itself escapes it, and the runner deals with that.
"""

from __future__ import annotations

import json
import math
import os
import signal
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from ..errors import Interrupted, UserError, one_line
from ..core.execution import prepare, run
from ..core.pool import InstancePool
from ..wiring import Wiring, with_overrides
from .metrics import MetricSpec, measure, signals
from .spec import Case

RECORD = "case.json"
OK = ("completed", "stopped")  # stopped: by stop_when, e.g. at the dock, or by an FMU
FINISHED = (*OK, "failed")  # a lost case (its worker died twice) is run again by the next sweep
NOT_RUN = "not run"  # in the partial summary of an interrupted sweep
MAX_RECORD = 1 << 24  # bytes of a case.json: its record and settings take a few kB


@dataclass(frozen=True)
class CaseTask:
    wiring: Wiring
    case: Case
    metrics: MetricSpec
    case_dir: Path  # absolute: a worker may start elsewhere
    attempt: int = 1


@dataclass
class CaseRecord:
    case_id: str
    status: str  # completed | stopped | failed | lost
    message: str
    error: str
    steps: int = 0
    end_time: float = math.nan
    wall_time: float = math.nan
    attempts: int = 1
    metrics: dict[str, float] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status in OK


def run_case(task: CaseTask, pool: InstancePool | None = None) -> CaseRecord:
    """Run the case, measure it and write its record beside its results; with a pool, on the FMU
    instances of the earlier cases, reset (orchestrator/core/pool.py)."""
    wall = time.perf_counter()
    case = task.case
    try:
        wiring = with_overrides(task.wiring, settings=case.overrides, origins=case.origins)
        result = run(wiring, task.case_dir, say=lambda _: None, pool=pool)  # warnings repeat the checked wiring's
        if result.status == "interrupted":  # a stop signal on the serial path ends the campaign, not the case
            raise Interrupted(result.signal or signal.SIGINT)
        metrics = _measure(result.csv, result.system, task.metrics) if result.ok else {}
        message = one_line(result.message)
        record = CaseRecord(case.id, result.status, message, "" if result.ok else message,
                            result.steps, result.end_time, result.wall_time, task.attempt, metrics)
    except UserError as exc:
        record = _failed(task, str(exc), wall)
    except Exception as exc:  # a bug or a broken FMU costs this case only; the message says which
        record = _failed(task, f"{type(exc).__name__}: {exc}", wall)
    save_record(task, record)
    return record


_worker_pool: InstancePool | None = None  # process bookkeeping: the instances between a worker's cases


def run_pooled_case(task: CaseTask) -> CaseRecord:
    """run_case in a worker process, on the instances its earlier cases left (freed at its exit,
    worker_setup.py)."""
    global _worker_pool
    if _worker_pool is None:
        _worker_pool = InstancePool()
    return run_case(task, _worker_pool)


def close_worker_pool() -> None:
    global _worker_pool
    if _worker_pool is not None:
        _worker_pool.close()
        _worker_pool = None


def remeasure(task: CaseTask, record: CaseRecord) -> CaseRecord:
    """The record with the metrics the campaign asks for now, from the case's stored results;
    DamagedCase if they cannot be read."""
    if record.ok:
        system = prepare(with_overrides(task.wiring, settings=task.case.overrides, origins=task.case.origins))
        csv = task.case_dir / "results.csv"
        try:
            record.metrics = _measure(csv, system, task.metrics)
        except (ValueError, KeyError, UnicodeDecodeError) as exc:  # pandas' ParserError is a ValueError
            raise DamagedCase(f"{csv}: unreadable ({one_line(str(exc))[:120]})") from None
    save_record(task, record)
    return record


class DamagedCase(Exception):
    """A stored case that cannot be believed: its case.json or results.csv is cut, binary or incomplete.
    Its text says what is wrong, in one line; the runner runs the case again."""


def finished_record(task: CaseTask) -> tuple[CaseRecord, bool] | None:
    """The record of an earlier sweep's run of this very case, and whether its metrics are the ones
    asked for now; None if the case has yet to run; DamagedCase if what is stored cannot be believed."""
    path = task.case_dir / RECORD
    if not path.is_file():
        return None
    stored = _stored(path)
    record = _record(path, stored["record"], task.case.id)
    if record.status not in FINISHED:
        return None
    if record.ok:
        _check_results(task.case_dir / "results.csv", record.end_time)
    return record, stored["metrics_spec"] == task.metrics.as_dict()


def _stored(path: Path) -> dict[str, Any]:
    """case.json as written by save_record: a JSON object with the record and the metrics asked for."""
    try:
        if path.stat().st_size > MAX_RECORD:
            raise DamagedCase(f"{path}: {path.stat().st_size} bytes, more than a sweep writes ({MAX_RECORD})")
        stored = json.loads(path.read_bytes().decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise DamagedCase(f"{path}: not the JSON that a sweep writes ({one_line(str(exc))[:120]})") from None
    except OSError as exc:
        raise DamagedCase(f"{path}: unreadable ({exc.strerror or exc})") from None
    if not isinstance(stored, dict) or not isinstance(stored.get("record"), dict) or "metrics_spec" not in stored:
        raise DamagedCase(f"{path}: no record and metrics_spec in it")
    return stored


_FIELD_TYPES = {"case_id": str, "status": str, "message": str, "error": str, "steps": int, "end_time": float,
                "wall_time": float, "attempts": int, "metrics": dict}


def _record(path: Path, fields: dict[str, Any], case_id: str) -> CaseRecord:
    """The stored record, each field of its type, and of this case."""
    if set(fields) != set(_FIELD_TYPES):
        wrong = sorted(set(fields) ^ set(_FIELD_TYPES))[0]
        raise DamagedCase(f"{path}: its record {'lacks' if wrong in _FIELD_TYPES else 'has an unknown'} key {wrong!r}")
    for key, kind in _FIELD_TYPES.items():
        value = fields[key]
        number = kind is float and isinstance(value, (int, float))
        if isinstance(value, bool) or not (number or isinstance(value, kind)):
            raise DamagedCase(f"{path}: record.{key} is not {'a number' if kind is float else kind.__name__}")
    if not all(isinstance(k, str) and isinstance(v, (int, float)) and not isinstance(v, bool)
               for k, v in fields["metrics"].items()):
        raise DamagedCase(f"{path}: record.metrics is not a table of numbers")
    if fields["case_id"] != case_id:
        raise DamagedCase(f"{path}: the record of case {fields['case_id'][:20]!r}, not of {case_id!r}")
    return CaseRecord(**fields)


def _check_results(csv: Path, end_time: float) -> None:
    """results.csv whole: its last row, complete, at the recorded end time."""
    try:
        with csv.open("rb") as f:
            f.seek(max(0, f.seek(0, os.SEEK_END) - 65536))
            tail = f.read()
    except OSError as exc:
        raise DamagedCase(f"{csv}: missing or unreadable ({exc.strerror or exc}), though its case completed") from None
    lines = tail.split(b"\n")
    if len(lines) < 3 or lines[-1]:
        raise DamagedCase(f"{csv}: cut short: no complete row after the header")
    try:
        last = float(lines[-2].split(b",", 1)[0])
    except ValueError:
        raise DamagedCase(f"{csv}: its last row does not start with a time") from None
    if not abs(last - end_time) <= 1e-9 * max(1.0, abs(end_time)):
        raise DamagedCase(f"{csv}: ends at t={last:g} s, before the case's recorded end t={end_time:g} s")


def save_record(task: CaseTask, record: CaseRecord) -> None:
    """Written last and renamed into place: a case.json exists only for a case that ran to its end."""
    task.case_dir.mkdir(parents=True, exist_ok=True)
    stored: dict[str, Any] = {"name": task.case.name, "settings": task.case.settings,
                              "metrics_spec": task.metrics.as_dict(), "record": asdict(record)}
    partial = task.case_dir / f".{RECORD}.{os.getpid()}"
    partial.write_text(json.dumps(stored, indent=1), encoding="utf-8")
    os.replace(partial, task.case_dir / RECORD)


def _measure(csv: Path, system: Any, spec: MetricSpec) -> dict[str, float]:
    import pandas as pd

    return measure(pd.read_csv(csv, usecols=signals(spec, system)), system, spec)


def _failed(task: CaseTask, error: str, wall: float) -> CaseRecord:
    error = one_line(error)
    return CaseRecord(task.case.id, "failed", error, error, wall_time=time.perf_counter() - wall,
                      attempts=task.attempt)
