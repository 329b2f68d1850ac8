"""The expressions a xacro file may evaluate in exochain's safe mode, checked with `ast`.

xacro evaluates ``${...}`` and ``$(eval ...)`` as Python. Its sandbox (no builtins, no name
starting with ``__``) does not hold: the names it exposes (``python.vars``, ``python.type``,
``xacro.load_yaml`` ...) reach ``os.system`` through string subscripts. The safe mode therefore
accepts only a small expression language and refuses everything else before xacro runs:

- numbers, string literals, ``True``/``False``;
- arithmetic (``+ - * / // % **``), comparisons (``in`` a tuple of values too), ``and``/``or``/
  ``not``, conditional expressions;
- names the document declares (properties, macro parameters; in ``$(eval)`` its arguments),
  never one of xacro's global symbols (``python``, ``xacro``, ``math``, ``load_yaml`` ...);
- calls of a fixed set of math functions by name, ``pi``;
- a subscript of a declared name by a constant (``xyz[0]``).

Attribute access, subscripts of anything else, lambdas, comprehensions, f-strings and calls of
anything else are refused. So are the two ways arithmetic can hang or fill the memory from one
expression: a power whose exponent is not a small constant (``9**9**9``) or whose base is itself
a power, and a string literal repeated or %-formatted (``'a' * 10**9``, ``'%999999999d' % 1``).
"""

from __future__ import annotations

import ast
import builtins
import keyword
import math

FUNCTIONS = frozenset(
    ("sin cos tan asin acos atan atan2 sqrt exp log radians degrees abs min max floor ceil").split()
)
CONSTANTS = frozenset(("pi", "True", "False"))
EVAL_CONSTANTS = CONSTANTS | {"true", "false"}
MAX_EXPONENT = 64  # |n| of a power's constant exponent
_BINARY = (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.FloorDiv, ast.Mod, ast.Pow)
_UNARY = (ast.UAdd, ast.USub, ast.Not)
_COMPARE = (ast.Eq, ast.NotEq, ast.Lt, ast.LtE, ast.Gt, ast.GtE, ast.In, ast.NotIn)
_NUMBER = (int, float)


class Refused(Exception):
    """An expression outside the safe language; the message says which part and why."""


def reserved_names(xacro_symbols: set[str]) -> frozenset[str]:
    """Return the names a document may not declare or use as its own.

    Args:
        xacro_symbols: The names of xacro's global symbol table (``python``, ``xacro``,
            ``math``, every math function ...).
    """
    return frozenset(xacro_symbols) | FUNCTIONS | CONSTANTS | frozenset(keyword.kwlist)


def eval_reserved_names() -> frozenset[str]:
    """Return the names ``$(eval ...)`` resolves before the file's arguments.

    xacro's ``$(eval)`` looks a name up in its own functions (``arg``, ``env``, ``optenv``,
    ``find``, ``dirname``, every math name), then in the arguments, then in Python's builtins.
    """
    own = {"arg", "env", "optenv", "find", "dirname", "true", "false"}
    return frozenset(own | set(dir(math)) | set(dir(builtins)) | set(keyword.kwlist))


def check(source: str, names: frozenset[str], *, constants: frozenset[str] = CONSTANTS) -> None:
    """Check one expression.

    Args:
        source: The Python text xacro would evaluate (after its ``$(arg)`` substitutions).
        names: The declared names it may use (properties and macro parameters, or arguments).
        constants: The constant names it may use besides them.

    Raises:
        Refused: The expression is outside the safe language.
    """
    try:
        tree = ast.parse(source.strip(), mode="eval")
    except (SyntaxError, ValueError, MemoryError, RecursionError) as exc:
        raise Refused(f"not an expression ({type(exc).__name__})") from None
    try:
        _Checker(names, constants).visit(tree.body)
    except RecursionError:
        raise Refused("nested too deeply") from None


