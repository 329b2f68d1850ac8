"""A tiny tracer: arithmetic on symbols recorded as a graph, folded and shared as it is built.

`Graph` holds the nodes; `Sym` is a handle on one of them that overloads ``+ - * /`` (with
floats or other symbols) and `sin`, `cos`, `tanh` and `saturate` apply to it. Every node is
built through `Graph.node`, which

- folds constants (``2 * 3 -> 6``, ``x * 0 -> 0``, ``x * 1 -> x``, ``0 + x -> x``,
  ``x - 0 -> x``, ``0 / x -> 0``, ``x / 1 -> x``, ``-(-x) -> x``), so that the structural zeros
  of a chain (a planar chain's out-of-plane terms) vanish;
- eliminates common subexpressions: a node is hashed by its operation and operands (sorted for
  ``+`` and ``*``) and an equal one is returned instead of a new one.

The folding assumes finite operands (``x * 0`` is 0 only for a finite x): the values are those
of the unfolded arithmetic as long as the state is finite, which the divergence guard checks.
`evaluate` computes the nodes with Python floats (to test a traced function); the C back end
writes one line per live node (`live`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from typing import Union

Operand = Union["Sym", float, int]

_COMMUTATIVE = frozenset({"add", "mul"})
_UNARY: dict[str, Callable[[float], float]] = {
    "neg": lambda x: -x,
    "sin": math.sin,
    "cos": math.cos,
    "tanh": math.tanh,
    "sat": lambda x: x if not (x < -1.0 or x > 1.0) else math.copysign(1.0, x),
}
_BINARY: dict[str, Callable[[float, float], float]] = {
    "add": lambda a, b: a + b,
    "sub": lambda a, b: a - b,
    "mul": lambda a, b: a * b,
    "div": lambda a, b: a / b,
}


class Graph:
    """The nodes of a traced computation.

    Attributes:
        ops: Each node's operation: ``"const"``, ``"input"``, ``"neg"``, ``"sin"``, ``"cos"``,
            ``"tanh"``, ``"sat"`` (clip to [-1, 1]), ``"add"``, ``"sub"``, ``"mul"``, ``"div"``.
        args: Each node's operands (node indices), or ``(value,)`` of a constant, or
            ``(name,)`` of an input.
    """

    def __init__(self) -> None:
        self.ops: list[str] = []
        self.args: list[tuple] = []
        self._index: dict[tuple, int] = {}

    def _add(self, op: str, args: tuple) -> Sym:
        key = (op, args)
        found = self._index.get(key)
        if found is None:
            found = len(self.ops)
            self.ops.append(op)
            self.args.append(args)
            self._index[key] = found
        return Sym(self, found)

    def const(self, value: float) -> Sym:
        """Return the constant ``value`` (0.0 and -0.0 are one zero)."""
        value = float(value) + 0.0
        return self._add("const", (value,))

    def input(self, name: str) -> Sym:
        """Return the input called ``name`` (the C back end's expression for it)."""
        return self._add("input", (name,))

    def value(self, sym: Sym) -> float | None:
        """Return the value of a constant node, or None."""
        return self.args[sym.index][0] if self.ops[sym.index] == "const" else None

    def lift(self, x: Operand) -> Sym:
        """Return ``x`` as a symbol of this graph."""
        return x if isinstance(x, Sym) else self.const(float(x))

    def unary(self, op: str, x: Operand) -> Sym:
        """Return ``op(x)``, folded."""
        x = self.lift(x)
        value = self.value(x)
        if value is not None:
            return self.const(_UNARY[op](value))
        if op == "neg" and self.ops[x.index] == "neg":
            return Sym(self, self.args[x.index][0])
        return self._add(op, (x.index,))

    def binary(self, op: str, a: Operand, b: Operand) -> Sym:
        """Return ``a op b``, folded and shared."""
        a, b = self.lift(a), self.lift(b)
        va, vb = self.value(a), self.value(b)
        if va is not None and vb is not None:
            return self.const(_BINARY[op](va, vb))
        folded = self._fold(op, a, b, va, vb)
        if folded is not None:
            return folded
        ia, ib = a.index, b.index
        if op in _COMMUTATIVE and ib < ia:
            ia, ib = ib, ia
        return self._add(op, (ia, ib))

    def _fold(self, op: str, a: Sym, b: Sym, va: float | None, vb: float | None) -> Sym | None:
        negated = {s.index: self._negated(s) for s in (a, b)}
        if op == "add":
            if va == 0.0:
                return b
            if vb == 0.0:
                return a
            if negated[b.index] is not None:
                return self.binary("sub", a, negated[b.index])  # type: ignore[arg-type]
            if negated[a.index] is not None:
                return self.binary("sub", b, negated[a.index])  # type: ignore[arg-type]
        elif op == "sub":
            if vb == 0.0:
                return a
            if va == 0.0:
                return self.unary("neg", b)
            if a.index == b.index:
                return self.const(0.0)
            if negated[b.index] is not None:
                return self.binary("add", a, negated[b.index])  # type: ignore[arg-type]
        elif op == "mul":
            for value, other in ((va, b), (vb, a)):
                if value == 0.0:
                    return self.const(0.0)
                if value == 1.0:
                    return other
                if value == -1.0:
                    return self.unary("neg", other)
            na, nb = negated[a.index], negated[b.index]
            if na is not None or nb is not None:  # pull the sign out: -(x y) shares x y
                product = self.binary("mul", a if na is None else na, b if nb is None else nb)
                return product if (na is not None and nb is not None) else -product
        elif op == "div":
            if va == 0.0:
                return self.const(0.0)
            if vb == 1.0:
                return a
        return None

    def _negated(self, s: Sym) -> Sym | None:
        """Return x if ``s`` is ``-x``, else None."""
        return Sym(self, self.args[s.index][0]) if self.ops[s.index] == "neg" else None

    def live(self, outputs: Iterable[Sym]) -> list[int]:
        """Return the nodes the outputs depend on, in the order they were built."""
        seen: set[int] = set()
        stack = [s.index for s in outputs]
        while stack:
            node = stack.pop()
            if node in seen:
                continue
            seen.add(node)
            if self.ops[node] not in ("const", "input"):
                stack.extend(self.args[node])
        return sorted(seen)

    def evaluate(self, outputs: Sequence[Sym], inputs: dict[str, float]) -> list[float]:
        """Return the outputs' values with Python floats for the named ``inputs``."""
        values: dict[int, float] = {}
        for node in self.live(outputs):
            op, args = self.ops[node], self.args[node]
            if op == "const":
                values[node] = args[0]
            elif op == "input":
                values[node] = float(inputs[args[0]])
            elif op in _UNARY:
                values[node] = _UNARY[op](values[args[0]])
            else:
                values[node] = _BINARY[op](values[args[0]], values[args[1]])
        return [values[s.index] for s in outputs]

    def count(self, outputs: Iterable[Sym]) -> dict[str, int]:
        """Return how many live nodes of each operation the outputs need."""
        counts: dict[str, int] = {}
        for node in self.live(outputs):
            counts[self.ops[node]] = counts.get(self.ops[node], 0) + 1
        return counts


class Sym:
    """A handle on a node of a `Graph`; arithmetic on it builds new nodes."""

    __slots__ = ("graph", "index")

    def __init__(self, graph: Graph, index: int) -> None:
        self.graph = graph
        self.index = index

    def __add__(self, other: Operand) -> Sym:
        return self.graph.binary("add", self, other)

    def __radd__(self, other: Operand) -> Sym:
        return self.graph.binary("add", other, self)

    def __sub__(self, other: Operand) -> Sym:
        return self.graph.binary("sub", self, other)

    def __rsub__(self, other: Operand) -> Sym:
        return self.graph.binary("sub", other, self)

    def __mul__(self, other: Operand) -> Sym:
        return self.graph.binary("mul", self, other)

    def __rmul__(self, other: Operand) -> Sym:
        return self.graph.binary("mul", other, self)

    def __truediv__(self, other: Operand) -> Sym:
        return self.graph.binary("div", self, other)

    def __rtruediv__(self, other: Operand) -> Sym:
        return self.graph.binary("div", other, self)

    def __neg__(self) -> Sym:
        return self.graph.unary("neg", self)

    def is_zero(self) -> bool:
        """Whether the symbol is the constant 0 (a structural zero)."""
        return self.graph.value(self) == 0.0


def sin(x: Sym) -> Sym:
    """Return ``sin(x)``."""
    return x.graph.unary("sin", x)


def cos(x: Sym) -> Sym:
    """Return ``cos(x)``."""
    return x.graph.unary("cos", x)


def tanh(x: Sym) -> Sym:
    """Return ``tanh(x)``."""
    return x.graph.unary("tanh", x)


def saturate(x: Sym) -> Sym:
    """Return ``clip(x, -1, 1)`` (NaN kept)."""
    return x.graph.unary("sat", x)


def total(terms: Iterable[Operand], graph: Graph) -> Sym:
    """Return the sum of ``terms`` from the left (0 for none)."""
    result = graph.const(0.0)
    for term in terms:
        result = result + term
    return result
