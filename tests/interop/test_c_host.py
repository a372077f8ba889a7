"""Our FMUs in a C host: with `auv-cosim env`'s settings the plant gives the numbers the Python master
gives, and every FMU, two instances at a time, lets the host exit normally, run after run."""

from __future__ import annotations

import os
import shlex
import subprocess
import sys
import zipfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pandas as pd
import pytest

from auv_cosim.orchestrator.slaves.description import read_fmu
from auv_cosim.orchestrator.results.observers import grid_time
from tests.support import FMPY_HEADERS, ROOT, run_cli, write_wiring

HERE = Path(__file__).parent
STARTS = {"x0": -10.0, "u0": 1.3, "n": 1034.5, "delta_r": 0.1745, "delta_s": -0.05}
OUTPUTS = ["x", "y", "z", "theta", "psi", "u", "r"]
STEP, STEPS = 0.05, 40


@pytest.fixture(scope="module")
def host(tmp_path_factory) -> Path:
    executable = tmp_path_factory.mktemp("host") / "host"
    subprocess.run(["gcc", "-std=c11", "-D_POSIX_C_SOURCE=200809L", "-O2", "-Wall", "-Wextra", "-Werror",
                    f"-I{FMPY_HEADERS}", str(HERE / "c" / "host.c"), "-o", str(executable), "-ldl"], check=True)
    return executable


def fmu_args(fmu: Path, unpacked: Path, starts: dict[str, float] = STARTS,
             outputs: list[str] = OUTPUTS) -> list[str]:
    """The host's six arguments for one FMU, unzipped into unpacked."""
    info = read_fmu(fmu)
    refs = {name: info.variables[name].value_reference for name in (*starts, *outputs)}
    return [str(unpacked / "binaries" / "linux64" / f"{info.identifier}.so"), info.identifier, info.guid,
            (unpacked / "resources").as_uri(), ",".join(f"{refs[name]}={value!r}" for name, value in starts.items()),
            ",".join(str(refs[name]) for name in outputs)]


def host_command(host: Path, *fmus: list[str], steps: int = STEPS, instances: int = 1) -> list[str]:
    return [str(host), repr(STEP), str(steps), str(instances), *(arg for fmu in fmus for arg in fmu)]


def unpack(fmu: Path, folder: Path) -> Path:
    with zipfile.ZipFile(fmu) as archive:
        archive.extractall(folder / fmu.stem)
    return folder / fmu.stem


def test_plant_in_a_c_host_gives_the_python_masters_numbers(built_fmus, host, tmp_path):
    fmu = built_fmus / "AuvPlant.fmu"
    command = shlex.join(host_command(host, fmu_args(fmu, unpack(fmu, tmp_path))))
    env_command = shlex.join([sys.executable, "-m", "auv_cosim.orchestrator", "env"])
    done = subprocess.run(["bash", "-c", f'eval "$({env_command})" && {command}'], capture_output=True, text=True,
                          cwd=ROOT, timeout=300)
    assert done.returncode == 0, done.stderr
    rows = [[float(value) for value in line.split()] for line in done.stdout.splitlines()]
    assert len(rows) == STEPS + 1

    parameters = ", ".join(f"{name} = {value!r}" for name, value in STARTS.items())
    wiring = write_wiring(tmp_path / "plant.toml", f"""
        [experiment]
        stop = {STEP * STEPS!r}
        step = {STEP!r}
        [components.plant]
        fmu = "{fmu}"
        parameters = {{ {parameters} }}
        [output]
        log = [{", ".join(f'"plant.{name}"' for name in OUTPUTS)}]
        """)
    assert run_cli("run", str(wiring), "-o", str(tmp_path / "python"), "-q", "--no-plots").returncode == 0
    python = pd.read_csv(tmp_path / "python" / "results.csv")
    assert [grid_time(row[0]) for row in rows] == python["time"].tolist()  # the CSV writes times as on the grid
    for i, name in enumerate(OUTPUTS, start=1):
        assert [row[i] for row in rows] == python[f"plant.{name}"].tolist(), name  # the same numbers, bit for bit
    assert rows[-1][OUTPUTS.index("psi") + 1] < -0.01  # and a turn to port: the rudder acted


def test_without_the_settings_the_host_cannot_resolve_python(built_fmus, host, tmp_path):
    fmu = built_fmus / "AuvPlant.fmu"
    done = subprocess.run(host_command(host, fmu_args(fmu, unpack(fmu, tmp_path))), capture_output=True, text=True,
                          env={"PATH": "/usr/bin:/bin"}, timeout=60)
    assert done.returncode == 2
    assert "undefined symbol: _Py" in done.stderr


