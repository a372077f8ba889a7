"""The `auv-cosim` command line.

Every user error ends as one line on stderr and a non-zero exit status; pass
--debug for the traceback.
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
import traceback
from pathlib import Path
from collections.abc import Callable
from typing import Any, NoReturn

from .. import __version__, plugins, supervisor
from ..errors import Interrupted, SimulationError, UserError, one_line
from ..exits import EXIT_BUG, EXIT_FAILED, EXIT_USAGE

# One module per command, in the order --help lists them; each has register(subparsers, common)
# adding a parser whose handler returns an exit status, and imports what it runs only when it runs.
_COMMAND_MODULES = ("run", "info", "validate", "export_ssp", "env", "sweep", "cache", "crosscheck", "schema")
_BUILT_IN = ("run", "info", "validate", "export-ssp", "env", "sweep", "cache", "crosscheck", "schema")


def main(argv: list[str] | None = None) -> None:
    sys.exit(_main(argv))


def _raise_interrupted(signum: int, frame: Any) -> None:
    raise Interrupted(signum)


def _main(argv: list[str] | None) -> int:
    for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):  # from start-up on: one line, 128 + signal
        signal.signal(signum, _raise_interrupted)
    args = argparse.Namespace(debug=False)

    def parse_and_run() -> int:
        nonlocal args
        parser = _parser(sys.argv[1:] if argv is None else argv)
        if "_ARGCOMPLETE" in os.environ:  # a shell asking for completions; importing argcomplete costs 50 ms otherwise
            import argcomplete

            argcomplete.autocomplete(parser)
        args = parser.parse_args(argv)
        if getattr(args, "supervised", False) and supervisor.enabled():  # a run: in a child (supervisor.py)
            return supervisor.supervised(lambda: _reported(lambda: args.handler(args), lambda: args.debug))
        return args.handler(args)

    return _reported(parse_and_run, lambda: args.debug)


def _reported(task: Callable[[], int], debug: Callable[[], bool]) -> int:
    """task()'s exit status; an error it raises as one line on stderr and the status for its kind."""
    try:
        return task()
    except SimulationError as exc:  # a run that failed before it began (a component's import called sys.exit)
        if debug():
            traceback.print_exc()
        print(f"auv-cosim: failed: {one_line(str(exc))}", file=sys.stderr)
        return EXIT_FAILED
    except UserError as exc:
        if debug():
            traceback.print_exc()
        print(f"auv-cosim: error: {one_line(str(exc))}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt as exc:
        signum = getattr(exc, "signum", signal.SIGINT)  # a sweep's own interruption says how to resume
        stopped = "interrupted" if signum == signal.SIGINT else f"stopped by {signal.Signals(signum).name}"
        print(f"auv-cosim: {str(exc) or stopped}", file=sys.stderr)
        return 128 + signum
    except BrokenPipeError:  # e.g. `auv-cosim info X.fmu | head -1`
        _drop_stdout()
        print("auv-cosim: error: the output pipe was closed before everything was written", file=sys.stderr)
        return EXIT_FAILED
    except OSError as exc:  # the environment's: a full disk, a folder that vanished, a name too long
        if debug():
            traceback.print_exc()
        print(f"auv-cosim: error: {_os_error(exc)}", file=sys.stderr)
        return EXIT_FAILED
    except Exception as exc:
        if debug():
            traceback.print_exc()
        print(f"auv-cosim: internal error: {type(exc).__name__}: {one_line(str(exc))} (rerun with --debug for the traceback "
              "and report it)", file=sys.stderr)
        return EXIT_BUG
    finally:
        try:
            sys.stdout.flush()
        except BrokenPipeError:  # output that only a pipe closed early was waiting for
            _drop_stdout()
        sys.stderr.flush()


def _drop_stdout() -> None:
    """Send what stdout still holds to /dev/null: the reader has gone."""
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


def _os_error(exc: OSError) -> str:
    """An operating system error as one line: the file, then what went wrong with it."""
    from ..errors import printable

    what = exc.strerror or str(exc)
    return f"{printable(Path(exc.filename))}: {what}" if isinstance(exc.filename, str) else what


class _Parser(argparse.ArgumentParser):
    """argparse whose errors are one line, as every other error is; --help still shows the usage.
    Its subcommands' parsers are of this class too."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {one_line(message)} (see {self.prog} --help)\n")


def _parser(argv: list[str]) -> argparse.ArgumentParser:
    parser = _Parser(
        prog="auv-cosim",
        description="FMI 2.0 co-simulation of AUV guidance, control and vehicle dynamics.",
        epilog="Start with: auv-cosim examples DIR && cd DIR && auv-cosim run examples/docking.toml "
               "(auv-cosim examples copies the examples and our FMUs into DIR)",
    )
    parser.add_argument("--version", action="version", version=f"auv-cosim {__version__}")
    _global_options(parser, argparse.SUPPRESS)
    common = argparse.ArgumentParser(add_help=False)
    _global_options(common, argparse.SUPPRESS)
    parser.set_defaults(debug=False, verbose=False, quiet=False)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    for module in _COMMAND_MODULES:
        importlib.import_module(f"{__package__}.{module}").register(sub, common)
    for name in _plugin_commands(argv):
        plugins.load("commands", name)(sub, common)
    return parser


def _global_options(parser: argparse.ArgumentParser, default: Any) -> None:
    """--debug, -v and -q, accepted before or after the command. The copy after the command
    defaults to SUPPRESS, so it does not undo the one before it."""
    parser.add_argument("--debug", action="store_true", default=default, help="show the traceback of an error")
    volume = parser.add_mutually_exclusive_group()
    volume.add_argument("-v", "--verbose", action="store_true", default=default,
                        help="also show the FMUs' informational log messages")
    volume.add_argument("-q", "--quiet", action="store_true", default=default,
                        help="no progress bar, no warnings and no summary; errors still print")


def _plugin_commands(argv: list[str]) -> tuple[str, ...]:
    """The application commands to load: only the one asked for, so that running any
    built-in command imports no application code; all of them for the overview."""
    asked = next((a for a in argv if not a.startswith("-")), None)
    if asked in _BUILT_IN:
        return ()
    return (asked,) if asked in plugins.names("commands") else plugins.names("commands")
