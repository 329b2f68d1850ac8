"""The fast path of the semi-implicit Euler loop: the common forces as generated straight-line code.

`System.generalized_force` loops over `Force` objects and allocates arrays at every call, which
costs more than Pinocchio's ABA itself for the paper's small chains. For the common force set
(`Relay`, `ViscousDamping` and `Spring`, on joint or paper coordinates) this module writes the
same elementwise operations, in the same order, as one generated Python function over
preallocated arrays, and runs the step loop around it:

- ``tau`` is summed term by term in the order of ``System.forces``; paper-coordinate terms are
  summed apart and mapped by ``T^T`` at the end, with the matrix products the general path uses
  (``dot`` on one state computes what ``@`` does on a (1, n) row, bit for bit; an identity
  ``T`` is skipped);
- a hard relay whose coordinate is at exactly zero velocity is resolved as `System.accelerations`
  does it (the signs of the acceleration the rest of the system gives, then a second ABA);
- the integration is ``v += dt a``, ``q += dt v`` as in `semi_implicit_euler`;
- a single run steps straight into the trajectory arrays and checks the divergence guard once
  per block of steps, finding the first bad step inside the block (the same error, raised a few
  steps of arithmetic later); a batch checks every step, a cheap test before the exact one.

The results are those of the general loop (``tests/test_fast_path.py``): the same IEEE
operations in the same order, except that a sum starts at its first term instead of ``0.0 +``
it (and ``q @ I`` is ``q``), so a zero may carry the other sign. Anything else (`UserForce`,
subclasses, other forces, ``nq != nv``, another integrator or ABA) takes the general loop.
"""

from __future__ import annotations

import copy
import functools
import types
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from exochain.errors import SimulationDiverged
from exochain.forces import Force, Relay, Spring, ViscousDamping
from exochain.system import ParallelAba, SingleAba, System

if TYPE_CHECKING:
    from exochain.simulate import _Guard

BLOCK = 256  # steps of a single run between two divergence checks
ENABLED = True  # False sends every run through the general loop (the benchmarks time both)
FUSED = (Relay, ViscousDamping, Spring)  # exact types: a subclass may change __call__

