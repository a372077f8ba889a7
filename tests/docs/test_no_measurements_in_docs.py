"""Hand-written docs state design; measured numbers live in files a command writes.

A time stamp, a load figure or a commit hash in README.md or a page of docs/ is a
measurement narrated by hand, which goes stale the day the code changes. Those belong
in benchmarks/results.md or docs/report/, which their commands rewrite, and which the
hand-written pages link to.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
WRITTEN_BY_COMMANDS = (ROOT / "docs" / "report",)
PAGES = [ROOT / "README.md"] + sorted(p for p in (ROOT / "docs").rglob("*.md")
                                      if not any(p.is_relative_to(folder) for folder in WRITTEN_BY_COMMANDS))

NARRATED = {
    "a time stamp": re.compile(r"\b\d{1,2}:\d{2}(:\d{2})? ?UTC\b|\b\d{4}-\d{2}-\d{2}[ T]\d{2}:\d{2}"),
    "a load figure": re.compile(r"\bload(?: average)?(?: of| was| at| reached)? ?\d", re.IGNORECASE),
    # 7 to 12 hex digits with both a letter and a digit, as `git log --oneline` prints a commit
    "a commit hash": re.compile(r"(?<![{-])\b(?=[0-9a-f]{0,11}[a-f])(?=[0-9a-f]{0,11}[0-9])[0-9a-f]{7,12}\b(?!-)"),
}


def narrated_measurements(text: str) -> list[str]:
    """Each line that narrates a measurement, with what it narrates."""
    found = []
    for number, line in enumerate(text.splitlines(), 1):
        for what, pattern in NARRATED.items():
            match = pattern.search(line)
            if match:
                found.append(f"line {number}: {what}: {match.group(0)!r}")
    return found


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_a_hand_written_page_narrates_no_measurement(page: Path) -> None:
    assert narrated_measurements(page.read_text(encoding="utf-8")) == []


def test_each_kind_of_narration_is_caught() -> None:
    text = "Measured at 17:20 UTC (1ea8797), load 3.5-3.7\nthe run of 2026-12-15 17:59\nload average 0.16"
    assert [line.split(": ")[1] for line in narrated_measurements(text)] == [
        "a time stamp", "a load figure", "a commit hash", "a time stamp", "a load figure"]


def test_design_text_is_not_taken_for_a_measurement() -> None:
    assert narrated_measurements("the plant's 12 states; SHA-256 digests; a load path; decade 1e-10; "
                                 "GUID {abcdef12-3456-...}; commit early") == []
