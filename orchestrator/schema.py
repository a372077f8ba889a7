"""The JSON Schema of a wiring file, made from the key definitions that wiring.py checks by
(wiring_keys.py), for editors: taplo / Even Better TOML complete and check a file that
starts with ``#:schema ./wiring.schema.json`` (docs/wiring.md)."""

from __future__ import annotations

import json
from typing import Any

from . import plugins
from .wiring_keys import (ARROW_PATTERN, COMPONENT, CONNECTION, EVENT, EXPERIMENT, FMI_INTEGER, NAME_PATTERN, OUTPUT,
                          SOURCE, Key)

DRAFT = "http://json-schema.org/draft-07/schema#"  # the draft taplo and VS Code implement
_SCALAR = {"type": ["number", "boolean", "string"]}


def wiring_schema() -> dict[str, Any]:
    figures = tuple(plugins.names("figures"))
    output = {**OUTPUT, "figures": Key("string", OUTPUT["figures"].description, "", choices=figures)}
    component = _table(COMPONENT)
    component["oneOf"] = [{"required": ["fmu"]}, {"required": ["python"]}]
    source = _table(SOURCE)
    source["oneOf"] = [{"required": ["csv"]}, {"required": ["constant"]}]
    return {
        "$schema": DRAFT,
        "title": "auv-cosim wiring file",
        "description": "A co-simulation system: FMUs, signal sources, connections, events and output (docs/wiring.md)",
        "type": "object",
        "additionalProperties": False,
        "required": ["experiment", "components"],
        "properties": {
            "experiment": _table(EXPERIMENT),
            "components": {"type": "object", "description": "the FMUs and Python components, by name",
                           "minProperties": 1, "propertyNames": {"pattern": NAME_PATTERN},
                           "additionalProperties": component},
            "sources": {"type": "object", "description": "signals that no FMU computes, by name",
                        "propertyNames": {"pattern": NAME_PATTERN}, "additionalProperties": source},
            "connections": {"type": "array", "description": "\"a.y -> b.u\" strings or {from, to} tables",
                            "items": {"oneOf": [{"type": "string", "pattern": ARROW_PATTERN}, _table(CONNECTION)]}},
            "events": {"type": "array", "description": "values set at given times",
                       "items": _table(EVENT)},
            "output": _table(output),
        },
    }


def schema_text() -> str:
    return json.dumps(wiring_schema(), indent=2) + "\n"


def _table(keys: dict[str, Key]) -> dict[str, Any]:
    table: dict[str, Any] = {"type": "object", "additionalProperties": False,
                             "properties": {name: _key(key) for name, key in keys.items()}}
    required = [name for name, key in keys.items() if key.required]
    if required:
        table["required"] = required
    return table


def _key(key: Key) -> dict[str, Any]:
    schema: dict[str, Any] = {"description": key.description}
    schema.update(_KINDS[key.kind](key))
    if key.default is not None and key.default != "" and key.kind not in ("scalars", "texts"):
        schema["default"] = list(key.default) if isinstance(key.default, tuple) else key.default
    return schema


def _number(key: Key) -> dict[str, Any]:
    schema: dict[str, Any] = {"type": "number"}
    if key.above is not None:
        schema["exclusiveMinimum"] = key.above
    if key.below is not None:
        schema["exclusiveMaximum"] = key.below
    return schema


def _string(key: Key) -> dict[str, Any]:
    schema: dict[str, Any] = {"type": "string"}
    if key.choices:
        schema["enum"] = list(key.choices)
    if key.pattern:
        schema["pattern"] = key.pattern
    return schema


def _texts(key: Key) -> dict[str, Any]:
    value: dict[str, Any] = {"type": "string"}
    if key.choices:
        value["enum"] = list(key.choices)
    return {"type": "object", "additionalProperties": value}


_KINDS = {
    "number": _number,
    "integer": lambda key: {"type": "integer", "minimum": key.minimum, "maximum": FMI_INTEGER[1]},
    "boolean": lambda key: {"type": "boolean"},
    "string": _string,
    "strings": lambda key: {"type": "array", "items": {"type": "string"}},
    "path": lambda key: {"type": "string"},
    "scalars": lambda key: {"type": "object", "additionalProperties": _SCALAR},
    "texts": _texts,
    "real_time": lambda key: {"oneOf": [{"type": "boolean"}, _number(key)]},
    "relaxation": lambda key: {"oneOf": [{"const": "aitken"}, _number(key)]},
}
