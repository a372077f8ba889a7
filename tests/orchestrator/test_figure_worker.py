"""A run's figures come from a worker process (orchestrator/results/figure_worker.py) and are the figures,
the order and the errors of drawing them in the master's process."""

from __future__ import annotations

from pathlib import Path

import pytest

from auv_cosim.orchestrator.results import figure_worker
from auv_cosim.orchestrator import load_wiring, prepare, run
from auv_cosim.orchestrator.results.figure_worker import FigureWorker, draw_figures
from tests.support import GAIN_LOOP, build_c_gain, run_cli, write_wiring


@pytest.fixture()
def finished_run(tmp_path, monkeypatch):
    monkeypatch.setattr(figure_worker, "_core_to_spare", lambda: True)  # a worker however busy the machine
    build_c_gain(tmp_path, sampled=True)
    wiring = load_wiring(write_wiring(tmp_path / "loop.toml", GAIN_LOOP))
    result = run(wiring, tmp_path / "run", say=lambda text: None)
    return result.csv, prepare(wiring), tmp_path


def test_the_worker_draws_the_files_the_master_would_byte_for_byte(finished_run):
    csv, system, tmp_path = finished_run
    for folder in ("here", "there"):
        (tmp_path / folder).mkdir()
    here = draw_figures(csv, system, tmp_path / "here", None, parallel=False)
    worker = FigureWorker(None)
    there = worker.draw(csv, system, tmp_path / "there")
    assert [p.name for p in there] == [p.name for p in here] == ["a.png", "b.png"]
    assert all(a.read_bytes() == b.read_bytes() for a, b in zip(here, there))


def test_a_worker_that_died_leaves_the_figures_to_the_master(finished_run):
    csv, system, tmp_path = finished_run
    worker = FigureWorker(None)
    worker._process.kill()
    (tmp_path / "out").mkdir()
    assert [p.name for p in worker.draw(csv, system, tmp_path / "out")] == ["a.png", "b.png"]
    assert (tmp_path / "out" / "b.png").is_file()


def test_an_error_in_the_worker_is_the_masters_one_line(tmp_path):
    build_c_gain(tmp_path, sampled=True)
    wiring = write_wiring(tmp_path / "loop.toml", GAIN_LOOP + '    [output]\n    figures = "docking"\n')
    done = run_cli("run", str(wiring), "-o", str(tmp_path / "out"))
    assert done.returncode == 2, done.stderr
    assert done.stderr.strip().splitlines()[-1] == (
        f'auv-cosim: error: {wiring}: output.figures = "docking" needs a plant component with outputs x, y, z, '
        "psi, theta, u and a guidance component with outputs psi_d, theta_d, u_d, cross_track_error")
    assert "Traceback" not in done.stderr
    assert (tmp_path / "out" / "results.csv").is_file() and (tmp_path / "out" / "a.png").is_file()