class _Checker(ast.NodeVisitor):
    def __init__(self, names: frozenset[str], constants: frozenset[str]) -> None:
        self.names = names
        self.constants = constants

    def generic_visit(self, node: ast.AST) -> None:
        raise Refused(f"{_kind(node)} is not allowed")

    def visit_Constant(self, node: ast.Constant) -> None:
        if isinstance(node.value, bool | str) or type(node.value) in _NUMBER:
            return
        raise Refused(f"the constant {node.value!r} is not allowed")

    def visit_Name(self, node: ast.Name) -> None:
        if node.id.startswith("_"):
            raise Refused(f"the name {node.id!r} is not allowed")
        if node.id in self.constants or node.id in self.names:
            return
        if node.id in FUNCTIONS:
            raise Refused(f"the function {node.id!r} is only allowed in a call")
        raise Refused(f"the name {node.id!r} is not declared by the document")

    def visit_UnaryOp(self, node: ast.UnaryOp) -> None:
        if not isinstance(node.op, _UNARY):
            raise Refused(f"{_kind(node.op)} is not allowed")
        self.visit(node.operand)

    def visit_BinOp(self, node: ast.BinOp) -> None:
        if not isinstance(node.op, _BINARY):
            raise Refused(f"{_kind(node.op)} is not allowed")
        if isinstance(node.op, ast.Pow):
            _check_power(node)
        if isinstance(node.op, ast.Mult) and (_is_text(node.left) or _is_text(node.right)):
            raise Refused("repeating a string is not allowed")
        if isinstance(node.op, ast.Mod) and _is_text(node.left):
            raise Refused("%-formatting a string is not allowed")
        self.visit(node.left)
        self.visit(node.right)

    def visit_BoolOp(self, node: ast.BoolOp) -> None:
        for value in node.values:
            self.visit(value)

    def visit_Compare(self, node: ast.Compare) -> None:
        self.visit(node.left)
        for op, right in zip(node.ops, node.comparators, strict=True):
            if not isinstance(op, _COMPARE):
                raise Refused(f"{_kind(op)} is not allowed")
            if isinstance(op, ast.In | ast.NotIn) and isinstance(right, ast.Tuple | ast.List):
                for element in right.elts:
                    self.visit(element)
            else:
                self.visit(right)

    def visit_IfExp(self, node: ast.IfExp) -> None:
        for part in (node.test, node.body, node.orelse):
            self.visit(part)

    def visit_Call(self, node: ast.Call) -> None:
        func = node.func
        if not isinstance(func, ast.Name):
            self.visit(func)
            raise Refused("calling the result of an expression is not allowed")
        if func.id not in FUNCTIONS:
            raise Refused(f"calling {func.id!r} is not allowed (only math functions)")
        if node.keywords or any(isinstance(a, ast.Starred) for a in node.args):
            raise Refused(f"keyword or starred arguments of {func.id!r} are not allowed")
        for argument in node.args:
            self.visit(argument)

    def visit_Subscript(self, node: ast.Subscript) -> None:
        if not (isinstance(node.value, ast.Name) and node.value.id in self.names):
            raise Refused("a subscript of anything but a declared name is not allowed")
        index = node.slice
        parts = [index.lower, index.upper, index.step] if isinstance(index, ast.Slice) else [index]
        for part in parts:
            if part is not None and not _is_small_int(part):
                raise Refused("a subscript by anything but a constant integer is not allowed")


def _check_power(node: ast.BinOp) -> None:
    exponent = node.right
    if isinstance(exponent, ast.UnaryOp) and isinstance(exponent.op, ast.USub | ast.UAdd):
        exponent = exponent.operand
    value = exponent.value if isinstance(exponent, ast.Constant) else None
    if isinstance(value, bool) or not isinstance(value, int | float) or abs(value) > MAX_EXPONENT:
        raise Refused(f"a power's exponent must be a number constant of at most {MAX_EXPONENT}")
    if any(isinstance(n, ast.BinOp) and isinstance(n.op, ast.Pow) for n in ast.walk(node.left)):
        raise Refused("a power of a power is not allowed")


def _is_text(node: ast.expr) -> bool:
    return isinstance(node, ast.Constant) and isinstance(node.value, str)


def _is_small_int(node: ast.expr) -> bool:
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        node = node.operand
    return isinstance(node, ast.Constant) and type(node.value) is int and abs(node.value) < 2**31


def _kind(node: ast.AST) -> str:
    names = {
        "Attribute": "attribute access",
        "Lambda": "a lambda",
        "ListComp": "a comprehension",
        "SetComp": "a comprehension",
        "DictComp": "a comprehension",
        "GeneratorExp": "a comprehension",
        "JoinedStr": "an f-string",
        "NamedExpr": "an assignment expression",
        "Await": "await",
        "Yield": "yield",
        "Starred": "unpacking",
    }
    kind = type(node).__name__
    return names.get(kind, f"the syntax {kind}")