# Functions the generated code calls; ufuncs take their output as the last positional argument.
_FUNCTIONS = {
    "add": np.add,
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


def supports(system: System) -> bool:
    """Whether the fast path computes this system's semi-implicit steps."""
    return (
        system.chain.nq == system.chain.nv
        and isinstance(system.aba, SingleAba | ParallelAba)
        and all(type(force) in FUSED for force in system.forces)
    )


class _Forces:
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
        self.names: dict[str, object] = dict(_FUNCTIONS)
        self.shape = shape
        self.single = len(shape) == 1
        self.identity = system.T is not None and np.array_equal(system.T, np.eye(shape[-1]))
        self._count = 0
        self.plain: list[str] = []
        self.resolved: list[str] = []
        self._rest: list[str] = []
        self._emit(system)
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

    def _emit(self, system: System) -> None:
        forces = system.forces
        if system.T is None or self.identity:
            forces = _flattened(forces) or forces
        if system.T is not None:
            self.names["T"] = np.ascontiguousarray(system.T)
            self.names["TT"] = system.T.T  # the general path's operand, as it is
        paper = [f for f in forces if f.coords == "paper"]
        p, pv, pa = "q", "v", "a"
        common: list[str] = []
        if any(isinstance(f, Spring) for f in paper):
            lines, p = self._to_paper("q")
            common += lines
        if any(not isinstance(f, Spring) for f in paper):
            lines, pv = self._to_paper("v")
            common += lines
        self.plain += common
        self.resolved += common
        if any(isinstance(f, Relay) and f.smoothing is None for f in paper):
            lines, pa = self._to_paper("a")
            self.resolved += lines
        own = {"joint": ("q", "v", "a"), "paper": (p, pv, pa)}
        accumulator = {"joint": "tau", "paper": self._buffer() if paper else ""}
        started = {"joint": False, "paper": False}
        for force in forces:
            target, first = accumulator[force.coords], not started[force.coords]
            hard = isinstance(force, Relay) and force.smoothing is None
            out = target if first and not hard else self._buffer()
            own_q, own_v, own_a = own[force.coords]
            if isinstance(force, Relay) and hard:
                self._hard_relay(force, own_v, own_a, out)
            else:
                lines = self._term(force, own_q, own_v, out)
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

    def _hard_relay(self, relay: Relay, v: str, a: str, out: str) -> None:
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

    def _term(self, force: Force, q: str, v: str, out: str) -> list[str]:
        """Lines writing a damper, a spring or a smooth relay into ``out``."""
        if isinstance(force, ViscousDamping):
            return [f"mul({self._param(-force.coefficients)}, {v}, {out})"]
        if isinstance(force, Spring):
            stiffness = self._param(-force.stiffness)
            if not np.any(force.rest):  # q - 0.0 is q
                return [f"mul({stiffness}, {q}, {out})"]
            rest = self._param(force.rest)
            return [f"sub({q}, {rest}, {out})", f"mul({stiffness}, {out}, {out})"]
        assert isinstance(force, Relay)
        lines = [f"div({v}, {self._full(force.eps)}, {out})"]
        if force.smoothing == "tanh":
            lines.append(f"tanh({out}, {out})")
        else:  # saturation: np.clip(x, -1, 1) is minimum(maximum(x, -1), 1), NaN kept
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


def _support(force: Force) -> np.ndarray:
    """The coordinates where ``force`` can be nonzero (for some member, at a finite state)."""
    if isinstance(force, ViscousDamping):
        values = force.coefficients
    elif isinstance(force, Spring):
        values = force.stiffness
    else:
        assert isinstance(force, Relay)
        values = force.gains
    return np.any(values != 0.0, axis=0)


def _flattened(forces: list[Force]) -> list[Force] | None:
    """The forces as joint-coordinate terms of one sum in a free order, or None.

    For chains whose paper coordinates are the joint coordinates (``T = I``) and where no
    coordinate has more than two terms that can be nonzero: a sum of at most two nonzero
    numbers is one rounding in any order, and zeros change nothing but a zero's sign. So the
    joint and paper sums may be one, and dampers (springs at rest 0) with disjoint supports one
    term, their coefficients added (exactly: one of the two is zero).
    """
    supports = [_support(force) for force in forces]
    if not forces or np.sum(supports, axis=0).max() > 2:
        return None
    flat: list[Force] = []
    for force in forces:
        term = copy.copy(force)
        term.coords = "joint"
        if isinstance(term, ViscousDamping | Spring) and _merge_into(flat, term):
            continue
        flat.append(term)
    return flat


def _merge_into(flat: list[Force], term: Force) -> bool:
    """Add damper or spring ``term`` to a like term of ``flat`` with a disjoint support."""
    for other in flat:
        if type(other) is not type(term) or np.any(_support(other) & _support(term)):
            continue
        if isinstance(other, ViscousDamping) and isinstance(term, ViscousDamping):
            other.coefficients = other.coefficients + term.coefficients
            return True
        if isinstance(other, Spring) and isinstance(term, Spring):
            if not (np.any(other.rest) or np.any(term.rest)):
                other.stiffness = other.stiffness + term.stiffness
                return True
    return False


@functools.lru_cache(maxsize=128)
def _code(source: str, function: str) -> types.CodeType:
    return compile(source, f"<exochain fast path: {function}>", "exec")


def _compile(source: str, names: dict[str, object], function: str) -> Callable[..., object]:
    scope = dict(names)
    exec(_code(source, function), scope)
    return scope[function]  # type: ignore[return-value]


def _indent(lines: list[str], level: int) -> str:
    return "\n".join("    " * level + line for line in lines) if lines else "    " * level + "pass"


def _single_source(forces: _Forces) -> str:
    """``block(Q, V, TAU, count)``: steps from row 0 of Q, V, writing rows 1..count and TAU."""
    rest = ""
    if forces.rest is not None:
        rest = (
            f"        if {forces.rest}:\n{_indent(forces.resolved, 3)}\n"
            "            a = aba(model, data, q, v, tau)\n"
        )
    return (
        "def block(Q, V, TAU, count):\n"
        "    q = Q[0]\n"
        "    v = V[0]\n"
        "    for tau, qn, vn in zip(TAU[:count], Q[1 : count + 1], V[1 : count + 1]):\n"
        f"{_indent(forces.plain, 2)}\n"
        "        a = aba(model, data, q, v, tau)\n"
        f"{rest}"
        "        mul(a, DT, vn)\n"
        "        add(v, vn, vn)\n"
        "        mul(vn, DT, qn)\n"
        "        add(q, qn, qn)\n"
        "        q = qn\n"
        "        v = vn\n"
    )


def _batch_source(forces: _Forces) -> str:
    """``step(q, v, tau, qn, vn)``: one step of the batch (B, n)."""
    rest = ""
    if forces.rest is not None:
        rest = (
            f"    if {forces.rest}:\n"
            "        a = A\n"
            f"{_indent(forces.resolved, 2)}\n"
            "        aba(threads, pool, q.T, v.T, tau.T, OUT)\n"
        )
    return (
        "def step(q, v, tau, qn, vn):\n"
        f"{_indent(forces.plain, 1)}\n"
        "    aba(threads, pool, q.T, v.T, tau.T, OUT)\n"
        f"{rest}"
        "    mul(A, DT, vn)\n"
        "    add(v, vn, vn)\n"
        "    mul(vn, DT, qn)\n"
        "    add(q, qn, qn)\n"
    )


class _Limits:
    """A cheap test that all rows of ``q`` are finite and inside the joint limits.

    False means: look closer with the exact test. A first bad state always has a bad ``q``:
    with the previous ``q`` finite, a non-finite ``v`` makes ``q + dt v`` non-finite.
    """

    def __init__(self, guard: _Guard, rows: int) -> None:
        self.lower = np.ascontiguousarray(np.broadcast_to(guard.lower, (rows, guard.lower.size)))
        self.upper = np.ascontiguousarray(np.broadcast_to(guard.upper, self.lower.shape))
        self.finite = bool(np.isfinite(guard.lower).all() and np.isfinite(guard.upper).all())

    def inside(self, q: np.ndarray) -> bool:
        rows = q.shape[0]
        # NaN fails both comparisons; +-inf fails finite limits.
        inside = bool((q >= self.lower[:rows]).all() and (q <= self.upper[:rows]).all())
        return inside and (self.finite or bool(np.isfinite(q.sum())))


class FastStepper:
    """Semi-implicit Euler steps of a `System` with fused forces (see the module docstring).

    Args:
        system: The system; `supports(system)` must hold.
        dt: Time step, s.

    Attributes:
        source: The generated step code (for reading; the names it uses are bound at build).
    """

    def __init__(self, system: System, dt: float) -> None:
        self.system = system
        self.dt = dt
        aba = system.aba
        n = system.chain.nv
        self.single = isinstance(aba, SingleAba)
        if isinstance(aba, SingleAba):
            forces = _Forces(system, (n,))
            self.source = _single_source(forces)
            names = {"aba": pin.aba, "model": aba.model, "data": aba.data, "DT": np.full(n, dt)}
            self._block = _compile(self.source, forces.names | names, "block")
        else:
            assert isinstance(aba, ParallelAba)
            forces = _Forces(system, (aba.out.shape[1], n))
            self.source = _batch_source(forces)
            names = {
                "aba": pin.abaInParallel,
                "threads": aba.threads,
                "pool": aba.pool,
                "OUT": aba.out,
                "A": aba.out.T,
                "DT": dt,
            }
            self._step = _compile(self.source, forces.names | names, "step")

    def run(
        self,
        q: np.ndarray,
        v: np.ndarray,
        *,
        steps: int,
        record_every: int,
        guard: _Guard,
        out: tuple[np.ndarray, np.ndarray, np.ndarray],
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Run ``steps`` steps from (B, n) states, recording into Q, V, TAU (B, records, n).

        Returns:
            The final q, v (B, n) and each member's first diverged record index (``records``
            for none), as the general loop of `exochain.simulate` computes them.
        """
        run = self._run_single if self.single else self._run_batch
        return run(q, v, steps=steps, every=record_every, guard=guard, out=out)

    def _run_single(
        self,
        q: np.ndarray,
        v: np.ndarray,
        *,
        steps: int,
        every: int,
        guard: _Guard,
        out: tuple[np.ndarray, np.ndarray, np.ndarray],
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        Q, V, TAU = (array[0] for array in out)  # (records, n)
        n = q.shape[1]
        if every == 1:  # step straight into the records
            states_q, states_v, taus = Q, V, TAU
        else:  # a block's states, row 0 the one it starts from
            states_q, states_v, taus = np.empty((3, BLOCK + 1, n))
        states_q[0], states_v[0] = q[0], v[0]
        limits = _Limits(guard, BLOCK)
        start = 0
        # Past a divergence a block runs on with non-finite numbers until its check raises.
        with np.errstate(all="ignore"):
            while start < steps:
                count = min(BLOCK, steps - start)
                offset = start if every == 1 else 0
                rows_q, rows_v = states_q[offset:], states_v[offset:]
                self._block(rows_q, rows_v, taus[offset:], count)
                if not limits.inside(rows_q[1 : count + 1]):
                    self._raise_first(guard, rows_q[1 : count + 1], rows_v[1 : count + 1], start)
                if every != 1:
                    first = -start % every  # the block's first row of a recorded step
                    if first < count:
                        rows = slice(first, count, every)
                        record = (start + first) // every
                        size = len(range(first, count, every))
                        Q[record : record + size] = states_q[rows]
                        V[record : record + size] = states_v[rows]
                        TAU[record : record + size] = taus[rows]
                    states_q[0], states_v[0] = states_q[count], states_v[count]
                start += count
        last = steps if every == 1 else 0
        return states_q[last][None].copy(), states_v[last][None].copy(), np.full(1, Q.shape[0])

    def _raise_first(self, guard: _Guard, q: np.ndarray, v: np.ndarray, start: int) -> None:
        """Raise `SimulationDiverged` for the first bad state of a block, as the loop would."""
        finite = np.isfinite(q).all(axis=1) & np.isfinite(v).all(axis=1)
        bad = ~finite | ((q < guard.lower) | (q > guard.upper)).any(axis=1)
        if not bad.any():  # the cheap test's false alarm (an overflowing sum)
            return
        k = int(np.flatnonzero(bad)[0])
        t = (start + k) * self.dt  # the step that led to state k started at t
        raise SimulationDiverged(guard._message(t + self.dt, q[k], v[k]))

    def _run_batch(
        self,
        q: np.ndarray,
        v: np.ndarray,
        *,
        steps: int,
        every: int,
        guard: _Guard,
        out: tuple[np.ndarray, np.ndarray, np.ndarray],
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        Q, V, TAU = out
        records = Q.shape[1]
        dt = self.dt
        current = (np.array(q, order="C"), np.array(v, order="C"))
        upcoming = (np.empty_like(current[0]), np.empty_like(current[1]))
        tau = np.empty_like(current[1])
        limits = _Limits(guard, q.shape[0])
        dead_from = np.full(q.shape[0], records)  # first record index of a diverged member
        safe_q = np.array(q)
        step = self._step
        for i in range(steps):
            (q, v), (q_next, v_next) = current, upcoming
            step(q, v, tau, q_next, v_next)
            if i % every == 0:
                r = i // every
                Q[:, r], V[:, r], TAU[:, r] = q, v, tau
            if not limits.inside(q_next):
                bad = guard.check(i * dt + dt, q_next, v_next)
                if bad is not None:
                    new = bad & (dead_from == records)
                    dead_from[new] = -(-(i + 1) // every)
                    # Diverged members are parked at rest; their records become NaN later.
                    q_next[bad], v_next[bad] = safe_q[bad], 0.0
            current, upcoming = upcoming, current
        return current[0], current[1], dead_from
