"""Fault corpus: FMUs that crash or hang, and signals to a running `auv-cosim run`.

Each case asserts the exit status, the single line on stderr and a valid CSV
of every completed point (docs/reliability.md).
"""

from __future__ import annotations

import csv
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.support import FAULTS, ROOT, build_c_fault, run_cli, write_wiring


@pytest.fixture(scope="module")
def fault_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build_c_fault(tmp_path_factory.mktemp("fault_fmu"))


def fault_system(tmp_path: Path, fmu: Path, fault: str, at: float = 0.5, stop: float = 1.0,
                 experiment: str = "", isolate: str = "") -> Path:
    """A source feeding the faulty component, 0.1 s steps; the fault strikes in the step from t = at."""
    return write_wiring(tmp_path / "w.toml", f"""
        connections = ["source.y -> faulty.u"]
        [experiment]
        stop = {stop}
        step = 0.1
        {experiment}
        [components.source]
        fmu = "{fmu}"
        [components.faulty]
        fmu = "{fmu}"
        parameters = {{ fault = {FAULTS[fault]}, at = {at} }}
        {isolate}
        """)


def complete_rows(path: Path) -> list[list[float]]:
    """The CSV's rows after the header, each checked to be complete and numeric, times increasing."""
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["time", "source.y", "faulty.y"]
    values = [[float(v) for v in row] for row in rows[1:]]
    assert all(len(row) == 3 for row in values)
    times = [row[0] for row in values]
    assert times == sorted(times) and len(set(times)) == len(times)
    return values


@pytest.mark.parametrize("fault, how", [("segfault", "killed by SIGSEGV (Segmentation fault)"),
                                        ("abort", "killed by SIGABRT (Aborted)"),
                                        ("exit", "exited with status 3")])
def test_an_isolated_fmu_that_dies_ends_the_run_with_one_line_and_every_completed_point(
        fault_fmu, tmp_path, fault, how):
    wiring = fault_system(tmp_path, fault_fmu, fault, isolate="isolate = true")
    out = tmp_path / "out"
    done = run_cli("run", str(wiring), "-o", str(out), "-q", "--no-plots")
    assert done.returncode == 1
    assert done.stderr == (f"auv-cosim: failed: faulty: the FMU's process died in fmi2DoStep at t=0.5 s: {how}; "
                           f"results up to t=0.5 s in {out / 'results.csv'}\n")
    rows = complete_rows(out / "results.csv")
    assert [round(r[0], 9) for r in rows] == [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]  # every completed point, none lost


def test_isolate_on_the_command_line_isolates_every_component(fault_fmu, tmp_path):
    out = tmp_path / "out"
    done = run_cli("run", str(fault_system(tmp_path, fault_fmu, "segfault", at=0.2)), "-o", str(out), "-q",
                   "--no-plots", "--isolate")
    assert done.returncode == 1
    assert done.stderr.startswith("auv-cosim: failed: faulty: the FMU's process died in fmi2DoStep at t=0.2 s: "
                                  "killed by SIGSEGV")
    assert len(complete_rows(out / "results.csv")) == 3


def test_a_hung_fmu_is_stopped_by_the_call_timeout(fault_fmu, tmp_path):
    wiring = fault_system(tmp_path, fault_fmu, "hang", experiment="call_timeout = 0.5")  # isolates by default
    out = tmp_path / "out"
    done = run_cli("run", str(wiring), "-o", str(out), "-q", "--no-plots", timeout=120)
    assert done.returncode == 1
    assert done.stderr == ("auv-cosim: failed: faulty: fmi2DoStep at t=0.5 s did not return within 0.5 s "
                           "(experiment.call_timeout); its process was stopped; "
                           f"results up to t=0.5 s in {out / 'results.csv'}\n")
    assert len(complete_rows(out / "results.csv")) == 6


def test_an_explicitly_isolated_component_is_bit_for_bit_the_same_as_in_process(fault_fmu, tmp_path):
    wiring = fault_system(tmp_path, fault_fmu, "slow", at=99.0, isolate="isolate = true")
    assert run_cli("run", str(wiring), "-o", str(tmp_path / "isolated"), "-q", "--no-plots").returncode == 0
    wiring.write_text(wiring.read_text().replace("isolate = true", "isolate = false"))
    assert run_cli("run", str(wiring), "-o", str(tmp_path / "inside"), "-q", "--no-plots").returncode == 0
    assert (tmp_path / "isolated" / "results.csv").read_bytes() == (tmp_path / "inside" / "results.csv").read_bytes()


