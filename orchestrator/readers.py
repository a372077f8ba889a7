"""The user's text files (CSV sources and tables, JSON, .opt): read in one place, so that every
path, decoding and parsing problem is a UserError naming the file and the line, whichever reader
meets it; a new reader built on these cannot leak one as an internal error."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

from .errors import UserError, missing_file, printable

CSV_FIELD_LIMIT = csv.field_size_limit()  # characters in one cell (the csv module's default, 128 KiB)


def read_text(path: Path, what: str) -> str:
    """The file's text, UTF-8 (a byte order mark is dropped); `what` names the kind of file."""
    problem = missing_file(path, what)
    if problem:
        raise UserError(f"{printable(path)}: {problem}")
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise UserError(f"{printable(path)}: {exc.strerror or exc}") from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise UserError(f"{printable(path)}: line {line}: not UTF-8 text (byte 0x{data[exc.start]:02x}); "
                        f"save the {what} file as UTF-8") from None


def csv_rows(path: Path, what: str) -> list[list[str]]:
    """The rows of a CSV file (comma-separated, the csv module's excel dialect)."""
    text = read_text(path, what)
    reader = csv.reader(io.StringIO(text, newline=""))
    rows = []
    try:
        for row in reader:
            rows.append(row)
    except csv.Error as exc:
        problem = str(exc)
        if problem.startswith("field larger than field limit"):
            problem = f"a cell is longer than {CSV_FIELD_LIMIT:,} characters"
        raise UserError(f"{printable(path)}: line {reader.line_num}: {problem}") from None
    return rows


def json_document(path: Path, what: str) -> Any:
    """The JSON value a file holds."""
    text = read_text(path, what)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise UserError(f"{printable(path)}: line {exc.lineno}: not JSON: {exc.msg}") from None
    except RecursionError:
        raise UserError(f"{printable(path)}: nested too deeply to be read") from None
