"""Reading model XML safely: no DOCTYPE or ENTITY declarations, size-limited files, line numbers.

A DOCTYPE's entities can stand for any text (a mass, a whole element) and expand exponentially
("billion laughs"); no URDF or xacro file needs one, so every document is refused that declares
one, before any parser builds it. `parse_xacro_file` builds the very DOM that xacro builds from
a file (``xml.dom.minidom``'s expat builder, the file read as xacro reads it) and records the
line of each element, text and comment node for the safe mode's messages.
"""

from __future__ import annotations

import stat
import xml.dom.minidom
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from xml.dom import expatbuilder
from xml.parsers import expat

from exochain.errors import ModelError

MAX_FILE_BYTES = 64 * 1024 * 1024  # a model, include or mesh file
TRUST_HINT = "a trusted file loads unchecked with trusted=True (CLI --trust-xacro)"


def check_file(path: Path, what: str) -> int:
    """Check that ``path`` is a regular file of at most `MAX_FILE_BYTES`; return its size.

    Raises:
        ModelError: Missing, not a regular file (a fifo, a device, a folder), or too large.
    """
    try:
        info = path.stat()
    except OSError as exc:
        raise ModelError(f"{what} {str(path)!r} cannot be read: {exc.strerror}") from None
    if not stat.S_ISREG(info.st_mode):
        raise ModelError(
            f"{what} {str(path)!r} is not a regular file (a fifo, device or folder); "
            "accepted: a regular file"
        )
    if info.st_size > MAX_FILE_BYTES:
        raise ModelError(
            f"{what} {str(path)!r} has {info.st_size} bytes; accepted: at most {MAX_FILE_BYTES}"
        )
    return info.st_size


def refuse_declarations(text: str | bytes, label: str, kind: str = "XML") -> None:
    """Refuse a document with a DOCTYPE (and so any ENTITY declaration).

    Raises:
        ModelError: The document declares a DOCTYPE, or is not well-formed XML.
    """
    parser = expat.ParserCreate()

    def doctype(*_: object) -> None:
        raise _Declared(parser.CurrentLineNumber)

    parser.StartDoctypeDeclHandler = doctype
    parser.EntityDeclHandler = doctype
    try:
        parser.Parse(text, True)
    except _Declared as declared:
        raise ModelError(_declared_message(label, declared.line)) from None
    except expat.ExpatError as exc:
        raise ModelError(f"malformed {kind} in {label}: {exc}") from None


def parse_urdf_root(text: str, label: str) -> ET.Element:
    """Parse URDF text without declarations; return its ``<robot>`` element.

    Raises:
        ModelError: A DOCTYPE, malformed XML, or a root element other than ``<robot>``.
    """
    refuse_declarations(text, label, "URDF XML")
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise ModelError(f"malformed URDF XML in {label}: {exc}") from None
    if root.tag != "robot":
        raise ModelError(f"{label}: root element is <{root.tag}>; accepted: <robot>")
    return root


@dataclass
class XacroFile:
    """A parsed xacro file: its DOM (as xacro builds it) and the line of each node."""

    path: Path
    label: str
    document: xml.dom.minidom.Document
    lines: dict[int, int] = field(default_factory=dict)

    @property
    def root(self) -> Any:
        """The document element (typed Any: minidom's stubs type its children as bare Nodes)."""
        return self.document.documentElement

    def line(self, node: xml.dom.minidom.Node) -> int:
        """Return the line on which ``node`` starts (0 if unknown)."""
        return self.lines.get(id(node), 0)

    def where(self, node: xml.dom.minidom.Node) -> str:
        """Return ``file:line`` of ``node`` for messages."""
        return f"{self.label}:{self.line(node)}"


def parse_xacro_file(path: Path, label: str) -> XacroFile:
    """Parse a xacro file as xacro does, refusing declarations.

    Raises:
        ModelError: Not a regular file, too large, a DOCTYPE, or malformed XML.
    """
    check_file(path, "xacro file")
    builder = _LineBuilder(label)
    try:
        with path.open() as stream:  # xacro opens its files in text mode, as here
            document = builder.parseFile(stream)
    except _Declared as declared:
        raise ModelError(_declared_message(label, declared.line)) from None
    except expat.ExpatError as exc:
        raise ModelError(f"malformed XML in {label}: {exc}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ModelError(f"cannot read {label}: {exc}") from None
    return XacroFile(path, label, document, builder.node_lines)


class _Declared(Exception):
    def __init__(self, line: int) -> None:
        super().__init__(line)
        self.line = line


def _declared_message(label: str, line: int) -> str:
    return (
        f"{label}:{line}: a DOCTYPE/ENTITY declaration (entities can expand without bound); "
        "accepted: a document without <!DOCTYPE>"
    )


class _LineBuilder(expatbuilder.ExpatBuilderNS):
    """minidom's own builder, recording where each node starts and refusing a DOCTYPE."""

    def __init__(self, label: str) -> None:
        super().__init__()
        self.label = label
        self.node_lines: dict[int, int] = {}
        self._keep: list[Any] = []  # the nodes whose ids are keys, kept alive with the document

    def _record(self, node: Any, line: int) -> None:
        if id(node) not in self.node_lines:
            self.node_lines[id(node)] = line
            self._keep.append(node)

    def _here(self) -> int:
        parser: Any = self._parser  # type: ignore[attr-defined]
        return int(parser.CurrentLineNumber)

    def start_doctype_decl_handler(self, *_: object) -> None:
        raise _Declared(self._here())

    def start_element_handler(self, name: str, attributes: Any) -> None:
        super().start_element_handler(name, attributes)
        self._record(self.curNode, self._here())

    def character_data_handler_cdata(self, data: str) -> None:
        # Buffered text is reported where it ends: it started that many newlines before.
        super().character_data_handler_cdata(data)
        self._record(self.curNode.childNodes[-1], self._here() - data.count("\n"))

    def character_data_handler(self, data: str) -> None:
        super().character_data_handler(data)
        self._record(self.curNode.childNodes[-1], self._here() - data.count("\n"))

    def comment_handler(self, data: str) -> None:
        super().comment_handler(data)
        self._record(self.curNode.childNodes[-1], self._here())
