"""The docs' commands run as written (docs/docs.md has the conventions).

Every fenced block of shell in README.md and docs/*.md is one of:
* ```sh: a script, run with bash from a folder laid out by `auv-cosim examples`
  (examples/ and fmus/); it must exit 0;
* ```console: a session; each `$ command` runs there and its output must be the
  lines that follow it, where `...` stands for any text within a line, and a
  line of only `...` for any number of lines;
* ```python: the page's Python blocks, in order, as one script run there;
  it must exit 0;
* ```sh illustrative, ```console illustrative or ```python illustrative: shown,
  not run (a cluster address, a host program of the reader's, a 5-minute report).
The README's first block is the quickstart that .ci/run itself runs.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from tests.support import ROOT

DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
RUN = ("sh", "console")
PYTHON = "python"


@dataclass(frozen=True)
class Block:
    file: Path
    line: int
    kind: str
    illustrative: bool
    text: str

    def __str__(self) -> str:
        return f"{self.file.relative_to(ROOT)}:{self.line}"


def fenced_blocks(path: Path) -> list[Block]:
    blocks, opened, body = [], None, []
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        if line.startswith("```"):
            if opened is None:
                opened, body = (number, line[3:].split()), []
            else:
                start, words = opened
                blocks.append(Block(path, start, words[0] if words else "", "illustrative" in words[1:],
                                    "\n".join(body)))
                opened = None
        elif opened is not None:
            body.append(line)
    return blocks


ALL = [block for path in DOCS for block in fenced_blocks(path)]
QUICKSTART = next(b for b in ALL if b.file.name == "README.md" and b.kind == "sh")
RUNNABLE = [b for b in ALL if b.kind in RUN and not b.illustrative and b is not QUICKSTART]
PYTHON_PAGES = sorted({b.file for b in ALL if b.kind == PYTHON and not b.illustrative})


def test_every_shell_block_says_whether_it_runs():
    unmarked = [str(b) for b in ALL if b.kind not in RUN and (b.kind in ("bash", "shell", "zsh", "")
                                                             and re.search(r"^\$ ", b.text, re.M))]
    assert not unmarked, f"mark these blocks ```console (run and checked) or ```console illustrative: {unmarked}"
    assert RUNNABLE, "no runnable block found"


@pytest.fixture(scope="module")
def workdir(tmp_path_factory) -> tuple[Path, dict[str, str]]:
    work = tmp_path_factory.mktemp("docs")
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    subprocess.run(["auv-cosim", "examples", str(work)], check=True, capture_output=True, env=env)
    return work, env


def _bash(script: str, work: Path, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    """stderr into stdout, in the order a terminal shows them."""
    return subprocess.run(["bash", "-c", script], cwd=work, env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=600)


def _session(text: str) -> list[tuple[str, list[str]]]:
    steps: list[tuple[str, list[str]]] = []
    for line in text.splitlines():
        if line.startswith("$ "):
            steps.append((line[2:], []))
        elif steps and steps[-1][1] == [] and steps[-1][0].endswith("\\"):
            steps[-1] = (steps[-1][0] + "\n" + line, [])  # a command continued on the next line
        elif steps:
            steps[-1][1].append(line)
    return steps


def matches(expected: list[str], actual: list[str]) -> bool:
    """Line by line; `...` inside a line is any text, a line of only `...` any number of lines."""
    if not expected:
        return not actual
    head, rest = expected[0], expected[1:]
    if head.strip() == "...":
        return any(matches(rest, actual[i:]) for i in range(len(actual) + 1))
    pattern = ".*".join(re.escape(part) for part in head.rstrip().split("..."))
    return bool(actual) and re.fullmatch(pattern, actual[0].rstrip()) is not None and matches(rest, actual[1:])


@pytest.mark.parametrize("block", RUNNABLE, ids=str)
def test_the_documented_commands_run_as_written(block, workdir):
    work, env = workdir
    if block.kind == "sh":
        done = _bash("set -euo pipefail\n" + block.text, work, env)
        assert done.returncode == 0, f"{block}: {done.stdout.strip()[-800:]}"
        return
    for command, expected in _session(block.text):
        done = _bash(command, work, env)
        actual = done.stdout.splitlines()
        assert matches(expected, actual), f"{block}: `{command}` printed:\n" + "\n".join(actual)


@pytest.mark.parametrize("page", PYTHON_PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_the_documented_python_runs_as_written(page, workdir):
    work, env = workdir
    script = "\n\n".join(b.text for b in fenced_blocks(page) if b.kind == PYTHON and not b.illustrative)
    done = subprocess.run([sys.executable, "-c", script], cwd=work, env={**env, "MPLBACKEND": "Agg"},
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=900)
    assert done.returncode == 0, f"{page.relative_to(ROOT)}: {done.stdout.strip()[-1500:]}"


def test_the_wildcards_match_what_they_say():
    assert matches(["a ... c", "...", "end"], ["a b c", "x", "y", "end"])
    assert matches(["...", "end"], ["end"])
    assert not matches(["a ... c"], ["a b d"])
    assert not matches(["one"], ["one", "two"])
