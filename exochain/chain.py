"""The `Chain`: a Pinocchio model with its visuals, passive elements and paper coordinates."""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from exochain.coordinates import PaperCoordinates, paper_coordinates
from exochain.errors import CoordinatesError, ParameterError
from exochain.models.extensions import Passive

COORDS = ("joint", "paper")


@dataclass(frozen=True, eq=False)
class Chain:
    """A kinematic chain loaded by :func:`exochain.load_model`.

    Attributes:
        name: The URDF robot name.
        model: The Pinocchio model (joint coordinates; ``model.gravity`` holds ``g``).
        visual_model: The Pinocchio visual geometry model.
        passive: Dampers and springs from the model file.
        urdf: The URDF text the model was built from.
        params: The model file's parameters (xacro arguments with their values), if any.
        source: Where the chain came from (builtin name, path or ``"<string>"``).
    """

    name: str
    model: pin.Model
    visual_model: pin.GeometryModel
    passive: Passive
    urdf: str
    params: Mapping[str, str] = field(default_factory=dict)
    source: str = "<string>"

    @functools.cached_property
    def data(self) -> pin.Data:
        """A Pinocchio ``Data`` for this chain's own computations (not thread-safe)."""
        return self.model.createData()

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The joint names in velocity order (Pinocchio's universe joint left out)."""
        return tuple(self.model.names[1:])

    @property
    def nq(self) -> int:
        """Number of configuration coordinates."""
        return int(self.model.nq)

    @property
    def nv(self) -> int:
        """Number of velocity coordinates (degrees of freedom)."""
        return int(self.model.nv)

    @property
    def g(self) -> float:
        """Gravitational acceleration, m/s^2 (magnitude of ``model.gravity``)."""
        return float(np.linalg.norm(self.model.gravity.linear))

    @functools.cached_property
    def _paper(self) -> PaperCoordinates | CoordinatesError:
        try:
            return paper_coordinates(self.model, self.passive.coordinate_names)
        except CoordinatesError as exc:
            return exc

    @property
    def is_planar(self) -> bool:
        """Whether the chain has paper coordinates."""
        return isinstance(self._paper, PaperCoordinates)

    @property
    def paper(self) -> PaperCoordinates:
        """The paper-coordinate map; raises `CoordinatesError` for a non-planar chain."""
        paper = self._paper
        if isinstance(paper, CoordinatesError):
            raise CoordinatesError(f"{self.name}: {paper}")
        return paper

    def coordinate_names(self, coords: str = "paper") -> tuple[str, ...]:
        """Names of the coordinates in ``coords`` (``"joint"`` or ``"paper"``)."""
        if check_coords(coords) == "paper":
            return self.paper.names
        return self.joint_names

    def to_paper(self, q: npt.ArrayLike) -> np.ndarray:
        """Map joint coordinates (or velocities) of shape (..., nv) to paper coordinates."""
        return self._apply(self.paper.T, q)

    def from_paper(self, p: npt.ArrayLike) -> np.ndarray:
        """Map paper coordinates (or velocities) of shape (..., nv) to joint coordinates."""
        return self._apply(self.paper.T_inv, p)

    def to_joint(self, values: npt.ArrayLike, coords: str) -> np.ndarray:
        """Return ``values`` (..., nv) given in ``coords`` as joint coordinates."""
        if check_coords(coords) == "paper":
            return self.from_paper(values)
        return self._checked(values)

    def _apply(self, matrix: np.ndarray, values: npt.ArrayLike) -> np.ndarray:
        return self._checked(values) @ matrix.T

    def _checked(self, values: npt.ArrayLike) -> np.ndarray:
        array = np.asarray(values, dtype=float)
        if array.ndim == 0 or array.shape[-1] != self.nv:
            raise ParameterError(
                f"expected an array of shape (..., {self.nv}) for {self.name} "
                f"({', '.join(self.joint_names)}); got shape {array.shape}"
            )
        return array

    def __repr__(self) -> str:
        return f"Chain({self.name!r}, nv={self.nv}, joints={list(self.joint_names)})"


def check_coords(coords: str) -> str:
    """Return ``coords`` if it names a coordinate system, else raise `ParameterError`."""
    if coords not in COORDS:
        raise ParameterError(f"unknown coords {coords!r}; accepted: {', '.join(COORDS)}")
    return coords