def _start(args: list[str], env: dict[str, str] | None = None) -> subprocess.Popen[str]:
    return subprocess.Popen([sys.executable, "-m", "auv_cosim.orchestrator", *args], cwd=ROOT, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)


def _wait_for(condition, what: str, limit: float = 120.0) -> None:
    deadline = time.monotonic() + limit
    while not condition():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.05)


def _handles_stop_signals(pid: int) -> bool:
    """Whether the process catches SIGHUP: the command line installs its handlers first thing."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("SigCgt:"):
            return bool(int(line.split()[1], 16) & (1 << (signal.SIGHUP - 1)))
    return False


@pytest.mark.parametrize("signum, status, said", [(signal.SIGTERM, 143, "stopped by SIGTERM"),
                                                  (signal.SIGHUP, 129, "stopped by SIGHUP"),
                                                  (signal.SIGINT, 130, "interrupted by the user")])
def test_a_stop_signal_closes_the_csv_removes_the_unpacked_ssp_and_exits_128_plus_its_number(
        fault_fmu, tmp_path, signum, status, said):
    wiring = fault_system(tmp_path, fault_fmu, "slow", at=0.0, stop=1e5)
    archive = tmp_path / "system.ssp"
    assert run_cli("export-ssp", str(wiring), "-o", str(archive)).returncode == 0
    temp = tmp_path / "temp"
    temp.mkdir()
    out = tmp_path / "out"
    process = _start(["run", str(archive), "-o", str(out), "-q", "--no-plots"], env={**os.environ, "TMPDIR": str(temp)})
    results = out / "results.csv"
    _wait_for(lambda: results.is_file() and len(results.read_text().splitlines()) > 5, "the first rows")
    assert any(temp.iterdir())  # the unpacked archive
    process.send_signal(signum)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == status
    match = re.fullmatch(rf"auv-cosim: {said} after t=([0-9.e+]+) s; results up to t=\1 s in {results}\n", stderr)
    assert match, stderr
    rows = complete_rows(results)
    assert abs(rows[-1][0] - float(match[1])) < 1e-9  # the CSV ends at the last completed point
    assert not any(temp.iterdir())


def _hung_run(tmp_path: Path, fmu: Path, isolate: str, temp: Path) -> tuple[subprocess.Popen[str], Path]:
    """A run of an .ssp archive whose FMU hangs in fmi2DoStep from t = 0.5 s, once it hangs."""
    archive = tmp_path / "system.ssp"
    assert run_cli("export-ssp", str(fault_system(tmp_path, fmu, "hang", isolate=isolate)), "-o",
                   str(archive)).returncode == 0
    out = tmp_path / "out"
    process = _start(["run", str(archive), "-o", str(out), "-q", "--no-plots"] + (["--isolate"] if isolate else []),
                     env={**os.environ, "TMPDIR": str(temp)})
    assert process.stdout.readline() == "CFault: hanging\n"
    return process, out / "results.csv"


@pytest.mark.parametrize("isolate, signum, status, said", [
    ("isolate = true", signal.SIGINT, 130, "interrupted by the user after t=0.5 s"),
    ("", signal.SIGINT, 130, "interrupted by the user after t=0.5 s while an FMU call did not return"),
    ("", signal.SIGTERM, 143, "stopped by SIGTERM after t=0.5 s while an FMU call did not return")])
def test_a_stop_signal_ends_a_run_whose_fmu_hangs(fault_fmu, tmp_path, isolate, signum, status, said):
    """Isolated, at once (the master only waits); in-process, after stopping.GRACE, since the call
    never returns to Python. Before, a hung C FMU ignored Ctrl-C forever."""
    temp = tmp_path / "temp"
    temp.mkdir()
    process, results = _hung_run(tmp_path, fault_fmu, isolate, temp)
    process.send_signal(signum)
    _, stderr = process.communicate(timeout=30)
    assert process.returncode == status
    assert stderr == f"auv-cosim: {said}; results up to t=0.5 s in {results}\n"
    assert [round(r[0], 9) for r in complete_rows(results)] == [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
    assert not any(temp.iterdir())  # the unpacked archive is removed, also when the process is ended where it is


@pytest.mark.parametrize("delay", [0.0, 0.2])
def test_ctrl_c_during_start_up_is_one_line_and_exit_130(fault_fmu, tmp_path, delay):
    """While modules are imported and FMUs loaded: no traceback (before, 42 lines)."""
    process = _start(["run", str(fault_system(tmp_path, fault_fmu, "slow", at=0.0, stop=1e5)), "-o",
                      str(tmp_path / "out"), "-q", "--no-plots"])
    _wait_for(lambda: _handles_stop_signals(process.pid), "the signal handlers")
    time.sleep(delay)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 130
    assert len(stderr.splitlines()) == 1 and stderr.startswith("auv-cosim: interrupted"), stderr


def test_isolation_carries_every_fmi_type_and_event_bit_for_bit(tmp_path):
    """Strings travel pickled, the numbers through the shared block, a discard with a request to
    terminate and its last successful time are forwarded: the results equal the in-process run's."""
    from auv_cosim.orchestrator import load_wiring, run
    from tests.support import build_c_types

    fmu = build_c_types(tmp_path, sampled=False)
    wiring = load_wiring(write_wiring(tmp_path / "w.toml", f"""
        connections = [{", ".join(f'"src.{v}_out -> a.{v}_in"' for v in ("r", "i", "b", "s", "e"))}]
        [experiment]
        stop = 1.0
        step = 0.1
        [components.src]
        fmu = "{fmu}"
        parameters = {{ label = 'say "hi", then', mode = "Slow" }}
        [components.a]
        fmu = "{fmu}"
        parameters = {{ k = 3.0, stop_at = 0.35 }}
        [[events]]
        time = 0.2
        set = {{ "src.r_in" = 1.5, "src.i_in" = 4, "src.b_in" = true, "src.s_in" = "x,y", "src.e_in" = "Fast" }}
        """))
    inside = run(wiring, tmp_path / "inside", say=lambda _: None)
    isolated = run(wiring, tmp_path / "isolated", say=lambda _: None, isolate=True)
    assert inside.status == isolated.status == "stopped", isolated.message
    assert isolated.end_time == 0.35
    text = isolated.csv.read_text()
    assert text == inside.csv.read_text() and "x,y" in text and "10" in text


