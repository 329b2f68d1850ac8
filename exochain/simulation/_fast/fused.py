"""The generalized force of a `System` as generated straight-line code (the fast path's core).

`System.generalized_force` loops over `Force` objects and allocates arrays at every call. For
forces whose `Force.elementwise` law is a `LinearDamping`, a `LinearSpring` or a `RelayLaw`, on
joint or paper coordinates, `FusedForces` writes the same elementwise operations as lines of
Python over named, preallocated arrays:

- ``tau`` is summed term by term in the order of ``System.forces``; paper-coordinate terms are
  summed apart and mapped by ``T^T`` at the end, with the matrix products the general path uses
  (``dot`` on one state computes what ``@`` does on a (1, n) row, bit for bit);
- where the paper coordinates are the joint coordinates (``T = I``, or no paper force) and no
  coordinate has more than two terms that can be nonzero, the order of the sum is free (a sum
  of two nonzero numbers is one rounding in any order): then there is one sum, and dampers
  (springs at rest 0) with disjoint supports are one term;
- a hard relay whose coordinate is at exactly zero velocity is resolved as `System.accelerations`
  does it: the caller runs the ``resolved`` lines (the signs of the acceleration the rest of the
  system gives) and a second ABA when ``rest`` holds.

The values are those of the general path, except that a sum starts at its first term instead
of ``0.0 +`` it, so a zero may carry the other sign.
"""

from __future__ import annotations

import functools
import types
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from exochain.forces import LinearDamping, LinearSpring, RelayLaw
from exochain.forces.base import ElementwiseLaw
from exochain.simulation.system import System

try:  # the ufunc behind np.clip (numpy >= 2): one call where its wrapper costs a few
    from numpy._core.umath import clip as _clip  # type: ignore[attr-defined]
except ImportError:  # pragma: no cover - older numpy: maximum, then minimum (the same values)
    _clip = None


@dataclass(frozen=True, eq=False)
class Term:
    """One fused force: its coordinates and its elementwise law."""

    coords: str
    law: ElementwiseLaw


def terms(system: System) -> list[Term] | None:
    """Return the system's forces as fusable terms, or None if one of them is not."""
    found = []
    for force in system.forces:
        law = force.elementwise()
        if law is None:
            return None
        found.append(Term(force.coords, law))
    return found


# Functions the generated code calls; ufuncs take their output as the last positional argument.
_FUNCTIONS = {
    "add": np.add,
    "clip": _clip,
    "copyto": np.copyto,
    "count_nonzero": np.count_nonzero,
    "div": np.divide,
    "dot": np.dot,
    "equal": np.equal,
    "maximum": np.maximum,
    "minimum": np.minimum,
    "mul": np.multiply,
    "sign": np.sign,
    "sub": np.subtract,
    "tanh": np.tanh,
}


