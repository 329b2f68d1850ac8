"""exochain's safe mode for xacro: check a whole document before xacro runs any of it.

xacro runs the Python in ``${...}`` and ``$(eval ...)``, reads the environment (``$(env)``,
``$(optenv)``), any YAML file (``load_yaml``) and includes any file. `check_document` parses the
file and everything it includes (only from the model's own folder and exochain's ``urdf/``), and
refuses, with the file, the line and the expression:

- an expression outside `exochain.models._expressions`' language, after xacro's own splicing of
  ``$(arg NAME)`` into it (an argument's value is Python text there, so it is checked too);
- every substitution but ``$(arg NAME)`` and a checked ``$(eval ...)``: ``$(env)``,
  ``$(optenv)`` (the loader's environment would be written into the URDF and every output),
  ``$(find)`` (needs ROS's package index; points outside the model), ``$(dirname)``,
  ``$(cwd)`` (absolute local paths into the output), and any substitution built by another one;
- declarations that would shadow xacro's global symbols, names computed by expressions
  (property names, ``xacro:element`` names, ``xacro:call`` targets, include filenames);
- an include outside the allowed folders, globbed, inside a macro, or including itself;
- a macro that calls itself, and documents that expand to more than
  `exochain.models._xacro_expansion.MAX_ELEMENTS` elements.
"""

from __future__ import annotations

import functools
import itertools
import re
import unicodedata
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import xacro

from exochain.errors import ModelError
from exochain.models import _expressions
from exochain.models._expressions import Refused
from exochain.models._xacro_expansion import Declarations, Expansion
from exochain.models._xml import TRUST_HINT, XacroFile, parse_xacro_file

_Node = Any  # a minidom node (its stubs type every child as a bare Node)
MAX_DEPTH = 200  # element nesting
_MAX_SPLICES = 64  # combinations of $(arg) values checked in one expression
_SPECIAL = frozenset(
    "include macro property arg if unless insert_block element attribute call".split()
)
_REFUSED_COMMANDS = {
    "env": "reads the environment into the model",
    "optenv": "reads the environment into the model",
    "find": "looks up ROS packages outside the model's folder",
    "dirname": "writes an absolute local path into the model",
    "cwd": "writes an absolute local path into the model",
}


def check_document(path: Path, mappings: Mapping[str, str], roots: Sequence[Path]) -> None:
    """Check a xacro file and its includes for the safe mode.

    Args:
        path: The top ``.urdf.xacro`` file.
        mappings: The argument values xacro will get (as text).
        roots: The folders includes may come from (the model's own, exochain's ``urdf/``).

    Raises:
        ModelError: The first construct the safe mode refuses, naming the file, the line and
            the expression.
    """
    doc = Declarations(tuple(r.resolve() for r in roots), mappings)
    try:
        top = _collect(doc, path, str(path), stack=())
        bad = sorted(doc.names & _reserved())
        if bad:
            raise ModelError(
                f"{path}: the property, macro parameter or namespace {bad[0]!r} shadows one of "
                f"xacro's global symbols; accepted: other names ({TRUST_HINT})"
            )
        for file in doc.files.values():
            _check_texts(doc, file)
        Expansion(doc).check(top)
    except RecursionError:  # chains of thousands of includes or macros: xacro would fail too
        raise ModelError(
            f"{path}: includes or macros nested too deeply; accepted: a few hundred levels"
        ) from None


@functools.cache
def _reserved() -> frozenset[str]:
    return _expressions.reserved_names(set(xacro.create_global_symbols()))


def _collect(doc: Declarations, path: Path, label: str, stack: tuple[Path, ...]) -> XacroFile:
    """Parse ``path`` and, recursively, its includes; record declarations."""
    resolved = path.resolve()
    if resolved in stack:
        raise ModelError(f"{label}: includes itself (through {', '.join(map(str, stack))})")
    if resolved in doc.files:
        return doc.files[resolved]
    file = parse_xacro_file(path, label)
    doc.files[resolved] = file
    _collect_element(doc, file, file.root, (*stack, resolved), 0, False)
    return file


