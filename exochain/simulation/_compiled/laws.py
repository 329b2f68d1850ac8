"""The generalized force of a `System` traced on symbols, its parameters a per-member table.

Every force of the system must have an elementwise law (`Force.elementwise`: dampers, springs,
relays) or a pairwise one (`Force.pairwise`: straps). `trace_forces` writes ``tau`` as symbols
of the inputs ``q[k]``, ``v[k]``, the hard relays' switch values ``s[j]`` and the parameters
``P[m]``; as `System.generalized_force` does, joint-coordinate terms add to ``tau`` and
paper-coordinate terms are summed apart and mapped by ``T^T`` (``T`` folded in as numbers).

A parameter enters the code only for a coordinate where some member has it nonzero (the
others are structural zeros); its values, one row per member, go into `ForceTrace.table`, so
one compiled object serves every gain and stiffness of the same structure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from exochain.forces import LinearDamping, LinearSpring, PairwiseLaw, RelayLaw
from exochain.simulation._compiled.tracer import Graph, Sym, saturate, tanh, total
from exochain.simulation.system import System


@dataclass(frozen=True, eq=False)
class RelaySlot:
    """One driven coordinate of a hard relay: its switch value ``s[index]``.

    Attributes:
        rate: Its velocity (paper or joint) as a symbol of the inputs ``x[k]``.
        gain: The parameter index ``P[gain]`` of its gain.
    """

    rate: Sym
    gain: int


@dataclass(frozen=True, eq=False)
class ForceTrace:
    """The traced generalized force.

    Attributes:
        graph: The graph of ``tau``.
        tau: The joint-space force, one symbol per coordinate.
        sources: Where each parameter ``P[m]`` comes from: (law index, attribute, column).
        slots: The hard relays' driven coordinates, in the order of ``s``.
        rates: The graph of the slots' rates (inputs ``x[k]``).
        damping: With ``implicit``: the joint-space matrix ``D`` of the linear dampers (their
            force ``-D v``, left out of ``tau``), else None.
    """

    graph: Graph
    tau: list[Sym]
    sources: list[tuple[int, str, int]]
    slots: list[RelaySlot]
    rates: Graph
    damping: list[list[Sym]] | None = None

    def table(self, found: list[object], batch: int) -> np.ndarray:
        """Return the (B, P) parameters of the laws ``found`` (of a system of this structure)."""
        table = np.empty((batch, len(self.sources)))
        for m, (law, attribute, column) in enumerate(self.sources):
            values = getattr(found[law], attribute)
            table[:, m] = values[:, column] if values.ndim == 2 else values[column]
        return table


def signature(system: System, found: list[object]) -> tuple:
    """Return what the traced force depends on: the structure, not the parameter values.

    Two systems of one signature share a `ForceTrace` (and a compiled object).
    """
    parts: list[object] = [None if system.T is None else system.T.tobytes()]
    for force, law in zip(system.forces, found, strict=True):
        arrays = {k: v for k, v in vars(law).items() if isinstance(v, np.ndarray)}
        support = tuple(
            (k, np.any(v != 0.0, axis=0).tobytes() if v.ndim == 2 else v.tobytes())
            for k, v in sorted(arrays.items())
            if k not in ("stiffness", "damping") or v.ndim == 2
        )
        masks = [
            np.asarray(getattr(law, k)) != 0.0 for k in ("stiffness", "damping") if hasattr(law, k)
        ]
        pairs = tuple(m.tobytes() for m in masks if m.ndim == 1)
        extra = (getattr(law, "smoothing", None), getattr(law, "eps", None))
        parts.append((force.coords, type(law).__name__, support, pairs, extra))
    return tuple(parts)


def laws(system: System) -> list[object] | None:
    """Return each force's elementwise or pairwise law, or None if one has neither."""
    found: list[object] = []
    for force in system.forces:
        law = force.elementwise() or force.pairwise()
        if law is None:
            return None
        found.append(law)
    return found