def test_env_prints_the_libpython_home_and_packages_of_this_installation():
    done = run_cli("env", "--format", "env")
    assert done.returncode == 0
    settings = dict(line.split("=", 1) for line in done.stdout.splitlines())
    assert sorted(settings) == ["LD_PRELOAD", "PYTHONHOME", "PYTHONPATH"]
    assert Path(settings["LD_PRELOAD"]).is_file() and "libpython3" in settings["LD_PRELOAD"]
    assert (Path(settings["PYTHONHOME"]) / "lib").is_dir()
    folders = [Path(p) for p in settings["PYTHONPATH"].split(":")]
    assert any((folder / "pythonfmu").is_dir() and (folder / "numpy").is_dir() for folder in folders)
    shell = run_cli("env").stdout.splitlines()
    assert [line.split("=", 1)[0] for line in shell if not line.startswith("#")] == [
        "export LD_PRELOAD", "export PYTHONHOME", "export PYTHONPATH"]


RUNS = 50
# Per FMU: start values, two outputs, and what they must show after a few steps.
EXIT_CASES = {
    "AuvPlant": ({"u0": 1.3, "n": 1034.5}, ["x", "u"], lambda x, u: x > 0.0 and u > 1.0),  # moving north
    "AuvController": ({"psi_d": 0.5, "u": 1.5, "u_d": 1.5}, ["delta_r", "n"],
                      lambda delta_r, n: delta_r < 0.0 and n > 0.0),  # rudder to starboard, toward psi_d > psi
    "AuvGuidance": ({"x": -100.0, "y": 20.0, "z": 5.0, "u": 1.5}, ["distance_to_dock", "z_d"],
                    lambda distance, z_d: distance > 50.0 and z_d >= 0.0),  # planned from that fix, far out
}


def run_repeatedly(command: list[str], runs: int) -> list[subprocess.CompletedProcess[str]]:
    """The host run `runs` times, two at a time, with `auv-cosim env`'s settings."""
    settings = dict(line.split("=", 1) for line in run_cli("env", "--format", "env").stdout.splitlines())
    env = {**os.environ, **settings, "OPENBLAS_NUM_THREADS": "1"}

    def run_host(_: int) -> subprocess.CompletedProcess[str]:
        return subprocess.run(command, capture_output=True, text=True, env=env, timeout=300)

    with ThreadPoolExecutor(max_workers=2) as pool:
        done = list(pool.map(run_host, range(runs)))
    assert [run.returncode for run in done] == [0] * runs, [run.stderr[-300:] for run in done if run.returncode]
    assert len({run.stdout for run in done}) == 1  # every run gives the same numbers
    return done


@pytest.mark.parametrize("identifier", sorted(EXIT_CASES))
def test_two_instances_and_a_normal_exit_in_50_of_50_runs(built_fmus, host, tmp_path, identifier):
    """pythonfmu 0.7.0's binary corrupted the heap at exit (components/fmi/exit_order.py): before the
    fix this host got SIGABRT or SIGSEGV in most runs of the plant and the guidance."""
    fmu = built_fmus / f"{identifier}.fmu"
    starts, outputs, plausible = EXIT_CASES[identifier]
    command = host_command(host, fmu_args(fmu, unpack(fmu, tmp_path), starts, outputs), steps=4, instances=2)
    runs = run_repeatedly(command, RUNS)
    rows = [[float(value) for value in line.split()] for line in runs[0].stdout.splitlines()]
    assert len(rows) == 5
    assert all(row[1:3] == row[3:5] for row in rows)  # the second instance gives the first one's numbers
    assert plausible(*rows[-1][1:3])


def test_our_three_fmus_in_one_c_host_exit_normally_in_20_of_20_runs(built_fmus, host, tmp_path):
    """The plant, loaded first, owns the interpreter; the controller then imports scipy, whose C++ static
    destructors must not run before Python is finalized (8 of 30 runs segfaulted when each FMU's
    finalizer was registered only at its own first instance)."""
    order = ["AuvPlant", "AuvController", "AuvGuidance"]
    fmus = [fmu_args(built_fmus / f"{name}.fmu", unpack(built_fmus / f"{name}.fmu", tmp_path), *EXIT_CASES[name][:2])
            for name in order]
    runs = run_repeatedly(host_command(host, *fmus, steps=4), 20)
    last = [float(value) for value in runs[0].stdout.splitlines()[-1].split()]
    for i, name in enumerate(order):
        assert EXIT_CASES[name][2](*last[1 + 2 * i:3 + 2 * i]), name
