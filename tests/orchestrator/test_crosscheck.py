"""`auv-cosim crosscheck`: a Cross-Check tree of small C FMUs, with references that pass and
references that must fail, imported as an importing tool reports it."""

from __future__ import annotations

import json
import math
import zipfile
from pathlib import Path

import pytest

from auv_cosim.orchestrator import __version__
from auv_cosim.orchestrator.validation.crosscheck import VERDICTS, platform, run_tree
from tests.orchestrator.test_validation import TYPES_IN, TYPES_REF, fmpy_reference
from tests.support import build_c_gain, build_c_stair, build_c_types, run_cli

RAMP_IN = '"time","u"\n' + "".join(f"{k / 10!r},{k / 10!r}\n" for k in range(11))
STAIR_TO_9_5 = '"time","counter"\n' + "".join(f"{k},{k}\n{k + 1},{k}\n" for k in range(9)) + "9,9\n9.5,9\n"
STAIR_TO_12 = '"time","counter"\n' + "".join(f"{k},{k}\n{k + 1},{k}\n" for k in range(12))


def model(base: Path, where: str, fmu: Path | None, files: dict[str, str], opt: str | None) -> Path:
    name = fmu.stem if fmu else where.rsplit("/", 1)[-1]
    folder = base / where / name if fmu else base / where
    folder.mkdir(parents=True)
    if fmu:
        (folder / fmu.name).write_bytes(fmu.read_bytes())
    for suffix, text in files.items():
        (folder / f"{name}{suffix}").write_text(text)
    if opt:
        (folder / f"{name}_ref.opt").write_text(opt)
    return folder


def windows_only(fmu: Path, out: Path) -> Path:
    """The FMU with its binary moved to binaries/win64: nothing this platform can load."""
    out.mkdir()
    with zipfile.ZipFile(fmu) as source, zipfile.ZipFile(out / fmu.name, "w") as target:
        target.writestr("modelDescription.xml", source.read("modelDescription.xml"))
        target.writestr(f"binaries/win64/{fmu.stem}.dll", b"not for this platform")
    return out / fmu.name


@pytest.fixture(scope="module")
def tree(tmp_path_factory) -> Path:
    build = tmp_path_factory.mktemp("build")
    types, gain = build_c_types(build, sampled=False), build_c_gain(build, sampled=False)
    stair = build_c_stair(build, stop_at=9.5)
    crash = build_c_stair(build, stop_at=100.0, identifier="Crash", crash_at=2.0)
    root = tmp_path_factory.mktemp("xc")
    base = root / "fmus" / "2.0" / "cs" / platform()
    one_s = "StartTime,0.0\nStopTime,1.0\nStepSize,0.1\nRelTol,1e-6\n"
    # references that pass
    model(base, "gcc/1", types, {"_in.csv": TYPES_IN, "_ref.csv": TYPES_REF}, one_s.replace("0.1", "0.5"))
    model(base, "gcc/1", gain, {"_in.csv": RAMP_IN, "_ref.csv": RAMP_IN.replace('"u"', '"y"')}, one_s)
    model(base, "gcc/1", stair, {"_ref.csv": STAIR_TO_9_5}, "StartTime,0\nStopTime,12\nStepSize,0.5\nRelTol,1e-6\n")
    # references that must fail, models that must be rejected
    doubled = '"time","y"\n' + "".join(f"{k / 10!r},{k / 5!r}\n" for k in range(11))
    model(base, "gcc/2", gain, {"_in.csv": RAMP_IN, "_ref.csv": doubled}, one_s)
    model(base, "gcc/2", stair, {"_ref.csv": STAIR_TO_12}, "StartTime,0\nStopTime,12\nStepSize,0.5\nRelTol,1e-6\n")
    model(base, "gcc/2", crash, {"_ref.csv": STAIR_TO_12}, "StartTime,0\nStopTime,12\nStepSize,0.5\nRelTol,1e-6\n")
    model(base, "gcc/2", types, {"_in.csv": TYPES_IN, "_ref.csv": TYPES_REF}, None)
    model(base, "gcc/3", windows_only(gain, build / "win"), {"_in.csv": RAMP_IN, "_ref.csv": RAMP_IN}, one_s)
    (model(base, "gcc/3/NoFmu", None, {}, None) / "NoFmu.nofmu").touch()
    # a reference made by fmpy: a feedthrough output one step late
    sine = '"time","u"\n' + "".join(f"{k * 0.05!r},{math.sin(2 * math.pi * k * 0.05)!r}\n" for k in range(21))
    folder = model(base, "fmpy/0.3.32", gain, {"_in.csv": sine}, one_s.replace("0.1", "0.05"))
    fmpy_reference(gain, folder / "CGain_in.csv", folder / "CGain_ref.csv", ["y"])
    # not run: marked by the rules' flag, or for another platform
    (model(base, "gcc/4", gain, {"_ref.csv": doubled}, one_s) / "notCompliantWithLatestRules").touch()
    model(root / "fmus" / "2.0" / "cs" / "win64", "gcc/1", gain, {"_ref.csv": doubled}, one_s)
    return root


