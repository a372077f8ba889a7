"""No failed run exits 0 and no crash loses a completed row (orchestrator/supervisor.py).

An FMU that segfaults, aborts or exits in the master's process, and a Python
component that calls sys.exit or os._exit, raises SystemExit or
KeyboardInterrupt, in process or under --isolate: exit 1, one line naming the
component, the call and the time, and a CSV of every completed point.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tests.reliability.test_faults import complete_rows, fault_system
from tests.support import build_c_fault, run_cli, write_wiring


@pytest.fixture(scope="module")
def fault_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build_c_fault(tmp_path_factory.mktemp("fault_fmu"))


@pytest.mark.parametrize("fault, how", [("segfault", "killed by SIGSEGV (Segmentation fault)"),
                                        ("abort", "killed by SIGABRT (Aborted)"),
                                        ("exit", "exited with status 3")])
@pytest.mark.parametrize("stop", [2.0, 2000.0])  # a short run (all its rows were lost), a long one
def test_an_fmu_that_dies_in_the_process_costs_no_row_and_says_where_in_one_line(
        fault_fmu, tmp_path, fault, how, stop):
    at = stop / 2
    out = tmp_path / "out"
    done = run_cli("run", str(fault_system(tmp_path, fault_fmu, fault, at=at, stop=stop)), "-o", str(out), "-q",
                   "--no-plots")
    assert done.returncode == 1
    assert done.stderr == (f"auv-cosim: failed: faulty: the run's process died in fmi2DoStep at t={at:g} s: {how}; "
                           f"results up to t={at:g} s in {out / 'results.csv'}\n")
    rows = complete_rows(out / "results.csv")
    assert len(rows) == round(at / 0.1) + 1  # t = 0, 0.1, ..., at: every completed point
    assert abs(rows[-1][0] - at) < 1e-9


def test_a_process_killed_from_outside_keeps_every_row_written(fault_fmu, tmp_path):
    """SIGKILL to the run's own process (the child): the parent says so and the CSV is whole."""
    out = tmp_path / "out"
    wiring = fault_system(tmp_path, fault_fmu, "slow", at=0.0, stop=1e5)
    process = subprocess.Popen([sys.executable, "-m", "auv_cosim.orchestrator", "run", str(wiring), "-o", str(out),
                                "-q", "--no-plots"], stderr=subprocess.PIPE, text=True)
    results = out / "results.csv"
    deadline = time.monotonic() + 120
    while not (results.is_file() and len(results.read_text().splitlines()) > 5):
        assert time.monotonic() < deadline
        time.sleep(0.05)
    child = int(Path(f"/proc/{process.pid}/task/{process.pid}/children").read_text().split()[0])
    os.kill(child, signal.SIGKILL)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 1
    assert stderr.startswith("auv-cosim: failed: faulty: the run's process died in fmi2DoStep at t=")
    assert ": killed by SIGKILL (Killed); results up to t=" in stderr and len(stderr.splitlines()) == 1
    rows = complete_rows(results)
    assert f"results up to t={rows[-1][0]:g} s in {results}\n" in stderr


COMPONENT = '''
import os
import sys

from auv_cosim.components.fmi.ports import input_port, output_port
from auv_cosim.components.fmi.slave import CoreSlave

FAULT = {fault!r}
if FAULT == "sys.exit(4) at import":
    sys.exit(4)
if FAULT == "os._exit(0) at import":
    os._exit(0)


class Faulty(CoreSlave):
    description = "y = u, until the step from t = 1 s"
    ports = (input_port("u", "1", 0.0), output_port("y", "1", depends_on=("u",)))

    def create_core(self):
        return None

    def update_outputs(self):
        self.y = self.u

    def advance(self, t, h):
        if t < 1.0 - 1e-9:
            return
        if FAULT == "sys.exit(0)":
            sys.exit(0)
        if FAULT == "sys.exit(3)":
            sys.exit(3)
        if FAULT == "raise SystemExit":
            raise SystemExit
        if FAULT == "raise KeyboardInterrupt":
            raise KeyboardInterrupt
        if FAULT == "os._exit(0)":
            os._exit(0)
        if FAULT == "os._exit(5)":
            os._exit(5)
        if FAULT == "endless loop":
            while True:
                pass
        if FAULT == "sleep":
            import time
            time.sleep(1000)
'''


def python_system(tmp_path: Path, fmu: Path, fault: str, experiment: str = "") -> Path:
    (tmp_path / "faulty.py").write_text(COMPONENT.format(fault=fault))
    return write_wiring(tmp_path / "w.toml", f"""
        connections = ["source.y -> faulty.u"]
        [experiment]
        stop = 3.0
        step = 0.5
        {experiment}
        [components.source]
        fmu = "{fmu}"
        [components.faulty]
        python = "faulty.py:Faulty"
        """)


