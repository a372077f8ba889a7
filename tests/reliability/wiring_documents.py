"""Generated wiring files for the fuzz test (tests/reliability/test_fuzz_wiring.py) and benchmark
(benchmarks/fuzz_wiring.py): documents shaped like wiring files, with any TOML value anywhere,
near-valid names and numbers at their edges, and raw text that is no TOML at all.

`check_document` runs what a user's file goes through before anything is instantiated: the TOML
reader, the shape checks, the command line's overrides and the checks against the FMUs' model
descriptions. The only exception it may raise is the project's own UserError.
"""

from __future__ import annotations

import datetime
import json
import math
from pathlib import Path
from typing import Any

from hypothesis import strategies as st

from auv_cosim.orchestrator.core.system import load_infos, resolve
from auv_cosim.orchestrator.wiring import load_wiring, with_overrides

FMUS = ("gain.fmu", "clock.fmu", "sampled.fmu")  # copies of the C test FMUs beside the document
COMPONENTS = ("a", "b", "c")
VARIABLES = ("u", "y", "k", "t", "n", "rate")
EXPERIMENT_KEYS = ("start", "stop", "step", "algorithm", "order", "stop_when", "nan", "init_iterations", "exchange",
                   "initialization", "call_timeout")


def build_fmus(folder: Path) -> None:
    """The FMUs that documents name, compiled from tests/fmus/c into folder."""
    from tests.reliability.edge_fmus import build_clock
    from tests.support import build_c_gain

    build_c_gain(folder, sampled=False).rename(folder / "gain.fmu")
    build_c_gain(folder, sampled=True).rename(folder / "sampled.fmu")
    build_clock(folder).rename(folder / "clock.fmu")


def check_document(text: str, folder: Path, settings: list[str]) -> None:
    """Read, shape-check and resolve a wiring file against the FMUs, as `auv-cosim run` does first."""
    path = folder / "fuzz.toml"
    path.write_text(text, encoding="utf-8")
    wiring = with_overrides(load_wiring(path), settings=settings)
    resolve(wiring, load_infos(wiring))


# -- values: mostly what a wiring file holds, now and then something at the edge or of any type ------

def mostly(good: st.SearchStrategy, other: st.SearchStrategy, weight: int = 6) -> st.SearchStrategy:
    """good, about weight times as often as other: most documents get past the first checks
    (st.one_of would draw the two about evenly, however often good is repeated)."""
    return st.sampled_from([True] * weight + [False]).flatmap(lambda pick: good if pick else other)


_edge_numbers = st.sampled_from([0, -1, 1, 2**31 - 1, 2**31, -(2**31) - 1, 2**40, 2**63 - 1, 10**400, 0.0, -0.0,
                                 1e-300, 5e-324, 1e308, -1.5e308, math.inf, -math.inf, math.nan, 0.05, 0.1, 0.3])
numbers = st.one_of(_edge_numbers, st.integers(), st.floats(), st.floats(min_value=-100, max_value=100))
names = mostly(st.sampled_from(COMPONENTS + VARIABLES), st.text(max_size=6), 3)
references = mostly(st.builds(lambda c, v: f"{c}.{v}", st.sampled_from(COMPONENTS), st.sampled_from(VARIABLES)),
                    st.one_of(st.builds(lambda c, v: f"{c}.{v}", names, names), st.text(max_size=12)))
_scalars = st.one_of(numbers, st.booleans(), st.text(max_size=8), references,
                     st.datetimes(min_value=datetime.datetime(1, 1, 1)), st.dates(), st.times())
values = st.recursive(_scalars, lambda inner: st.one_of(st.lists(inner, max_size=3),
                                                        st.dictionaries(names, inner, max_size=3)), max_leaves=6)
settable = mostly(mostly(st.floats(-10, 10), numbers, 2), values, 4)  # a parameter's or an event's value


def sometimes(strategy: st.SearchStrategy) -> st.SearchStrategy:
    """The strategy's value, or now and then any TOML value at all in its place."""
    return mostly(strategy, values, 8)


# -- documents ---------------------------------------------------------------------------------

