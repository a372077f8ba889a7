"""Errors a user can act on. Each renders as one line: where, what, and the fix.

The CLI prints them without a traceback (``--debug`` shows one); anything
that is not a `UserError` is a bug in auv-cosim and is reported as such.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from pathlib import Path


class UserError(Exception):
    """Bad input or a failed run that the user can fix or explain."""


class WiringError(UserError):
    """A wiring file (or command-line override) that cannot be run as written."""

    def __init__(self, source: str, key: str, message: str, hint: str = "") -> None:
        self.source, self.key, self.message, self.hint = source, key, message, hint
        where = f"{source}: {key}" if key else source
        super().__init__(f"{where}: {message}" + (f" ({hint})" if hint else ""))


class SimulationError(UserError):
    """A run that stopped because an FMU failed or a signal went bad."""

    def __init__(self, message: str, component: str = "", time: float | None = None) -> None:
        self.component, self.time = component, time
        super().__init__(message)


def with_article(word: str) -> str:
    """'an output', 'a Real', 'an Integer': for messages that name a kind of variable."""
    return ("an " if word[:1].lower() in "aeiou" else "a ") + word


class Interrupted(KeyboardInterrupt):
    """A stop signal (SIGINT, SIGTERM, SIGHUP): the process exits with 128 + its number."""

    def __init__(self, signum: int) -> None:
        self.signum = signum
        super().__init__()  # no text: the command line names the signal


def did_you_mean(name: str, choices: Iterable[str]) -> str:
    """A hint naming the closest valid names, or listing a few valid ones."""
    choices = list(choices)
    close = difflib.get_close_matches(name, choices, n=3, cutoff=0.6)
    if close:
        return "did you mean " + " or ".join(repr(c) for c in close) + "?"
    if not choices:
        return "there are none"
    shown = ", ".join(sorted(choices)[:8])
    return f"valid: {shown}" + (", ..." if len(choices) > 8 else "")


def missing_file(path: Path, what: str) -> str:
    """Why path names no readable file ("no such wiring file", "is a folder", "File name too long",
    a NUL character), or "" if it does; never raises, whatever the path holds."""
    if "\0" in str(path):  # no operating system takes it in a path (is_file only says False)
        return "the path contains a NUL character"
    try:
        if path.is_file():
            return ""
        return "is a folder, not a file" if path.is_dir() else f"no such {what} file"
    except ValueError:  # a NUL byte, which no operating system takes in a path
        return "the path contains a NUL character"
    except OSError as exc:
        return exc.strerror or str(exc)


def printable(path: Path) -> str:
    """A path as a message shows it: a NUL byte, which would cut the line short in C, as \\0."""
    return str(path).replace("\0", "\\0")


LINE_LIMIT = 2000  # characters of a message line: past that a huge value in it is cut


def one_line(text: str) -> str:
    """A message folded onto one line: an FMU's or an exception's text may span several, and
    quote a value of megabytes (cut, saying how long the line was)."""
    return cut(" ".join(text.split()), LINE_LIMIT)


CUT = 200  # characters of a value a message quotes


def cut(text: str, limit: int = CUT) -> str:
    """A value as a message quotes it: a huge one cut, saying how long it was."""
    return text if len(text) <= limit else f"{text[:limit]}... ({len(text):,} characters)"
