"""The paper's matrix form (24): ``A(q) q'' + B(q) q'^2 + G(q) = F``, for any chain.

``G = g C(q) l`` is the gravity vector. ``B[:, j]`` holds the coefficients of ``q_j'^2``: the
bias at unit velocity ``e_j`` with gravity removed. The bias is a quadratic form in the
velocities, so it also has velocity-product terms ``q_i' q_j'`` (i < j) in general; the form
``B q'^2`` is exact only where all of them vanish. For the paper's three models in paper
coordinates (absolute angles) they do; for a two-link leg in joint coordinates the hip-knee
products ``q_hip' q_knee'`` do not.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from exochain.chain import Chain, check_coords
from exochain.dynamics.terms import bias, gravity, mass_matrix

# Relative size under which a velocity-product coefficient counts as zero: the bias is
# computed in floating point, so exact zeros come back as round-off.
CROSS_TOL = 1e-12


@dataclass(frozen=True)
class MatrixForm:
    """The terms of eq (24) at one configuration.

    Attributes:
        coords: ``"joint"`` or ``"paper"``.
        names: (n,) coordinate names.
        q: (n,) the configuration (in ``coords``).
        A: (n, n) mass matrix.
        B: (n, n) velocity-squared coefficients, ``B[:, j]`` multiplies ``q_j'^2``.
        G: (n,) gravity vector ``g C(q) l``.
        cross: (n, n, n) velocity-product coefficients: ``cross[:, i, j]`` (i < j) multiplies
            ``q_i' q_j'``; zero on and below the diagonal.
        exact: Whether ``A q'' + B q'^2 + G`` is the whole left-hand side (no cross terms).
    """

    coords: str
    names: tuple[str, ...]
    q: np.ndarray
    A: np.ndarray
    B: np.ndarray
    G: np.ndarray
    cross: np.ndarray
    exact: bool

    def bias(self, v: npt.ArrayLike) -> np.ndarray:
        """Return ``B v^2 + sum_{i<j} cross[:, i, j] v_i v_j + G``, shape (n,)."""
        v = np.asarray(v, dtype=float)
        return self.B @ v**2 + np.einsum("kij,i,j->k", self.cross, v, v) + self.G

    def cross_terms(self) -> list[tuple[str, str]]:
        """Return the pairs of coordinates whose velocity product appears."""
        n = len(self.names)
        return [
            (self.names[i], self.names[j])
            for i in range(n)
            for j in range(i + 1, n)
            if np.any(self.cross[:, i, j])
        ]


def matrix_form(chain: Chain, q: npt.ArrayLike, *, coords: str = "paper") -> MatrixForm:
    """Return the matrix form (24) of ``chain`` at configuration ``q``.

    Args:
        chain: Any chain (``coords="paper"`` needs a planar one).
        q: (n,) configuration in ``coords`` (m, rad).
        coords: ``"paper"`` (the default) or ``"joint"``.

    Returns:
        The `MatrixForm`; its ``exact`` flag says whether the ``B q'^2`` form holds.
    """
    coords = check_coords(coords)
    q = np.array(q, dtype=float)
    names = chain.coordinate_names(coords)
    n = chain.nv
    A = mass_matrix(chain, q, coords=coords)
    G = gravity(chain, q, coords=coords)
    eye = np.eye(n)
    # h(e_j) - G is column j of B: the bias is quadratic in the velocity.
    B = np.stack([bias(chain, q, eye[j], coords=coords) - G for j in range(n)], axis=1)
    cross = np.zeros((n, n, n))
    for i in range(n):
        for j in range(i + 1, n):
            pair = bias(chain, q, eye[i] + eye[j], coords=coords) - G
            cross[:, i, j] = pair - B[:, i] - B[:, j]
    scale = max(1.0, float(np.max(np.abs(B))), float(np.max(np.abs(A))))
    cross[np.abs(cross) <= CROSS_TOL * scale] = 0.0
    for array in (q, A, B, G, cross):
        array.setflags(write=False)
    return MatrixForm(
        coords=coords,
        names=names,
        q=q,
        A=A,
        B=B,
        G=G,
        cross=cross,
        exact=not np.any(cross),
    )
