"""Bad input on the newer surfaces: one line naming the file, key or component, exit 2 for bad
input and 1 for a failed run, never 70 (an internal error). Before, each case here was exit 70,
a silent wrong value, or a message that was false or vague."""

from __future__ import annotations

from pathlib import Path

import pytest

from auv_cosim.orchestrator.errors import cut
from tests.support import ROOT, build_c_fault, run_cli, write_wiring


@pytest.fixture(scope="module")
def fault_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build_c_fault(tmp_path_factory.mktemp("fault_fmu"))


def source_system(tmp_path: Path, fmu: Path, csv: str) -> Path:
    return write_wiring(tmp_path / "w.toml", f"""
        connections = ["s.y -> c.u"]
        [experiment]
        stop = 1.0
        step = 0.5
        [sources.s]
        csv = "{csv}"
        [components.c]
        fmu = "{fmu}"
        """)


def source_case(tmp_path: Path, name: str) -> str:
    """A source file of each bad kind, by name; returns the path to write into the wiring."""
    path = tmp_path / "signal.csv"
    if name == "latin-1":
        path.write_bytes("time,y\n0,1\n1,2 \u00e9\n".encode("latin-1"))
    elif name == "binary":
        path.write_bytes(bytes(range(256)) * 8)
    elif name == "huge cell":
        path.write_text("time,y\n0," + "9" * 140_000 + "\n")
    elif name == "semicolons":
        path.write_text("time;y\n0;1\n1;2\n")
    elif name == "folder":
        path.mkdir()
    elif name == "NUL":
        return "sig\\u0000nal.csv"
    elif name == "too long":
        return "x" * 300 + ".csv"
    return str(path)


@pytest.mark.parametrize("name, message", [
    ("latin-1", "{wiring}: sources.s.csv: {csv}: line 3: not UTF-8 text (byte 0xe9); save the CSV file as UTF-8"),
    ("binary", "{wiring}: sources.s.csv: {csv}: line 2: not UTF-8 text (byte 0x80); save the CSV file as UTF-8"),
    ("huge cell", "{wiring}: sources.s.csv: {csv}: line 2: a cell is longer than 131,072 characters"),
    ("semicolons", "{csv}: line 1: a source needs a header: time, then one column per signal, separated by commas "
                   "(its cells are separated by ';': write commas)"),
    ("folder", "{wiring}: sources.s.csv: {csv}: is a folder, not a file"),
    ("NUL", "{wiring}: sources.s.csv: the path contains a NUL character"),
    ("too long", "{wiring}: sources.s.csv: {cut_csv}: File name too long"),  # the path cut
])
def test_a_bad_csv_source_is_one_line_naming_the_key(fault_fmu, tmp_path, name, message):
    csv = source_case(tmp_path, name)
    wiring = source_system(tmp_path, fault_fmu, csv)
    done = run_cli("run", str(wiring), "-o", str(tmp_path / "out"), "-q", "--no-plots")
    assert done.returncode == 2
    expected = message.format(wiring=wiring, csv=tmp_path / csv, cut_csv=cut(str(tmp_path / csv)))
    assert done.stderr == f"auv-cosim: error: {expected}\n"


OUTPUTS = '''
from auv_cosim.components.fmi.ports import output_port
from auv_cosim.components.fmi.slave import CoreSlave


class Bad(CoreSlave):
    description = "an output its type cannot hold"
    ports = (output_port("y", "1"), output_port("n", None, type="Integer"))

    def create_core(self):
        return None

    def update_outputs(self):
        self.y, self.n = {y}, {n}

    def advance(self, t, h):
        pass
'''


@pytest.mark.parametrize("y, n, said", [
    ('"text"', "1", "get_real returned 'text' for y, which is a Real output: give a float within the range of a "
                    "double"),
    ("10 ** 400", "1", "get_real returned 1000000000"),
    ("1.0", "2 ** 40", "get_integer returned 1099511627776 for n, which is an Integer output: give an int of 32 bits"),
])
def test_a_python_output_its_type_cannot_hold_fails_the_run_in_one_line(tmp_path, y, n, said):
    (tmp_path / "bad.py").write_text(OUTPUTS.format(y=y, n=n))
    wiring = write_wiring(tmp_path / "w.toml", """
        connections = []
        [experiment]
        stop = 1.0
        step = 0.5
        [components.bad]
        python = "bad.py:Bad"
        """)
    out = tmp_path / "out"
    done = run_cli("run", str(wiring), "-o", str(out), "-q", "--no-plots")
    assert done.returncode == 1
    assert done.stderr.startswith(f"auv-cosim: failed: bad: {said}")
    assert "results" not in done.stderr  # it failed in initialization, before the CSV: no claim of rows
    assert len(done.stderr.splitlines()) == 1 and len(done.stderr) < 2100  # 10**400 is cut


