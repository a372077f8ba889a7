"""The oracle's FMUs, built once per session, and a temporary FMU cache for the master."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from tests.oracle.fmus import build_all


@pytest.fixture(scope="session")
def oracle_fmus(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    return build_all(tmp_path_factory.mktemp("oracle_fmus"))


@pytest.fixture(scope="session")
def unpacked(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Where the reference unpacks the FMUs (its own folder: it shares nothing with the master)."""
    return tmp_path_factory.mktemp("oracle_unpacked")


@pytest.fixture(scope="package", autouse=True)
def fmu_cache(tmp_path_factory: pytest.TempPathFactory):
    """The master unpacks into a temporary cache, never into the home folder; the tests after
    this package see the environment as it was."""
    before = os.environ.get("AUVCOSIM_CACHE")
    os.environ["AUVCOSIM_CACHE"] = str(tmp_path_factory.mktemp("oracle_cache"))
    yield
    if before is None:
        del os.environ["AUVCOSIM_CACHE"]
    else:
        os.environ["AUVCOSIM_CACHE"] = before
