"""The docking example, wired to the session's FMUs, for the Python API's tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.support import ROOT


@pytest.fixture
def docking(built_fmus: Path, tmp_path: Path) -> Path:
    text = (ROOT / "examples" / "docking.toml").read_text().replace('"../fmus/', f'"{built_fmus.as_posix()}/')
    path = tmp_path / "docking.toml"
    path.write_text(text)
    return path