class FusedForces:
    """The generalized force of a `System` as lines of Python over named, preallocated arrays.

    The lines read ``q``, ``v`` (and ``a`` when resolving relays at rest) and write ``tau``.

    Attributes:
        names: The arrays and functions the lines refer to.
        plain: Lines computing ``tau`` as ``System.generalized_force(t, q, v)``.
        resolved: Lines computing it with the hard relays' zero-velocity signs resolved from
            ``a`` (``relay_signs=System.resolved_signs(v, a)``).
        rest: The condition (a Python expression) under which a hard relay coordinate is at
            rest after ``plain``, or None without hard relays.
    """

    def __init__(self, system: System, shape: tuple[int, ...]) -> None:
        fused = terms(system)
        assert fused is not None, "the system has forces that cannot be fused"
        self.names: dict[str, object] = dict(_FUNCTIONS)
        self.shape = shape
        self.single = len(shape) == 1
        self.identity = system.T is not None and np.array_equal(system.T, np.eye(shape[-1]))
        self._count = 0
        self.plain: list[str] = []
        self.resolved: list[str] = []
        self._rest: list[str] = []
        self._emit(system, fused)
        self.rest = " or ".join(self._rest) if self._rest else None

    def _name(self, value: object, prefix: str) -> str:
        name = f"{prefix}{self._count}"
        self._count += 1
        self.names[name] = value
        return name

    def _buffer(self) -> str:
        return self._name(np.empty(self.shape), "b")

    def _param(self, values: np.ndarray) -> str:
        """Register a (B, n) parameter: (n,) for one state, (1, n) if all members share it."""
        values = np.asarray(values, dtype=float)
        if self.single:
            values = values[0]
        elif np.all(values == values[:1]):
            values = values[:1]
        return self._name(np.ascontiguousarray(values), "c")

    def _full(self, value: float) -> str:
        return self._param(np.full((1, self.shape[-1]), value))

    def _to_paper(self, source: str) -> tuple[list[str], str]:
        """Lines mapping joint values to paper values, ``source @ T.T``, and the result's name."""
        if self.identity:
            return [], source
        if self.single:
            out = self._buffer()
            return [f"dot(T, {source}, {out})"], out
        out = f"{source}_paper"
        return [f"{out} = {source} @ TT"], out

    def _emit(self, system: System, forces: list[Term]) -> None:
        if system.T is None or self.identity:
            forces = _flattened(forces) or forces
        if system.T is not None:
            self.names["T"] = np.ascontiguousarray(system.T)
            self.names["TT"] = system.T.T  # the general path's operand, as it is
        paper = [f for f in forces if f.coords == "paper"]
        p, pv, pa = "q", "v", "a"
        common: list[str] = []
        if any(isinstance(f.law, LinearSpring) for f in paper):
            lines, p = self._to_paper("q")
            common += lines
        if any(not isinstance(f.law, LinearSpring) for f in paper):
            lines, pv = self._to_paper("v")
            common += lines
        self.plain += common
        self.resolved += common
        if any(_hard(f.law) for f in paper):
            lines, pa = self._to_paper("a")
            self.resolved += lines
        own = {"joint": ("q", "v", "a"), "paper": (p, pv, pa)}
        accumulator = {"joint": "tau", "paper": self._buffer() if paper else ""}
        started = {"joint": False, "paper": False}
        for force in forces:
            target, first = accumulator[force.coords], not started[force.coords]
            law = force.law
            out = target if first and not _hard(law) else self._buffer()
            own_q, own_v, own_a = own[force.coords]
            if isinstance(law, RelayLaw) and _hard(law):
                self._hard_relay(law, own_v, own_a, out)
            else:
                lines = self._term(law, own_q, own_v, out)
                self.plain += lines
                self.resolved += lines
            if out != target:
                join = f"copyto({target}, {out})" if first else f"add({target}, {out}, {target})"
                self.plain.append(join)
                self.resolved.append(join)
            started[force.coords] = True
        tail = self._tail(accumulator["paper"], joint=started["joint"], paper=started["paper"])
        self.plain += tail
        self.resolved += tail

    def _hard_relay(self, relay: RelayLaw, v: str, a: str, out: str) -> None:
        gains = self._param(relay.gains)
        # G sign(v) is zero exactly where a driven coordinate rests (the states are finite).
        driven = int(np.count_nonzero(relay.gains[:1] if self.single else relay.gains))
        count = f"n{self._count}"  # a local of the generated function
        self._count += 1
        self.plain += [f"sign({v}, {out})", f"mul({gains}, {out}, {out})"]
        self.plain.append(f"{count} = count_nonzero({out})")
        self._rest.append(f"{count} != {driven}")
        self.resolved += [
            f"sign({v}, {out})",
            f"copyto({out}, sign({a}), where=equal({out}, 0.0))",  # np.where(v != 0, ...)
            f"mul({gains}, {out}, {out})",
        ]

    def _term(self, force: ElementwiseLaw, q: str, v: str, out: str) -> list[str]:
        """Lines writing a damper, a spring or a smooth relay into ``out``."""
        if isinstance(force, LinearDamping):
            return [f"mul({self._param(-force.coefficients)}, {v}, {out})"]
        if isinstance(force, LinearSpring):
            stiffness = self._param(-force.stiffness)
            if not np.any(force.rest):  # q - 0.0 is q
                return [f"mul({stiffness}, {q}, {out})"]
            rest = self._param(force.rest)
            return [f"sub({q}, {rest}, {out})", f"mul({stiffness}, {out}, {out})"]
        lines = [f"div({v}, {self._full(force.eps)}, {out})"]
        if force.smoothing == "tanh":
            lines.append(f"tanh({out}, {out})")
        elif _clip is not None:  # saturation: np.clip(x, -1, 1)
            lines.append(f"clip({out}, {self._full(-1.0)}, {self._full(1.0)}, {out})")
        else:  # np.clip(x, -1, 1) is minimum(maximum(x, -1), 1), NaN kept
            lines.append(f"maximum({out}, {self._full(-1.0)}, out={out})")
            lines.append(f"minimum({out}, {self._full(1.0)}, out={out})")
        lines.append(f"mul({self._param(force.gains)}, {out}, {out})")
        return lines

    def _tail(self, total: str, *, joint: bool, paper: bool) -> list[str]:
        """Lines adding the paper-coordinate sum, mapped by ``T^T``, to ``tau``."""
        if not paper:
            return [] if joint else ["tau.fill(0.0)"]
        if self.identity:
            return [f"add(tau, {total}, tau)" if joint else f"copyto(tau, {total})"]
        if not self.single:
            return [f"add(tau, {total} @ T, tau)" if joint else f"copyto(tau, {total} @ T)"]
        if not joint:
            return [f"dot({total}, T, tau)"]
        product = self._buffer()
        return [f"dot({total}, T, {product})", f"add(tau, {product}, tau)"]


