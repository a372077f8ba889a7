"""Running a campaign's cases: resumed, in parallel, surviving workers that die.

Three ways, one result: ``serial`` runs the cases one after another in this
process (the reference path, no Dask); by default an embedded Dask
LocalCluster runs them on one worker process per core; ``scheduler`` hands
them to an existing Dask cluster. Worker processes run one case at a time
(one thread each): pythonfmu FMUs share their process's interpreter, and a
worker runs many cases in sequence on the same FMU instances, reset between
cases (orchestrator/core/pool.py; reuse=False instantiates them for every case).

A worker that dies (killed, out of memory, a crash inside an FMU) costs
its case only: the scheduler reports it as KilledWorker, the case is marked
and run once more, and the other cases go on.
"""

from __future__ import annotations

import logging
import os
import signal
import socket
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import UserError
from ..core.pool import InstancePool
from ..core.stopping import describe
from ..paths import inside
from .case import NOT_RUN, OK, CaseRecord, CaseTask, DamagedCase, finished_record, remeasure, run_case, run_pooled_case
from .spec import Campaign
from .summary import plot_summary, summary_frame

# BLAS threads fight over the cores that the other workers use: the SDRE laws' CARE
# solves took 0.6-6 ms instead of 0.6 ms with OpenBLAS threading on 2 cores.
WORKER_ENVIRONMENT = {"OPENBLAS_NUM_THREADS": 1, "OMP_NUM_THREADS": 1, "MKL_NUM_THREADS": 1}
ATTEMPTS = 2  # a case whose worker dies is run once more


@dataclass
class CampaignResult:
    campaign: Campaign
    out_dir: Path
    summary: Any  # pandas DataFrame, one row per case in campaign order
    summary_csv: Path
    plot: Path | None  # None unless asked for
    failed: list[str]  # ids of the cases that failed or were lost
    reused: int  # cases whose results an earlier sweep left
    wall_time: float  # s, cluster start-up included

    @property
    def ok(self) -> bool:
        return not self.failed


class SweepInterrupted(KeyboardInterrupt):
    """A stop signal during a sweep, after the partial summary was written; its text says how to resume,
    its signum which signal it was (the exit status is 128 + signum)."""

    def __init__(self, text: str, signum: int) -> None:
        super().__init__(text)
        self.signum = signum


def run_campaign(campaign: Campaign, out_dir: Path, workers: int | None = None, scheduler: str | None = None,
                 serial: bool = False, progress: bool = False, say: Callable[[str], None] = print,
                 reuse: bool = True, plot: bool = True) -> CampaignResult:
    """Run every case not finished by an earlier sweep into out_dir and write summary.csv and, if `plot`,
    summary.png; `reuse` runs each worker's cases on the same FMU instances, reset between cases."""
    _check_where(workers, scheduler, serial)
    wall = time.perf_counter()
    out_dir = Path(out_dir).resolve()
    tasks = [CaseTask(campaign.wiring, case, campaign.metrics, inside(out_dir / "cases" / case.id, out_dir))
             for case in campaign.cases]
    records, todo = _earlier_results(tasks, say)
    reused = len(records)
    if not serial and not scheduler:
        workers = min(workers or _cores(), len(todo))  # a worker without a case would only cost its start-up
    where = ("in this process" if serial else f"on the Dask cluster at {scheduler}" if scheduler
             else f"on {workers} local worker process(es)")
    summary_csv = inside(out_dir / "summary.csv", out_dir)
    try:
        with _Progress(campaign, reused, progress, say) as bar:
            bar.say(f"{campaign.name}: {len(tasks)} cases, {reused} done by an earlier sweep, {len(todo)} to run"
                    + (f" {where}" if todo else ""))
            cases = (_serial(todo, reuse) if serial or not todo
                     else _on_dask(todo, workers, scheduler, reuse, bar.say, out_dir))
            for record in cases:
                records[record.case_id] = record
                bar.done(record)
    except KeyboardInterrupt as stop:
        _write_partial_summary(campaign, tasks, records, summary_csv)
        unfinished = sum(record.status == NOT_RUN for record in records.values())
        raise SweepInterrupted(f"{describe(getattr(stop, 'signum', signal.SIGINT))}: {unfinished} of "
                               f"{len(tasks)} cases not run; the partial summary is {summary_csv}; rerun the same "
                               "command to run only those", getattr(stop, "signum", signal.SIGINT)) from None
    summary = summary_frame(campaign, records)
    summary.to_csv(summary_csv, index=False)
    drawn = plot_summary(summary, campaign, inside(out_dir / "summary.png", out_dir)) if plot else None
    failed = summary.loc[~summary["status"].isin(OK), "case_id"].tolist()
    return CampaignResult(campaign, out_dir, summary, summary_csv, drawn, failed, reused, time.perf_counter() - wall)


