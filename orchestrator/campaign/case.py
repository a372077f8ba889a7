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
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from ..errors import UserError, one_line
from ..core.execution import prepare, run
from ..core.pool import InstancePool
from ..wiring import Wiring, with_overrides
from .metrics import MetricSpec, measure, signals
from .spec import Case

RECORD = "case.json"
OK = ("completed", "stopped")  # stopped: by stop_when, e.g. at the dock, or by an FMU
FINISHED = (*OK, "failed")  # a lost case (its worker died twice) is run again by the next sweep
NOT_RUN = "not run"  # in the partial summary of an interrupted sweep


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
        if result.status == "interrupted":  # Ctrl-C on the serial path ends the campaign, not the case
            raise KeyboardInterrupt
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
    """The record with the metrics the campaign asks for now, from the case's stored results."""
    if record.ok:
        system = prepare(with_overrides(task.wiring, settings=task.case.overrides, origins=task.case.origins))
        record.metrics = _measure(task.case_dir / "results.csv", system, task.metrics)
    save_record(task, record)
    return record


def finished_record(task: CaseTask) -> tuple[CaseRecord, bool] | None:
    """The record of an earlier sweep's run of this very case, and whether its metrics are the ones
    asked for now; None if the case has yet to run."""
    path = task.case_dir / RECORD
    if not path.is_file():
        return None
    stored = json.loads(path.read_text(encoding="utf-8"))
    record = CaseRecord(**stored["record"])
    if record.status not in FINISHED:
        return None
    return record, stored["metrics_spec"] == task.metrics.as_dict()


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
