"""docs/cli.md: every command and flag, written from the argparse definitions themselves
(tests/docs/test_cli_reference.py keeps the page in sync). Regenerate it with
``python -m auv_cosim.orchestrator.commands.reference > docs/cli.md``."""

from __future__ import annotations

import argparse

from .cli import _parser

WIDTH = 100  # of the usage lines, whatever the terminal that regenerates the page

_HEADER = """# Command-line reference

Generated from the command line's own definitions by
`python -m auv_cosim.orchestrator.commands.reference > docs/cli.md`; a test
fails when the two differ. Every command takes `--debug` (the traceback of an
error), `-v` (the FMUs' informational messages) and `-q` before or after its
name. `-q` drops progress, warnings and summaries, leaving what a command was
asked to print (an FMU's interface, the schema, the environment, a list) and
its errors; the exit status still tells the outcome. `--json` prints the
command's outcome as one JSON document on stdout instead of text.
Exit status: 0 done, 1 a failed run or check, 2 bad input, 128 + N stopped by
signal N, 70 a bug in auv-cosim.
"""


def cli_reference() -> str:
    parser = _parser([])
    lines = [_HEADER, _usage(parser), "", *_options(parser, top=True)]
    for name, sub in _commands(parser).items():
        lines += ["", f"## {name}", "", (sub.description or "").strip() or _help_of(parser, name), "",
                  _usage(sub), "", *_options(sub)]
    return "\n".join(lines).rstrip() + "\n"


def _commands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(action.choices)


def _help_of(parser: argparse.ArgumentParser, name: str) -> str:
    action = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return next(c.help for c in action._choices_actions if c.dest == name)


def _usage(parser: argparse.ArgumentParser) -> str:
    formatter = argparse.HelpFormatter(parser.prog, width=WIDTH)
    formatter.add_usage(parser.usage, parser._actions, parser._mutually_exclusive_groups, prefix="")
    return "```text\n" + formatter.format_help().strip() + "\n```"


def _options(parser: argparse.ArgumentParser, top: bool = False) -> list[str]:
    formatter = argparse.HelpFormatter(parser.prog, width=WIDTH)
    rows = ["| argument | meaning |", "| --- | --- |"]
    for action in parser._actions:
        if isinstance(action, (argparse._HelpAction, argparse._SubParsersAction)):
            continue
        if not top and action.dest in ("debug", "verbose", "quiet"):
            continue  # the global options, listed once at the top
        invocation = formatter._format_action_invocation(action)
        text = formatter._expand_help(action) if action.help else ""
        rows.append(f"| `{invocation}` | {text.replace('|', '&#124;').replace('<', '&lt;')} |")
    return rows if len(rows) > 2 else []


if __name__ == "__main__":
    print(cli_reference(), end="")
