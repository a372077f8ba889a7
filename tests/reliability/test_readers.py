"""orchestrator/readers.py: every problem of a user's text file, as one UserError naming the file and line."""

from __future__ import annotations

import pytest

from auv_cosim.orchestrator.errors import UserError
from auv_cosim.orchestrator.readers import csv_rows, json_document, read_text


@pytest.mark.parametrize("data, message", [
    (b"time,y\n0,1\n1,\xe92\n", "line 3: not UTF-8 text (byte 0xe9); save the CSV file as UTF-8"),
    (b"\xff\xfet\x00i\x00", "line 1: not UTF-8 text (byte 0xff); save the CSV file as UTF-8"),  # UTF-16
    (b"time,y\n0," + b"7" * 200_000 + b"\n", "line 2: a cell is longer than 131,072 characters"),
    (b'time,y\n0,"open\n1,2\n', None),  # an open quote swallows the rest: rows, not an error
])
def test_a_csv_file_is_read_or_refused_in_one_line(tmp_path, data, message):
    path = tmp_path / "signal.csv"
    path.write_bytes(data)
    if message is None:
        assert csv_rows(path, "CSV") == [["time", "y"], ["0", "open\n1,2\n"]]
        return
    with pytest.raises(UserError) as caught:
        csv_rows(path, "CSV")
    assert str(caught.value) == f"{path}: {message}"


def test_a_byte_order_mark_is_dropped(tmp_path):
    path = tmp_path / "ref.csv"
    path.write_bytes(b"\xef\xbb\xbftime,y\n")
    assert csv_rows(path, "reference") == [["time", "y"]]


@pytest.mark.parametrize("name, message", [("missing.csv", "no such CSV file"), ("folder", "is a folder, not a file"),
                                           ("nul\0.csv", "the path contains a NUL character")])
def test_a_path_that_names_no_file_is_one_line(tmp_path, name, message):
    (tmp_path / "folder").mkdir()
    with pytest.raises(UserError) as caught:
        read_text(tmp_path / name, "CSV")
    assert str(caught.value) == f"{tmp_path / name}: {message}".replace("\0", "\\0")


@pytest.mark.parametrize("data, message", [(b'{"columns": {', "line 1: not JSON: Expecting property name enclosed in "
                                                             "double quotes"),
                                           (b"[" * 100_000, "nested too deeply to be read"),
                                           (b"\x00\x9f", "line 1: not UTF-8 text (byte 0x9f); save the metadata file "
                                                         "as UTF-8")])
def test_a_damaged_json_file_is_one_line(tmp_path, data, message):
    path = tmp_path / "results.meta.json"
    path.write_bytes(data)
    with pytest.raises(UserError) as caught:
        json_document(path, "metadata")
    assert str(caught.value) == f"{path}: {message}"