def _collect_element(
    doc: Declarations,
    file: XacroFile,
    element: _Node,
    stack: tuple[Path, ...],
    depth: int,
    in_macro: bool,
) -> None:
    if depth > MAX_DEPTH:
        raise ModelError(f"{file.where(element)}: elements nested deeper than {MAX_DEPTH}")
    doc.owner[id(element)] = file
    tag = element.tagName
    if tag == "xacro:include":
        _collect_include(doc, file, element, stack, in_macro)
        return
    if tag == "xacro:macro":
        _collect_macro(doc, file, element)
        in_macro = True
    elif tag == "xacro:property":
        name = _literal(file, element, "name")
        doc.names.add(unicodedata.normalize("NFKC", name))  # as Python reads identifiers
        if not element.hasAttribute("value") and not element.hasAttribute("default"):
            doc.blocks.setdefault(name, []).append(element)
            in_macro = True  # a block is expanded where it is inserted, maybe in another file
    elif tag == "xacro:arg":
        doc.args.setdefault(element.getAttribute("name"), []).append(
            element.getAttribute("default")
        )
    elif tag == "xacro:element":
        name = _literal(file, element, "xacro:name")
        if name.startswith("xacro:"):
            raise ModelError(f"{file.where(element)}: xacro:element named {name!r}; {TRUST_HINT}")
    elif tag == "xacro:call":
        _literal(file, element, "macro")
    for child in element.childNodes:
        if child.nodeType == child.ELEMENT_NODE:
            _collect_element(doc, file, child, stack, depth + 1, in_macro)


def _collect_include(
    doc: Declarations,
    file: XacroFile,
    element: _Node,
    stack: tuple[Path, ...],
    in_macro: bool,
) -> None:
    where = file.where(element)
    spec = _literal(file, element, "filename")
    if element.hasAttribute("ns"):  # a namespace is a symbol of the including scope
        doc.names.add(unicodedata.normalize("NFKC", _literal(file, element, "ns")))
    if in_macro:
        raise ModelError(
            f"{where}: an include inside a macro or a property block (resolved where it is "
            "expanded); accepted: includes at file level"
        )
    if re.search(r"[*[?]", spec):
        raise ModelError(f"{where}: include {spec!r} is a glob; accepted: one file by name")
    target = (file.path.parent / spec).resolve()
    if not any(target.is_relative_to(root) for root in doc.roots):
        folders = ", ".join(str(r) for r in doc.roots)
        raise ModelError(
            f"{where}: include {spec!r} ({target}) lies outside the model's folders; "
            f"accepted: files in {folders} ({TRUST_HINT})"
        )
    optional = element.getAttribute("optional") in ("true", "True", "1")
    if optional and not target.exists():
        return
    doc.included[id(element)] = _collect(doc, target, str(target), stack)


def _collect_macro(doc: Declarations, file: XacroFile, element: _Node) -> None:
    doc.macros.setdefault(element.getAttribute("name").removeprefix("xacro:"), []).append(element)
    for param, _ in macro_params(file, element):
        name = param.lstrip("*")
        if not name.isidentifier() or name.startswith("_"):
            raise ModelError(f"{file.where(element)}: macro parameter {param!r}; {TRUST_HINT}")
        doc.names.add(unicodedata.normalize("NFKC", name))


def macro_params(file: XacroFile, element: _Node) -> list[tuple[str, str]]:
    """Return a macro's parameters and their default texts (``""`` without one), as xacro."""
    params = element.getAttribute("params")
    found = []
    while params.strip():
        try:
            param, spec, params = xacro.parse_macro_arg(params)
        except Exception:  # xacro's parser fails on malformed specs with plain errors
            raise ModelError(f"{file.where(element)}: malformed macro params") from None
        found.append((param, (spec[1] or "") if spec else ""))
    return found


def _literal(file: XacroFile, element: _Node, attribute: str) -> str:
    value = element.getAttribute(attribute)
    if "$" in value:
        raise ModelError(
            f"{file.where(element)}: <{element.tagName} {attribute}={value!r}> is computed; "
            f"accepted in safe mode: a literal {attribute} ({TRUST_HINT})"
        )
    return value


def _check_texts(doc: Declarations, file: XacroFile) -> None:
    """Check every attribute, text and evaluated comment of one file."""
    checker = _TextChecker(doc, file)
    nodes = list(_nodes(file.root))
    evaluated_comments = any(
        n.nodeType == n.COMMENT_NODE and "xacro:eval-comments" in n.data for n in nodes
    )
    for node in nodes:
        if node.nodeType == node.ELEMENT_NODE:
            for value in node.attributes.values():
                checker.check(value.value, file.line(node))
            if node.tagName == "xacro:macro":
                for _, default in macro_params(file, node):
                    checker.check(default, file.line(node))
        elif node.nodeType == node.TEXT_NODE or (
            node.nodeType == node.COMMENT_NODE and evaluated_comments
        ):
            checker.check(node.data, file.line(node))


