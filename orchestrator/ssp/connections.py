"""Connections: which output feeds which input, and the LinearTransformation on the way.

A connection's start and end do not say which way data flows; the connected
variables do. A LinearTransformation acts after any unit conversion, unless
suppressUnitConversion is true (SSP 1.0, ssc schema).
"""

from __future__ import annotations

from lxml import etree

from ..errors import did_you_mean
from ..slaves.description import Variable
from ..wiring import Connection
from .document import NS, Document, Part

_TRANSFORMATIONS = ("BooleanMappingTransformation", "IntegerMappingTransformation",
                    "EnumerationMappingTransformation")


def read_connections(doc: Document, system: etree._Element, parts: dict[str, Part]) -> list[Connection]:
    connections = []
    for element in system.iterfind("ssd:Connections/ssd:Connection", NS):
        (a, va), (b, vb) = (_end(doc, element, parts, side) for side in ("start", "end"))
        if va.causality == "input" and vb.causality == "output":  # start and end do not give the direction
            (a, va), (b, vb) = (b, vb), (a, va)
        key = doc.where(element)
        gain, offset = _transformation(doc, element, a, va, b, vb)
        explicit = gain is not None
        connections.append(Connection(f"{a.name}.{va.name}", f"{b.name}.{vb.name}", key, gain, offset,
                                      convert=not explicit and va.type == "Real"))
    return connections



def _end(doc: Document, element: etree._Element, parts: dict[str, Part], side: str) -> tuple[Part, Variable]:
    component, connector = element.get(f"{side}Element"), element.get(f"{side}Connector", "")
    if component is None:
        raise doc.fail(element, "connections to system connectors are not supported")
    if component not in parts:
        raise doc.fail(element, f"unknown component {component!r}", did_you_mean(component, parts))
    part = parts[component]
    if connector not in part.connectors:
        raise doc.fail(element, f"{component} has no Connector {connector!r}",
                       "every connected variable needs a Connector on its Component")
    return part, part.connectors[connector]



def _transformation(doc: Document, element: etree._Element, a: Part, va: Variable, b: Part,
                   vb: Variable) -> tuple[float | None, float | None]:
    """(gain, offset) for the wiring, or (None, None) to convert units by the FMUs' definitions."""
    for name in _TRANSFORMATIONS:
        if element.find(f"ssc:{name}", NS) is not None:
            raise doc.fail(element, f"{name} is not supported", "only LinearTransformation is")
    linear = element.find("ssc:LinearTransformation", NS)
    suppress = doc.boolean(element, "suppressUnitConversion", False)
    if va.type != "Real" or (linear is None and not suppress):
        return None, None
    factor = doc.number(linear, "factor", 1.0) if linear is not None else 1.0
    offset = doc.number(linear, "offset", 0.0) if linear is not None else 0.0
    if suppress or va.unit == vb.unit or va.unit is None or vb.unit is None:
        return factor, offset
    source, target = a.info.units.get(va.unit), b.info.units.get(vb.unit)
    if source is None or target is None or source.dimension != target.dimension:
        raise doc.fail(element, f"cannot convert [{va.unit}] to [{vb.unit}] before the LinearTransformation",
                       'set suppressUnitConversion="true" if the transformation is the whole conversion')
    # the transformation acts on the value already converted to the target unit (SSP 1.0, ssc schema)
    unit_gain, unit_offset = source.factor / target.factor, (source.offset - target.offset) / target.factor
    return factor * unit_gain, factor * unit_offset + offset
