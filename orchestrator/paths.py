"""Where auv-cosim may write: inside the folder the user named, never through a link out of it."""

from __future__ import annotations

from pathlib import Path

from .errors import UserError


def inside(path: Path, root: Path) -> Path:
    """path if, with every symlink and '..' resolved, it stays inside root; else a UserError naming both."""
    base, resolved = root.resolve(), path.resolve()
    if resolved != base and base not in resolved.parents:
        raise UserError(f"{path}: leads out of {root} (to {resolved}), through a symlink or '..'; refused: "
                        "remove the link or choose another folder")
    return path


def plain_name(name: str) -> str:
    """Why name cannot be one folder's name ("" if it can): no separator, no '..', not absolute."""
    if not name.strip() or name.strip() in (".", ".."):
        return "is empty, '.' or '..'"
    for char, what in (("/", "a slash"), ("\\", "a backslash"), ("\0", "a NUL character")):
        if char in name:
            return f"contains {what}"
    return ""
