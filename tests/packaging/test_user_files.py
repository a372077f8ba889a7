"""The test suite keeps out of the user's files: caches and home point into a temporary folder."""

from __future__ import annotations

import subprocess
import sys
import tempfile
from pathlib import Path

from auv_cosim.orchestrator.cache import cache_root
from tests.conftest import SESSION_HOME


def test_the_fmu_cache_is_the_sessions_own() -> None:
    assert cache_root().is_relative_to(SESSION_HOME)
    assert SESSION_HOME.is_relative_to(Path(tempfile.gettempdir()))


def test_a_child_process_inherits_the_sessions_cache() -> None:
    done = subprocess.run([sys.executable, "-c", "from auv_cosim.orchestrator.cache import cache_root; "
                           "import pathlib; print(cache_root()); print(pathlib.Path.home())"],
                          capture_output=True, text=True, check=True)
    cache, home = (Path(line) for line in done.stdout.splitlines())
    assert cache.is_relative_to(SESSION_HOME) and home.is_relative_to(SESSION_HOME)
