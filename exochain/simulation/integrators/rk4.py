"""The classical fourth-order Runge-Kutta method on ``(q, v)``."""

from __future__ import annotations

import numpy as np

from exochain.simulation.integrators.base import FixedStep
from exochain.simulation.system import System


class RungeKutta4(FixedStep):
    """Classical RK4: fourth order for smooth forces (a hard relay makes it first order)."""

    name = "rk4"
    order = 4
    vector_space_only = True

    def step(
        self, system: System, t: float, q: np.ndarray, v: np.ndarray, dt: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One step of (B, n) states."""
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