def _nodes(node: _Node) -> Iterator[_Node]:
    pending = [node]
    while pending:
        current = pending.pop()
        yield current
        pending.extend(reversed(current.childNodes))


class _TextChecker:
    """Check the ``${...}`` and ``$(...)`` of one text exactly as xacro's lexer splits them."""

    def __init__(self, doc: Declarations, file: XacroFile) -> None:
        self.doc = doc
        self.file = file
        self.names = frozenset(doc.names)
        eval_reserved = _expressions.eval_reserved_names()
        self.arg_names = frozenset(set(doc.args) | set(doc.mappings)) - eval_reserved

    def refuse(self, line: int, token: str, reason: str) -> ModelError:
        shown = " ".join(token.split())
        shown = shown if len(shown) <= 100 else shown[:97] + "..."
        return ModelError(
            f"{self.file.label}:{line}: {shown}: {reason}; accepted in safe mode: numbers, "
            "strings, arithmetic, comparisons, declared names, $(arg NAME), math functions; "
            f"{TRUST_HINT}"
        )

    def check(self, text: str, line: int) -> None:
        if "$" not in text:
            return
        offset = 0
        for kind, token in _tokens(text, lambda: self.refuse(line, text, "not valid xacro text")):
            token_line = line + text.count("\n", 0, offset)
            offset += len(token)
            try:
                if kind == xacro.LEXER.EXPR:
                    for source in self.splice(token[2:-1]):
                        _expressions.check(source, self.names)
                elif kind == xacro.LEXER.EXTENSION:
                    self.check_extension(token[2:-1])
            except Refused as exc:
                raise self.refuse(token_line, token, str(exc)) from None

    def check_extension(self, inner: str) -> None:
        if "$" in inner:
            raise Refused("a substitution inside $(...) is not allowed")
        words = [w for w in inner.split(" ") if w]
        command = words[0] if words else ""
        if inner.startswith("eval "):
            constants = _expressions.EVAL_CONSTANTS
            _expressions.check(inner[5:], self.arg_names, constants=constants)
        elif command == "arg" and len(words) == 2:
            return
        elif command in _REFUSED_COMMANDS:
            raise Refused(f"$({command}) {_REFUSED_COMMANDS[command]}")
        else:
            raise Refused(f"the substitution $({command}) is not allowed")

    def splice(self, inner: str) -> list[str]:
        """The Python texts xacro may evaluate for ``${inner}``: each ``$(arg)`` replaced."""
        pieces: list[list[str]] = []
        refused = lambda: Refused("not valid xacro text")  # noqa: E731
        for kind, token in _tokens(inner, refused):
            if kind == xacro.LEXER.EXTENSION:
                pieces.append(self.arg_values(token[2:-1]))
            elif kind == xacro.LEXER.DOLLAR_DOLLAR_BRACE:
                pieces.append([token[1:]])
            elif kind == xacro.LEXER.TEXT:
                pieces.append([token])
            else:
                raise Refused("a ${...} inside ${...} is not allowed")
        combinations = list(itertools.islice(itertools.product(*pieces), _MAX_SPLICES + 1))
        if len(combinations) > _MAX_SPLICES:
            raise Refused("too many argument values to check")
        return ["".join(parts) for parts in combinations]

    def arg_values(self, inner: str) -> list[str]:
        words = [w for w in inner.split(" ") if w]
        if "$" in inner or len(words) != 2 or words[0] != "arg":
            raise Refused("only $(arg NAME) is allowed inside ${...}")
        name = words[1]
        if name in self.doc.mappings:
            return [self.doc.mappings[name]]
        defaults = self.doc.args.get(name)
        if not defaults:
            raise Refused(f"the argument {name!r} is not declared")
        if any("$" in d for d in defaults):
            raise Refused(f"$(arg {name}) inside ${{...}} needs a literal default")
        return defaults


def _tokens(text: str, refused: Callable[[], Exception]) -> list[tuple[int, str]]:
    lexer = xacro.QuickLexer(xacro.LEXER)
    try:
        lexer.lex(text)
        tokens = []
        while lexer.peek():
            tokens.append(lexer.next())
    except xacro.XacroException:
        raise refused() from None
    return tokens
