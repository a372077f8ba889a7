"""Every failure is one line: an FMU's multi-line message folded, a Python exception inside one of our
FMUs as its type and text, argparse's errors, and a bad value named by where it was given."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from tests.reliability.edge_fmus import build_clock, error_line, one_component
from tests.support import build_c_gain, build_test_fmu, run_cli, write_wiring


@pytest.fixture(scope="module")
def fmus(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    out = tmp_path_factory.mktemp("message_fmus")
    return {"clock": build_clock(out), "refuse": build_test_fmu("auvcosim_test_refuse", out),
            "gain": build_c_gain(out, sampled=False)}


def test_an_fmu_s_multi_line_message_is_folded_into_one(fmus, tmp_path):
    wiring = one_component(tmp_path / "w.toml", fmus["clock"], "parameters = { rate = 2.0 }")
    done = run_cli("run", str(wiring), "-o", str(tmp_path / "out"), "-q")
    assert done.returncode == 1
    assert error_line(done) == ("auv-cosim: failed: c: setting rate returned error -- FMU says: rate cannot be set: "
                                "this clock runs at one second per second")


def test_a_python_exception_inside_our_fmu_shows_its_type_and_text(fmus, tmp_path):
    wiring = one_component(tmp_path / "w.toml", fmus["refuse"], "parameters = { refuse = 3.0 }")
    done = run_cli("run", str(wiring), "-o", str(tmp_path / "out"), "-q")
    assert done.returncode == 1
    assert error_line(done) == ("auv-cosim: failed: c: fmi2ExitInitializationMode returned fatal -- FMU says: "
                                "ValueError: initialization refused: refuse = 3")


def test_argument_errors_are_one_line_and_help_still_shows_the_usage(fmus, tmp_path):
    done = run_cli("run", "--stop", "soon", "w.toml")
    assert done.returncode == 2
    assert error_line(done) == ("auv-cosim run: error: argument --stop: invalid float value: 'soon' "
                                "(see auv-cosim run --help)")
    done = run_cli("run")
    assert done.returncode == 2
    assert error_line(done) == ("auv-cosim run: error: the following arguments are required: wiring "
                                "(see auv-cosim run --help)")
    done = run_cli("run", "--help")
    assert done.returncode == 0 and done.stdout.startswith("usage: auv-cosim run ")


def test_a_bad_value_names_the_option_or_the_campaign_key_it_came_from(fmus, tmp_path):
    wiring = one_component(tmp_path / "w.toml", fmus["gain"])
    done = run_cli("run", str(wiring), "-o", str(tmp_path / "out"), "--set", "c.k=fast")
    assert done.returncode == 2
    assert error_line(done) == "auv-cosim: error: command line: --set c.k=fast: 'fast' is not a valid Real for k"
    done = run_cli("run", str(wiring), "-o", str(tmp_path / "out"), "--set", "c.kk=1")
    assert done.returncode == 2
    assert error_line(done) == ("auv-cosim: error: command line: --set c.kk=1: c (CGain.fmu) has no parameter 'kk' "
                                "(did you mean 'k'?)")
    campaign = write_wiring(tmp_path / "c.toml", """
        wiring = "w.toml"
        [set]
        "c.u" = 1.0
        [[cases]]
        name = "fine"
        set = { "c.k" = 2.0 }
        [[cases]]
        name = "bad"
        set = { "c.k" = "fast" }
        """)
    done = run_cli("sweep", str(campaign), "-o", str(tmp_path / "sweep"), "--serial", "-q")
    assert done.returncode == 1
    summary = pd.read_csv(tmp_path / "sweep" / "summary.csv", keep_default_na=False).set_index("name")
    assert summary.loc["fine", "status"] == "completed"
    assert summary.loc["bad", "error"] == f"{campaign}: cases[1].set.c.k: 'fast' is not a valid Real for k"
