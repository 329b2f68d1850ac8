"""Fixed-step integrators on a `System`: semi-implicit Euler, implicit damping, RK4.

Each advances a batch of states (B, n) by one step of ``dt`` and returns the new state and
the generalized force at the old one (what a trajectory records beside its state).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin

from exochain.simulation.system import System

# (system, t, q, v, dt) -> (q_next, v_next, tau_at_q_v)
Step = Callable[
    [System, float, np.ndarray, np.ndarray, float], tuple[np.ndarray, np.ndarray, np.ndarray]
]


def integrate_positions(system: System, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """Return ``q (+) dq`` on the configuration manifold, for a batch."""
    model = system.chain.model
    if model.nq == model.nv:
        return q + dq  # revolute and prismatic joints: a vector space (pin.integrate = +)
    return np.array([pin.integrate(model, qi, di) for qi, di in zip(q, dq, strict=True)])


def semi_implicit_euler(
    system: System, t: float, q: np.ndarray, v: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Symplectic Euler: ``v += dt aba(q, v, tau)``, then ``q = integrate(q, dt v)``.

    This is MuJoCo's ``Euler`` integrator with its implicit damping switched off.
    """
    a, tau = system.accelerations(t, q, v)
    v_next = v + dt * a
    return integrate_positions(system, q, dt * v_next), v_next, tau


def implicit_damping_euler(
    system: System, t: float, q: np.ndarray, v: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Semi-implicit Euler with the linear dampers taken at the new velocity (MuJoCo's Euler).

    ``(M + dt D) v_next = M (v + dt a0)``, ``a0`` the acceleration without the dampers: stable
    for any damping, where the explicit step needs ``dt < 2 m / k``.
    """
    a0, tau0 = system.accelerations(t, q, v, implicit_damping=True)
    D = system.damping_matrix()
    model, data = system.chain.model, system.chain.data
    v_next = np.empty_like(v)
    for b in range(q.shape[0]):
        upper = pin.crba(model, data, q[b])
        M = np.triu(upper) + np.triu(upper, 1).T
        Db = D[b if D.shape[0] > 1 else 0]
        v_next[b] = np.linalg.solve(M + dt * Db, M @ (v[b] + dt * a0[b]))
    tau = tau0 - np.einsum("bij,bj->bi", np.broadcast_to(D, (q.shape[0], *D.shape[1:])), v)
    return integrate_positions(system, q, dt * v_next), v_next, tau


def rk4(
    system: System, t: float, q: np.ndarray, v: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Classical fourth-order Runge-Kutta on ``(q, v)`` (vector-space chains, nq == nv)."""
    a1, tau = system.accelerations(t, q, v)
    q2, v2 = q + 0.5 * dt * v, v + 0.5 * dt * a1
    a2, _ = system.accelerations(t + 0.5 * dt, q2, v2)
    q3, v3 = q + 0.5 * dt * v2, v + 0.5 * dt * a2
    a3, _ = system.accelerations(t + 0.5 * dt, q3, v3)
    q4, v4 = q + dt * v3, v + dt * a3
    a4, _ = system.accelerations(t + dt, q4, v4)
    q_next = q + dt / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4)
    v_next = v + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
    return q_next, v_next, tau


STEPS: dict[str, Step] = {
    "semi-implicit": semi_implicit_euler,
    "implicit-damping": implicit_damping_euler,
    "rk4": rk4,
}
