"""Property-based differential tests: random systems of our C FMUs through our master and the
reference master (tests/oracle/reference.py), compared bit for bit on every logged column."""

from __future__ import annotations

from pathlib import Path

import os

from hypothesis import HealthCheck, Phase, given, settings

from tests.oracle.compare import differences
from tests.oracle.systems import systems

# Fixed for CI: the same examples on every run, no example database written anywhere. Shrinking
# a failure takes minutes on a loaded machine, so it runs only with ORACLE_SHRINK=1.
EXAMPLES = int(os.environ.get("ORACLE_EXAMPLES", "60"))
ORACLE = settings(max_examples=EXAMPLES, derandomize=True, deadline=None, database=None, print_blob=False,
                  phases=[Phase.explicit, Phase.generate] + ([Phase.shrink] if os.environ.get("ORACLE_SHRINK") else []),
                  suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


def _check(system, oracle_fmus, unpacked, tmp_path_factory) -> None:
    folder = tmp_path_factory.mktemp("system")
    for path in set(oracle_fmus.values()):
        (folder / path.name).symlink_to(path)
    wiring = folder / "system.toml"
    wiring.write_text(system.toml())
    found = differences(wiring, unpacked, folder)
    assert not found, wiring.read_text() + "\n" + "\n".join(found[:10])


def test_random_systems_match_the_reference(oracle_fmus, unpacked, tmp_path_factory):
    fmus = {kind: path.name for kind, path in oracle_fmus.items()}

    @ORACLE
    @given(systems(fmus))
    def check(system):
        _check(system, oracle_fmus, unpacked, tmp_path_factory)

    check()