EXPECTED = {
    ("gcc", "1", "CTypes"): ("passed", ""),
    ("gcc", "1", "CGain"): ("passed", ""),
    ("gcc", "1", "Stair"): ("passed", ""),  # it stops at 9.5 s, where its reference ends
    ("gcc", "2", "CGain"): ("failed", "1 of 1 signals do not match the reference: y"),
    ("gcc", "2", "Stair"): ("failed", "the FMU asked to terminate at t=9.5 s, before the reference ends (12 s); "
                                      "the signals match up to there"),
    ("gcc", "2", "Crash"): ("failed", "Crash.fmu: simulation failed: Crash: the FMU's process died in fmi2DoStep "
                                      "at t=1.5 s: killed by SIGABRT (Aborted)"),
    ("gcc", "2", "CTypes"): ("rejected", "no CTypes_ref.opt"),
    ("gcc", "3", "CGain"): ("rejected", f"CGain.fmu has no binary for {platform()} (it has: win64)"),
    ("gcc", "3", "NoFmu"): ("rejected", "no NoFmu.fmu (the exporter gives a .nofmu)"),
    ("fmpy", "0.3.32", "CGain"): ("failed", "1 of 1 signals do not match the reference: y; they would all pass "
                                            "with the other exchange convention"),
}


def test_every_model_gets_the_verdict_and_files_the_rules_ask_for(tree, tmp_path):
    outcomes = run_tree(tree, tmp_path, platform(), "consistent")
    assert {(o.tool, o.version, o.model): (o.verdict, o.reason) for o in outcomes} == EXPECTED
    for o in outcomes:
        results = Path(o.results)
        assert results == tmp_path.joinpath("2.0", "cs", platform(), "auv-cosim", __version__, o.tool, o.version, o.model)
        assert [v for v in VERDICTS if (results / v).is_file()] == [o.verdict]
        readme = (results / "README.md").read_text()
        assert readme.startswith(f"# {o.model}: {o.verdict}") and o.reason in readme
        assert (results / f"{o.model}_out.csv").is_file() == (o.verdict == "passed" or "signals" in o.reason)


def test_a_passed_result_satisfies_the_cross_check_validation_of_results(tree, tmp_path):
    """The repository's own check of a `passed` claim (fmpy.cross_check.validate_result) accepts our result."""
    from fmpy.cross_check import validate_result
    from fmpy.util import read_csv

    outcome = next(o for o in run_tree(tree, tmp_path, platform(), "consistent") if (o.tool, o.version, o.model) ==
                   ("gcc", "1", "CGain"))
    model_dir = tree / "fmus" / "2.0" / "cs" / platform() / "gcc" / "1" / "CGain"
    result = read_csv(str(Path(outcome.results) / "CGain_out.csv"))
    assert validate_result(result, read_csv(str(model_dir / "CGain_ref.csv")), t_start=0.0, t_stop=1.0) is None


def test_the_command_prints_a_summary_or_json_and_honours_the_exchange(tree, tmp_path):
    done = run_cli("crosscheck", str(tree), "--results", str(tmp_path / "a"))
    assert done.returncode == 1, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].split() == ["model", "exporter", "result", "reason"]
    assert lines[-1] == "10 models: 3 passed, 4 failed, 3 rejected"
    delayed = run_cli("crosscheck", str(tree / "fmus"), "--results", str(tmp_path / "b"), "--exchange", "delayed",
                      "--json")
    outcomes = {(o["tool"], o["model"]): o["verdict"] for o in json.loads(delayed.stdout)}
    assert outcomes[("fmpy", "CGain")] == "passed" and outcomes[("gcc", "CTypes")] != "passed", delayed.stdout


def test_a_folder_without_models_is_a_one_line_error(tmp_path):
    done = run_cli("crosscheck", str(tmp_path))
    assert done.returncode == 2 and done.stderr == (
        f"auv-cosim: error: {tmp_path}: no model under {tmp_path}/fmus/2.0/cs/{platform()} (the Cross-Check "
        "layout is fmus/2.0/cs/<platform>/<tool>/<version>/<model>/<model>.fmu)\n")


