"""`auv-cosim crosscheck-export`: our FMUs in the Cross-Check layout, checked by the Cross-Check's own
validator (fmpy.cross_check.validate_vendor_repo) and imported back by `auv-cosim crosscheck`."""

from __future__ import annotations

from auv_cosim.orchestrator import __version__
from auv_cosim.orchestrator.validation.crosscheck import platform
from tests.support import run_cli


def test_the_exported_tree_is_valid_and_every_model_passes_when_imported(built_fmus, tmp_path):
    from fmpy.cross_check.validate_vendor_repo import validate_repo

    done = run_cli("crosscheck-export", str(tmp_path), "--fmus", str(built_fmus))
    assert done.returncode == 0, done.stderr
    base = tmp_path / "fmus" / "2.0" / "cs" / platform() / "auv-cosim" / __version__
    for model in ("AuvPlant", "AuvController", "AuvGuidance"):
        names = sorted(p.name for p in (base / model).iterdir())
        assert names == sorted([f"{model}.fmu", f"{model}_in.csv", f"{model}_ref.csv", f"{model}_ref.opt",
                                "README.md", "LICENSE.txt"])
        assert f"auv-cosim validate {model}.fmu" in (base / model / "README.md").read_text()
    imported = run_cli("crosscheck", str(tmp_path))
    assert imported.returncode == 0, imported.stdout + imported.stderr
    assert imported.stdout.splitlines()[-1] == "3 models: 3 passed, 0 failed, 0 rejected"
    # the repository's validator: file sizes, modelDescription, .opt and CSVs, and our `passed` results
    assert validate_repo(str(tmp_path)) == (3, 3, [])
