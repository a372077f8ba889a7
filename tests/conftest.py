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
