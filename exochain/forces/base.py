"""The generalized-force interface: a term of ``Q(t, q, v)`` declared in joint or paper coordinates.

Every force is vectorised over a leading batch axis: it takes ``q, v`` of shape (B, n) in its
own coordinates and returns (B, n). A force on paper coordinates acts in joint space as
``Q = T^T Q_paper`` (the virtual power ``Q . q' = Q_paper . p'`` is the same).
"""

from __future__ import annotations

import abc
import copy
from collections.abc import Mapping

import numpy as np
import numpy.typing as npt

from exochain.chain import Chain, check_coords
from exochain.errors import ParameterError

# The (B, n) parameter arrays of a force before `Force.bind` fixes B and n.
UNBOUND = np.empty((0, 0))


class Force(abc.ABC):
    """A generalized force term.

    Attributes:
        coords: ``"joint"`` or ``"paper"``: the coordinates it reads and acts on.
    """

    coords: str

    def __init__(self, *, coords: str) -> None:
        self.coords = check_coords(coords)

    @abc.abstractmethod
    def __call__(self, t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Return the force (B, n) at time ``t`` (s) for states ``q, v`` of shape (B, n)."""

    def bind(self, chain: Chain, batch: int) -> Force:
        """Return a copy of the force checked against ``chain`` for a batch of ``batch`` states.

        The user's object is left as it is, so one force serves many simulations.

        Raises:
            ParameterError: A size or coordinate name that does not fit the chain.
            CoordinatesError: Paper coordinates on a non-planar chain.
        """
        chain.coordinate_names(self.coords)  # raises CoordinatesError for a non-planar chain
        bound = copy.copy(self)
        bound._bind(chain, batch)
        return bound

    @abc.abstractmethod
    def _bind(self, chain: Chain, batch: int) -> None:
        """Broadcast the force's parameters for ``chain`` and ``batch``."""

    @property
    def is_linear_damping(self) -> bool:
        """Whether the force is ``-D v`` with a constant diagonal ``D`` (for implicit damping)."""
        return False


def per_coordinate(
    values: npt.ArrayLike | Mapping[str, float],
    chain: Chain,
    coords: str,
    batch: int,
    *,
    what: str,
) -> np.ndarray:
    """Return ``values`` as a (B, n) array: one value per coordinate, optionally per member.

    Args:
        values: A scalar, an (n,) array, a (B, n) array, or a mapping from coordinate names to
            values (the others zero).
        chain: The chain that fixes n.
        coords: The coordinates the values belong to (for the error message's names).
        batch: B.
        what: The name of the parameter, for errors.
    """
    n = chain.nv
    names = chain.coordinate_names(coords)
    if isinstance(values, Mapping):
        unknown = sorted(set(values) - set(names))
        if unknown:
            raise ParameterError(
                f"{what} name coordinate {unknown[0]!r}, which {chain.name} does not have in "
                f"{coords} coordinates; accepted: {', '.join(names)}"
            )
        values = [float(values.get(name, 0.0)) for name in names]
    array = np.asarray(values, dtype=float)
    if array.ndim == 0:
        array = np.full(n, float(array))
    if array.shape not in ((n,), (batch, n)):
        raise ParameterError(
            f"{what} has shape {array.shape}; accepted: ({n},) for ({', '.join(names)}), "
            f"({batch}, {n}), or a mapping by coordinate name"
        )
    if not np.all(np.isfinite(array)):
        raise ParameterError(f"{what} has non-finite values {array.tolist()}; accepted: finite")
    return np.broadcast_to(array, (batch, n)).copy()
