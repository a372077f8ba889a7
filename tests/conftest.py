"""Shared fixtures: FMUs built once per session, and a session that stays out of the user's files."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from tests.support import build_c_gain, build_test_fmu

ROOT = Path(__file__).resolve().parents[1]

# Every cache and configuration folder that our code, matplotlib or a child process might write
# under the home folder points into one temporary folder instead, set before anything is imported
# and inherited by every subprocess the tests start (the CLI, isolated workers, campaign workers).
SESSION_HOME = Path(tempfile.mkdtemp(prefix="auvcosim-tests-"))
for variable, folder in (("AUVCOSIM_CACHE", "cache/auv-cosim"), ("XDG_CACHE_HOME", "cache"),
                         ("XDG_CONFIG_HOME", "config"), ("MPLCONFIGDIR", "config/matplotlib"), ("HOME", "home")):
    os.environ[variable] = str(SESSION_HOME / folder)
    (SESSION_HOME / folder).mkdir(parents=True, exist_ok=True)


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    shutil.rmtree(SESSION_HOME, ignore_errors=True)


# The developer's quick tier is `pytest -m "not slow"`; the README's command runs everything. These
# modules took most of the suite's time (pytest --durations=0): whole missions, other masters, a C
# host, a wheel install, every documented command, campaigns, crash and fault runs, figure sets.
SLOW_MODULES = {
    "tests/interop/test_other_masters.py", "tests/mission/test_docking.py", "tests/interop/test_c_host.py",
    "tests/packaging/test_install.py", "tests/docs/test_docs_commands.py", "tests/campaign/test_execution.py",
    "tests/reliability/test_faults.py", "tests/orchestrator/test_crosscheck.py",
    "tests/reliability/test_durability.py", "tests/api/test_formats.py", "tests/guidance/test_guidance_figures.py",
    "tests/reliability/test_bad_input_surfaces.py", "tests/orchestrator/test_quiet_and_json.py",
    "tests/campaign/test_damaged_store.py", "tests/api/test_notebook.py", "tests/orchestrator/test_cli.py",
    "tests/guidance/test_field_figures.py", "tests/docs/test_core_figures.py",
    "tests/reliability/test_environment.py", "tests/fmi/test_our_fmus.py",
    "tests/mission/test_thesis_geometry_docking.py", "tests/reliability/test_numeric_edges.py",
    "tests/interop/test_replace_controller.py", "tests/reliability/test_fuzz_readers.py",
}


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        if Path(item.fspath).relative_to(ROOT).as_posix() in SLOW_MODULES:
            item.add_marker(pytest.mark.slow)


@pytest.fixture(scope="session")
def test_fmus(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Small FMUs with analytic behaviour: pythonfmu gain and integrator, C gains."""
    out = tmp_path_factory.mktemp("test_fmus")
    fmus = {name: build_test_fmu(name, out) for name in ("auvcosim_test_gain", "auvcosim_test_integrator")}
    fmus["CGain"] = build_c_gain(out, sampled=False)
    fmus["CSampledGain"] = build_c_gain(out, sampled=True)
    fmus["CGainRad"] = build_c_gain(out, sampled=False, unit="rad", identifier="CGainRad")
    fmus["CGainDeg"] = build_c_gain(out, sampled=False, unit="deg", identifier="CGainDeg")
    return fmus


@pytest.fixture(scope="session")
def built_fmus(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Our three FMUs, built by the CLI in a separate process, as a user would."""
    out = tmp_path_factory.mktemp("fmus")
    subprocess.run([sys.executable, "-m", "auv_cosim.orchestrator", "build", "--out", str(out)], check=True,
                   capture_output=True, text=True, cwd=ROOT)
    return out
