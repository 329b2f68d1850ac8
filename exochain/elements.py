"""What a model file declares beyond URDF: passive elements and the exoskeleton, as plain data.

`exochain.models.extensions` reads them from a URDF's ``<exochain>`` and ``<exoskeleton>``
elements when the model loads; the `Chain` carries them; `exochain.forces.model_forces` and
`exochain.analysis.comfort` read them from there. This module owns the data only: it imports
nothing of exochain but numpy.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt


def readonly(values: npt.ArrayLike) -> np.ndarray:
    """Return ``values`` as a float array that cannot be written to."""
    array = np.array(values, dtype=float)
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class Passive:
    """Passive elements in joint space, one value per velocity coordinate.

    Attributes:
        joint_damping: (nv,) viscous coefficients on the joint rates (URDF ``<dynamics>``).
        absolute_damping: (nv,) viscous coefficients on the paper coordinate of each joint (its
            child link's absolute angle, or the base coordinate): the paper's link resistance.
        stiffness: (nv,) linear spring coefficients on the joint coordinates, rest at zero.
        coordinate_names: Paper coordinate names declared by the model file, by joint name.
    """

    joint_damping: np.ndarray
    absolute_damping: np.ndarray
    stiffness: np.ndarray
    coordinate_names: dict[str, str] = field(default_factory=dict)

    @property
    def is_conservative(self) -> bool:
        """Whether the joint and absolute dampers dissipate nothing (straps not counted)."""
        return not (np.any(self.joint_damping) or np.any(self.absolute_damping))


@dataclass(frozen=True)
class SegmentPair:
    """A human segment and the exoskeleton segment beside it.

    Attributes:
        human_joint: The joint whose child is the human segment.
        exo_joint: The joint whose child is the exoskeleton segment.
        human: The human segment's paper coordinate (absolute angle).
        exo: The exoskeleton segment's paper coordinate.
        stiffness: Strap stiffness on ``exo - human``, N m/rad (0: no strap spring).
        damping: Strap damping, N m s/rad.
    """

    human_joint: str
    exo_joint: str
    human: str
    exo: str
    stiffness: float
    damping: float

    @property
    def strapped(self) -> bool:
        """Whether a strap couples the two segments."""
        return self.stiffness > 0 or self.damping > 0


@dataclass(frozen=True)
class ExoskeletonSpec:
    """The ``<exoskeleton>`` element of a chain (empty for a chain that declares none).

    Attributes:
        pairs: The human/exoskeleton segment pairs, in document order.
        actuators: The joints the exoskeleton drives.
    """

    pairs: tuple[SegmentPair, ...] = ()
    actuators: tuple[str, ...] = ()
