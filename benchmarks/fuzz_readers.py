"""Fuzz of the readers of the user's text files: `python benchmarks/fuzz_readers.py [--documents 10000] [--seed 0]`.

Generates CSV sources, reference CSVs and .opt files with hypothesis
(tests/reliability/reader_documents.py: CSV-shaped texts with bad cells, separators and line
endings, in UTF-8, with a byte order mark, in Latin-1 or with bytes cut, inserted or replaced;
raw bytes; a cell over the csv module's limit) and runs each through what `auv-cosim run` and
`validate` do with such a file before they step anything. A crash is any exception other than the
project's own UserError; the script prints, for each reader, the count and each kind of crash once.
"""

from __future__ import annotations

import argparse
import collections
import sys
import tempfile
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the generators live beside the tests that use them too

from hypothesis import HealthCheck, Phase, given, seed, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from auv_cosim.orchestrator.errors import UserError  # noqa: E402
from tests.reliability.reader_documents import (check_options, check_reference, check_source,  # noqa: E402
                                                option_files, reference_files, source_files)

READERS = {"CSV source": (st.tuples(source_files, st.booleans()), lambda d, f: check_source(d[0], f, d[1])),
           "reference CSV": (reference_files, check_reference),
           ".opt file": (option_files, check_options)}


def fuzz(reader: str, documents: int, random_seed: int, folder: Path) -> tuple[int, collections.Counter[str],
                                                                               dict[str, str]]:
    strategy, check = READERS[reader]
    crashes: collections.Counter[str] = collections.Counter()
    examples: dict[str, str] = {}
    count = 0

    @seed(random_seed)
    @settings(max_examples=documents, phases=[Phase.generate], database=None, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(strategy)
    def one(document) -> None:
        nonlocal count
        count += 1
        try:
            check(document, folder)
        except UserError:
            pass
        except Exception as exc:  # a crash: what the fuzz is here to find
            frame = traceback.extract_tb(exc.__traceback__)[-1]
            kind = f"{type(exc).__name__} at {Path(frame.filename).name}:{frame.lineno}"
            crashes[kind] += 1
            examples.setdefault(kind, f"{exc!r:.200} from {repr(document)[:200]}")

    one()
    return count, crashes, examples


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--documents", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    failed = False
    for reader in READERS:
        with tempfile.TemporaryDirectory() as tmp:
            count, crashes, examples = fuzz(reader, args.documents, args.seed, Path(tmp))
        print(f"{reader}: {count} generated files, {sum(crashes.values())} crashes")
        for kind, n in crashes.most_common():
            print(f"  {n:5d}  {kind}: {examples[kind]}")
        failed = failed or bool(crashes)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