def test_a_real_time_factor_that_would_never_end_is_refused(fault_fmu, tmp_path):
    wiring = source_system(tmp_path, fault_fmu, source_case(tmp_path, "good"))
    (tmp_path / "signal.csv").write_text("time,y\n0,1\n")
    done = run_cli("run", str(wiring), "-o", str(tmp_path / "out"), "-q", "--no-plots", "--real-time", "1e-300")
    assert done.returncode == 2
    assert done.stderr == ("auv-cosim: error: command line: --real-time: real time x1e-300 would take 1e+300 s of wall "
                           "time for 1 s simulated, more than 1e+09 s (give a factor nearer 1, which is real time)\n")


def test_an_unwritable_results_file_says_that_no_row_was_written(fault_fmu, tmp_path):
    wiring = source_system(tmp_path, fault_fmu, source_case(tmp_path, "good"))
    (tmp_path / "signal.csv").write_text("time,y\n0,1\n")
    out = tmp_path / "out"
    (out / "results.csv").mkdir(parents=True)
    done = run_cli("run", str(wiring), "-o", str(out), "-q", "--no-plots")
    assert done.returncode == 1
    csv = out / "results.csv"
    assert done.stderr == f"auv-cosim: failed: cannot write {csv}: Is a directory; no row was written to {csv}\n"


def test_the_docking_figures_name_the_columns_they_miss(tmp_path):
    text = (ROOT / "examples" / "docking.toml").read_text().replace(
        'figures = "docking"', 'figures = "docking"\nlog = ["plant.*", "guidance.psi_d", "guidance.u_d"]')
    wiring = tmp_path / "docking.toml"
    wiring.write_text(text.replace('"../fmus/', f'"{ROOT}/fmus/'))
    done = run_cli("run", str(wiring), "-o", str(tmp_path / "out"), "-q", "--stop", "2", cwd=ROOT)
    assert done.returncode == 2, done.stderr
    assert done.stderr == (f"auv-cosim: error: {wiring}: output.figures = \"docking\" needs guidance.theta_d in the "
                           "results; add them to output.log\n")


def test_a_huge_value_is_cut_in_the_message():
    from auv_cosim.orchestrator.errors import one_line

    line = one_line("components.c.parameters.s: " + "x" * 20_000_000 + " is not valid")
    assert len(line) < 2100 and line.endswith("... (20,000,040 characters)")


@pytest.mark.parametrize("reference, options, message", [
    ("time,y\n1,0\n1,1\n", None, "{ref} (its time grid): StopTime (1 s) must be after StartTime (1 s)"),
    ("time,y\n0,0\n0.5,nan\n1,1\n", None, "{ref}: row 3, column 'y': 'nan' is not a finite number"),
    ("time,y\n0,0\n0.5,0.5\n1,1\n", "StartTime, 0\nStopTime, nan\nStepSize, 0.1\nRelTol, 1e-6\n",
     "{opt}: StopTime is nan, not a finite number (lines like StartTime,0.0 / StopTime,10.0 / StepSize,0.1 / "
     "RelTol,1e-6)"),
    ("time,y\n0,0\n0.5,0.5\n1,1\n", "StartTime, 0\nStopTime, 1\nStepSize, 1e-300\nRelTol, 1e-6\n",
     "{opt}: a step of 1e-300 s is too small for times of 1 s: the time points would round; take a longer StepSize"),
    ("time,y\n0,0\n0.5,0.5\n1,1\n", "StartTime, 0\nStopTime, 1\nStepSize, 1e-6\nRelTol, 1e-6\n",
     "{opt}: 0 s to 1 s in steps of 1e-06 s is 1e+06 steps, more than 100,000 (100 per row of the reference, or "
     "100,000); take a longer StepSize"),
    ("time,y\n0,0\n1e-12,0\n1,1\n", None, "{ref} (its time grid): a step of 1e-12 s is too small for times of 1 s: "
                                          "the time points would round; take a longer StepSize"),
    ("time,y\n0,0\n0.5,\xe9\n", None, "{ref}: line 3: not UTF-8 text (byte 0xe9); save the reference file as UTF-8"),
])
def test_a_reference_or_options_file_validate_cannot_run_is_one_line(fault_fmu, tmp_path, reference, options,
                                                                     message):
    ref, opt = tmp_path / "CFault_ref.csv", tmp_path / "CFault_ref.opt"
    ref.write_bytes(reference.encode("latin-1"))
    args = ["validate", str(fault_fmu), "--reference", str(ref), "-o", str(tmp_path / "out")]
    if options is not None:
        opt.write_text(options)
        args += ["--opt", str(opt)]
    done = run_cli(*args, timeout=60)
    assert done.returncode == 2
    assert done.stderr == f"auv-cosim: error: {message.format(ref=ref, opt=opt)}\n"


def test_a_reference_with_a_byte_order_mark_is_read(fault_fmu, tmp_path):
    """Spreadsheets save UTF-8 with one; it was "the first column must be \"time\""."""
    ref = tmp_path / "CFault_ref.csv"
    ref.write_bytes(b"\xef\xbb\xbftime,y\n0,0\n0.5,0.5\n1,1\n")
    done = run_cli("validate", str(fault_fmu), "--reference", str(ref), "-o", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[-1].startswith("PASS: 1 of 1 signals")
