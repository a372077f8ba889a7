"""Unpacking FMU (and SSP) archives: bounded, with safe member names, into the user cache once per content.

An archive is untrusted input (docs/security.md). Every member name must be a
relative path with forward slashes and no ``..``, colon or backslash (the
FMI 2.0 standard's rule for an FMU's zip, section 2.3, and what fmpy checks).
What it unpacks to is bounded by one absolute size, ``AUVCOSIM_MAX_UNPACKED``
(bytes, or with a K/M/G suffix; 1 GiB by default), and 100,000 members: the
declared sizes are checked before anything is written and the bytes counted
while writing, since a member's declared size can lie.

Why an absolute bound and not a ratio to the archive's size: the harm is a
full disk, which is absolute, and a ratio lets a large archive write ten times
itself; deflate also reaches a ratio of about 1000 on legitimate data (a table
of zeros, padding in a binary), which a ratio rule would refuse.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import socket
import tempfile
import time
import zipfile
from pathlib import Path

from ..cache import cache_root
from ..errors import UserError

LIMIT_VARIABLE = "AUVCOSIM_MAX_UNPACKED"
DEFAULT_LIMIT = 1 << 30  # bytes
MAX_MEMBERS = 100_000
STAGING = ".staging-"  # a cache folder being unpacked: .staging-<host>-<pid>-<random>
STALE_AFTER = 86400.0  # s after which a staging folder of another host counts as abandoned
_UNITS = {"": 1, "K": 1 << 10, "M": 1 << 20, "G": 1 << 30, "T": 1 << 40}
_CHUNK = 1 << 20


def cache_dir() -> Path:
    """Where FMUs are unpacked: fmus/ in the user cache (orchestrator/cache.py)."""
    return cache_root() / "fmus"


def max_unpacked() -> int:
    """The bound on what one archive unpacks to, from AUVCOSIM_MAX_UNPACKED."""
    text = os.environ.get(LIMIT_VARIABLE, "").strip().upper().removesuffix("B").removesuffix("I")
    if not text:
        return DEFAULT_LIMIT
    number, unit = (text[:-1], text[-1]) if text[-1] in _UNITS else (text, "")
    try:
        limit = int(float(number) * _UNITS[unit])
    except (ValueError, OverflowError):
        limit = 0
    if limit <= 0:
        raise UserError(f"{LIMIT_VARIABLE}={os.environ[LIMIT_VARIABLE]!r}: not a size; give bytes or a size "
                        "such as 500M or 4G")
    return limit


def unsafe_name(name: str) -> str:
    """Why a member name may not be unpacked ("" if it may)."""
    if "\\" in name:
        return "a backslash (an archive's paths use forward slashes)"
    if ":" in name:
        return "a colon (a drive or a device)"
    if name.startswith("/"):
        return "an absolute path"
    if ".." in name.split("/"):
        return "a '..' part, which leads out of the folder"
    if "\0" in name:
        return "a NUL character"
    return ""


def check_description(fmu: Path) -> None:
    """Refuse an FMU whose modelDescription.xml declares more than the bound, before it is parsed
    (zipfile stops reading a member at its declared size)."""
    try:
        with zipfile.ZipFile(fmu) as zf:
            size = zf.getinfo("modelDescription.xml").file_size
    except (KeyError, zipfile.BadZipFile, OSError):
        return  # the reader says what is wrong
    limit = max_unpacked()
    if size > limit:
        raise UserError(f"{fmu}: its modelDescription.xml declares {_size(size)}, more than the bound of "
                        f"{_size(limit)}; refused (set {LIMIT_VARIABLE} higher for an FMU you trust)")


def _size(n: int) -> str:
    return f"{n / (1 << 30):.3g} GiB" if n >= 1 << 30 else f"{n / (1 << 20):.3g} MiB"


def safe_extract(archive: Path, dest: Path) -> None:
    """Unpack archive into dest (made if need be) within the bounds above; a UserError names the
    archive, the member and the bound."""
    limit = max_unpacked()
    bomb = (f"refused as a likely zip bomb (the bound is {_size(limit)}: set {LIMIT_VARIABLE} higher "
            "for an archive you trust)")
    try:
        dest.mkdir(parents=True, exist_ok=True)
        with zipfile.ZipFile(archive) as zf:
            members = zf.infolist()
            if len(members) > MAX_MEMBERS:
                raise UserError(f"{archive}: {len(members)} members, more than {MAX_MEMBERS}; refused")
            for info in members:
                reason = unsafe_name(info.filename)
                if reason:
                    raise UserError(f"{archive}: member {info.filename!r} has {reason}; refused")
            declared = sum(info.file_size for info in members)
            if declared > limit:
                largest = max(members, key=lambda info: info.file_size)
                raise UserError(f"{archive}: its members declare {_size(declared)} unpacked (the largest, "
                                f"{largest.filename!r}, {_size(largest.file_size)}); {bomb}")
            free = shutil.disk_usage(dest).free
            if declared > free:
                raise UserError(f"{archive}: unpacks to {_size(declared)}, but {dest.parent} has only "
                                f"{_size(free)} free")
            written = 0
            for info in members:
                written = _member(zf, info, dest, written, limit, f"{archive}: member {info.filename!r} "
                                  f"unpacks to more than its archive declares; {bomb}")
    except (OSError, zipfile.BadZipFile, zipfile.LargeZipFile, EOFError) as exc:  # a full disk, a damaged archive
        raise UserError(f"{archive}: cannot unpack it into {dest.parent}: {exc}") from None


def _member(zf: zipfile.ZipFile, info: zipfile.ZipInfo, dest: Path, written: int, limit: int, bomb: str) -> int:
    """Write one member, counting its bytes against the bound; the bytes written so far."""
    target = dest / info.filename
    if info.is_dir():
        target.mkdir(parents=True, exist_ok=True)
        return written
    target.parent.mkdir(parents=True, exist_ok=True)
    with zf.open(info) as source, open(target, "wb") as out:
        while chunk := source.read(_CHUNK):
            written += len(chunk)
            if written > limit:
                raise UserError(bomb)
            out.write(chunk)
    return written


def extract_fmu(path: Path) -> Path:
    """Unpack an FMU once, into a cache folder named by its content, and keep it there.

    A pythonfmu FMU imports its bundled Python package from its own folder and that
    package stays in sys.modules; if the folder were deleted after a run, the next
    FMU in the process needing a not-yet-imported module of the same package would
    fail. A content-named folder also lets parallel workers share one extraction.
    It is unpacked into a staging folder and renamed into place, so that no
    half-unpacked folder is ever taken for an FMU: an error or an interruption
    removes the staging folder, and one that a killed process left is removed
    by the next extraction.
    """
    digest = hashlib.sha256(path.read_bytes()).hexdigest()[:16]
    target = cache_dir() / f"{path.stem}-{digest}"
    if (target / "modelDescription.xml").is_file():
        return target
    target.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_staging(target.parent)
    staging = Path(tempfile.mkdtemp(prefix=f"{STAGING}{socket.gethostname()}-{os.getpid()}-", dir=target.parent))
    try:
        safe_extract(path, staging)
    except BaseException:  # an interruption too
        shutil.rmtree(staging, ignore_errors=True)
        raise
    try:
        os.replace(staging, target)
    except OSError:  # another process got there first: use its copy
        shutil.rmtree(staging, ignore_errors=True)
    return target


def remove_stale_staging(folder: Path) -> list[Path]:
    """Remove the staging folders that no running extraction owns: this host's whose process is gone,
    and any older than a day; the folders removed."""
    removed = []
    host = socket.gethostname()
    for entry in folder.glob(f"{STAGING}*"):
        owner_host, _, rest = entry.name.removeprefix(STAGING).rpartition("-")[0].rpartition("-")
        pid = int(rest) if rest.isdigit() else 0
        try:
            old = time.time() - entry.stat().st_mtime > STALE_AFTER
        except OSError:
            continue
        if old or (owner_host == host and not _alive(pid)):
            shutil.rmtree(entry, ignore_errors=True)
            removed.append(entry)
    return removed


def _alive(pid: int) -> bool:
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True
