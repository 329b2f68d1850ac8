"""Dynamics terms of any chain from Pinocchio, in joint or paper coordinates.

The equations of motion in joint coordinates are ``M(q) q'' + h(q, q') = Q`` with
``h = C(q, q') q' + g(q)``. Under the paper's linear map ``p = T q`` and with generalized forces
transforming as ``Q = T^T Q_p``, they become ``A_p p'' + h_p = Q_p`` with
``A_p = T^-T M T^-1``, ``h_p = T^-T h`` and ``C_p = T^-T C T^-1`` — exact, no finite differences.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from exochain.chain import Chain, check_coords
from exochain.errors import ParameterError


def _joint_state(
    chain: Chain, q: npt.ArrayLike, v: npt.ArrayLike | None, coords: str
) -> tuple[np.ndarray, np.ndarray | None]:
    qj = chain.to_joint(q, coords)
    vj = None if v is None else chain.to_joint(v, coords)
    if qj.shape != (chain.nv,) or (vj is not None and vj.shape != (chain.nv,)):
        raise_shape(chain, qj if qj.shape != (chain.nv,) else vj)
    return qj, vj


def raise_shape(chain: Chain, array: np.ndarray | None) -> None:
    """Raise the `ParameterError` of a state vector of the wrong shape."""
    shape = None if array is None else array.shape
    raise ParameterError(
        f"expected a state vector of shape ({chain.nv},) for {chain.name}; got shape {shape}"
    )


def _to_coords(chain: Chain, matrix: np.ndarray, coords: str, *, square: bool) -> np.ndarray:
    if coords == "joint":
        return matrix
    T_inv = chain.paper.T_inv
    return T_inv.T @ matrix @ T_inv if square else T_inv.T @ matrix


def mass_matrix(chain: Chain, q: npt.ArrayLike, *, coords: str = "joint") -> np.ndarray:
    """Return the mass matrix ``A(q)``, shape (nv, nv), by Pinocchio's CRBA.

    Args:
        chain: The chain.
        q: (nv,) configuration in ``coords`` (m, rad).
        coords: ``"joint"`` or ``"paper"``.
    """
    coords = check_coords(coords)
    qj, _ = _joint_state(chain, q, None, coords)
    upper = pin.crba(chain.model, chain.data, qj)
    M = np.triu(upper) + np.triu(upper, 1).T  # CRBA fills the upper triangle only
    return _to_coords(chain, M, coords, square=True)


def bias(chain: Chain, q: npt.ArrayLike, v: npt.ArrayLike, *, coords: str = "joint") -> np.ndarray:
    """Return the bias ``h(q, q') = C(q, q') q' + g(q)``, shape (nv,), by RNEA (N, N m).

    Springs, dampers and actuators are not in it: they are generalized forces.
    """
    coords = check_coords(coords)
    qj, vj = _joint_state(chain, q, v, coords)
    h = pin.nonLinearEffects(chain.model, chain.data, qj, vj)
    return _to_coords(chain, np.array(h), coords, square=False)


def gravity(chain: Chain, q: npt.ArrayLike, *, coords: str = "joint") -> np.ndarray:
    """Return the generalized gravity ``g(q)``, shape (nv,) (N, N m)."""
    coords = check_coords(coords)
    qj, _ = _joint_state(chain, q, None, coords)
    G = pin.computeGeneralizedGravity(chain.model, chain.data, qj)
    return _to_coords(chain, np.array(G), coords, square=False)


def coriolis_matrix(
    chain: Chain, q: npt.ArrayLike, v: npt.ArrayLike, *, coords: str = "joint"
) -> np.ndarray:
    """Return Pinocchio's Coriolis matrix ``C(q, q')``, shape (nv, nv).

    It is the factorization with ``A' - 2 C`` skew-symmetric, and ``C q' + g = h``.
    """
    coords = check_coords(coords)
    qj, vj = _joint_state(chain, q, v, coords)
    C = pin.computeCoriolisMatrix(chain.model, chain.data, qj, vj)
    return _to_coords(chain, np.array(C), coords, square=True)
