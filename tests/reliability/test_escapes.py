"""A run writes nothing through a symlink that leads out of its output folder (orchestrator/paths.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.support import GAIN_LOOP, build_c_gain, run_cli, write_wiring


@pytest.mark.parametrize("linked", ["results.csv", "results.meta.json"])
def test_a_results_file_linked_out_of_the_output_folder_is_refused_unwritten(tmp_path, linked):
    build_c_gain(tmp_path, sampled=True)
    wiring = write_wiring(tmp_path / "loop.toml", GAIN_LOOP)
    outside = tmp_path / "elsewhere.txt"
    outside.write_text("the user's file\n")
    out = tmp_path / "out"
    out.mkdir()
    (out / linked).symlink_to(outside)
    done = run_cli("run", str(wiring), "-o", str(out), "--no-plots", cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    assert done.stderr.splitlines() == [f"auv-cosim: error: {out / linked}: leads out of {out} (to {outside}), "
                                        "through a symlink or '..'; refused: remove the link or choose another folder"]
    assert outside.read_text() == "the user's file\n"
