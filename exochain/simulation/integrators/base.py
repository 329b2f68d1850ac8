"""The `Integrator` interface, the arrays a run fills, and the fixed-step integrators' loop.

An integrator runs a whole simulation of a `System` from states (B, n) and fills `Records`.
Fixed-step integrators (`FixedStep`) only say how one step goes; `general_loop` steps them,
records every ``record_every`` steps and checks the divergence guard after every step.
"""

from __future__ import annotations

import abc
from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pinocchio as pin

from exochain.simulation.guard import Guard
from exochain.simulation.options import SimulationOptions
from exochain.simulation.system import System

# (system, t, q, v, dt) -> (q_next, v_next, tau_at_q_v)
Step = Callable[
    [System, float, np.ndarray, np.ndarray, float], tuple[np.ndarray, np.ndarray, np.ndarray]
]


@dataclass(eq=False)
class Records:
    """The arrays a run fills, preallocated for its options.

    Attributes:
        t: (n_t,) recording times, s.
        q: (B, n_t, nq) configurations.
        v: (B, n_t, nv) velocities.
        tau: (B, n_t, nv) the generalized force at each recorded state.
        work: (B, n_t) work of the non-conservative forces, J, or None (not integrated).
        diverged_from: (B,) the first record index of each diverged member (n_t for none).
        q_paper: (B, n_t, nv) paper coordinates, where the path records them (the compiled
            path), else None (`Trajectory` maps ``q``).
        v_paper: (B, n_t, nv) paper velocities, likewise.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    tau: np.ndarray
    work: np.ndarray | None
    diverged_from: np.ndarray
    q_paper: np.ndarray | None = None
    v_paper: np.ndarray | None = None

    @classmethod
    def allocate(
        cls, options: SimulationOptions, *, batch: int, nq: int, nv: int, work: bool
    ) -> Records:
        """Return uninitialised records for ``batch`` members."""
        records = options.records
        return cls(
            t=np.arange(records) * (options.record_every * options.dt),
            q=np.empty((batch, records, nq)),
            v=np.empty((batch, records, nv)),
            tau=np.empty((batch, records, nv)),
            work=np.empty((batch, records)) if work else None,
            diverged_from=np.full(batch, records),
        )

    def mark_diverged(self) -> np.ndarray:
        """Set the records of diverged members to NaN from their divergence; return the mask."""
        dead = self.diverged_from < self.t.size
        for member in np.flatnonzero(dead):
            start = int(self.diverged_from[member])
            self.q[member, start:] = self.v[member, start:] = self.tau[member, start:] = np.nan
            for array in (self.work, self.q_paper, self.v_paper):
                if array is not None:
                    array[member, start:] = np.nan
        return dead


@dataclass(frozen=True, eq=False)
class Run:
    """What an integrator works on.

    Attributes:
        system: The chain and its bound forces.
        options: The run's options.
        guard: The divergence guard.
        records: The arrays to fill.
    """

    system: System
    options: SimulationOptions
    guard: Guard
    records: Records


class Integrator(abc.ABC):
    """A way to integrate a `System`: one subclass per integrator, registered by `name`.

    Attributes:
        name: The registry name (``integrator=`` of `exochain.simulate`).
        order: The order of convergence of the state (for a smooth right-hand side).
        locates_events: Whether relay switches are located exactly (no step across a switch).
        integrates_work: Whether the work of the non-conservative forces is integrated too.
        vector_space_only: Whether the configuration must be a vector space (``nq == nv``).
    """

    name: ClassVar[str]
    order: ClassVar[int]
    locates_events: ClassVar[bool] = False
    integrates_work: ClassVar[bool] = False
    vector_space_only: ClassVar[bool] = False

    @abc.abstractmethod
    def run(self, run: Run, q: np.ndarray, v: np.ndarray) -> str:
        """Integrate from (B, nq), (B, nv) states, fill ``run.records``; return the path's name."""

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


def integrate_positions(system: System, q: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """Return ``q (+) dq`` on the configuration manifold, for a batch (B, nq), (B, nv)."""
    model = system.chain.model
    if model.nq == model.nv:
        return q + dq  # revolute and prismatic joints: a vector space (pin.integrate = +)
    return np.array([pin.integrate(model, qi, di) for qi, di in zip(q, dq, strict=True)])


class FixedStep(Integrator):
    """An integrator that advances every member by one step of ``dt`` at a time."""

    @abc.abstractmethod
    def step(
        self, system: System, t: float, q: np.ndarray, v: np.ndarray, dt: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Advance (B, n) states by ``dt``; return q, v after it and the force before it."""

    def run(self, run: Run, q: np.ndarray, v: np.ndarray) -> str:
        """Step the run (`steps`), then record the final state when it falls on a record."""
        q, v, path = self.steps(run, q, v)
        options, records = run.options, run.records
        if options.steps % options.record_every == 0:
            records.q[:, -1], records.v[:, -1] = q, v
            records.tau[:, -1] = run.system.accelerations(options.steps * options.dt, q, v)[1]
        return path

    def steps(self, run: Run, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray, str]:
        """Run every step; return the final q, v and the path (``"general"``)."""
        return (*general_loop(self.step, run, q, v), "general")


def general_loop(
    step: Step, run: Run, q: np.ndarray, v: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The general step loop: any forces, any fixed-step ``step``; returns the final q, v."""
    system, options, guard, records = run.system, run.options, run.guard, run.records
    n_records, dt, every = records.t.size, options.dt, options.record_every
    dead_from = records.diverged_from
    safe_q = np.array(q)
    for i in range(options.steps):
        t = i * dt
        q_next, v_next, tau = step(system, t, q, v, dt)
        if i % every == 0:
            r = i // every
            records.q[:, r], records.v[:, r], records.tau[:, r] = q, v, tau
        bad = guard.check(t + dt, q_next, v_next)
        if bad is not None:
            new = bad & (dead_from == n_records)
            dead_from[new] = -(-(i + 1) // every)
            # Diverged members of a batch are parked at rest; their records become NaN later.
            q_next[bad], v_next[bad] = safe_q[bad], 0.0
        q, v = q_next, v_next
    return q, v
