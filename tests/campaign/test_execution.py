"""Campaigns run alike in this process and on a Dask cluster; failing and dying cases cost only themselves."""

from __future__ import annotations

import os
import subprocess
import sys

import pandas as pd
import pytest
from distributed import LocalCluster

from auv_cosim.orchestrator.campaign import load_campaign, run_campaign
from auv_cosim.orchestrator.errors import UserError
from tests.campaign.conftest import write_campaign
from tests.support import ROOT, run_cli

SWEEP = """
    stop = 1.5
    [grid]
    "int.x0" = [1.0, 2.0]
    "gain.k" = [-1.0, -0.5]
    [random]
    count = 2
    seed = 7
    "int.limit" = { uniform = [0.2, 0.8] }
    [metrics]
    rms = ["int.y"]
    final = ["int.y", "int.reached"]
    settling = [{ signal = "int.y", target = 0.0, band = 0.3 }]
    """
METRICS = ["rms.int.y", "final.int.y", "final.int.reached", "settling.int.y"]


@pytest.fixture(scope="module")
def cluster():
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:
        yield cluster


def test_serial_and_a_dask_cluster_give_identical_metrics_in_campaign_order(system, cluster, tmp_path):
    campaign = load_campaign(write_campaign(tmp_path / "sweep.toml", SWEEP))
    serial = run_campaign(campaign, tmp_path / "serial", serial=True, say=lambda _: None)
    dask = run_campaign(campaign, tmp_path / "dask", scheduler=cluster.scheduler_address, say=lambda _: None)
    assert len(serial.summary) == 8 and serial.failed == [] and dask.failed == []
    pd.testing.assert_frame_equal(serial.summary[["case_id", "name", *METRICS]], dask.summary[["case_id", "name", *METRICS]])
    s = serial.summary
    # 15 steps of x_{n+1} = (1 + 0.1 k) x_n
    expected = s["int.x0"] * (1 + 0.1 * s["gain.k"]) ** 15
    assert s["final.int.y"].tolist() == pytest.approx(expected.tolist(), rel=1e-12)
    assert s["final.int.reached"].tolist() == (s["final.int.y"] >= s["int.limit"]).astype(float).tolist()
    assert s["int.limit"].between(0.2, 0.8).all() and s["int.limit"].nunique() == 2  # 2 draws for every grid point
    assert (s["status"] == "completed").all() and (s["end_time"] == 1.5).all()
    x0, k, t = 1.0, -1.0, 0.1 * pd.Series(range(16))
    first = s[(s["int.x0"] == x0) & (s["gain.k"] == k)].iloc[0]
    assert first["settling.int.y"] == pytest.approx(t[(x0 * 0.9 ** pd.Series(range(16))) <= 0.3].iloc[0])
    assert (serial.out_dir / "summary.png").stat().st_size > 0
    assert pd.read_csv(serial.summary_csv)["case_id"].tolist() == s["case_id"].tolist()


def test_a_cluster_whose_workers_run_several_threads_is_refused(system, tmp_path):
    campaign = load_campaign(write_campaign(tmp_path / "sweep.toml", SWEEP))
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=False, dashboard_address=":0") as threaded:
        with pytest.raises(UserError, match=r"run several threads: start them with `dask worker --nthreads 1`"):
            run_campaign(campaign, tmp_path / "out", scheduler=threaded.scheduler_address, say=lambda _: None)
    assert not (tmp_path / "out" / "cases").exists()


def test_failing_cases_are_recorded_with_their_error_and_the_campaign_goes_on(system, tmp_path):
    text = """
        [metrics]
        final = ["int.y"]
        [[cases]]
        name = "fine"
        set = { "int.x0" = 1.0 }
        [[cases]]
        name = "fmu error"
        set = { "int.fail_at" = 0.45 }
        [[cases]]
        name = "bad value"
        set = { "int.x0" = "abc" }
        """
    scratch = tmp_path / "tmpdir"  # where Dask would leave its dask-scratch-space
    scratch.mkdir()
    done = subprocess.run([sys.executable, "-m", "auv_cosim.orchestrator", "sweep",
                           str(write_campaign(tmp_path / "failing.toml", text)), "-o", str(tmp_path / "out"),
                           "--workers", "2"], capture_output=True, text=True, cwd=ROOT, timeout=300,
                          env={**os.environ, "TMPDIR": str(scratch)})
    assert done.returncode == 1, done.stderr
    assert not list(tmp_path.rglob("dask-scratch-space")) and not list((tmp_path / "out").glob(".dask-*"))
    assert "auv-cosim: 2 of 3 cases failed; their errors are in" in done.stderr
    summary = pd.read_csv(tmp_path / "out" / "summary.csv", keep_default_na=False).set_index("name")
    assert summary.loc["fine", "status"] == "completed" and float(summary.loc["fine", "final.int.y"]) == pytest.approx(0.9 ** 20)
    assert summary.loc["fmu error", "status"] == "failed"
    assert "RuntimeError at t=0.5: integrator failure requested by fail_at" in summary.loc["fmu error", "error"]
    assert summary.loc["bad value", "status"] == "failed"
    assert "'abc' is not a valid Real for x0" in summary.loc["bad value", "error"]
    assert summary.loc["bad value", "final.int.y"] == "" and summary.loc["bad value", "steps"] == 0


def test_a_killed_worker_costs_only_its_case_which_is_marked_and_retried_once(system, tmp_path):
    text = """
        [metrics]
        final = ["int.y"]
        [grid]
        "int.x0" = [1.0, 2.0]
        "crash.kill_at" = [-1.0, 0.5]
        """
    said: list[str] = []
    campaign = load_campaign(write_campaign(tmp_path / "killing.toml", text))
    result = run_campaign(campaign, tmp_path / "out", workers=2, say=said.append)
    s = result.summary
    killed, steady = s[s["crash.kill_at"] == 0.5], s[s["crash.kill_at"] < 0]
    assert (killed["status"] == "lost").all() and (killed["attempts"] == 2).all()
    assert killed["error"].str.contains("the worker process died running it, 2 times").all()
    assert sorted(result.failed) == sorted(killed["case_id"])
    assert (steady["status"] == "completed").all() and (steady["attempts"] == 1).all()
    assert steady["final.int.y"].tolist() == pytest.approx([0.9 ** 20, 2 * 0.9 ** 20])
    assert sum("its worker process died; running it once more" in line for line in said) == len(killed)
    # a crash is no result: the next sweep reuses the steady cases and tries the lost ones again
    again = run_campaign(campaign, tmp_path / "out", workers=1, say=lambda _: None)
    assert again.reused == len(steady) and sorted(again.failed) == sorted(result.failed)
