"""docs/cli.md is the command line's own reference: every command and flag, as argparse defines them."""

from __future__ import annotations

import argparse

from auv_cosim.orchestrator.commands.cli import _parser
from auv_cosim.orchestrator.commands.reference import _commands, cli_reference
from tests.support import ROOT


def test_docs_cli_md_is_generated_from_the_parser():
    assert (ROOT / "docs" / "cli.md").read_text(encoding="utf-8") == cli_reference(), \
        "regenerate it: python -m auv_cosim.orchestrator.commands.reference > docs/cli.md"


def test_the_reference_lists_every_command_and_every_flag():
    page = cli_reference()
    for name, sub in _commands(_parser([])).items():
        assert f"\n## {name}\n" in page
        for action in (a for a in sub._actions if not isinstance(a, argparse._HelpAction)):  # -h: in the usage
            for flag in action.option_strings:
                assert flag in page, f"{name} {flag}"


def test_every_command_takes_json():
    missing = [name for name, sub in _commands(_parser([])).items()
               if not any("--json" in action.option_strings for action in sub._actions)]
    assert missing == []
