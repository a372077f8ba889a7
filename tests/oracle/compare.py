"""Run one wiring through our master and the reference, and compare every logged cell."""

from __future__ import annotations

import itertools
import tomllib
from pathlib import Path

from tests.oracle import reference, subject

_run_number = itertools.count()


def differences(wiring: Path, unpacked: Path, out: Path, tolerance: float = 0.0) -> list[str]:
    """What differs between the two runs of the wiring, one line each (empty: bit for bit equal).
    Times compare as numbers (results.csv writes 15 significant digits); every other cell as the
    text results.csv holds, which for a Real is its shortest round trip, so equal text is equal bits.
    A tolerance (where a loop solver iterates) lets numbers differ by that times max(1, |value|)."""
    expected = reference.simulate(wiring, unpacked)
    status, got = subject.simulate(wiring, out / f"run{next(_run_number)}")
    found = [] if status == "completed" else [f"status {status}"]
    if len(got) != len(expected):
        found.append(f"{len(got)} rows, the reference has {len(expected)}")
    header = ["time", *tomllib.loads(wiring.read_text())["output"]["log"]]
    for ours, theirs in zip(got, expected):
        if float(ours[0]) != float(theirs[0]):
            found.append(f"time {ours[0]} where the reference has {theirs[0]}")
            break
        for column, a, b in zip(header[1:], ours[1:], theirs[1:]):
            if a != b and not _close(a, b, tolerance):
                found.append(f"t={theirs[0]} {column}: master {a}, reference {b}")
    return found


def _close(a: str, b: str, tolerance: float) -> bool:
    try:
        x, y = float(a), float(b)
    except ValueError:
        return False
    return abs(x - y) <= tolerance * max(1.0, abs(y))

