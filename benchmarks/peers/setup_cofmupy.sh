#!/bin/sh
# CoFmuPy (PyPI `cofmupy`) in a venv of its own, benchmarks/.venv-cofmupy (gitignored):
# it pins fmpy 0.3.20 and pythonfmu 0.6.3, ours are 0.3.32 and 0.7.0, so it never goes
# into the project's own environment. benchmarks/run.py calls this when the venv is missing;
# rerun it by hand to rebuild (`rm -rf benchmarks/.venv-cofmupy` first).
set -e
venv="$(cd "$(dirname "$0")/.." && pwd)/.venv-cofmupy"
"${PYTHON:-python3}" -m venv "$venv"
"$venv/bin/pip" install -q --disable-pip-version-check "cofmupy==${COFMUPY_VERSION:-1.0.0}" 2>&1 \
  | grep -v "^WARNING: Location .* is ignored" || true
"$venv/bin/python" -c "import cofmupy, fmpy; print('cofmupy', cofmupy.__version__, 'fmpy', fmpy.__version__)"