def _check_where(workers: int | None, scheduler: str | None, serial: bool) -> None:
    if serial and (scheduler or workers):
        raise UserError("a serial campaign runs in this process: it takes neither workers nor a scheduler")
    if scheduler and workers:
        raise UserError("the cluster at the scheduler address has its own workers: give workers or scheduler")
    if workers is not None and workers < 1:
        raise UserError(f"workers must be at least 1, got {workers}")


def _write_partial_summary(campaign: Campaign, tasks: list[CaseTask], records: dict[str, CaseRecord],
                           summary_csv: Path) -> None:
    """The summary of an interrupted sweep: a case a worker recorded before the stop counts as run,
    though its result had not reached this process yet."""
    for task in tasks:
        if task.case.id in records:
            continue
        try:
            recorded = finished_record(task)
        except DamagedCase:
            recorded = None
        records[task.case.id] = (recorded[0] if recorded is not None
                                 else CaseRecord(task.case.id, NOT_RUN, "", "the sweep was interrupted before it"))
    summary_csv.parent.mkdir(parents=True, exist_ok=True)
    summary_frame(campaign, records).to_csv(summary_csv, index=False)


def _earlier_results(tasks: list[CaseTask], say: Callable[[str], None]) -> tuple[dict[str, CaseRecord], list[CaseTask]]:
    """The records that earlier sweeps left, measured again if the metrics asked for changed, and the
    tasks still to run: those not run, and those whose stored case is damaged."""
    records: dict[str, CaseRecord] = {}
    todo = []
    for task in tasks:
        try:
            earlier = finished_record(task)
            if earlier is not None:
                record, measured = earlier
                records[task.case.id] = record if measured else remeasure(task, record)
        except DamagedCase as exc:
            say(f"case {task.case.name} ({task.case.id}): {exc}; running it again")
            earlier = None
        if earlier is None:
            todo.append(task)
    return records, todo


def _cores() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1


def _serial(tasks: list[CaseTask], reuse: bool) -> Iterator[CaseRecord]:
    pool = InstancePool() if reuse else None
    try:
        for task in tasks:
            yield run_case(task, pool)
    finally:
        if pool is not None:
            pool.close()


def _on_dask(tasks: list[CaseTask], workers: int | None, scheduler: str | None, reuse: bool,
             say: Callable[[str], None], out_dir: Path) -> Iterator[CaseRecord]:
    from dataclasses import replace

    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    from .worker_setup import FreePoolAtExit

    with _client(workers, scheduler, say, out_dir) as client:
        if reuse:
            client.register_plugin(FreePoolAtExit())

        def submit(task: CaseTask) -> Any:
            return client.submit(run_pooled_case if reuse else run_case, task, key=f"case-{task.case.id}-{task.attempt}", pure=False)

        running = {submit(task): task for task in tasks}
        completed = as_completed(list(running))
        for future in completed:
            task = running.pop(future)
            error = future.exception()
            if error is None:
                yield future.result()
            elif isinstance(error, KilledWorker) and task.attempt < ATTEMPTS:
                say(f"case {task.case.name} ({task.case.id}): its worker process died; running it once more")
                retry = replace(task, attempt=task.attempt + 1)
                new = submit(retry)
                running[new] = retry
                completed.add(new)
            elif isinstance(error, KilledWorker):
                yield CaseRecord(task.case.id, "lost", "", f"the worker process died running it, {task.attempt} "
                                 "times (killed, out of memory, or a crash inside an FMU)", attempts=task.attempt)
            else:  # the task never ran its case, e.g. a worker without auv-cosim installed
                yield CaseRecord(task.case.id, "failed", "", f"{type(error).__name__}: {error}",
                                 attempts=task.attempt)
            future.release()


