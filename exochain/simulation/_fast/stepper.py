"""The fast path of the semi-implicit Euler loop: fused forces, preallocated arrays, lean checks.

For a `System` whose forces all have an elementwise law (`Force.elementwise`: dampers, springs,
relays) that `fused` writes as straight-line code, `FastStepper` generates the whole step as
one Python function around that code and runs the loop:

- the integration is ``v += dt a``, ``q += dt v`` as in `SemiImplicitEuler.step`, into
  preallocated arrays; ABA is ``pin.aba`` on the states themselves, or ``pin.abaInParallel``
  on (n, B) views of a batch;
- a single run steps straight into the trajectory arrays (a block of rows with
  ``record_every > 1``) and checks the divergence guard once per block of steps, finding the
  first bad step inside the block: the same error, raised a few steps of arithmetic later;
- a batch checks every step, a cheap test before the exact one, parks diverged members as the
  general loop does, and stages its records time-major (`_Stage`).

The results are those of the general loop (``tests/simulation/test_fast_path.py``; a zero may
carry the other sign, see `fused`). Anything else (`UserForce`, `Strap`, subclasses that change
a law, ``nq != nv``, another integrator or ABA) takes the general loop.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from exochain.errors import SimulationDiverged
from exochain.simulation._fast.fused import FusedForces, compile_function, indent, terms
from exochain.simulation.guard import Guard
from exochain.simulation.system import ParallelAba, SingleAba, System

BLOCK = 256  # steps of a single run between two divergence checks


def supports(system: System) -> bool:
    """Whether the fast path computes this system's semi-implicit steps."""
    return (
        system.chain.nq == system.chain.nv
        and isinstance(system.aba, SingleAba | ParallelAba)
        and terms(system) is not None
    )


def _single_source(forces: FusedForces) -> str:
    """``block(Q, V, TAU, count)``: steps from row 0 of Q, V, writing rows 1..count and TAU."""
    rest = ""
    if forces.rest is not None:
        rest = (
            f"        if {forces.rest}:\n{indent(forces.resolved, 3)}\n"
            "            a = aba(model, data, q, v, tau)\n"
        )
    return (
        "def block(Q, V, TAU, count):\n"
        "    q = Q[0]\n"
        "    v = V[0]\n"
        "    for tau, qn, vn in zip(TAU[:count], Q[1 : count + 1], V[1 : count + 1]):\n"
        f"{indent(forces.plain, 2)}\n"
        "        a = aba(model, data, q, v, tau)\n"
        f"{rest}"
        "        mul(a, DT, vn)\n"
        "        add(v, vn, vn)\n"
        "        mul(vn, DT, qn)\n"
        "        add(q, qn, qn)\n"
        "        q = qn\n"
        "        v = vn\n"
    )


def _batch_source(forces: FusedForces) -> str:
    """``step(q, v, tau, qn, vn)``: one step of the batch (B, n)."""
    rest = ""
    if forces.rest is not None:
        rest = (
            f"    if {forces.rest}:\n"
            "        a = A\n"
            f"{indent(forces.resolved, 2)}\n"
            "        aba(threads, pool, q.T, v.T, tau.T, OUT)\n"
        )
    return (
        "def step(q, v, tau, qn, vn):\n"
        f"{indent(forces.plain, 1)}\n"
        "    aba(threads, pool, q.T, v.T, tau.T, OUT)\n"
        f"{rest}"
        "    mul(A, DT, vn)\n"
        "    add(v, vn, vn)\n"
        "    mul(vn, DT, qn)\n"
        "    add(q, qn, qn)\n"
    )


