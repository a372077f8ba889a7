"""Unpacking FMU archives into the user cache, once per content."""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
import zipfile
from pathlib import Path

from fmpy import extract

from ..cache import cache_root
from ..errors import UserError


def cache_dir() -> Path:
    """Where FMUs are unpacked: fmus/ in the user cache (orchestrator/cache.py)."""
    return cache_root() / "fmus"


def extract_fmu(path: Path) -> Path:
    """Unpack an FMU once, into a cache folder named by its content, and keep it there.

    A pythonfmu FMU imports its bundled Python package from its own folder and that
    package stays in sys.modules; if the folder were deleted after a run, the next
    FMU in the process needing a not-yet-imported module of the same package would
    fail. A content-named folder also lets parallel workers share one extraction.
    """
    digest = hashlib.sha256(path.read_bytes()).hexdigest()[:16]
    target = cache_dir() / f"{path.stem}-{digest}"
    if not (target / "modelDescription.xml").is_file():
        target.parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=f".{path.stem}-", dir=target.parent))
        try:
            extract(str(path), unzipdir=str(staging))
        except (OSError, zipfile.BadZipFile, zipfile.LargeZipFile) as exc:  # a full disk, a damaged archive
            shutil.rmtree(staging, ignore_errors=True)
            raise UserError(f"{path}: cannot unpack it into {target.parent}: {exc}") from None
        try:
            os.replace(staging, target)
        except OSError:  # another process got there first: use its copy
            shutil.rmtree(staging, ignore_errors=True)
    return target
