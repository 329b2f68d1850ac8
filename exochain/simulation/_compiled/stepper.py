"""The compiled path of the semi-implicit loop: one call of generated C per run.

For a `System` on a chain of revolute and prismatic joints whose forces all have an
elementwise or pairwise law (`laws`), `compiled_stepper` traces the forces (`laws`) and the
ABA (`aba`, once per chain), writes the whole run as C (`codegen`), and loads the object that
`build` compiled once (cached on disk). `CompiledStepper.run` calls it once for all members
and steps, then does what the general loop does with the outcome: the same first diverged step
(`SimulationDiverged` with the same message), diverged members parked at rest and their
records NaN from there.

`supports` asks the structure only; `compiled_stepper` returns None where there is no
compiler or the build failed: the caller then takes the NumPy fast path.
"""

from __future__ import annotations

import ctypes
import weakref

import numpy as np

from exochain.chain import Chain
from exochain.errors import SimulationDiverged
from exochain.simulation._compiled import build, codegen
from exochain.simulation._compiled.aba import joint_axes, solve_spd, trace_aba, trace_crba
from exochain.simulation._compiled.laws import ForceTrace, laws, signature, trace_forces
from exochain.simulation._compiled.tracer import Graph, total
from exochain.simulation.guard import Guard
from exochain.simulation.system import ParallelAba, SingleAba, System

_KEY_LINE = '#define KEY "{key}"'
_ABA: weakref.WeakKeyDictionary[Chain, tuple[Graph, list]] = weakref.WeakKeyDictionary()
# Per chain: force signature -> (trace, source, function); a repeated run only builds its table.
_RUNS: weakref.WeakKeyDictionary[Chain, dict[tuple, tuple]] = weakref.WeakKeyDictionary()
_AXES: weakref.WeakKeyDictionary[Chain, bool] = weakref.WeakKeyDictionary()
_PAPER: weakref.WeakKeyDictionary[Chain, tuple[np.ndarray | None]] = weakref.WeakKeyDictionary()


def supports(system: System) -> bool:
    """Whether the compiled path can run this system's semi-implicit steps (a compiler aside)."""
    return (
        system.chain.nq == system.chain.nv
        and isinstance(system.aba, SingleAba | ParallelAba)
        and _joints_supported(system.chain)
        and laws(system) is not None
    )


def _joints_supported(chain: Chain) -> bool:
    found = _AXES.get(chain)
    if found is None:
        found = _AXES[chain] = joint_axes(chain.model) is not None
    return found


def traced_aba(chain: Chain) -> tuple[Graph, list]:
    """Return the chain's ABA traced on inputs ``q[k]``, ``v[k]``, ``tau[k]`` (cached)."""
    found = _ABA.get(chain)
    if found is None:
        g = Graph()
        n = chain.nv
        q, v, tau = ([g.input(f"{name}[{k}]") for k in range(n)] for name in ("q", "v", "tau"))
        found = (g, trace_aba(chain.model, q, v, tau, g))
        _ABA[chain] = found
    return found


