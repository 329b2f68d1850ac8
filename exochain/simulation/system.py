"""A chain with its bound forces: joint-space generalized forces and accelerations of a batch.

The integrators only ever see this: ``accelerations(t, q, v)`` for states of shape (B, n).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import pinocchio as pin

from exochain.chain import Chain
from exochain.forces import Force, Relay, Spring, Strap, model_forces

# Acceleration of a batch: (q, v, tau) of shape (B, n) -> (B, n).
AccelerationFn = Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray]


class SingleAba:
    """Pinocchio's ABA for a batch of one, on a ``Data`` of its own.

    Attributes:
        model: The Pinocchio model.
        data: The ``Data`` the calls write into.
    """

    def __init__(self, chain: Chain) -> None:
        self.model = chain.model
        self.data = chain.model.createData()

    def __call__(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Return the accelerations (1, n) of the states (1, n)."""
        return pin.aba(self.model, self.data, q[0], v[0], tau[0])[None, :]


class ParallelAba:
    """``pin.abaInParallel`` over a `pin.ModelPool` of ``threads`` datas, for a batch of B.

    Attributes:
        threads: Worker threads.
        pool: The model pool.
        out: (n, B) Fortran-ordered result array, overwritten by every call.
    """

    def __init__(self, chain: Chain, batch: int, threads: int) -> None:
        self.threads = threads
        self.pool = pin.ModelPool(chain.model, threads)
        self.out = np.zeros((chain.nv, batch), order="F")

    def __call__(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """Return the accelerations (B, n) of the states (B, n) (a new array)."""
        pin.abaInParallel(self.threads, self.pool, q.T, v.T, tau.T, self.out)
        return self.out.T.copy()


def single_aba(chain: Chain) -> SingleAba:
    """Return Pinocchio's ABA for a batch of one."""
    return SingleAba(chain)


def parallel_aba(chain: Chain, batch: int, threads: int) -> ParallelAba:
    """Return ``pin.abaInParallel`` over a `pin.ModelPool` of ``threads`` datas."""
    return ParallelAba(chain, batch, threads)


class System:
    """The forces of a simulation bound to a chain, mapped to joint space.

    Args:
        chain: The chain.
        forces: User forces (`Force` objects).
        batch: Number of states B evaluated at once.
        aba: The forward-dynamics function.
        include_model: Whether the model file's dampers and springs are added.
    """

    def __init__(
        self,
        chain: Chain,
        forces: Sequence[Force],
        *,
        batch: int,
        aba: AccelerationFn,
        include_model: bool = True,
    ) -> None:
        self.chain = chain
        every = [*(model_forces(chain) if include_model else []), *forces]
        self.forces = [force.bind(chain, batch) for force in every]
        self.T = chain.paper.T if any(f.coords == "paper" for f in self.forces) else None
        self.relays = [f for f in self.forces if isinstance(f, Relay)]
        self.springs = [f for f in self.forces if isinstance(f, Spring)]
        self.straps = [f for f in self.forces if isinstance(f, Strap)]
        self.aba = aba

    def _paper(self, values: np.ndarray) -> np.ndarray:
        assert self.T is not None
        return values @ self.T.T

    def generalized_force(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        *,
        implicit_damping: bool = False,
        relay_signs: list[np.ndarray] | None = None,
    ) -> np.ndarray:
        """Return the joint-space force (B, n) of every term.

        Args:
            t: Time, s.
            q: (B, n) joint coordinates.
            v: (B, n) joint velocities.
            implicit_damping: Leave the linear dampers out (the integrator takes them).
            relay_signs: The switch values of the hard relays, in `relays` order, instead of
                ``sign(v)`` (zero velocities resolved, or held fixed between relay switches).
        """
        tau = np.zeros_like(v)
        paper_tau = np.zeros_like(v)
        p, pv = (self._paper(q), self._paper(v)) if self.T is not None else (q, v)
        signs = iter(relay_signs) if relay_signs is not None else None
        for force in self.forces:
            if implicit_damping and force.is_linear_damping:
                continue
            own_q, own_v = (q, v) if force.coords == "joint" else (p, pv)
            if signs is not None and isinstance(force, Relay) and force.smoothing is None:
                value = force.gains * next(signs)
            else:
                value = force(t, own_q, own_v)
            if force.coords == "joint":
                tau += value
            else:
                paper_tau += value
        if self.T is not None:
            tau += paper_tau @ self.T  # Q = T^T Q_paper, row-wise
        return tau

    @property
    def hard_relays(self) -> list[Relay]:
        """The relays without smoothing, whose sign at zero velocity needs resolving."""
        return [r for r in self.relays if r.smoothing is None]

    def resolved_signs(
        self, v: np.ndarray, a: np.ndarray, *, always: bool = False
    ) -> list[np.ndarray] | None:
        """Return the hard relays' switch values: ``sign(v)``, or at ``v = 0`` ``sign(a)``.

        ``a`` is the acceleration with the relays at rest contributing nothing: the direction
        in which the rest of the system starts the coordinate. Returns None when no driven
        coordinate is at rest (unless ``always``): then ``sign(v)`` is the whole story.
        """
        signs = []
        any_at_rest = False
        for relay in self.hard_relays:
            own_v = v if relay.coords == "joint" else self._paper(v)
            own_a = a if relay.coords == "joint" else self._paper(a)
            at_rest = relay.at_rest(own_v)
            any_at_rest |= at_rest is not None
            signs.append(np.where(own_v != 0.0, np.sign(own_v), np.sign(own_a)))
        return signs if (any_at_rest or always) else None

    def accelerations(
        self,
        t: float,
        q: np.ndarray,
        v: np.ndarray,
        *,
        implicit_damping: bool = False,
        relay_signs: list[np.ndarray] | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Return the accelerations and the generalized forces, each (B, n).

        A relay coordinate at exactly zero velocity pushes in the direction of the
        acceleration the rest of the system gives it (see `Relay`).
        """
        tau = self.generalized_force(
            t, q, v, implicit_damping=implicit_damping, relay_signs=relay_signs
        )
        a = self.aba(q, v, tau)
        if relay_signs is None and self.hard_relays:
            resolved = self.resolved_signs(v, a)
            if resolved is not None:
                tau = self.generalized_force(
                    t, q, v, implicit_damping=implicit_damping, relay_signs=resolved
                )
                a = self.aba(q, v, tau)
        return a, tau

    def spring_force(self, t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Return the joint-space force (B, n) of the springs alone (the conservative part).

        Springs and the spring part of straps: the part whose energy `spring_energy` counts.
        """
        tau = np.zeros_like(q)
        for spring in self.springs:
            if spring.coords == "joint":
                tau += spring(t, q, v)
            else:
                assert self.T is not None
                tau += spring(t, self._paper(q), self._paper(v)) @ self.T
        for strap in self.straps:
            assert self.T is not None
            p = self._paper(q)
            tau += strap(t, p, np.zeros_like(p)) @ self.T  # at rest: the spring part alone
        return tau

    def damping_matrix(self) -> np.ndarray:
        """Return the joint-space matrix D (B, n, n) of the linear dampers: their force is -D v."""
        n = self.chain.nv
        batch = None
        D = None
        for force in self.forces:
            if not force.is_linear_damping:
                continue
            k = force.coefficients  # type: ignore[attr-defined]
            batch = k.shape[0]
            diag = np.einsum("bi,ij->bij", k, np.eye(n))
            if force.coords == "paper":
                assert self.T is not None
                diag = self.T.T @ diag @ self.T
            D = diag if D is None else D + diag
        if D is None:
            return np.zeros((batch or 1, n, n))
        return D

    def spring_energy(self, q: np.ndarray) -> np.ndarray:
        """Return the energy stored in springs and straps for q (B, n_t, n): (B, n_t), J."""
        energy = np.zeros(q.shape[:2])
        for spring in self.springs:
            own = q if spring.coords == "joint" else self._paper(q)
            stiffness, rest = spring.stiffness[:, None, :], spring.rest[:, None, :]
            energy += 0.5 * np.sum(stiffness * (own - rest) ** 2, axis=-1)
        for strap in self.straps:
            energy += strap.potential(self._paper(q))
        return energy