def _table(required: dict[str, st.SearchStrategy], optional: dict[str, st.SearchStrategy]) -> st.SearchStrategy:
    table = st.fixed_dictionaries({k: sometimes(v) for k, v in required.items()},
                                  optional={k: sometimes(v) for k, v in optional.items()})
    misspelt = st.builds(lambda t, k, v: {**t, k: v}, table, names, values)
    return mostly(table, misspelt, 12)


experiment = _table({"stop": mostly(st.sampled_from([1.0, 2, 0.9, 10.0]), numbers),
                     "step": mostly(st.sampled_from([0.1, 0.3, 0.25, 1, 5.0]), numbers)}, {
    "start": mostly(st.sampled_from([0.0, 0.5, -1]), numbers), "order": st.lists(names, max_size=3),
    "algorithm": st.sampled_from(["jacobi"] * 3 + ["gauss-seidel"] * 3 + ["gauss"]), "stop_when": references,
    "nan": st.sampled_from(["error", "warn"] * 3 + ["x"]), "init_iterations": mostly(st.integers(0, 30), numbers),
    "exchange": st.sampled_from(["consistent", "delayed"]), "initialization": st.sampled_from(["exchange", "none"]),
    "call_timeout": numbers})
component = _table({"fmu": mostly(st.sampled_from(FMUS), st.text(max_size=10), 10)}, {
    "parameters": st.dictionaries(names, settable, max_size=3), "step_multiple": mostly(st.integers(-1, 4), numbers),
    "isolate": st.booleans()})
connection = mostly(st.builds(lambda a, b: f"{a} -> {b}", references, references),
                    st.one_of(st.text(max_size=16),
                              _table({"from": references, "to": references},
                                     {"gain": numbers, "offset": numbers, "convert": st.booleans(),
                                      "variables": st.lists(names, max_size=3)})), 2)
event = _table({"time": mostly(st.floats(0, 2), numbers), "set": st.dictionaries(references, settable, max_size=2)},
               {})
output = _table({}, {"log": st.lists(mostly(references, st.sampled_from(["a.*", "*.y", "a"])), max_size=3),
                     "plots": st.booleans(), "interval": mostly(st.sampled_from([0.1, 0.2, 0.25]), numbers),
                     "figures": st.text(max_size=8)})

documents = _table(
    {"experiment": experiment,
     "components": mostly(st.dictionaries(st.sampled_from(COMPONENTS), component, min_size=1, max_size=3),
                          st.dictionaries(names, component, max_size=3))},
    {"connections": st.lists(connection, max_size=4), "events": st.lists(event, max_size=2), "output": output})

overrides = st.lists(st.one_of(st.builds(lambda r, v: f"{r}={v}", references, st.one_of(numbers, st.text(max_size=6))),
                               st.text(max_size=10)), max_size=2)


def toml(value: Any) -> str:
    """A value as a TOML inline value (the documents need no multi-line syntax)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return "nan" if math.isnan(value) else "inf" if value == math.inf else "-inf" if value == -math.inf \
            else repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False).replace("\x7f", "\\u007f")
    if isinstance(value, (datetime.datetime, datetime.date, datetime.time)):
        return value.isoformat()
    if isinstance(value, list):
        return "[" + ", ".join(toml(v) for v in value) + "]"
    return "{" + ", ".join(f"{toml(str(k))} = {toml(v)}" for k, v in value.items()) + "}"


def document_text(document: dict[str, Any]) -> str:
    return "".join(f"{toml(key)} = {toml(value)}\n" for key, value in document.items())


def _mutated(text: str, position: int, insert: str, cut: int) -> str:
    position %= len(text) + 1
    return text[:position] + insert + text[position + cut:]


texts = mostly(documents.map(document_text), st.one_of(
    st.builds(_mutated, documents.map(document_text), st.integers(0, 10**6), st.text(max_size=4), st.integers(0, 4)),
    st.builds(lambda n, open_, close: "x = " + open_ * n + close * n + "\n", st.integers(1, 3000),
              st.sampled_from(["[", "{a = "]), st.sampled_from(["]", "}"])),
    st.text(max_size=40)), 4)
