"""The linear equations of a chain about a configuration at rest, and its static equilibrium.

`linearize` expands the equations of motion about a configuration ``q`` at rest (default: all
paper coordinates zero, the springs relaxed) to ``M p'' + D p' + K p = 0`` in paper
coordinates: ``M`` is Pinocchio's CRBA (`exochain.dynamics.terms.mass_matrix`), the gravity
stiffness ``dg/dq`` is Pinocchio's analytic derivative, and every other force (the model file's
springs and dampers, the given forces) is linearized numerically: ``K_f = -dQ/dq`` and
``D = -dQ/dv`` by central differences (step `STEP`) of the total generalized force at rest.
Relays (`exochain.forces.RelayLaw`, hard or smoothed) are left out: ``E sign(v)`` has no
linearization at ``v = 0``. For linear springs and dampers the differences are exact up to
rounding.

`equilibrium` Newton-steps to the static equilibrium nearest a configuration (a base that
sinks on its vertical spring).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from exochain.chain import Chain
from exochain.dynamics.terms import mass_matrix
from exochain.errors import ParameterError
from exochain.forces import Force, RelayLaw, model_forces
from exochain.simulation.system import System, single_aba

STEP = 1e-6  # central-difference step of the force linearization, m and rad (m/s, rad/s)


@dataclass(frozen=True, eq=False)
class Linearization:
    """``M p'' + D p' + K p = 0`` about ``q`` at rest, in paper coordinates.

    Attributes:
        coords: The paper coordinates (n).
        q: (n,) the configuration, m and rad.
        mass: (n, n) ``M``, kg and kg m^2.
        stiffness: (n, n) ``K = dg/dq - dQ/dq`` (gravity and springs), N/m and N m/rad.
        damping: (n, n) ``D = -dQ/dv``, N s/m and N m s/rad.
        imbalance: (n,) the paper generalized force left at ``q`` at rest (relays out), N and
            N m: zero at an equilibrium.
    """

    coords: tuple[str, ...]
    q: np.ndarray
    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    imbalance: np.ndarray

    @property
    def residual(self) -> float:
        """The largest entry of `imbalance` (N or N m)."""
        return float(np.max(np.abs(self.imbalance), initial=0.0))


def _linear_forces(chain: Chain, forces: Sequence[Force], include_model: bool) -> System:
    every = [*(model_forces(chain) if include_model else []), *forces]
    bound = [force.bind(chain, 1) for force in every]
    kept = [force for force in bound if not isinstance(force.elementwise(), RelayLaw)]
    return System(chain, kept, batch=1, aba=single_aba(chain), include_model=False)


def linearize(
    chain: Chain,
    forces: Sequence[Force] = (),
    *,
    q: npt.ArrayLike | None = None,
    model_forces: bool = True,
) -> Linearization:
    """Linearize the chain and its forces (relays left out) about ``q`` at rest.

    Args:
        chain: A planar chain (paper coordinates).
        forces: Further forces (e.g. a scenario's dampers and springs); relays are dropped.
        q: (n,) paper configuration, m and rad (default zero).
        model_forces: Include the model file's dampers, springs and straps.
    """
    T, T_inv = chain.paper.T, chain.paper.T_inv
    n = chain.nv
    p = np.zeros(n) if q is None else np.asarray(q, dtype=float)
    if p.shape != (n,) or not np.all(np.isfinite(p)):
        raise ParameterError(f"q has shape {p.shape}; accepted: ({n},) finite paper coordinates")
    qj = T_inv @ p
    system = _linear_forces(chain, forces, model_forces)

    def force(dq: np.ndarray, dv: np.ndarray) -> np.ndarray:
        config = chain.configuration(qj + dq)[None, :]
        return system.generalized_force(0.0, config, dv[None, :])[0]

    dQdq, dQdv = np.zeros((n, n)), np.zeros((n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = STEP
        dQdq[:, j] = (force(e, 0 * e) - force(-e, 0 * e)) / (2 * STEP)
        dQdv[:, j] = (force(0 * e, e) - force(0 * e, -e)) / (2 * STEP)
    config = chain.configuration(qj)
    data = chain.model.createData()
    dgdq = np.array(pin.computeGeneralizedGravityDerivatives(chain.model, data, config))
    gravity = np.array(pin.computeGeneralizedGravity(chain.model, data, config))
    imbalance = T_inv.T @ (force(0 * qj, 0 * qj) - gravity)
    K = T_inv.T @ (dgdq - dQdq) @ T_inv
    D = T_inv.T @ (-dQdv) @ T_inv
    M = mass_matrix(chain, T @ qj, coords="paper")
    return Linearization(chain.paper.names, p, M, K, D, imbalance)


def equilibrium(
    chain: Chain,
    forces: Sequence[Force] = (),
    *,
    q: npt.ArrayLike | None = None,
    model_forces: bool = True,
    tol: float = 1e-9,
) -> np.ndarray:
    """Return the static equilibrium (n,) nearest ``q`` (paper, default zero) by Newton steps.

    Each step solves ``K dq = imbalance`` of `linearize` (e.g. model 3's base sinking on its
    vertical spring ``c_y``) until the imbalance is below ``tol`` (N, N m).

    Raises:
        ParameterError: No equilibrium reached in 50 steps (or ``K`` singular there).
    """
    lin = linearize(chain, forces, q=q, model_forces=model_forces)
    for _ in range(50):
        if lin.residual < tol:
            return lin.q
        try:
            step = np.linalg.solve(lin.stiffness, lin.imbalance)
        except np.linalg.LinAlgError:
            break
        lin = linearize(chain, forces, q=lin.q + step, model_forces=model_forces)
    raise ParameterError(
        f"no equilibrium of {chain.name} found from q (imbalance {lin.residual:.3g}); "
        "give q near one"
    )
