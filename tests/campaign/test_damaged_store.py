"""A campaign store that cannot lie: damaged cases are reported in one line and run again, never
summarised; a stopped sweep says 128 + its signal and counts what was recorded; names and sizes that
would escape the output folder or exhaust memory are refused before anything runs."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings

from auv_cosim.orchestrator.campaign import load_campaign, run_campaign
from auv_cosim.orchestrator.campaign import runner as runner_module
from auv_cosim.orchestrator.campaign.case import run_case
from auv_cosim.orchestrator.campaign.runner import SweepInterrupted
from auv_cosim.orchestrator.errors import WiringError
from tests.campaign.case_documents import case_jsons, check_store, results_csvs
from tests.campaign.conftest import write_campaign
from tests.support import ROOT

GRID = """
    stop = 1.0
    [metrics]
    final = ["int.y"]
    [grid]
    "int.x0" = [1.0, 2.0, 3.0]
    """


def sweep(path: Path, out: Path, said: list[str] | None = None):
    return run_campaign(load_campaign(path), out, serial=True, say=(said.append if said is not None else print))


def cut_results(csv: Path) -> None:
    lines = csv.read_text().splitlines(keepends=True)
    csv.write_text("".join(lines[:len(lines) // 2]))  # ends mid-run, each row whole


DAMAGES = {
    "a truncated case.json": (lambda d: (d / "case.json").write_bytes((d / "case.json").read_bytes()[:40]),
                              "case.json: not the JSON that a sweep writes"),
    "a binary case.json": (lambda d: (d / "case.json").write_bytes(bytes(range(256))),
                           "case.json: not the JSON that a sweep writes ('utf-8' codec can't decode"),
    "a case.json without steps": (
        lambda d: (d / "case.json").write_text(json.dumps(
            {**(stored := json.loads((d / "case.json").read_text())),
             "record": {k: v for k, v in stored["record"].items() if k != "steps"}})),
        "case.json: its record lacks key 'steps'"),
    "a case.json that is a list": (lambda d: (d / "case.json").write_text("[1, 2]"),
                                   "case.json: no record and metrics_spec in it"),
    "a results.csv cut at t = 0.4": (lambda d: cut_results(d / "results.csv"),
                                     "results.csv: ends at t=0.4 s, before the case's recorded end t=1 s"),
    "a results.csv cut mid-row": (lambda d: (d / "results.csv").write_bytes((d / "results.csv").read_bytes()[:-3]),
                                  "results.csv: cut short"),
    "no results.csv": (lambda d: (d / "results.csv").unlink(), "results.csv: missing or unreadable"),
}


@pytest.mark.parametrize("damage", DAMAGES)
def test_a_damaged_case_is_reported_in_one_line_and_run_again(system, tmp_path, damage):
    path = write_campaign(tmp_path / "c.toml", GRID)
    first = sweep(path, tmp_path / "out", [])
    victim = first.summary["case_id"].iloc[1]
    spoil, expected = DAMAGES[damage]
    spoil(tmp_path / "out" / "cases" / victim)
    said: list[str] = []
    again = sweep(path, tmp_path / "out", said)
    reports = [line for line in said if victim in line and "running it again" in line]
    assert len(reports) == 1 and expected in reports[0], said
    assert again.reused == 2 and again.ok  # the sweep resumed past it
    assert again.summary.drop(columns="wall_time").equals(first.summary.drop(columns="wall_time"))
    assert not [line for line in sweep(path, tmp_path / "out", []).summary["status"] if line != "completed"]


def test_a_damaged_case_shows_in_the_dry_run_as_to_run_again(system, tmp_path):
    path = write_campaign(tmp_path / "c.toml", GRID)
    first = sweep(path, tmp_path / "out", [])
    victim = first.summary["case_id"].iloc[0]
    (tmp_path / "out" / "cases" / victim / "case.json").write_bytes(b"\xff\xfe{")
    done = subprocess.run([sys.executable, "-m", "auv_cosim.orchestrator", "sweep", str(path), "--out",
                           str(tmp_path / "out"), "--dry-run"], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert done.returncode == 0, done.stderr
    assert f"{victim}  1  [damaged: to run again]  int.x0=1.0" in done.stdout.splitlines()
    assert done.stdout.splitlines()[-1].startswith("3 cases: 2 done in ")


def test_a_fuzz_of_stored_cases_finds_no_crash(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fuzz")
    seen = set()

    @settings(max_examples=300, deadline=None, database=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(case_jsons, results_csvs)
    def read(case_json: bytes, results_csv: bytes) -> None:
        seen.add(check_store(case_json, results_csv, folder / "case"))  # any other exception fails

    read()
    assert {"done", "damaged"} <= seen  # the valid store is read, the damaged ones are told


def test_cases_that_workers_recorded_before_the_stop_count_as_run(system, tmp_path, monkeypatch):
    campaign = load_campaign(write_campaign(tmp_path / "c.toml", GRID))

    def two_recorded_then_stopped(tasks, reuse):
        for task in tasks[:2]:
            run_case(task)  # recorded in the store, as a worker does, but not yet handed back
        raise SweepInterrupted("", signal.SIGTERM)
        yield  # a generator, as _serial is

    monkeypatch.setattr(runner_module, "_serial", two_recorded_then_stopped)
    with pytest.raises(SweepInterrupted) as caught:
        run_campaign(campaign, tmp_path / "out", serial=True, say=lambda _: None)
    assert caught.value.signum == signal.SIGTERM
    assert str(caught.value).startswith("stopped by SIGTERM: 1 of 3 cases not run")
    summary = pd.read_csv(tmp_path / "out" / "summary.csv")
    assert summary["status"].tolist() == ["completed", "completed", "not run"]


def test_sigterm_ends_a_sweep_with_143_and_says_what_was_recorded(system, tmp_path):
    path = write_campaign(tmp_path / "c.toml", """
        stop = 5.0
        step = 0.001
        [grid]
        "int.x0" = [1.0, 2.0, 3.0, 4.0]
        """)
    out = tmp_path / "out"
    child = subprocess.Popen([sys.executable, "-m", "auv_cosim.orchestrator", "sweep", str(path), "--out", str(out),
                              "--serial", "--no-plots"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                             cwd=ROOT)
    deadline = time.monotonic() + 120
    while not list(out.glob("cases/*/case.json")) and time.monotonic() < deadline:
        time.sleep(0.05)
    child.send_signal(signal.SIGTERM)
    _, stderr = child.communicate(timeout=60)
    recorded = len(list(out.glob("cases/*/case.json")))
    assert child.returncode == 143, stderr
    last = stderr.splitlines()[-1]
    assert last.startswith(f"auv-cosim: stopped by SIGTERM: {4 - recorded} of 4 cases not run; the partial summary")
    assert "Traceback" not in stderr
    summary = pd.read_csv(out / "summary.csv")
    assert (summary["status"] != "not run").sum() == recorded


@pytest.mark.parametrize("name", ["../../ESCAPED", "/tmp/ESCAPED", "a/b", "..", "a\\b", ""])
def test_a_campaign_name_that_is_not_a_plain_name_is_refused(system, tmp_path, name):
    path = write_campaign(tmp_path / "c.toml", f"name = {json.dumps(name)}\n" + GRID)
    with pytest.raises(WiringError) as raised:
        load_campaign(path)
    assert str(raised.value).startswith(f"{path}: name: {name!r} ")
    assert "the campaign's name is its output folder's" in str(raised.value)


def test_an_escaping_name_writes_nothing_outside_from_the_command_line(system, tmp_path):
    work = tmp_path / "a" / "b"
    work.mkdir(parents=True)
    path = write_campaign(work / "c.toml", 'name = "../../ESCAPED"\n' + GRID.replace("system.toml",
                                                                                    str(tmp_path / "system.toml")))
    path.write_text(path.read_text().replace('wiring = "system.toml"', f'wiring = "{tmp_path / "system.toml"}"'))
    done = subprocess.run([sys.executable, "-m", "auv_cosim.orchestrator", "sweep", str(path), "--serial"],
                          capture_output=True, text=True, cwd=work, timeout=120)
    assert done.returncode == 2 and len(done.stderr.splitlines()) == 1, done.stderr
    assert not list(tmp_path.rglob("ESCAPED*")) and not (work / "out").exists()


def test_a_grid_of_1_6e10_cases_is_refused_before_it_is_built(system, tmp_path):
    values = ", ".join(f"{k}.0" for k in range(356))
    path = write_campaign(tmp_path / "c.toml", f"""
        [grid]
        "int.x0" = [{values}]
        "int.limit" = [{values}]
        "int.fail_at" = [{values}]
        "gain.k" = [{values}]
        """)
    started = time.perf_counter()
    with pytest.raises(WiringError) as raised:
        load_campaign(path)
    assert time.perf_counter() - started < 10
    assert str(raised.value) == (f"{path}: grid: 16,062,013,696 cases (356 x 356 x 356 x 356), more than 1,000,000 "
                                 "(split the campaign into several files, or sample the space with [random] draws)")


def test_a_symlink_in_the_output_folder_that_leads_out_is_refused(system, tmp_path):
    path = write_campaign(tmp_path / "c.toml", GRID)
    outside = tmp_path / "outside"
    outside.mkdir()
    (tmp_path / "out").mkdir()
    os.symlink(outside, tmp_path / "out" / "cases")
    with pytest.raises(Exception, match=r"cases/[0-9a-f]{12}: leads out of .*out \(to .*outside/"):
        sweep(path, tmp_path / "out", [])
    assert list(outside.iterdir()) == []