def test_a_model_whose_fmu_never_returns_is_failed_after_the_call_timeout(tmp_path):
    build = tmp_path / "build"
    build.mkdir()
    hang = build_c_stair(build, stop_at=100.0, identifier="Hang", hang_at=1.0)
    base = tmp_path / "xc" / "fmus" / "2.0" / "cs" / platform()
    model(base, "gcc/1", hang, {"_ref.csv": STAIR_TO_12}, "StartTime,0\nStopTime,12\nStepSize,0.5\nRelTol,1e-6\n")
    [outcome] = run_tree(tmp_path / "xc", tmp_path / "results", platform(), "consistent", call_timeout=3.0)
    assert (outcome.verdict, outcome.reason) == ("failed", "Hang.fmu: simulation failed: Hang: fmi2DoStep at "
                                                 "t=0.5 s did not return within 3 s (experiment.call_timeout); "
                                                 "its process was stopped")
    assert (Path(outcome.results) / "failed").is_file()


ONE_S = "StartTime,0\nStopTime,1\nStepSize,0.1\nRelTol,1e-6\n"


@pytest.fixture()
def hostile(tmp_path) -> tuple[Path, Path, Path]:
    """A tree with one good model, a tool folder linked to a system folder, a model whose reference is
    a link out of the tree, and results whose README.md and a verdict are links to files outside."""
    build = tmp_path / "build"
    build.mkdir()
    gain = build_c_gain(build, sampled=False)
    root, outside = tmp_path / "xc", tmp_path / "outside"
    outside.mkdir()
    (outside / "README.md").write_text("the user's own README\n")
    (outside / "failed").write_text("keep me\n")
    (outside / "secret_ref.csv").write_text(RAMP_IN)
    base = root / "fmus" / "2.0" / "cs" / platform()
    good = model(base, "gcc/1", gain, {"_in.csv": RAMP_IN, "_ref.csv": RAMP_IN}, ONE_S)
    (base / "system").symlink_to("/usr/share")
    linked = model(base, "gcc/2", gain, {"_in.csv": RAMP_IN}, ONE_S)
    (linked / "CGain_ref.csv").symlink_to(outside / "secret_ref.csv")
    results = root / "results" / "2.0" / "cs" / platform() / "auv-cosim" / __version__ / "gcc" / "1" / "CGain"
    results.mkdir(parents=True)
    (results / "README.md").symlink_to(outside / "README.md")
    (results / "failed").symlink_to(outside / "failed")
    return root, outside, good


def test_crosscheck_follows_no_symlink_out_of_the_tree_for_models(hostile):
    root, outside, _ = hostile
    (root / "results").rename(root / "kept")  # results without links: this test is about reading
    outcomes = {(o.tool, o.version, o.model): (o.verdict, o.reason) for o in run_tree(root, root / "results",
                                                                                       platform(), "consistent")}
    assert outcomes.pop(("gcc", "1", "CGain")) == ("passed", "")
    assert outcomes.pop(("gcc", "2", "CGain")) == (
        "rejected", f"CGain_ref.csv is a symlink out of the tree (to {outside / 'secret_ref.csv'}); not followed")
    link = f"fmus/2.0/cs/{platform()}/system"
    assert outcomes == {(str(Path(link).parent), "", "system"): (
        "rejected", f"{link} is a symlink out of the tree (to /usr/share); not followed")}  # one line, not 1,000


def test_crosscheck_writes_no_result_through_a_symlink_out_of_the_results(hostile):
    root, outside, _ = hostile
    done = run_cli("crosscheck", str(root))
    assert done.returncode == 2 and len(done.stderr.splitlines()) == 1, done.stderr
    assert "README.md: leads out of" in done.stderr or "failed: leads out of" in done.stderr
    assert (outside / "README.md").read_text() == "the user's own README\n"
    assert (outside / "failed").read_text() == "keep me\n"


def test_a_results_folder_linked_out_of_the_results_root_is_refused(hostile, tmp_path):
    root, outside, _ = hostile
    (root / "results" / "2.0").rename(tmp_path / "moved")
    (root / "results" / "2.0").symlink_to(outside)
    done = run_cli("crosscheck", str(root))
    assert done.returncode == 2 and "leads out of" in done.stderr and len(done.stderr.splitlines()) == 1
    assert sorted(p.name for p in outside.iterdir()) == ["README.md", "failed", "secret_ref.csv"]