class _Tracer:
    def __init__(self, system: System) -> None:
        self.g = Graph()
        self.rates = Graph()
        n = system.chain.nv
        self.n = n
        self.columns: list[np.ndarray] = []
        self.sources: list[tuple[int, str, int]] = []
        self.law = 0  # the index of the law being traced
        self.slots: list[RelaySlot] = []
        self.q = [self.g.input(f"q[{k}]") for k in range(n)]
        self.v = [self.g.input(f"v[{k}]") for k in range(n)]
        x = [self.rates.input(f"x[{k}]") for k in range(n)]
        T = np.eye(n) if system.T is None else np.asarray(system.T, dtype=float)
        self.T = T
        self.own = {
            "joint": (self.q, self.v, x),
            "paper": (self._map(T, self.q), self._map(T, self.v), self._map(T, x)),
        }

    def _map(self, T: np.ndarray, x: list[Sym]) -> list[Sym]:
        g = x[0].graph
        return [total((float(T[i, j]) * x[j] for j in range(self.n)), g) for i in range(self.n)]

    def param(self, law: object, attribute: str, k: int) -> Sym:
        """The symbol of parameter column ``k`` of a law, a constant 0 if it is zero for all."""
        values = np.asarray(getattr(law, attribute), dtype=float)
        column = values[:, k] if values.ndim == 2 else values[k : k + 1]
        if not np.any(column):
            return self.g.const(0.0)
        self.columns.append(column)
        self.sources.append((self.law, attribute, k))
        return self.g.input(f"P[{len(self.columns) - 1}]")

    def term(self, law: object, coords: str) -> list[Sym]:
        """The force of one law in its own coordinates."""
        q, v, x = self.own[coords]
        zero = self.g.const(0.0)
        if isinstance(law, LinearDamping):
            return [-(self.param(law, "coefficients", k) * v[k]) for k in range(self.n)]
        if isinstance(law, LinearSpring):
            out = []
            for k in range(self.n):
                c = self.param(law, "stiffness", k)
                rest = self.param(law, "rest", k) if not c.is_zero() else zero
                out.append(-(c * (q[k] - rest)))
            return out
        if isinstance(law, RelayLaw):
            return [self._relay(law, k, v[k], x[k]) for k in range(self.n)]
        assert isinstance(law, PairwiseLaw)
        out = [zero] * self.n
        for k in range(len(law.first)):
            h, e = int(law.first[k]), int(law.second[k])
            c, d = self.param(law, "stiffness", k), self.param(law, "damping", k)
            t = -(c * (q[e] - q[h])) - d * (v[e] - v[h])
            out[e], out[h] = out[e] + t, out[h] - t
        return out

    def _relay(self, law: RelayLaw, k: int, v: Sym, x: Sym) -> Sym:
        gain = self.param(law, "gains", k)
        if gain.is_zero():
            return gain
        if law.smoothing is None:
            self.slots.append(RelaySlot(x, len(self.columns) - 1))
            return gain * self.g.input(f"s[{len(self.slots) - 1}]")
        ratio = v / law.eps
        return gain * (tanh(ratio) if law.smoothing == "tanh" else saturate(ratio))


def trace_forces(system: System, found: list[object], *, implicit: bool = False) -> ForceTrace:
    """Return the system's generalized force traced, ``found`` its forces' laws (`laws`).

    With ``implicit`` the linear dampers (`System.dampers`) are left out of ``tau`` and
    traced as their matrix ``D`` (`ForceTrace.damping`), as ``System.damping_matrix`` sums it.
    """
    tracer = _Tracer(system)
    g, n = tracer.g, tracer.n
    sums = {"joint": [g.const(0.0)] * n, "paper": [g.const(0.0)] * n}
    zero = g.const(0.0)
    D = [[zero] * n for _ in range(n)] if implicit else None
    for index, (force, law) in enumerate(zip(system.forces, found, strict=True)):
        tracer.law = index
        if D is not None and index in system.dampers:
            assert isinstance(law, LinearDamping)
            c = [tracer.param(law, "coefficients", k) for k in range(n)]
            own = tracer.T if force.coords == "paper" else np.eye(n)
            for i in range(n):
                for j in range(n):
                    terms = (float(own[k, i] * own[k, j]) * c[k] for k in range(n))
                    D[i][j] = D[i][j] + total(terms, g)
            continue
        sums[force.coords] = [
            a + b for a, b in zip(sums[force.coords], tracer.term(law, force.coords), strict=True)
        ]
    paper = sums["paper"]
    T = tracer.T
    tau = [
        a + total((float(T[i, j]) * paper[i] for i in range(n)), g)
        for j, a in enumerate(sums["joint"])
    ]
    return ForceTrace(g, tau, tracer.sources, tracer.slots, tracer.rates, D)
