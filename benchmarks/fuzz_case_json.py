"""Fuzz of reading a campaign's stored cases: `python benchmarks/fuzz_case_json.py [--documents 10000] [--seed 0]`.

Generates case.json and results.csv pairs with hypothesis (tests/campaign/case_documents.py: a valid
store cut short or with bytes replaced, records with keys dropped or of any JSON value, JSON of any
shape, raw bytes) and reads each as a rerun of `auv-cosim sweep` does. A crash is any exception other
than the damaged-case report; the script prints the count, each kind of crash once, and how many
stores were read as done, to run and damaged.
"""

from __future__ import annotations

import argparse
import collections
import sys
import tempfile
import time
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the generator lives beside the tests that use it too

from hypothesis import HealthCheck, Phase, given, seed, settings  # noqa: E402

from tests.campaign.case_documents import case_jsons, check_store, results_csvs  # noqa: E402


def fuzz(documents: int, random_seed: int, folder: Path) -> tuple[collections.Counter[str], collections.Counter[str],
                                                                  dict[str, str]]:
    outcomes: collections.Counter[str] = collections.Counter()
    crashes: collections.Counter[str] = collections.Counter()
    examples: dict[str, str] = {}

    @seed(random_seed)
    @settings(max_examples=documents, phases=[Phase.generate], database=None, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(case_jsons, results_csvs)
    def one(case_json: bytes, results_csv: bytes) -> None:
        try:
            outcomes[check_store(case_json, results_csv, folder / "case")] += 1
        except Exception as exc:  # a crash: what the fuzz is here to find
            frame = traceback.extract_tb(exc.__traceback__)[-1]
            kind = f"{type(exc).__name__} at {Path(frame.filename).name}:{frame.lineno}"
            crashes[kind] += 1
            examples.setdefault(kind, f"{exc!r:.200} from {case_json[:200]!r}")

    one()
    return outcomes, crashes, examples


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--documents", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        started = time.perf_counter()
        outcomes, crashes, examples = fuzz(args.documents, args.seed, Path(tmp))
        wall = time.perf_counter() - started
    count = sum(outcomes.values()) + sum(crashes.values())
    print(f"{count} stores in {wall:.0f} s (seed {args.seed}): {sum(crashes.values())} crashes; "
          + ", ".join(f"{n} {outcome}" for outcome, n in sorted(outcomes.items())))
    for kind, n in crashes.most_common():
        print(f"  {n:5d}  {kind}: {examples[kind]}")


if __name__ == "__main__":
    main()