@pytest.mark.parametrize("isolate", [[], ["--isolate"]])
@pytest.mark.parametrize("fault, what", [("sys.exit(0)", "do_step at t=1 s called sys.exit(0)"),
                                         ("sys.exit(3)", "do_step at t=1 s called sys.exit(3)"),
                                         ("raise SystemExit", "do_step at t=1 s called sys.exit()"),
                                         ("raise KeyboardInterrupt", "do_step at t=1 s raised KeyboardInterrupt"),
                                         ("os._exit(0)", "the run's process died in do_step at t=1 s: "
                                                         "exited with status 0"),
                                         ("os._exit(5)", "the run's process died in do_step at t=1 s: "
                                                         "exited with status 5")])
def test_a_python_component_that_ends_the_process_fails_the_run_with_every_row(
        fault_fmu, tmp_path, fault, what, isolate):
    out = tmp_path / "out"
    done = run_cli("run", str(python_system(tmp_path, fault_fmu, fault)), "-o", str(out), "-q", "--no-plots",
                   *isolate)
    assert done.returncode == 1
    assert done.stderr == (f"auv-cosim: failed: faulty: {what}; results up to t=1 s in {out / 'results.csv'}\n")
    assert [r[0] for r in complete_rows_of(out / "results.csv")] == [0.0, 0.5, 1.0]


def complete_rows_of(path: Path) -> list[list[float]]:
    lines = path.read_text().splitlines()
    assert lines[0] == "time,source.y,faulty.y"
    return [[float(v) for v in line.split(",")] for line in lines[1:]]


@pytest.mark.parametrize("fault, what", [("sys.exit(4) at import", "faulty.py:10: importing it called sys.exit(4)"),
                                         ("os._exit(0) at import", None)])
def test_a_python_component_that_ends_the_process_at_import_fails_the_run(fault_fmu, tmp_path, fault, what):
    out = tmp_path / "out"
    done = run_cli("run", str(python_system(tmp_path, fault_fmu, fault)), "-o", str(out), "-q", "--no-plots")
    assert done.returncode == 1
    if what is None:
        assert done.stderr == "auv-cosim: failed: faulty: the run's process died in importing faulty.py: " \
                              "exited with status 0\n"
    else:
        assert done.stderr == f"auv-cosim: failed: faulty: {tmp_path / what}\n"


def test_unsupervised_the_run_is_one_process(fault_fmu, tmp_path, monkeypatch):
    """AUVCOSIM_SUPERVISE=0 (a debugger): the crash is the process's own, the rows still all there."""
    monkeypatch.setenv("AUVCOSIM_SUPERVISE", "0")
    out = tmp_path / "out"
    done = run_cli("run", str(fault_system(tmp_path, fault_fmu, "segfault", at=1.0, stop=2.0)), "-o", str(out),
                   "-q", "--no-plots")
    assert done.returncode == -signal.SIGSEGV and done.stderr == ""
    assert len(complete_rows(out / "results.csv")) == 11


def test_the_results_note_cuts_a_half_written_row(tmp_path):
    from auv_cosim.orchestrator.supervisor import results_note

    csv = tmp_path / "results.csv"
    csv.write_text("time,a.y\n0.0,1.0\n0.1,2.0\n0.2,3")
    assert results_note(csv, repair=True) == f"; results up to t=0.1 s in {csv}"
    assert csv.read_text() == "time,a.y\n0.0,1.0\n0.1,2.0\n"
    csv.write_text("time,a.y\n")
    assert results_note(csv) == f"; no row was written to {csv}"
    wide = "time," + ",".join(f"c{i}.y" for i in range(20000)) + "\n"
    csv.write_text(wide + ("0.5," + ",".join(["1.25"] * 20000) + "\n") * 3)
    assert results_note(csv) == f"; results up to t=0.5 s in {csv}"
    assert results_note(tmp_path / "none.csv") == ""



@pytest.mark.parametrize("fault", ["endless loop", "sleep"])
def test_call_timeout_interrupts_a_python_component_in_process(fault_fmu, tmp_path, fault):
    out = tmp_path / "out"
    wiring = python_system(tmp_path, fault_fmu, fault, "call_timeout = 0.5")
    started = time.monotonic()
    done = run_cli("run", str(wiring), "-o", str(out), "-q", "--no-plots", timeout=60)
    assert time.monotonic() - started < 30
    assert done.returncode == 1
    assert done.stderr == ("auv-cosim: failed: faulty: do_step at t=1 s did not return within 0.5 s "
                           f"(experiment.call_timeout); it was interrupted; results up to t=1 s in {out / 'results.csv'}\n")
    assert [r[0] for r in complete_rows_of(out / "results.csv")] == [0.0, 0.5, 1.0]


def test_call_timeout_outside_the_main_thread_is_a_warning(fault_fmu, tmp_path):
    import threading

    from auv_cosim.orchestrator import load_wiring, run

    said: list[str] = []
    wiring = load_wiring(python_system(tmp_path, fault_fmu, "none", "call_timeout = 0.5"))
    worker = threading.Thread(target=lambda: said.append(run(wiring, tmp_path / "out", say=said.append).status))
    worker.start()
    worker.join(120)
    assert said[-1] == "completed"
    assert ("warning: faulty: experiment.call_timeout does not apply to a Python component in a run outside the main "
            "thread (a campaign's); build it into an FMU and isolate it to limit its calls") in said
