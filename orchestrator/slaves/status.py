"""FMI status names and an FMU's log messages as one line."""

from __future__ import annotations

import ast
import re

from ..errors import one_line

STATUS = ("ok", "warning", "discard", "error", "fatal", "pending")
OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(len(STATUS))  # fmi2Status, fmi3Status

# pythonfmu reports an exception raised in a slave's method as this, then the exception's repr
_PYTHONFMU_EXCEPTION = re.compile(r"Fatal py exception encountered: (?:\[\w+\] PyObject_CallMethod)?\s*(.*)", re.S)
_EXCEPTION_REPR = re.compile(r"([A-Za-z_][\w.]*)\((.*)\)", re.S)


def fmu_message(text: str) -> str:
    """An FMU's message on one line; pythonfmu's report of a Python exception as "Type: text"."""
    match = _PYTHONFMU_EXCEPTION.match(text)
    if match:
        text = _exception_text(match[1].strip()) or text
    return one_line(text)


def _exception_text(exception: str) -> str:
    """'ValueError: bad k' from pythonfmu's repr of the exception, ValueError('bad k')."""
    match = _EXCEPTION_REPR.fullmatch(exception)
    if not match:
        return exception
    try:
        args = ast.literal_eval(f"({match[2]},)") if match[2].strip() else ()
    except (ValueError, SyntaxError, MemoryError, RecursionError):
        return exception
    return f"{match[1]}: {' '.join(str(a) for a in args)}" if args else match[1]
