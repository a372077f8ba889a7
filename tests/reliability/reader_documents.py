"""Generated files for the readers of the user's text files: CSV sources, .opt files and reference
CSVs (hypothesis strategies), and the check each gets: what `auv-cosim run` and `validate` do
with such a file before they step anything. Used by test_fuzz_readers.py and
benchmarks/fuzz_readers.py; a crash is any exception but the project's own UserError."""

from __future__ import annotations

from pathlib import Path

from hypothesis import strategies as st

from auv_cosim.orchestrator.results.tables import Table, experiment_step, read_options, read_table
from auv_cosim.orchestrator.slaves.sources import read_source
from auv_cosim.orchestrator.validation.validate import check_grid
from auv_cosim.orchestrator.wiring import Source

_SPECIAL = ["", " ", "nan", "NaN", "inf", "-inf", "1e400", "-0", "0x10", "1_000", "true", "false", "1.0", "0.0",
            '"a,b"', '"', "\0", "\ufeff", "1e-300", "5e-324", "9" * 400, "time", "y [m]", "y [", "t;y"]
cells = st.one_of(st.floats().map(repr), st.integers(-10**30, 10**30).map(str), st.text(max_size=12),
                  st.sampled_from(_SPECIAL))
separators = st.sampled_from([",", ",", ",", ";", "\t", " , "])
endings = st.sampled_from(["\n", "\r\n", "\r", "\n\n"])


@st.composite
def tables(draw: st.DrawFn, header: list[str] | None = None) -> str:
    """A CSV-shaped text: a header of names (with units), rows of cells, some of them bad."""
    names = header or draw(st.lists(st.one_of(st.from_regex(r"[a-z][a-z0-9_]{0,6}( \[[a-z/]{0,3}\])?",
                                                            fullmatch=True), cells), min_size=0, max_size=5))
    sep, end = draw(separators), draw(endings)
    times = draw(st.lists(st.one_of(st.floats(-1e3, 1e3).map(repr), cells), max_size=12))
    if draw(st.booleans()):
        times = sorted(times, key=lambda t: float(t) if _number(t) else 0.0)
    rows = []
    for t in times:
        width = max(0, len(names) + draw(st.integers(-1, 1)))  # a cell too few or too many, now and then
        rows.append(sep.join([t, *draw(st.lists(cells, min_size=width, max_size=width))]))
    first = draw(st.sampled_from(["time", "time", "Time", "", "t"]))
    return end.join([sep.join([first, *names]), *rows]) + draw(st.sampled_from([end, ""]))


@st.composite
def encoded(draw: st.DrawFn, text: st.SearchStrategy[str]) -> bytes:
    """The text as bytes: UTF-8, with a byte order mark, Latin-1, or with bytes cut, inserted or replaced."""
    body = draw(text)
    kind = draw(st.sampled_from(["utf-8", "utf-8", "bom", "latin-1", "mutated"]))
    if kind == "bom":
        return b"\xef\xbb\xbf" + body.encode("utf-8", "surrogatepass")
    if kind == "latin-1":
        return body.encode("latin-1", "replace")
    data = bytearray(body.encode("utf-8", "surrogatepass"))
    if kind == "mutated":
        for _ in range(draw(st.integers(1, 4))):
            at = draw(st.integers(0, len(data)))
            action = draw(st.sampled_from(["cut", "insert", "replace"]))
            if action == "cut":
                del data[at:at + draw(st.integers(1, 8))]
            elif action == "insert":
                data[at:at] = draw(st.binary(min_size=1, max_size=4))
            elif at < len(data):
                data[at] = draw(st.integers(0, 255))
    return bytes(data)


huge_cell = st.just(b"time,y\n0," + b"9" * 140_000 + b"\n")
source_files = st.one_of(encoded(tables()), st.binary(max_size=600), huge_cell)
reference_files = st.one_of(encoded(tables()), st.binary(max_size=600), huge_cell,
                            encoded(tables(header=["y"])))

_OPTION_VALUES = st.one_of(st.floats().map(repr), st.sampled_from(["nan", "inf", "-1", "0", "1e-300", "1e300", "x",
                                                                  "", "1,2", "0.0.1"]), st.text(max_size=8))


@st.composite
def option_texts(draw: st.DrawFn) -> str:
    keys = draw(st.lists(st.sampled_from(["StartTime", "StopTime", "StepSize", "RelTol", "AbsTol", "Other", ""]),
                         max_size=6))
    sep = draw(st.sampled_from([", ", ",", " ", ";", ":"]))
    return "\n".join(f"{key}{sep}{draw(_OPTION_VALUES)}" for key in keys) + draw(st.sampled_from(["\n", ""]))


option_files = st.one_of(encoded(option_texts()), st.binary(max_size=300))


def check_source(data: bytes, folder: Path, hold: bool) -> None:
    path = folder / "source.csv"
    path.write_bytes(data)
    source = Source(name="s", csv=path, constant={}, interpolation="hold" if hold else "linear", extrapolation="hold",
                    units={}, types={"y": "Integer"} if hold else {})
    read_source(source, folder / "w.toml")


def check_reference(data: bytes, folder: Path) -> None:
    """What validate does with a reference before it simulates: read it, take its grid, bound the work."""
    path = folder / "reference.csv"
    path.write_bytes(data)
    reference = read_table(path, "reference", min_rows=2)  # as validate reads it
    options = read_options(None, reference)
    check_grid(options, reference, None)


REFERENCE = Table(Path("ref.csv"), ["y"], __import__("numpy").array([0.0, 0.5, 1.0]), {"y": ["0", "1", "2"]})


def check_options(data: bytes, folder: Path) -> None:
    path = folder / "model_ref.opt"
    path.write_bytes(data)
    options = read_options(path, REFERENCE)
    experiment_step(options)
    check_grid(options, REFERENCE, path)


def _number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True
