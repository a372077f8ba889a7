"""After a plain, non-editable `pip install .`, every documented command works from an empty folder:
nothing may depend on the repository's layout (docs/packaging.md)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

from tests.support import ROOT


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """A fresh virtual environment with auv-cosim installed from a wheel built here; its
    dependencies are this environment's (a .pth file), so the test needs no network."""
    venv = tmp_path_factory.mktemp("venv")
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    python = venv / "bin" / "python"
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          check=True, capture_output=True, text=True).stdout.strip()
    Path(site, "dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    source = tmp_path_factory.mktemp("source") / "auv-cosim"  # pip builds in the tree: not in ours
    shutil.copytree(ROOT, source, ignore=shutil.ignore_patterns(".git", ".venv", "build", "out", "fmus", "*.egg-info",
                                                                "__pycache__", ".pytest_cache"))
    subprocess.run([str(python), "-m", "pip", "install", "-q", "--no-deps", str(source)],
                   check=True, capture_output=True, text=True, cwd=venv)
    return venv


def _cli(venv: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    return subprocess.run([str(venv / "bin" / "auv-cosim"), *args], capture_output=True, text=True, cwd=cwd,
                          env=env, timeout=600)


def test_the_wheel_is_one_import_package_with_no_generic_top_level_names(installed):
    python = installed / "bin" / "python"
    site = Path(subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               check=True, capture_output=True, text=True).stdout.strip())
    assert (site / "auv_cosim" / "components" / "plant" / "dynamics.py").is_file()
    assert not (site / "components").exists() and not (site / "orchestrator").exists()
    assert (site / "auv_cosim" / "examples" / "validation" / "AuvPlant" / "rudder_step" / "AuvPlant_ref.csv").is_file()


def test_build_examples_run_and_validate_work_from_an_empty_folder(installed, tmp_path):
    built = _cli(installed, "build", cwd=tmp_path)
    assert built.returncode == 0, built.stderr
    assert (tmp_path / "fmus" / "AuvGuidance.fmu").is_file()

    work = tmp_path / "work"
    copied = _cli(installed, "examples", str(work), cwd=tmp_path)
    assert copied.returncode == 0, copied.stderr
    assert (work / "fmus" / "AuvPlant.fmu").is_file() and (work / "examples" / "docking.toml").is_file()

    ran = _cli(installed, "run", "examples/turning_circle.toml", "--stop", "2", "--no-plots", cwd=work)
    assert ran.returncode == 0, ran.stderr
    assert "completed: 40 steps to t=2 s" in ran.stdout

    case = work / "examples" / "validation" / "AuvPlant" / "rudder_step"
    checked = _cli(installed, "validate", "fmus/AuvPlant.fmu", "--input", str(case / "AuvPlant_in.csv"),
                   "--reference", str(case / "AuvPlant_ref.csv"), cwd=work)
    assert checked.returncode == 0, checked.stdout + checked.stderr
    assert "PASS" in checked.stdout

    schema = work / "examples" / "wiring.schema.json"  # beside the examples, for an editor's #:schema line
    assert json.loads(schema.read_text()) == json.loads(_cli(installed, "schema", cwd=work).stdout)
    api = ("import auv_cosim; r = auv_cosim.simulate('examples/turning_circle.toml', stop=1.0, output='out/api'); "
           "print(r.status, len(r.df), r.units['plant.u'])")
    from_python = subprocess.run([str(installed / "bin" / "python"), "-c", api], capture_output=True, text=True,
                                 cwd=work, timeout=300)
    assert from_python.stdout.split() == ["completed", "21", "m/s"], from_python.stderr
