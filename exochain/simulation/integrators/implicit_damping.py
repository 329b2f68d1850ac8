"""Semi-implicit Euler with the linear dampers taken at the new velocity (MuJoCo's ``Euler``)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from exochain.simulation.integrators.base import integrate_positions
from exochain.simulation.integrators.compiled_path import CompiledPath
from exochain.simulation.system import System


class ImplicitDampingEuler(CompiledPath):
    """``(M + dt D) v_next = M (v + dt a0)``, ``a0`` the acceleration without the dampers.

    Stable for any damping, where the explicit step needs ``dt < 2 m / k``. ``D`` is the sum
    of the forces' `damping_matrix`.

    Args:
        compiled: The compiled path (`CompiledPath`): None (default) where it can run, else
            this loop; False never; True required (`ParameterError` where it cannot run).
    """

    name = "implicit-damping"
    order = 1
    implicit = True

    def __init__(self, *, compiled: bool | None = None) -> None:
        self.compiled = compiled

    def step(
        self, system: System, t: float, q: np.ndarray, v: np.ndarray, dt: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One step of (B, n) states."""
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

    def __repr__(self) -> str:
        return f"ImplicitDampingEuler(compiled={self.compiled})"
