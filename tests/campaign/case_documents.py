"""Generated case stores for the fuzz of case.json reading (tests/campaign/test_damaged_store.py,
benchmarks/fuzz_case_json.py): a valid case.json and results.csv, cut, with bytes flipped, with keys
dropped or given other values, JSON of any shape, and raw bytes."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from hypothesis import strategies as st

from auv_cosim.orchestrator.campaign.case import CaseTask, DamagedCase, finished_record
from auv_cosim.orchestrator.campaign.metrics import MetricSpec
from auv_cosim.orchestrator.campaign.spec import Case

CASE_ID = "0123456789ab"
METRICS = MetricSpec(final=("int.y",))
RECORD = {"case_id": CASE_ID, "status": "completed", "message": "", "error": "", "steps": 10, "end_time": 1.0,
          "wall_time": 0.01, "attempts": 1, "metrics": {"final.int.y": 0.5}}
VALID = json.dumps({"name": "x0=1", "settings": {"int.x0": 1.0}, "metrics_spec": METRICS.as_dict(),
                    "record": RECORD}, indent=1).encode()
RESULTS = b'"time","int.y"\n' + b"".join(f"{k / 10!r},{k / 20!r}\n".encode() for k in range(11))

json_values = st.recursive(st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=20),
                           lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=10), inner,
                                                                                       max_size=4), max_leaves=20)


@st.composite
def records(draw: st.DrawFn) -> bytes:
    """The valid record with keys dropped, added or given any JSON value."""
    record = dict(RECORD)
    for key in draw(st.lists(st.sampled_from([*RECORD, "extra"]), max_size=3)):
        if draw(st.booleans()):
            record.pop(key, None)
        else:
            record[key] = draw(json_values)
    document = {"metrics_spec": METRICS.as_dict(), "record": record}
    if draw(st.booleans()):
        del document[draw(st.sampled_from(sorted(document)))]
    return json.dumps(document).encode()


@st.composite
def mutated(draw: st.DrawFn, valid: bytes) -> bytes:
    """A valid file cut short, or with a few bytes replaced."""
    data = bytearray(valid)
    if draw(st.booleans()):
        return bytes(data[:draw(st.integers(0, len(data)))])
    for _ in range(draw(st.integers(1, 4))):
        data[draw(st.integers(0, len(data) - 1))] = draw(st.integers(0, 255))
    return bytes(data)


case_jsons = st.one_of(mutated(VALID), records(), json_values.map(lambda v: json.dumps(v).encode()),
                       st.binary(max_size=200), st.just(VALID))
results_csvs = st.one_of(st.just(RESULTS), mutated(RESULTS), st.binary(max_size=100))


def task_in(folder: Path) -> CaseTask:
    return CaseTask(None, Case(CASE_ID, "x0=1", {"int.x0": 1.0}, {"int.x0": 1.0}), METRICS, folder)  # type: ignore[arg-type]


def check_store(case_json: bytes, results_csv: bytes, folder: Path) -> str:
    """Read a case stored with these files: "done", "to run" or "damaged"; any other exception is a crash."""
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    (folder / "case.json").write_bytes(case_json)
    (folder / "results.csv").write_bytes(results_csv)
    try:
        return "to run" if finished_record(task_in(folder)) is None else "done"
    except DamagedCase as exc:
        assert "\n" not in str(exc) and str(folder) in str(exc)
        return "damaged"
