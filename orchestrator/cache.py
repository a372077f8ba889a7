"""The user cache, and `auv-cosim cache list|clean`.

One root, ``$AUVCOSIM_CACHE`` or ``~/.cache/auv-cosim`` (``$XDG_CACHE_HOME``
honoured), with one folder per use: ``fmus/`` holds unpacked FMUs, named by
their content (orchestrator/slaves/fmi2.py), and an application may keep its
own beside it (the AUV toolkit's FMU builds live in ``built/``). Everything in
it is rebuilt on demand, so cleaning it is always safe between runs.
"""

from __future__ import annotations

import os
import time
from pathlib import Path



def cache_root() -> Path:
    configured = os.environ.get("AUVCOSIM_CACHE")
    if configured:
        return Path(configured)
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "auv-cosim"


def entries() -> list[tuple[Path, int, float]]:
    """(folder, bytes, age in days) of every cached item, in each use's folder; a symlink is an item
    itself, never followed, so that cleaning removes the link and nothing it points to."""
    now = time.time()
    found = []
    root = cache_root()
    for area in sorted(p for p in root.iterdir() if p.is_dir() and not p.is_symlink()) if root.is_dir() else ():
        for item in sorted(area.iterdir()):
            folder = item.is_dir() and not item.is_symlink()
            files = [f for f in item.rglob("*") if f.is_file() and not f.is_symlink()] if folder else [item]
            found.append((item, sum(f.lstat().st_size for f in files), (now - item.lstat().st_mtime) / 86400))
    return found