@contextmanager
def _client(workers: int | None, scheduler: str | None, say: Callable[[str], None], out_dir: Path) -> Iterator[Any]:
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        with _connected(Client, scheduler) as client:
            workers_info = client.scheduler_info()["workers"]
            threaded = sorted(address for address, worker in workers_info.items() if worker["nthreads"] > 1)
            if threaded:
                raise UserError(f"the Dask workers {', '.join(threaded)} of {scheduler} run several "
                                "threads: start them with `dask worker --nthreads 1`, since pythonfmu FMUs share "
                                "their process's interpreter")
            yield client
        return
    started = time.perf_counter()
    config = {
        # a task whose worker dies fails at once, so that the runner decides about the retry
        "distributed.scheduler.allowed-failures": 0,
        # one case per worker at a time: a dying worker takes no queued case with it
        "distributed.scheduler.worker-saturation": 1.0,
        **{f"distributed.nanny.pre-spawn-environ.{name}": value for name, value in WORKER_ENVIRONMENT.items()},
    }
    # the workers' scratch space (dask-scratch-space) in a folder of the output folder, removed at the end
    out_dir.mkdir(parents=True, exist_ok=True)
    scratch = tempfile.TemporaryDirectory(prefix=".dask-", dir=out_dir, ignore_cleanup_errors=True)
    with scratch, dask.config.set({**config, "temporary-directory": scratch.name}):
        # pre-spawn-environ reaches a worker before it starts, unless this process's environment sets the
        # variable already; env= then still sets it before the worker imports scipy, whose BLAS solves CARE
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                               env={name: str(value) for name, value in WORKER_ENVIRONMENT.items()},
                               preload=["auv_cosim.orchestrator.campaign.worker_setup"],
                               silence_logs=logging.CRITICAL)  # deaths are reported per case, as above
        with cluster, Client(cluster) as client:
            say(f"started {workers} local worker process(es) in {time.perf_counter() - started:.1f} s")
            yield client


CONNECT_TIMEOUT = 5.0  # s to reach a scheduler that answers at all (Dask's default waits 30 s)


def _connected(client_class: Any, scheduler: str) -> Any:
    """A client of the scheduler, or a one-line UserError at once if nothing listens there."""
    unreachable = f"cannot reach the Dask scheduler at {scheduler}"
    hint = "(start one with `dask scheduler`, or leave out --scheduler to run on local workers)"
    host, _, port = scheduler.removeprefix("tcp://").rpartition(":")
    if scheduler.startswith("tcp://") and port.isdigit():  # a refused connection needs no 30 s to tell
        try:
            socket.create_connection((host.strip("[]"), int(port)), timeout=CONNECT_TIMEOUT).close()
        except OSError as exc:
            raise UserError(f"{unreachable}: {exc.strerror or exc} {hint}") from None
    try:
        return client_class(scheduler, timeout=CONNECT_TIMEOUT)
    except Exception as exc:  # a bad address, a timeout, something else listening there
        raise UserError(f"{unreachable}: {' '.join(str(exc).split()) or type(exc).__name__} {hint}") from None


class _Progress:
    """A tqdm bar on a TTY with the counts of finished and failed cases; messages pass above it."""

    def __init__(self, campaign: Campaign, reused: int, enabled: bool, say: Callable[[str], None]) -> None:
        self.campaign, self.reused, self.enabled, self._say = campaign, reused, enabled, say
        self.names = {case.id: case.name for case in campaign.cases}
        self.ok = self.failed = 0
        self.bar: Any = None

    def __enter__(self) -> _Progress:
        if self.enabled:
            from tqdm import tqdm

            self.bar = tqdm(total=len(self.campaign.cases), initial=self.reused, desc=self.campaign.name,
                            unit="case", file=sys.stderr, dynamic_ncols=True)
        return self

    def say(self, text: str) -> None:
        if self.bar is None:
            self._say(text)
            return
        with self.bar.external_write_mode(file=sys.stderr):
            self._say(text)

    def done(self, record: CaseRecord) -> None:
        if record.ok:
            self.ok += 1
        else:
            self.failed += 1
            self.say(f"case {self.names[record.case_id]} ({record.case_id}) {record.status}: {record.error}")
        if self.bar is not None:
            self.bar.set_postfix(completed=self.ok, failed=self.failed, refresh=False)
            self.bar.update()

    def __exit__(self, *exc: Any) -> None:
        if self.bar is not None:
            self.bar.close()
