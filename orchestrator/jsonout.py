"""--json: every command's machine-readable output, as strict JSON on stdout."""

from __future__ import annotations

import argparse
import json
import math
from typing import Any


def json_option(parser: argparse.ArgumentParser, what: str) -> None:
    parser.add_argument("--json", action="store_true", help=f"print {what} as one JSON document on stdout")


def print_json(document: Any) -> None:
    """Strict JSON (no NaN: a value that is not a number is null), paths as strings."""
    print(json.dumps(_strict(document), indent=1, default=str, allow_nan=False))


def _strict(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _strict(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_strict(v) for v in value]
    return value