def _hard(law: ElementwiseLaw) -> bool:
    return isinstance(law, RelayLaw) and law.smoothing is None


def _support(law: ElementwiseLaw) -> np.ndarray:
    """The coordinates where the law can be nonzero (for some member, at a finite state)."""
    if isinstance(law, LinearDamping):
        values = law.coefficients
    elif isinstance(law, LinearSpring):
        values = law.stiffness
    else:
        values = law.gains
    return np.any(values != 0.0, axis=0)


def _flattened(forces: list[Term]) -> list[Term] | None:
    """The terms as joint-coordinate terms of one sum in a free order, or None.

    For chains whose paper coordinates are the joint coordinates (``T = I``) and where no
    coordinate has more than two terms that can be nonzero: a sum of at most two nonzero
    numbers is one rounding in any order, and zeros change nothing but a zero's sign. So the
    joint and paper sums may be one, and dampers (springs at rest 0) with disjoint supports one
    term, their coefficients added (exactly: one of the two is zero).
    """
    supports = [_support(force.law) for force in forces]
    if not forces or np.sum(supports, axis=0).max() > 2:
        return None
    flat: list[Term] = []
    for force in forces:
        if not _merge_into(flat, force.law):
            flat.append(Term("joint", force.law))
    return flat


def _merge_into(flat: list[Term], law: ElementwiseLaw) -> bool:
    """Add damper or spring ``law`` to a like term of ``flat`` with a disjoint support."""
    for k, other in enumerate(flat):
        if type(other.law) is not type(law) or np.any(_support(other.law) & _support(law)):
            continue
        if isinstance(other.law, LinearDamping) and isinstance(law, LinearDamping):
            merged = other.law.coefficients + law.coefficients
            flat[k] = Term("joint", replace(other.law, coefficients=merged))
            return True
        if isinstance(other.law, LinearSpring) and isinstance(law, LinearSpring):
            if not (np.any(other.law.rest) or np.any(law.rest)):
                merged = other.law.stiffness + law.stiffness
                flat[k] = Term("joint", replace(other.law, stiffness=merged))
                return True
    return False


@functools.lru_cache(maxsize=128)
def _code(source: str, function: str) -> types.CodeType:
    return compile(source, f"<exochain fast path: {function}>", "exec")


def compile_function(source: str, names: dict[str, object], function: str) -> Callable[..., object]:
    """Return the function ``function`` defined by ``source``, its global names ``names``.

    The code object is cached by source: runs with the same structure compile once.
    """
    scope = dict(names)
    exec(_code(source, function), scope)
    return scope[function]  # type: ignore[return-value]


def indent(lines: list[str], level: int) -> str:
    """Return ``lines`` as one block indented by ``level`` levels (``pass`` when empty)."""
    return "\n".join("    " * level + line for line in lines) if lines else "    " * level + "pass"