@pytest.mark.parametrize("experiment, isolate, key, message", [
    ("call_timeout = 0", "", "experiment.call_timeout", "must be > 0 s, got 0 (leave it out for no limit)"),
    ("", 'isolate = "yes"', "components.faulty.isolate", "expected true or false, got 'yes'")])
def test_isolation_settings_are_checked(fault_fmu, tmp_path, experiment, isolate, key, message):
    from auv_cosim.orchestrator import load_wiring
    from auv_cosim.orchestrator.errors import WiringError

    wiring = fault_system(tmp_path, fault_fmu, "slow", experiment=experiment, isolate=isolate)
    with pytest.raises(WiringError) as caught:
        load_wiring(wiring)
    assert str(caught.value) == f"{wiring}: {key}: {message}"


def test_each_row_is_in_the_file_as_soon_as_it_is_observed(tmp_path):
    """Handed to the kernel before the master calls a component again: a crash then costs no row."""
    from auv_cosim.orchestrator.results.observers import CsvObserver

    observer = CsvObserver(tmp_path / "results.csv")
    observer.start(["a.y", "a.s"])
    for k in range(5):
        observer.observe(0.1 * k, [float(k), f"x,{k}"])
        assert (tmp_path / "results.csv").read_text().splitlines() == ["time,a.y,a.s"] + [
            f'{float(f"{0.1 * i:.15g}")!r},{float(i)!r},"x,{i}"' for i in range(k + 1)]
    observer.finish()
    assert observer.written_until == 0.1 * 4 and observer.rows == 5


def test_a_run_finished_while_a_row_is_being_logged_keeps_the_whole_rows(tmp_path):
    """A second stop signal's handler finishes the CSV at any moment of the master's work
    (orchestrator/core/stopping.py), here in the middle of taking a row's values."""
    from auv_cosim.orchestrator.results.observers import CsvObserver

    observer = CsvObserver(tmp_path / "results.csv")
    observer.start(["a.y", "a.z"])
    for k in range(3):
        observer.observe(0.1 * k, [1.0, 2.0])

    def values_of_a_row_cut_by_the_handler():
        observer.finish()
        yield from (3.0, 4.0)

    observer.observe(0.3, values_of_a_row_cut_by_the_handler())
    assert (tmp_path / "results.csv").read_text().splitlines() == ["time,a.y,a.z", "0.0,1.0,2.0", "0.1,1.0,2.0",
                                                                     "0.2,1.0,2.0"]
