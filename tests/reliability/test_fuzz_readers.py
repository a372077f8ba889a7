"""A fuzz of the readers of the user's text files: generated CSV sources, .opt files and reference
CSVs (tests/reliability/reader_documents.py) raise no exception but the project's own UserError.
benchmarks/fuzz_readers.py runs 10,000 of each."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from auv_cosim.orchestrator.errors import UserError
from tests.reliability.reader_documents import (check_options, check_reference, check_source, option_files,
                                                reference_files, source_files)

FUZZED = {"CSV source": (st.tuples(source_files, st.booleans()), lambda d, f: check_source(d[0], f, d[1])),
          "reference CSV": (reference_files, check_reference),
          ".opt file": (option_files, check_options)}


@pytest.mark.filterwarnings("ignore:Generating overly large repr")
@pytest.mark.parametrize("reader", list(FUZZED))
def test_generated_files_fail_only_with_a_user_error(tmp_path: Path, reader: str) -> None:
    documents, check = FUZZED[reader]

    @settings(max_examples=300, deadline=None, database=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(documents)
    def checked(document) -> None:
        try:
            check(document, tmp_path)
        except UserError:
            pass  # any other exception fails the test, and hypothesis shrinks its file

    checked()
