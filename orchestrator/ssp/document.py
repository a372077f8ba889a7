"""An SSP XML document as auv-cosim reads it: files, locations for error messages, typed attributes.

Every error names the file, the line and the element path, e.g.
``SystemStructure.ssd:14 Component 'plant' Connector 'x'``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import unquote, urlparse
from urllib.request import url2pathname

from lxml import etree

from ..errors import WiringError
from ..slaves.description import FmuInfo, Variable
from .format import AUV, OSP, SSC, SSD, SSV, Value, parse_typed

NS = {"ssd": SSD, "ssc": SSC, "ssv": SSV, "osp": OSP, "auv": AUV}


@dataclass
class Part:
    """A component as read: its FMU, connectors and parameter values."""

    element: etree._Element
    name: str
    fmu: Path
    info: FmuInfo
    connectors: dict[str, Variable] = field(default_factory=dict)
    parameters: dict[str, Value] = field(default_factory=dict)
    step_hint: float | None = None


class Document:
    """The .ssd of a system and the files it refers to, read safely (no entities, no network)."""

    def __init__(self, path: Path, ssd: Path) -> None:
        self.source = str(path)
        self.ssd = ssd.resolve()
        self.base = self.ssd.parent
        self.parser = etree.XMLParser(resolve_entities=False, no_network=True, remove_comments=True, remove_pis=True)

    # -- errors ---------------------------------------------------------------------

    def fail(self, element: etree._Element | None, message: str, hint: str = "") -> WiringError:
        return WiringError(self.source, self.where(element) if element is not None else "", message, hint)

    def where(self, element: etree._Element) -> str:
        """e.g. 'SystemStructure.ssd:14 Component 'plant' Connector 'x''."""
        file = self.relative(element.getroottree().docinfo.URL)
        parts = []
        for node in reversed([element, *element.iterancestors()]):
            tag = etree.QName(node).localname
            if tag in ("Component", "Connector", "Parameter", "ParameterSet"):
                parts.append(f"{tag} {node.get('name')!r}")
            elif tag == "Connection":
                start, end = (".".join(filter(None, (node.get(f"{side}Element"), node.get(f"{side}Connector"))))
                              for side in ("start", "end"))
                parts.append(f"Connection {start} -> {end}")
            elif tag in ("ParameterBinding", "DefaultExperiment", "Settings", "Event", "Set", "StepMultiple"):
                parts.append(tag)
        return f"{file}:{element.sourceline} " + (" ".join(parts) or etree.QName(element).localname)

    def relative(self, url: str | None) -> str:
        if not url:
            return "?"
        try:
            return Path(url).relative_to(self.base).as_posix()
        except ValueError:
            return url

    # -- files ----------------------------------------------------------------------

    def parse(self, path: Path, referrer: etree._Element | None) -> etree._Element:
        if not path.is_file():
            raise self.fail(referrer, f"no such file {self.relative(str(path))}")
        try:
            return etree.parse(str(path), self.parser).getroot()
        except etree.XMLSyntaxError as exc:
            raise WiringError(self.source, self.relative(str(path)), f"not well-formed XML: {exc}") from None

    def resolve(self, element: etree._Element, attribute: str) -> Path:
        """A source URI relative to the .ssd (SSP's default sourceBase) or a file: URI, as a path."""
        uri = element.get(attribute)
        if not uri:
            raise self.fail(element, f"missing {attribute} attribute")
        parsed = urlparse(uri)
        if parsed.scheme == "file":
            return Path(url2pathname(parsed.path))
        if parsed.scheme:
            raise self.fail(element, f"{attribute}={uri!r}: only relative and file: URIs are supported")
        return (self.base / unquote(parsed.path)).resolve()

    def annotation(self, owner: etree._Element | None, kind: str) -> etree._Element | None:
        """The owner's ssc:Annotation of the given type, if any."""
        if owner is None:
            return None
        return next((a for a in owner.iterfind("ssd:Annotations/ssc:Annotation", NS) if a.get("type") == kind), None)

    # -- attribute values -----------------------------------------------------------

    def number(self, element: etree._Element, name: str, default: float | None = None) -> float:
        text = element.get(name)
        if text is None:
            if default is None:
                raise self.fail(element, f"missing {name} attribute")
            return default
        try:
            return float(text)
        except ValueError:
            raise self.fail(element, f"{name}={text!r} is not a number") from None

    def boolean(self, element: etree._Element, name: str, default: bool) -> bool:
        text = element.get(name)
        try:
            return default if text is None else bool(parse_typed("Boolean", text))
        except ValueError:
            raise self.fail(element, f"{name}={text!r} is not true or false") from None
