"""How much a xacro document expands to, bounded before xacro runs (exochain's safe mode).

Macros may call macros and insert the blocks they are given several times: a few lines can
expand to millions of elements (a "billion laughs" of macros), and a macro that calls itself
recurses until Python's stack is exhausted. `Expansion` computes an upper bound of the elements
xacro will produce from the declarations `exochain.models._xacro_check` collected, and refuses
a recursion or a bound over `MAX_ELEMENTS`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from exochain.errors import ModelError
from exochain.models._xml import TRUST_HINT, XacroFile

MAX_ELEMENTS = 100_000  # elements after every macro expansion and include
_Node = Any  # a minidom node (its stubs type every child as a bare Node)


@dataclass
class Declarations:
    """What the safe mode found in a document and its includes.

    Attributes:
        roots: The folders includes may come from.
        mappings: The argument values xacro will get (text).
        files: Every parsed file, by resolved path.
        macros: Macro definitions by name.
        blocks: Property blocks (``<xacro:property>`` without a value) by name.
        names: Declared property and macro parameter names.
        args: The default texts of each ``<xacro:arg>``, by name.
        owner: The file of each element (by ``id``), for messages.
        included: The file each ``<xacro:include>`` element (by ``id``) brings in.
    """

    roots: tuple[Path, ...]
    mappings: Mapping[str, str]
    files: dict[Path, XacroFile] = field(default_factory=dict)
    macros: dict[str, list[_Node]] = field(default_factory=dict)
    blocks: dict[str, list[_Node]] = field(default_factory=dict)
    names: set[str] = field(default_factory=set)
    args: dict[str, list[str]] = field(default_factory=dict)
    owner: dict[int, XacroFile] = field(default_factory=dict)
    included: dict[int, XacroFile] = field(default_factory=dict)


class Expansion:
    """Bound the number of elements xacro will produce; refuse macros that call themselves.

    The size of a macro is ``a + k * B``: ``a`` elements of its own and ``k`` insertions of the
    blocks ``B`` of a call (counted at the call site).
    """

    def __init__(self, doc: Declarations) -> None:
        self.doc = doc
        self.macro_sizes: dict[str, tuple[int, int]] = {}
        self.block_sizes: dict[str, int] = {}
        self.file_sizes: dict[int, tuple[int, int]] = {}
        self.active: list[str] = []

    def check(self, top: XacroFile) -> None:
        size, _ = self.nodes(top.root.childNodes)
        if size > MAX_ELEMENTS:
            raise ModelError(
                f"{top.label}: expands to more than {MAX_ELEMENTS} elements (nested macros or "
                f"blocks); accepted: at most {MAX_ELEMENTS} ({TRUST_HINT})"
            )

    def nodes(self, nodes: Sequence[_Node]) -> tuple[int, int]:
        total, inserts = 0, 0
        for node in nodes:
            if node.nodeType == node.ELEMENT_NODE:
                size, k = self.element(node)
                total, inserts = _cap(total + size), _cap(inserts + k)
        return total, inserts

    def element(self, element: _Node) -> tuple[int, int]:
        tag = element.tagName
        name = tag.removeprefix("xacro:")
        if not tag.startswith("xacro:"):
            size, k = self.nodes(element.childNodes)
            return _cap(size + 1), k
        if name in ("macro", "property", "arg"):
            return 0, 0
        if name == "include":
            included = self.doc.included.get(id(element))
            if included is None:  # an optional include that is missing
                return 0, 0
            if id(included) not in self.file_sizes:  # a file included many times: walk it once
                self.file_sizes[id(included)] = self.nodes(included.root.childNodes)
            return self.file_sizes[id(included)]
        if name == "insert_block":
            block = element.getAttribute("name")
            return self.block(block), 1
        if name in ("if", "unless", "element", "attribute"):
            size, k = self.nodes(element.childNodes)
            return _cap(size + 1), k
        target = element.getAttribute("macro") if name == "call" else name
        own, k_macro = self.macro(target, element)
        blocks, k_blocks = self.nodes(element.childNodes)
        return _cap(own + blocks * (1 + k_macro)), _cap(k_blocks * (1 + k_macro))

    def macro(self, name: str, call: _Node) -> tuple[int, int]:
        short = name.rpartition(".")[2]
        definitions = self.doc.macros.get(name) or self.doc.macros.get(short)
        if not definitions:
            return 1, 0  # xacro fails on an unknown macro
        if short in self.active:
            chain = " -> ".join([*self.active[self.active.index(short) :], short])
            file = self.doc.owner.get(id(call))
            where = file.where(call) if file is not None else "the document"
            raise ModelError(f"{where}: macro {short!r} calls itself ({chain}); {TRUST_HINT}")
        if short not in self.macro_sizes:
            self.active.append(short)
            sizes = [self.nodes(d.childNodes) for d in definitions]
            self.active.pop()
            self.macro_sizes[short] = (max(s for s, _ in sizes), max(k for _, k in sizes))
        return self.macro_sizes[short]

    def block(self, name: str) -> int:
        definitions = self.doc.blocks.get(name)
        if not definitions:
            return 0
        key = f"*{name}"
        if key in self.active:
            raise ModelError(f"the property block {name!r} inserts itself; {TRUST_HINT}")
        if name not in self.block_sizes:
            self.active.append(key)
            self.block_sizes[name] = max(self.nodes(d.childNodes)[0] for d in definitions)
            self.active.pop()
        return self.block_sizes[name]


def _cap(value: int) -> int:
    return min(value, MAX_ELEMENTS + 1)
