"""Any user callable ``f(t, q, v) -> Q`` as a force."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from exochain.chain import Chain
from exochain.errors import ParameterError
from exochain.forces.base import Force


class UserForce(Force):
    """Wrap ``f(t, q, v) -> Q``.

    Args:
        function: Called with ``t`` (s) and ``q, v`` of shape (B, n) in ``coords`` when
            ``vectorized`` (the default), else once per batch member with (n,) arrays.
        coords: ``"joint"`` or ``"paper"``.
        vectorized: Whether ``function`` handles the batch axis itself.
    """

    def __init__(
        self,
        function: Callable[[float, np.ndarray, np.ndarray], np.ndarray],
        *,
        coords: str = "joint",
        vectorized: bool = True,
    ) -> None:
        super().__init__(coords=coords)
        if not callable(function):
            raise ParameterError(f"force {function!r} is not callable; accepted: f(t, q, v) -> Q")
        self.function = function
        self.vectorized = vectorized
        self.n = 0

    def prepare(self, chain: Chain, batch: int) -> None:
        """Remember n for the shape check."""
        self.n = chain.nv

    def __call__(self, t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Return the user's force as (B, n), checking its shape."""
        if self.vectorized:
            result = np.asarray(self.function(t, q, v), dtype=float)
        else:
            result = np.array([self.function(t, qi, vi) for qi, vi in zip(q, v, strict=True)])
        try:
            return np.broadcast_to(result, q.shape)
        except ValueError:
            raise ParameterError(
                f"user force {self.function!r} returned shape {result.shape}; accepted: "
                f"{q.shape} or ({self.n},)"
            ) from None
