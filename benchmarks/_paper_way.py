"""The paper's way: Lagrange equations derived with sympy, lambdified, integrated by scipy.

The model is the paper's own: point masses, dampers on the absolute angles (eq (5)), the base
spring, hard relays ``E sign(phi')``. The derivation is the repository's independent one
(``tests/reference/lagrange.py``); its equations, with the parameters substituted, are
lambdified into one function returning ``A(q)`` and ``spring(q) - bias(q, v)``, and the
right-hand side solves ``A a = spring - bias + E sign(v) - D v``, as a user of the paper would
write it. Accuracy is measured against exochain's reference integrator (DOP853 with an event at
every relay switch, rtol 1e-10, atol 1e-12) on a 0.01 s grid.
"""

from __future__ import annotations

import time

import numpy as np

import exochain
from benchmarks import _timing
from exochain import Relay

T_END = 5.0  # s
GRID = 0.01  # s, where the errors are measured
DT = 1e-3  # s, exochain's step
PARAMS = {"c_x": 300.0, "k0": 2.0, "k1": 0.4, "k2": 0.3}
SETUPS = {
    "model1": ([0.0, 1.5, 1.5], [0.01, 0.3, -0.2]),
    "model2": ([0.0, 1.5, 0.5, 1.5, 0.5], [0.01, 0.3, 0.1, -0.25, -0.1]),
}
TOLERANCES = tuple(10.0**-k for k in range(3, 11))
METHODS = ("RK45", "DOP853")


def _derive(name: str, chain: exochain.Chain):
    """Return the lambdified ``(q, v) -> (A, spring - bias)`` of the paper's model."""
    import sympy as sp

    from tests.reference import lagrange

    p = chain.params
    keys = ("m0", "m1", "m2", "l1", "l2", "com1", "com2", "gyr1", "gyr2", "c_x")
    values = {k: float(p[k]) for k in keys} | {"g": chain.g}
    model = getattr(lagrange, name)(**values)
    subs = model.subs
    A = model.A_sym.subs(subs)
    rhs = (model.spring_sym - model.bias_sym).subs(subs)
    q, v = model.symbols["q"], model.symbols["v"]
    return sp.lambdify((q, v), (A, rhs), modules="numpy", cse=True)


def _rhs(equations, gains: np.ndarray, damping: np.ndarray):
    n = gains.size

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        q, v = y[:n], y[n:]
        A, b = equations(q, v)
        force = gains * np.sign(v) - damping @ v
        a = np.linalg.solve(np.asarray(A, dtype=float), np.ravel(b) + force)
        return np.concatenate([v, a])

    return rhs


def paper_way(name: str, *, repeats: int) -> dict[str, object]:
    from scipy.integrate import solve_ivp

    chain = exochain.load_model(name, **PARAMS)
    gains_list, p0 = SETUPS[name]
    gains, p0 = np.asarray(gains_list), np.asarray(p0)
    n = chain.nv
    forces = [Relay(gains)]
    T, T_inv = chain.paper.T, chain.paper.T_inv
    passive = chain.passive
    # The model file's dampers in paper coordinates: Q_p = -(T^-T D_joint T^-1 + D_abs) p'.
    damping = T_inv.T @ np.diag(passive.joint_damping) @ T_inv + np.diag(passive.absolute_damping)
    assert not np.any(passive.stiffness[1:]) and np.allclose(T[0], np.eye(n)[0])

    start = time.perf_counter()
    reference = exochain.simulate(
        chain,
        p0,
        np.zeros(n),
        forces=forces,
        t_end=T_END,
        dt=GRID,
        integrator="reference",
        energy=False,
    )
    reference_time = time.perf_counter() - start
    every = round(GRID / DT)

    def exo():
        return exochain.simulate(
            chain,
            p0,
            np.zeros(n),
            forces=forces,
            t_end=T_END,
            dt=DT,
            record_every=every,
            energy=False,
        )

    exo_error = float(np.abs(exo().q_paper - reference.q_paper).max())

    start = time.perf_counter()
    equations = _derive(name, chain)
    derive_time = time.perf_counter() - start
    rhs = _rhs(equations, gains, damping)
    y0 = np.concatenate([p0, np.zeros(n)])
    grid = reference.t

    def scipy_run(method: str, rtol: float):
        return solve_ivp(
            rhs,
            (0.0, float(grid[-1])),
            y0,
            method=method,
            t_eval=grid,
            rtol=rtol,
            atol=rtol * 1e-3,
        )

    scans: dict[str, list[dict[str, float]]] = {}
    picked: dict[str, dict[str, float]] = {}
    for method in METHODS:
        scans[method] = []
        for rtol in TOLERANCES:
            start = time.perf_counter()
            solution = scipy_run(method, rtol)
            elapsed = time.perf_counter() - start
            error = float(np.abs(solution.y[:n].T - reference.q_paper).max())
            entry = {"rtol": rtol, "error": error, "nfev": int(solution.nfev), "seconds": elapsed}
            scans[method].append(entry)
            if error <= exo_error:
                picked[method] = entry
                break
    # The same model? At a tight tolerance the sympy route meets the reference closely.
    tight = scipy_run("DOP853", 1e-9)
    consistency = float(np.abs(tight.y[:n].T - reference.q_paper).max())
    methods = {"exochain semi-implicit": exo}
    for method, entry in picked.items():
        methods[f"sympy + scipy {method}"] = lambda method=method, rtol=entry["rtol"]: scipy_run(
            method, rtol
        )
    times = _timing.interleaved(methods, repeats=repeats)
    rows = {k: _timing.summary(t, per=1.0, scale=1e3) for k, t in times.items()}
    return {
        "model": name,
        "unit": "ms per trajectory",
        "setup": {
            "t_end": T_END,
            "grid": GRID,
            "dt": DT,
            "gains": gains_list,
            "p0": p0.tolist(),
            "params": PARAMS,
        },
        "rows": rows,
        "errors": {"exochain semi-implicit": exo_error}
        | {f"sympy + scipy {m}": e["error"] for m, e in picked.items()},
        "picked": picked,
        "scans": scans,
        "sympy + scipy DOP853 at rtol 1e-9, max error vs reference": consistency,
        "derive_and_lambdify_seconds": derive_time,
        "reference_seconds": reference_time,
    }
