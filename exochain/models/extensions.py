"""Passive elements of a chain: joint dampers, dampers on absolute link angles, base springs.

Pinocchio reads URDF ``<dynamics damping>`` into ``model.damping`` but never applies it; the
exochain extension element (ignored by other URDF parsers) adds what URDF cannot say::

    <exochain>
      <coordinate joint="base_x" name="x"/>           paper coordinate name of a joint
      <spring joint="base_x" stiffness="1000"/>       -c q on the joint coordinate (N/m, N m/rad)
      <absolute_damper joint="knee_a" coefficient="2"/>  -k phi' on the joint's child link's
                                                         absolute angle (the paper's eq (5))
    </exochain>
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from exochain.errors import ModelError


def _readonly(values: npt.ArrayLike) -> np.ndarray:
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
        """Whether the chain dissipates nothing (springs only)."""
        return not (np.any(self.joint_damping) or np.any(self.absolute_damping))


def parse_passive(urdf_text: str, joint_names: list[str], joint_damping: np.ndarray) -> Passive:
    """Read the exochain extension element of a URDF.

    Args:
        urdf_text: The URDF document.
        joint_names: The chain's joints in velocity order (one DOF each where elements apply).
        joint_damping: (nv,) the URDF ``<dynamics damping>`` values, as Pinocchio read them.

    Raises:
        ModelError: An element names a joint the chain does not have, or a bad number.
    """
    nv = len(joint_damping)
    stiffness = np.zeros(nv)
    absolute = np.zeros(nv)
    names: dict[str, str] = {}
    root = ET.fromstring(urdf_text)
    for ext in root.findall("exochain"):
        for element in ext:
            joint = element.get("joint", "")
            if joint not in joint_names:
                raise ModelError(
                    f"<exochain><{element.tag}> names joint {joint!r}, which is not in the model; "
                    f"joints: {', '.join(joint_names)}"
                )
            index = joint_names.index(joint)
            if element.tag == "coordinate":
                names[joint] = element.get("name", joint)
            elif element.tag == "spring":
                stiffness[index] = _non_negative(element, "stiffness")
            elif element.tag == "absolute_damper":
                absolute[index] = _non_negative(element, "coefficient")
            else:
                raise ModelError(
                    f"unknown element <{element.tag}> in <exochain>; "
                    "accepted: coordinate, spring, absolute_damper"
                )
    return Passive(
        joint_damping=_readonly(joint_damping),
        absolute_damping=_readonly(absolute),
        stiffness=_readonly(stiffness),
        coordinate_names=names,
    )


def _non_negative(element: ET.Element, attribute: str) -> float:
    text = element.get(attribute, "")
    try:
        value = float(text)
    except ValueError:
        raise ModelError(
            f"<{element.tag} {attribute}={text!r}> is not a number; accepted: a value >= 0"
        ) from None
    if not np.isfinite(value) or value < 0:
        raise ModelError(f"<{element.tag} {attribute}={text!r}>: accepted: a finite value >= 0")
    return value
