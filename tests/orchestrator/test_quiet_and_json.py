"""-q and --json, honoured by the commands that ignored them; the advice a pip install gets."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.support import build_c_gain, run_cli, write_wiring


def _cli(*args: str, cwd: Path, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "auv_cosim.orchestrator", *args], capture_output=True, text=True,
                          cwd=cwd, timeout=600, env={**os.environ, **(env or {})})


@pytest.fixture(scope="module")
def laid_out(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("laid_out")
    done = _cli("examples", str(folder), "-q", cwd=folder)
    assert (done.returncode, done.stdout, done.stderr) == (0, "", "")
    return folder


def test_examples_quiet_and_json(laid_out, tmp_path):
    assert (laid_out / "examples" / "docking.toml").is_file() and (laid_out / "fmus" / "AuvPlant.fmu").is_file()
    done = _cli("examples", str(tmp_path), "--json", cwd=tmp_path)
    assert json.loads(done.stdout) == {"examples": str(tmp_path / "examples"), "fmus": str(tmp_path / "fmus")}


def test_build_quiet_prints_nothing_and_json_lists_each_fmu(tmp_path):
    done = _cli("build", "AuvController", "--out", str(tmp_path), "-q", cwd=tmp_path)
    assert (done.returncode, done.stdout) == (0, "")
    done = _cli("build", "AuvController", "--out", str(tmp_path), "--json", cwd=tmp_path)
    assert json.loads(done.stdout) == {"fmus": [{"path": str(tmp_path / "AuvController.fmu"), "problems": []}]}


def test_export_ssp_quiet_and_json(tmp_path):
    gain = build_c_gain(tmp_path, sampled=False)
    wiring = write_wiring(tmp_path / "pair.toml", f"""
        connections = ["a.y -> b.u"]
        [experiment]
        stop = 1.0
        step = 0.1
        [components.a]
        fmu = "{gain.name}"
        [components.b]
        fmu = "{gain.name}"
    """)
    quiet = _cli("export-ssp", str(wiring), "-o", str(tmp_path / "q.ssp"), "-q", cwd=tmp_path)
    assert (quiet.returncode, quiet.stdout) == (0, "") and (tmp_path / "q.ssp").is_file()
    done = _cli("export-ssp", str(wiring), "-o", str(tmp_path / "j.ssp"), "--json", cwd=tmp_path)
    assert json.loads(done.stdout) == {"ssp": str(tmp_path / "j.ssp"), "components": {"a": gain.name, "b": gain.name},
                                       "connections": 1}


def test_sweep_dry_run_json_is_json(laid_out):
    done = _cli("sweep", "examples/campaigns/docking_laws.toml", "--dry-run", "--json", cwd=laid_out)
    listing = json.loads(done.stdout)
    assert listing["done"] == 0 and listing["to_run"] == len(listing["cases"]) > 1
    assert set(listing["cases"][0]) == {"id", "name", "done", "state", "settings"}
    assert {case["state"] for case in listing["cases"]} == {"to run"}


def test_cache_and_env_json(tmp_path):
    cache = tmp_path / "cache"
    (cache / "fmus" / "item").mkdir(parents=True)
    (cache / "fmus" / "item" / "f").write_bytes(b"x" * 1000)
    listed = json.loads(_cli("cache", "list", "--json", cwd=tmp_path, env={"AUVCOSIM_CACHE": str(cache)}).stdout)
    assert [item["bytes"] for item in listed["items"]] == [1000]
    quiet = _cli("cache", "clean", "-q", cwd=tmp_path, env={"AUVCOSIM_CACHE": str(cache)})
    assert (quiet.returncode, quiet.stdout) == (0, "") and not (cache / "fmus" / "item").exists()
    env = _cli("env", "--json", cwd=tmp_path)
    if env.returncode == 0:  # a Python without a shared libpython has no env to print
        assert set(json.loads(env.stdout)) == {"LD_PRELOAD", "PYTHONHOME", "PYTHONPATH"}


def test_help_and_a_missing_wiring_file_point_to_auv_cosim_examples(tmp_path):
    assert "auv-cosim examples DIR" in run_cli("--help", cwd=tmp_path).stdout
    done = run_cli("run", "examples/docking.toml", cwd=tmp_path)
    assert done.returncode == 2
    assert done.stderr == ("auv-cosim: error: examples/docking.toml: no such wiring file "
                           "(`auv-cosim examples DIR` copies the examples into DIR)\n")