class CompiledStepper:
    """Semi-implicit Euler runs of a `System` as one call of compiled C.

    Attributes:
        source: The generated C (with the key placeholder).
        table: (B, P) the per-member parameters the code reads.
    """

    def __init__(
        self,
        system: System,
        function: ctypes._CFuncPtr,  # type: ignore[name-defined]
        source: str,
        table: np.ndarray,
    ) -> None:
        self.system = system
        self.function = function
        self.source = source
        self.table = table
        aba = system.aba
        self.threads = aba.threads if isinstance(aba, ParallelAba) else 1
        self.writes_paper = paper_matrix(system.chain) is not None

    def run(
        self,
        q: np.ndarray,
        v: np.ndarray,
        *,
        dt: float,
        steps: int,
        record_every: int,
        guard: Guard,
        out: tuple[np.ndarray, np.ndarray, np.ndarray],
        paper: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Run ``steps`` steps from (B, n) states, recording into Q, V, TAU (B, records, n).

        Where `writes_paper`, ``paper`` takes the records' paper coordinates (B, records, n).

        Returns:
            The final q, v (B, n) and each member's first diverged record index (``records``
            for none), as the general loop computes them.

        Raises:
            SimulationDiverged: In ``"raise"`` mode, at the general loop's first bad step.
        """
        B, n = q.shape
        Q, V, TAU = out
        records = Q.shape[1]
        q0, v0 = np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(v, dtype=float)
        qf, vf = np.empty((B, n)), np.empty((B, n))
        bad = np.empty(B, dtype=np.int_)
        table = self.table
        lower = np.ascontiguousarray(guard.lower, dtype=float)
        upper = np.ascontiguousarray(guard.upper, dtype=float)
        arrays = (q0, v0, table, lower, upper, Q, V, TAU, qf, vf, bad)
        assert all(a.flags.c_contiguous for a in arrays)
        assert (paper is not None) == self.writes_paper
        pointers = [a.ctypes.data for a in (*arrays, *(paper or ()))]
        self.function(
            B, steps, record_every, records, self.threads, dt,
            *pointers[:3], table.shape[1], *pointers[3:], *([None, None] if paper is None else []),
        )  # fmt: skip
        diverged = bad >= 0
        dead_from = np.full(B, records)
        if diverged.any():
            if guard.raise_:
                first = int(np.argmin(np.where(diverged, bad, steps)))
                t = (int(bad[first]) + 1) * dt
                raise SimulationDiverged(guard.message(t, qf[first], vf[first]))
            dead_from[diverged] = -(-(bad[diverged] + 1) // record_every)
            qf[diverged], vf[diverged] = q0[diverged], 0.0  # parked at rest
        return qf, vf, dead_from


def compiled_stepper(system: System, *, implicit: bool = False) -> CompiledStepper | None:
    """Return the compiled run of ``system`` (`supports` holds), or None without a compiler.

    ``implicit``: the steps of `ImplicitDampingEuler` (the linear dampers taken at the new
    velocity), else those of `SemiImplicitEuler`.
    """
    if build.compiler() is None:
        return None
    batch = system.aba.out.shape[1] if isinstance(system.aba, ParallelAba) else 1
    found = laws(system)
    assert found is not None
    runs = _RUNS.setdefault(system.chain, {})
    key = (signature(system, found), implicit and tuple(sorted(system.dampers)))
    if key not in runs:
        forces = trace_forces(system, found, implicit=implicit)
        body = _body(system.chain, forces)
        runs[key] = (forces, body, build.load(body, _KEY_LINE))
    forces, body, function = runs[key]
    if function is None:
        return None
    return CompiledStepper(system, function, body, forces.table(found, batch))


def implicit_step(chain: Chain, forces: ForceTrace) -> tuple[Graph, list, list]:
    """The implicit-damping velocity update and recorded force, traced in the force graph.

    As `ImplicitDampingEuler.step`: ``(M + dt D) v_next = M (v + dt a0)`` with ``M`` the
    joint-space inertia (traced CRBA) and ``a0`` the accelerations without the dampers
    (inputs ``a[k]``); the recorded force is ``tau0 - D v`` (``tau0``: inputs ``tau[k]``).
    """
    g, D = forces.graph, forces.damping
    assert D is not None
    n = chain.nv
    q, v, tau, a = ([g.input(f"{name}[{k}]") for k in range(n)] for name in ("q", "v", "tau", "a"))
    dt = g.input("dt")
    M = trace_crba(chain.model, q, g)
    A = [[M[i][j] + dt * D[i][j] for j in range(n)] for i in range(n)]
    moved = [v[k] + dt * a[k] for k in range(n)]
    rhs = [total((M[i][j] * moved[j] for j in range(n)), g) for i in range(n)]
    recorded = [tau[i] - total((D[i][j] * v[j] for j in range(n)), g) for i in range(n)]
    return g, solve_spd(A, rhs, g), recorded


def _body(chain: Chain, forces: ForceTrace) -> str:
    return codegen.run_source(
        n=chain.nv,
        parameters=len(forces.sources),
        forces=(forces.graph, forces.tau),
        aba=traced_aba(chain),
        rates=(forces.rates, [slot.rate for slot in forces.slots]),
        gains=[slot.gain for slot in forces.slots],
        paper=paper_matrix(chain),
        implicit=None if forces.damping is None else implicit_step(chain, forces),
    )


def paper_matrix(chain: Chain) -> np.ndarray | None:
    """The chain's ``T`` if the compiled run records paper coordinates, else None.

    None for a non-planar chain and for ``T = I`` (the paper records are the joint ones).
    Asked once per chain (``chain.paper`` is not free).
    """
    if chain not in _PAPER:
        planar = chain.is_planar and not np.array_equal(chain.paper.T, np.eye(chain.nv))
        _PAPER[chain] = (chain.paper.T if planar else None,)
    return _PAPER[chain][0]
