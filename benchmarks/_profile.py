"""Where a single trajectory's step goes, before (general loop) and after (fast path).

Each part is timed alone, many calls on one fixed state, the way the loop calls it; the loop's
own Python overhead (indexing, recording, the step call) is the rest of the measured step.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from benchmarks import _engines, _models
from exochain import _fastpath
from exochain.integrators import integrate_positions
from exochain.simulate import _Guard
from exochain.system import System, single_aba


def _per_call(function: Callable[[], object], calls: int, repeats: int) -> float:
    """Median seconds per call."""
    function()
    runs = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls):
            function()
        runs.append((time.perf_counter() - start) / calls)
    return float(np.median(runs))


def breakdown(name: str, *, steps: int, calls: int, repeats: int) -> dict[str, object]:
    case = _models.case(name)
    chain = case.chain
    n = chain.nv
    q0s, v0s = _models.initial_states(case, 1)
    q, v = q0s, v0s + 0.1  # (1, n), moving
    dt = _models.DT
    system = System(chain, case.forces, batch=1, aba=single_aba(chain))
    guard = _Guard(chain, dt, "raise")
    tau = system.generalized_force(0.0, q, v)
    a = system.aba(q, v, tau)

    def integrate() -> None:
        v_next = v + dt * a
        integrate_positions(system, q, dt * v_next)

    before = {
        "forces (System.generalized_force)": _per_call(
            lambda: system.generalized_force(0.0, q, v), calls, repeats
        ),
        "ABA (System.aba: pin.aba on row views)": _per_call(
            lambda: system.aba(q, v, tau), calls, repeats
        ),
        "relay rest rule (System.accelerations less the two above)": 0.0,
        "integrate (v + dt a, q + dt v)": _per_call(integrate, calls, repeats),
        "divergence guard (every step)": _per_call(lambda: guard.check(0.0, q, v), calls, repeats),
    }
    accelerations = _per_call(lambda: system.accelerations(0.0, q, v), calls, repeats)
    before["relay rest rule (System.accelerations less the two above)"] = max(
        accelerations
        - before["forces (System.generalized_force)"]
        - before["ABA (System.aba: pin.aba on row views)"],
        0.0,
    )

    forces = _fastpath._Forces(system, (n,))
    source = "def forces(q, v, tau):\n" + "\n".join("    " + line for line in forces.plain)
    fused = _fastpath._compile(source, forces.names, "forces")
    q1, v1, tau1 = q[0].copy(), v[0].copy(), np.empty(n)
    model, data = chain.model, chain.model.createData()
    DT = np.full(n, dt)
    vn, qn = np.empty(n), np.empty(n)
    a1 = pin.aba(model, data, q1, v1, tau[0])

    def integrate_fast() -> None:
        np.multiply(a1, DT, out=vn)
        np.add(v1, vn, out=vn)
        np.multiply(vn, DT, out=qn)
        np.add(q1, qn, out=qn)

    block = np.tile(q1, (_fastpath.BLOCK, 1))
    limits = _fastpath._Limits(guard, _fastpath.BLOCK)
    after = {
        "forces (fused, generated)": _per_call(lambda: fused(q1, v1, tau1), calls, repeats),
        "ABA (pin.aba)": _per_call(lambda: pin.aba(model, data, q1, v1, tau1), calls, repeats),
        "integrate (4 ufuncs into the records)": _per_call(integrate_fast, calls, repeats),
        "divergence guard (one check per block)": _per_call(
            lambda: limits.inside(block), calls, repeats
        )
        / _fastpath.BLOCK,
    }

    def total(run: Callable[[], object]) -> float:
        return float(np.median([_timed(run) for _ in range(repeats)])) / steps

    q0, v0 = q0s[0], v0s[0]
    step_before = total(lambda: _engines.exo_general(case, q0, v0, steps))
    step_after = total(lambda: _engines.exo_single(case, q0, v0, steps))
    before["loop, recording and the rest"] = step_before - sum(before.values())
    after["loop, recording and the rest"] = step_after - sum(after.values())
    us = 1e6
    return {
        "model": name,
        "unit": "us/step",
        "before": {k: t * us for k, t in before.items()} | {"step": step_before * us},
        "after": {k: t * us for k, t in after.items()} | {"step": step_after * us},
        "fast path source": _fastpath.FastStepper(system, dt).source,
    }


def _timed(run: Callable[[], object]) -> float:
    start = time.perf_counter()
    run()
    return time.perf_counter() - start
