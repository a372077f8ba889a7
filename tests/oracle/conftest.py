"""The oracle's FMUs, built once per session (tests/conftest.py keeps the FMU cache temporary)."""

from __future__ import annotations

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
