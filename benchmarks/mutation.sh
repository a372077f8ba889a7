#!/bin/sh
# Mutation testing of the execution core with mutmut 2.5.1 from PyPI (not run in CI).
#
#   benchmarks/mutation.sh [MODULE ...]     default: orchestrator/core/algorithm.py orchestrator/core/execution.py
#
# mutmut 2 mutates the files in place, one mutant at a time, so this runs in a scratch copy of
# HEAD (a detached git worktree with its own venv) and never touches the working tree. Each
# mutant runs the core's own tests of stepping and exchange plus the oracle
# (tests/oracle, 20 random systems: ORACLE_EXAMPLES), stopping at the first failure.
# The results stay in the scratch copy's .mutmut-cache: `mutmut results` and `mutmut show ID`
# there list the survivors. About 20 s a mutant on a quiet machine with two cores.
set -eu
root=$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)
scratch=${MUTATION_DIR:-$(mktemp -d /tmp/auv-cosim-mutation.XXXXXX)}
[ -d "$scratch/.git" ] || [ -f "$scratch/.git" ] || git -C "$root" worktree add --detach "$scratch" HEAD
cd "$scratch"
[ -x .venv/bin/mutmut ] || { python3 -m venv .venv && .venv/bin/pip install -q -e '.[test]' 'mutmut==2.5.1'; }
modules=${*:-orchestrator/core/algorithm.py orchestrator/core/execution.py}
tests="tests/oracle/test_modes.py tests/orchestrator/test_master.py tests/orchestrator/test_algebraic_loops.py
       tests/orchestrator/test_generic_master.py tests/oracle/test_differential.py"
for module in $modules; do
    .venv/bin/mutmut run --paths-to-mutate "$module" --tests-dir tests \
        --runner "env ORACLE_EXAMPLES=20 $scratch/.venv/bin/python -m pytest -x -q -p no:cacheprovider $(echo $tests)" || true
    .venv/bin/mutmut results
done
echo "scratch copy: $scratch (remove with: git -C $root worktree remove --force $scratch)"
