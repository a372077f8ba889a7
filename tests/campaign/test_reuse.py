"""A campaign's worker reuses its FMU instances, reset, from case to case: results are bit-identical to
fresh instances', and a failing case's FMU is instantiated anew rather than passed on."""

from __future__ import annotations

import pandas as pd
import pytest
from distributed import Client, LocalCluster

from auv_cosim.orchestrator import load_wiring, with_overrides
from auv_cosim.orchestrator.campaign import load_campaign, run_campaign
from auv_cosim.orchestrator.core.execution import run
from auv_cosim.orchestrator.core.pool import InstancePool
from tests.campaign.conftest import write_campaign
from tests.support import ROOT, run_cli


def test_runs_on_reset_instances_equal_fresh_runs_and_a_failed_fmu_is_not_reused(system, tmp_path):
    wiring = load_wiring(system)
    cases = [["int.x0=1.0", "gain.k=-0.5"], ["int.x0=2.0", "int.fail_at=0.55"], ["int.x0=3.0", "gain.k=-2.0"]]
    pool = InstancePool()
    try:
        pooled = [run(with_overrides(wiring, settings=s), tmp_path / f"pooled{i}", say=lambda _: None, pool=pool)
                  for i, s in enumerate(cases)]
        counts = (pool.created, pool.reused)
    finally:
        pool.close()
    fresh = [run(with_overrides(wiring, settings=s), tmp_path / f"fresh{i}", say=lambda _: None)
             for i, s in enumerate(cases)]
    assert [r.status for r in pooled] == [r.status for r in fresh] == ["completed", "failed", "completed"]
    assert pooled[1].message == fresh[1].message and "int: fmi2DoStep at t=0.6 s returned" in pooled[1].message
    # int, gain and crash instantiated once; the failed int again for the third run, the others reset twice
    assert counts == (4, 5)
    for a, b in zip(pooled, fresh):
        assert a.csv.read_bytes() == b.csv.read_bytes()
    assert pd.read_csv(pooled[2].csv)["int.y"].iloc[-1] == pytest.approx(3.0 * 0.8 ** 20, rel=1e-12)  # x_n = x0 (1 + h k)^n, untouched by case 2


def test_a_docking_sweep_on_reused_fmus_writes_the_same_summary_and_csvs_as_on_fresh_ones(built_fmus, tmp_path):
    """Our three FMUs reset between cases (the guidance drops its plan): the same bytes, with a case whose
    guidance fails (fail_when) between two that dock."""
    wiring = (ROOT / "examples" / "docking.toml").read_text().replace("../fmus/", f"{built_fmus}/")
    (tmp_path / "docking.toml").write_text(wiring)
    (tmp_path / "three.toml").write_text("""
        wiring = "docking.toml"
        stop = 30.0
        [set]
        "plant.psi0" = 0.0
        "plant.z0" = 18.0
        [[cases]]
        name = "first"
        set = { "guidance.obstacles_json" = "[]", "plant.x0" = -300.0, "plant.y0" = 10.0 }
        [[cases]]
        name = "blocked"
        set = { "guidance.obstacles_json" = '[{"center": [-300, 10, 18], "radius": 5}]', "plant.x0" = -300.0, "plant.y0" = 10.0 }
        [[cases]]
        name = "second"
        set = { "guidance.obstacles_json" = "[]", "plant.x0" = -280.0, "plant.y0" = -30.0 }
        [metrics]
        final = ["plant.x", "plant.y", "guidance.phase"]
        rms = ["controller.delta_r"]
        """.replace("\n        ", "\n"))
    # in processes of their own: pythonfmu FMUs run here would leave their bundled pythonfmu imported
    sweeps = {}
    for label, extra in (("reused", ()), ("fresh", ("--fresh-instances",))):
        done = run_cli("sweep", str(tmp_path / "three.toml"), "-o", str(tmp_path / label), "--serial", "--no-plots",
                       *extra)
        assert done.returncode == 1, done.stderr  # the blocked case failed
        assert not (tmp_path / label / "summary.png").exists()
        sweeps[label] = pd.read_csv(tmp_path / label / "summary.csv").drop(columns="wall_time")
    pd.testing.assert_frame_equal(sweeps["reused"], sweeps["fresh"])
    assert sweeps["reused"]["status"].tolist() == ["completed", "failed", "completed"]
    for case_id in sweeps["reused"]["case_id"]:
        reused, fresh = (tmp_path / label / "cases" / case_id / "results.csv" for label in ("reused", "fresh"))
        assert reused.read_bytes() == fresh.read_bytes()


def _pool_counts() -> tuple[int, int] | None:
    from auv_cosim.orchestrator.campaign import case

    pool = case._worker_pool
    return None if pool is None else (pool.created, pool.reused)


def test_a_dask_worker_runs_its_cases_on_the_same_instances_with_the_serial_results(system, tmp_path):
    campaign = load_campaign(write_campaign(tmp_path / "sweep.toml", """
        [grid]
        "int.x0" = [1.0, 2.0, 3.0]
        [metrics]
        final = ["int.y"]
        """))
    serial = run_campaign(campaign, tmp_path / "serial", serial=True, plot=False, say=lambda _: None)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster, \
            Client(cluster) as client:
        dask = run_campaign(campaign, tmp_path / "dask", scheduler=cluster.scheduler_address, plot=False,
                            say=lambda _: None)
        (counts,) = client.run(_pool_counts).values()
    assert counts == (3, 6)  # int, gain and crash loaded once, reset for the two later cases
    columns = ["case_id", "final.int.y", "status"]
    pd.testing.assert_frame_equal(serial.summary[columns], dask.summary[columns])
    for case_id in serial.summary["case_id"]:
        assert (tmp_path / "serial" / "cases" / case_id / "results.csv").read_bytes() == \
            (tmp_path / "dask" / "cases" / case_id / "results.csv").read_bytes()
