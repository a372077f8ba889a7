"""`auv-cosim cache list|clean`: the user cache is visible and can be emptied."""

from __future__ import annotations

import os
import subprocess
import sys
import time


def cache_cli(root, *args):
    return subprocess.run([sys.executable, "-m", "auv_cosim.orchestrator", "cache", *args], capture_output=True,
                          text=True, env={**os.environ, "AUVCOSIM_CACHE": str(root)}, timeout=60)


def test_list_shows_each_item_and_clean_removes_the_old_ones_or_all(tmp_path):
    old, new = tmp_path / "fmus" / "Old-0123", tmp_path / "built" / "abcd"
    for folder in (old, new):
        folder.mkdir(parents=True)
        (folder / "modelDescription.xml").write_bytes(b"x" * 2_000_000)
    week_ago = time.time() - 7 * 86400
    os.utime(old, (week_ago, week_ago))

    listed = cache_cli(tmp_path, "list")
    assert listed.returncode == 0
    assert "built/abcd" in listed.stdout and "fmus/Old-0123" in listed.stdout
    assert listed.stdout.splitlines()[-1] == f"2 item(s), 4.0 MB in {tmp_path}"

    cleaned = cache_cli(tmp_path, "clean", "--older-than", "3")
    assert cleaned.stdout.strip() == f"removed 1 item(s), 2.0 MB, from {tmp_path}"
    assert not old.exists() and new.exists()
    assert cache_cli(tmp_path, "clean").returncode == 0 and not new.exists()


def test_clean_removes_a_symlink_in_the_cache_and_nothing_it_points_to(tmp_path):
    root, outside = tmp_path / "cache", tmp_path / "home"
    (outside / "thesis").mkdir(parents=True)
    (outside / "thesis" / "chapter1.tex").write_text("years of work\n")
    (root / "fmus").mkdir(parents=True)
    (root / "fmus" / "Link-0123").symlink_to(outside)
    (root / "built").symlink_to(outside)  # a whole area linked elsewhere is not listed, not entered
    listed = cache_cli(root, "list")
    assert listed.returncode == 0 and "fmus/Link-0123" in listed.stdout and "thesis" not in listed.stdout
    cleaned = cache_cli(root, "clean")
    assert cleaned.returncode == 0, cleaned.stderr
    assert not (root / "fmus" / "Link-0123").is_symlink() and (root / "built").is_symlink()
    assert (outside / "thesis" / "chapter1.tex").read_text() == "years of work\n"
