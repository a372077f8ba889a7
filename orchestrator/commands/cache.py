"""`auv-cosim cache list|clean`: the user cache of unpacked and built FMUs (orchestrator/cache.py)."""

from __future__ import annotations

import argparse
import shutil

from ..cache import cache_root, entries
from ..errors import UserError
from ..exits import EXIT_OK
from ..jsonout import json_option, print_json


def register(subparsers: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    parser = subparsers.add_parser(
        "cache", parents=[common], help="list or clean the cache of unpacked and built FMUs",
        description="The cache ($AUVCOSIM_CACHE, else ~/.cache/auv-cosim, $XDG_CACHE_HOME honoured; `cache list` "
                    "prints where) holds every FMU a run has unpacked, named by its content, and the FMUs built "
                    "for the examples. Everything in it is rebuilt on demand.")
    parser.add_argument("action", choices=("list", "clean"), help="list: each item with its size and age; "
                                                                  "clean: remove items")
    parser.add_argument("--older-than", type=float, metavar="DAYS",
                        help="clean only items not used for this many days (default: all)")
    json_option(parser, "the items listed or removed")
    parser.set_defaults(handler=_cache)


def _cache(args: argparse.Namespace) -> int:
    if args.older_than is not None and not args.older_than >= 0:
        raise UserError(f"--older-than {args.older_than:g}: give a number of days >= 0")
    items = entries()
    if args.action == "list":
        if args.json:
            print_json({"cache": cache_root(), "items": [{"path": path, "bytes": size, "age_days": age}
                                                         for path, size, age in items]})
            return EXIT_OK
        for path, size, age in items:
            print(f"{_megabytes(size):>9}  {age:6.1f} d  {path.relative_to(cache_root())}")
        print(f"{len(items)} item(s), {_megabytes(sum(size for _, size, _ in items))} in {cache_root()}")
        return EXIT_OK
    doomed = [(path, size) for path, size, age in items if args.older_than is None or age >= args.older_than]
    for path, _ in doomed:
        shutil.rmtree(path) if path.is_dir() and not path.is_symlink() else path.unlink()  # a link, not its target
    if args.json:
        print_json({"cache": cache_root(), "removed": [path for path, _ in doomed],
                    "bytes": sum(size for _, size in doomed)})
    elif not args.quiet:
        print(f"removed {len(doomed)} item(s), {_megabytes(sum(size for _, size in doomed))}, from {cache_root()}")
    return EXIT_OK


def _megabytes(size: int) -> str:
    return f"{size / 1e6:.1f} MB"
