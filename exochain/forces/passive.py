"""Viscous resistance ``-k q'`` (eqs (5), (18)) and linear springs ``-c q`` (eqs (3), (16))."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import numpy.typing as npt

from exochain.chain import Chain
from exochain.forces.base import UNBOUND, Force, per_coordinate


class ViscousDamping(Force):
    """``Q = -k v`` on each coordinate, ``k`` in N s/m or N m s/rad: (n,) or (B, n).

    In paper coordinates the builtin models' link dampers act on absolute angles, as the
    paper writes eq (5); in joint coordinates a damper acts on the joint rate (a physical joint
    damper: for a knee, on ``phi2' - phi1'``).
    """

    def __init__(
        self, coefficients: npt.ArrayLike | Mapping[str, float], *, coords: str = "paper"
    ) -> None:
        super().__init__(coords=coords)
        self.coefficients_input = coefficients
        self.coefficients: np.ndarray = UNBOUND

    def _bind(self, chain: Chain, batch: int) -> None:
        self.coefficients = per_coordinate(
            self.coefficients_input, chain, self.coords, batch, what="damping coefficients"
        )

    def __call__(self, t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Return ``-k v``, shape (B, n)."""
        return -self.coefficients * v

    @property
    def is_linear_damping(self) -> bool:
        """A viscous damper is linear: implicit-damping integrators take it implicitly."""
        return True

    def __repr__(self) -> str:
        return f"ViscousDamping({self.coefficients_input!r}, coords={self.coords!r})"


class Spring(Force):
    """``Q = -c (q - rest)`` on each coordinate, ``c`` in N/m or N m/rad: (n,) or (B, n)."""

    def __init__(
        self,
        stiffness: npt.ArrayLike | Mapping[str, float],
        *,
        coords: str = "paper",
        rest: npt.ArrayLike | Mapping[str, float] = 0.0,
    ) -> None:
        super().__init__(coords=coords)
        self.stiffness_input = stiffness
        self.rest_input = rest
        self.stiffness: np.ndarray = UNBOUND
        self.rest: np.ndarray = UNBOUND

    def _bind(self, chain: Chain, batch: int) -> None:
        self.stiffness = per_coordinate(
            self.stiffness_input, chain, self.coords, batch, what="spring stiffness"
        )
        self.rest = per_coordinate(self.rest_input, chain, self.coords, batch, what="spring rest")

    def __call__(self, t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Return ``-c (q - rest)``, shape (B, n)."""
        return -self.stiffness * (q - self.rest)

    def __repr__(self) -> str:
        return f"Spring({self.stiffness_input!r}, coords={self.coords!r})"


def model_forces(chain: Chain) -> list[Force]:
    """Return the passive elements of the chain's model file as forces.

    URDF ``<dynamics damping>`` becomes a joint-coordinate damper, the exochain extension's
    absolute dampers a paper-coordinate damper, its springs a joint-coordinate spring (base
    springs: a joint value is the paper coordinate up to sign, so ``c q^2/2`` is the same), the
    straps of its ``<exoskeleton>`` element a `Strap` (see `exochain.models.exoskeleton`).
    Terms that are all zero are left out.
    """
    passive = chain.passive
    forces: list[Force] = []
    if np.any(passive.joint_damping):
        forces.append(ViscousDamping(passive.joint_damping, coords="joint"))
    if np.any(passive.absolute_damping):
        forces.append(ViscousDamping(passive.absolute_damping, coords="paper"))
    if np.any(passive.stiffness):
        forces.append(Spring(passive.stiffness, coords="joint"))
    from exochain.models.exoskeleton import strap_forces  # here: exoskeleton imports the forces

    forces.extend(strap_forces(chain))
    return forces
