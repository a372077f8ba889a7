"""`auv-cosim build` (the application's FMUs, built with pythonfmu and validated with fmpy) and
`auv-cosim examples` (the shipped examples with those FMUs, anywhere)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from auv_cosim.orchestrator.exits import EXIT_FAILED, EXIT_OK
from auv_cosim.orchestrator.errors import UserError
from auv_cosim.orchestrator.jsonout import json_option, print_json


_OURS = ("AuvPlant", "AuvController", "AuvGuidance")  # what `auv-cosim build` makes, into fmus/


def missing_fmu_hint(path: Path) -> str:
    """The master's hint for an unreadable FMU (orchestrator/plugins.py): ours are built, not shipped."""
    return "run `auv-cosim build` first" if path.parent.name == "fmus" and path.stem in _OURS else ""


def register_build(sub: Any, common: argparse.ArgumentParser) -> None:
    build = sub.add_parser("build", parents=[common], help="build the FMUs of components/ with pythonfmu",
                           description="Build AuvPlant, AuvController and AuvGuidance (or the named ones, or a "
                                       "Python component FILE.py:CLASS, docs/python-components.md) and "
                                       "validate each with fmpy.")
    build.add_argument("names", nargs="*", metavar="NAME",
                       help="model identifiers, or FILE.py:CLASS for your own CoreSlave class (default: ours)")
    build.add_argument("--out", type=Path, default=Path("fmus"), help="destination folder (default: fmus/)")
    json_option(build, "each FMU and its validation problems")
    build.set_defaults(handler=_build)


def _build(args: argparse.Namespace) -> int:
    from fmpy.validation import validate_fmu

    from auv_cosim.orchestrator.slaves.python_component import load_class
    from auv_cosim.orchestrator.wiring import parse_reference

    from ..fmi.build import build, build_class

    references = [name for name in args.names if ":" in name]
    ours = [name for name in args.names if ":" not in name]
    try:
        paths = build(args.out, ours) if ours or not references else []
        for reference in references:
            file, name = parse_reference(reference)
            paths.append(build_class(Path(file), load_class(Path(file), name), args.out))
    except ValueError as exc:
        raise UserError(str(exc)) from None
    checked = {path: validate_fmu(str(path)) for path in paths}
    if args.json:
        print_json({"fmus": [{"path": path, "problems": problems} for path, problems in checked.items()]})
    for path, problems in checked.items() if not args.json else ():
        if not args.quiet or problems:  # -q: only the problems
            print(f"{path}  ({'valid' if not problems else f'{len(problems)} validation problem(s)'})")
        for problem in problems:
            print(f"  - {problem}")
    return EXIT_FAILED if any(checked.values()) else EXIT_OK


def register_examples(sub: Any, common: argparse.ArgumentParser) -> None:
    examples = sub.add_parser("examples", parents=[common], help="copy the shipped examples and our FMUs into a folder",
                              description="Write DIR/examples (wiring files, campaigns, validation references) and "
                                          "DIR/fmus (AuvPlant, AuvController, AuvGuidance, built from the installed "
                                          "sources on first need and cached), so that `auv-cosim run "
                                          "examples/docking.toml` works from DIR after any install.")
    examples.add_argument("dir", type=Path, metavar="DIR", help="destination folder (created; files are overwritten)")
    json_option(examples, "the folders written")
    examples.set_defaults(handler=_examples)


def _examples(args: argparse.Namespace) -> int:
    from .bundled import materialize

    examples = materialize(args.dir)
    if args.json:
        print_json({"examples": examples, "fmus": args.dir / "fmus"})
        return EXIT_OK
    if args.quiet:
        return EXIT_OK
    print(f"examples: {examples}")
    print(f"fmus:     {args.dir / 'fmus'}")
    print(f"try:      cd {args.dir} && auv-cosim run examples/docking.toml")
    return EXIT_OK
