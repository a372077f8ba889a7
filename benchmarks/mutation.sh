#!/bin/sh
# Mutation testing of the execution core with mutmut 2.5.1 from PyPI (not run in CI).
#
#   benchmarks/mutation.sh [MODULE ...]     default: the exchange, algorithm and execution modules of orchestrator/core
#
# mutmut 2 mutates the files in place, one mutant at a time, so this runs in a scratch copy of
# HEAD (a detached git worktree with its own venv) and never touches the working tree. Each
# mutant runs the core's own tests (tests/orchestrator) and the oracle (tests/oracle, 20 random
# systems: ORACLE_EXAMPLES), stopping at the first failure. A narrower runner (the stepping,
# event and loop tests only) leaves execution.py's messages, progress and termination paths
# untested, and their mutants survive.
# The results stay in the scratch copy's .mutmut-cache: `mutmut results` and `mutmut show ID`
# there list the survivors. A surviving mutant costs one whole run of those tests.
set -eu
root=$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)
scratch=${MUTATION_DIR:-$(mktemp -d /tmp/auv-cosim-mutation.XXXXXX)}
[ -d "$scratch/.git" ] || [ -f "$scratch/.git" ] || git -C "$root" worktree add --detach "$scratch" HEAD
cd "$scratch"
[ -x .venv/bin/mutmut ] || { python3 -m venv .venv && .venv/bin/pip install -q -e '.[test]' 'mutmut==2.5.1'; }
modules=${*:-orchestrator/core/exchange.py orchestrator/core/algorithm.py orchestrator/core/execution.py}
# the oracle's hand-written cases first (they kill most mutants in seconds), then the core's own tests
tests="tests/oracle/test_modes.py tests/orchestrator tests/oracle/test_differential.py"
for module in $modules; do
    .venv/bin/mutmut run --paths-to-mutate "$module" --tests-dir tests \
        --runner "env ORACLE_EXAMPLES=20 $scratch/.venv/bin/python -m pytest -x -q -p no:cacheprovider $(echo $tests)" || true
    .venv/bin/mutmut results
done
echo "scratch copy: $scratch (remove with: git -C $root worktree remove --force $scratch)"