class Limits:
    """A cheap test that all rows of ``q`` are finite and inside the joint limits.

    False means: look closer with the exact test. A first bad state always has a bad ``q``:
    with the previous ``q`` finite, a non-finite ``v`` makes ``q + dt v`` non-finite.
    """

    def __init__(self, guard: Guard, rows: int) -> None:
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
            forces = FusedForces(system, (n,))
            self.source = _single_source(forces)
            names = {"aba": pin.aba, "model": aba.model, "data": aba.data, "DT": np.full(n, dt)}
            self._block = compile_function(self.source, forces.names | names, "block")
        else:
            assert isinstance(aba, ParallelAba)
            forces = FusedForces(system, (aba.out.shape[1], n))
            self.source = _batch_source(forces)
            names = {
                "aba": pin.abaInParallel,
                "threads": aba.threads,
                "pool": aba.pool,
                "OUT": aba.out,
                "A": aba.out.T,
                "DT": dt,
            }
            self._step = compile_function(self.source, forces.names | names, "step")

    def run(
        self,
        q: np.ndarray,
        v: np.ndarray,
        *,
        steps: int,
        record_every: int,
        guard: Guard,
        out: tuple[np.ndarray, np.ndarray, np.ndarray],
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Run ``steps`` steps from (B, n) states, recording into Q, V, TAU (B, records, n).

        Returns:
            The final q, v (B, n) and each member's first diverged record index (``records``
            for none), as the general loop of `exochain.simulation.api` computes them.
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
        guard: Guard,
        out: tuple[np.ndarray, np.ndarray, np.ndarray],
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        Q, V, TAU = (array[0] for array in out)  # (records, n)
        n = q.shape[1]
        if every == 1:  # step straight into the records
            states_q, states_v, taus = Q, V, TAU
        else:  # a block's states, row 0 the one it starts from
            states_q, states_v, taus = np.empty((3, BLOCK + 1, n))
        states_q[0], states_v[0] = q[0], v[0]
        limits = Limits(guard, BLOCK)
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

    def _raise_first(self, guard: Guard, q: np.ndarray, v: np.ndarray, start: int) -> None:
        """Raise `SimulationDiverged` for the first bad state of a block, as the loop would."""
        bad = guard.diverged(q, v)
        if not bad.any():  # the cheap test's false alarm (an overflowing sum)
            return
        k = int(np.flatnonzero(bad)[0])
        t = (start + k) * self.dt  # the step that led to state k started at t
        raise SimulationDiverged(guard.message(t + self.dt, q[k], v[k]))

    def _run_batch(
        self,
        q: np.ndarray,
        v: np.ndarray,
        *,
        steps: int,
        every: int,
        guard: Guard,
        out: tuple[np.ndarray, np.ndarray, np.ndarray],
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        records = out[0].shape[1]
        dt = self.dt
        current = (np.array(q, order="C"), np.array(v, order="C"))
        upcoming = (np.empty_like(current[0]), np.empty_like(current[1]))
        tau = np.empty_like(current[1])
        limits = Limits(guard, q.shape[0])
        stage = _Stage(out)
        dead_from = np.full(q.shape[0], records)  # first record index of a diverged member
        safe_q = np.array(q)
        step = self._step
        for i in range(steps):
            (q, v), (q_next, v_next) = current, upcoming
            step(q, v, tau, q_next, v_next)
            if i % every == 0:
                stage.record(i // every, q, v, tau)
            if not limits.inside(q_next):
                bad = guard.check(i * dt + dt, q_next, v_next)
                if bad is not None:
                    new = bad & (dead_from == records)
                    dead_from[new] = -(-(i + 1) // every)
                    # Diverged members are parked at rest; their records become NaN later.
                    q_next[bad], v_next[bad] = safe_q[bad], 0.0
            current, upcoming = upcoming, current
        stage.flush()
        return current[0], current[1], dead_from


class _Stage:
    """Records of a batch gathered time-major, then written to (B, records, n) a block at once.

    Writing one record straight into ``Q[:, r]`` touches one memory page per member; a block of
    records written per member is one contiguous run of each member's row.
    """

    BYTES = 2 << 20  # the staging buffers' size at most

    def __init__(self, out: tuple[np.ndarray, np.ndarray, np.ndarray]) -> None:
        self.out = out
        batch, _, n = out[0].shape
        self.size = int(np.clip(self.BYTES // (24 * batch * n), 1, 64))
        self.buffers = np.empty((3, self.size, batch, n))
        self.first = 0  # the record index of the buffers' row 0
        self.count = 0

    def record(self, r: int, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> None:
        if r - self.first >= self.size:
            self.flush()
            self.first = r
        row = r - self.first
        self.buffers[0, row], self.buffers[1, row], self.buffers[2, row] = q, v, tau
        self.count = row + 1

    def flush(self) -> None:
        rows = slice(self.first, self.first + self.count)
        for array, buffer in zip(self.out, self.buffers, strict=True):
            array[:, rows] = buffer[: self.count].transpose(1, 0, 2)
        self.count = 0
