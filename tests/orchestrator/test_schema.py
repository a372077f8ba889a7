"""The JSON Schema of a wiring file: shipped as generated, made from the checks' own key
definitions, so that an editor never flags a file that auv-cosim runs, and flags what it rejects."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import jsonschema
import pytest
from hypothesis import HealthCheck, given, settings

from auv_cosim.orchestrator.errors import WiringError
from auv_cosim.orchestrator.schema import schema_text, wiring_schema
from auv_cosim.orchestrator.wiring import load_wiring, parse_wiring, read_toml
from tests.reliability.wiring_documents import documents
from tests.support import ROOT

SHIPPED = ROOT / "examples" / "wiring.schema.json"
VALIDATOR = jsonschema.Draft7Validator(wiring_schema())


def _wiring_examples() -> list[Path]:
    return sorted(p for p in (ROOT / "examples").rglob("*.toml") if "campaigns" not in p.parts)


def test_the_shipped_schema_is_the_generated_one_and_the_command_prints_it():
    assert SHIPPED.read_text(encoding="utf-8") == schema_text(), \
        "regenerate it: auv-cosim schema -o examples/wiring.schema.json"
    printed = subprocess.run([sys.executable, "-m", "auv_cosim.orchestrator", "schema"], capture_output=True,
                             text=True, check=True).stdout
    assert json.loads(printed) == wiring_schema()
    jsonschema.Draft7Validator.check_schema(wiring_schema())


@pytest.mark.parametrize("path", _wiring_examples(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_example_wiring_file_validates(path):
    load_wiring(path)  # a wiring file auv-cosim runs
    errors = [f"{'.'.join(map(str, e.absolute_path))}: {e.message}" for e in VALIDATOR.iter_errors(read_toml(path, "wiring"))]
    assert errors == []


def test_there_are_example_wiring_files():
    assert len(_wiring_examples()) >= 8


@settings(max_examples=300, deadline=None, database=None, derandomize=True, suppress_health_check=list(HealthCheck))
@given(documents)
def test_a_document_the_checks_accept_the_schema_accepts(document):
    try:
        parse_wiring(document, Path("/nowhere/fuzz.toml"))
    except WiringError:
        return
    assert [e.message for e in VALIDATOR.iter_errors(document)] == []


@pytest.mark.parametrize("document, key", [
    ({"experiment": {"stop": 1, "step": 0.1, "stpo": 2}, "components": {"a": {"fmu": "a.fmu"}}}, "experiment.stpo"),
    ({"experiment": {"stop": 1, "step": 0.1, "algorithm": "gauss"}, "components": {"a": {"fmu": "a.fmu"}}},
     "experiment.algorithm"),
    ({"experiment": {"step": 0.1}, "components": {"a": {"fmu": "a.fmu"}}}, "experiment.stop"),
    ({"experiment": {"stop": 1, "step": 0.1}, "components": {"a": {"fmu": "a.fmu", "python": "a.py:A"}}},
     "components.a"),
    ({"experiment": {"stop": 1, "step": 0.1}, "components": {"a": {"fmu": "a.fmu"}},
      "output": {"format": "hdf5"}}, "output.format"),
    ({"experiment": {"stop": 1, "step": 0.1}, "components": {"a": {"fmu": "a.fmu", "step_multiple": 0}}},
     "components.a.step_multiple"),
])
def test_what_the_checks_reject_by_shape_the_schema_rejects(document, key):
    with pytest.raises(WiringError, match=key.replace(".", r"\.")):
        parse_wiring(document, Path("/nowhere/bad.toml"))
    assert list(VALIDATOR.iter_errors(document)), f"the schema accepts what the checks reject at {key}"
