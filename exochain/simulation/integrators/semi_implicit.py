"""Semi-implicit (symplectic) Euler: MuJoCo's ``Euler`` with its implicit damping switched off."""

from __future__ import annotations

import numpy as np

from exochain.simulation._fast.stepper import FastStepper, supports
from exochain.simulation.integrators.base import FixedStep, Run, integrate_positions
from exochain.simulation.system import System


class SemiImplicitEuler(FixedStep):
    """``v += dt aba(q, v, tau)``, then ``q = integrate(q, dt v)``: first order, symplectic.

    Args:
        fused: Run the fused fast path when the system supports it (`FastStepper`): the same
            numbers as the general loop, several times faster. False always runs the general
            loop (the benchmarks and tests compare the two).
    """

    name = "semi-implicit"
    order = 1

    def __init__(self, *, fused: bool = True) -> None:
        self.fused = fused

    def step(
        self, system: System, t: float, q: np.ndarray, v: np.ndarray, dt: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One step of (B, n) states."""
        a, tau = system.accelerations(t, q, v)
        v_next = v + dt * a
        return integrate_positions(system, q, dt * v_next), v_next, tau

    def steps(self, run: Run, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, str]:
        """Run the fused fast path where the system supports it, else the general loop."""
        if not (self.fused and supports(run.system)):
            return super().steps(run, q, v)
        records = run.records
        q, v, dead_from = FastStepper(run.system, run.options.dt).run(
            q,
            v,
            steps=run.options.steps,
            record_every=run.options.record_every,
            guard=run.guard,
            out=(records.q, records.v, records.tau),
        )
        records.diverged_from[:] = dead_from
        return q, v, "fused"

    def __repr__(self) -> str:
        return f"SemiImplicitEuler(fused={self.fused})"
