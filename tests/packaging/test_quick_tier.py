"""The quick tier's list names modules that exist, so that a renamed module cannot slip into it unseen."""

from __future__ import annotations

from tests.conftest import ROOT, SLOW_MODULES


def test_every_slow_module_exists() -> None:
    assert sorted(m for m in SLOW_MODULES if not (ROOT / m).is_file()) == []
