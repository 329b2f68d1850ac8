"""What a chain's drawn colours stand for: the legend of a playback page and of a video.

`scene_legend` groups the chain's visual geometry by colour and names each group from the
model itself, not from a list of known models: spheres centred on their link's centre of mass
are "centre of mass", small shapes centred on a joint's origin are "joint", and any other
group is named by its links and the paper coordinates of their joints (``leg_a (phi1)``).
"""

from __future__ import annotations

import coal
import numpy as np

from exochain.chain import Chain

_AT = 1e-6  # m: a shape this close to a point is centred on it
_JOINT_SIZE = 0.15  # m: a joint marker reaches no farther than this from its centre


def _hex(rgba: np.ndarray) -> str:
    red, green, blue = (round(255 * float(np.clip(c, 0.0, 1.0))) for c in rgba[:3])
    return f"#{red:02x}{green:02x}{blue:02x}"


def _coordinate(chain: Chain, joint: int) -> str | None:
    """The paper coordinate of a one-DOF joint (None if not planar or the universe)."""
    if joint == 0 or chain.model.joints[joint].nv != 1 or not chain.is_planar:
        return None
    return chain.paper.names[chain.model.joints[joint].idx_v]


def scene_legend(chain: Chain) -> tuple[tuple[str, str], ...]:
    """Return ``(css colour, what it shows)`` per colour of the chain's visual geometry.

    In the order the colours first appear; e.g. model 1's: ``("#8c9199", "hip")``,
    ``("#1f78b5", "leg_a (phi1)")``, ``("#262630", "centre of mass of each link")``, ...
    """
    model = chain.model
    groups: dict[str, list[str]] = {}
    for geom in chain.visual_model.geometryObjects:
        colour = _hex(np.asarray(geom.meshColor))
        joint = geom.parentJoint
        offset = np.asarray(geom.placement.translation)
        shape = geom.geometry
        if isinstance(shape, coal.Sphere) and np.allclose(
            offset, model.inertias[joint].lever, atol=_AT
        ):
            kind = "centre of mass of each link"
        elif joint > 0 and _at_a_joint(chain, joint, offset) and _small(shape):
            kind = "joint"
        else:
            link = model.frames[geom.parentFrame].name
            coordinate = _coordinate(chain, joint)
            kind = link if coordinate is None else f"{link} ({coordinate})"
        names = groups.setdefault(colour, [])
        if kind not in names:
            names.append(kind)
    return tuple((colour, _join(names)) for colour, names in groups.items())


def _at_a_joint(chain: Chain, joint: int, offset: np.ndarray) -> bool:
    """Whether ``offset`` (in ``joint``'s frame) is that joint's origin or a child joint's."""
    model = chain.model
    origins = [np.zeros(3)] + [
        np.asarray(model.jointPlacements[child].translation)
        for child in range(1, model.njoints)
        if model.parents[child] == joint
    ]
    return any(np.linalg.norm(offset - origin) < _AT for origin in origins)


def _small(shape: object) -> bool:
    try:
        shape.computeLocalAABB()  # type: ignore[attr-defined]
        return float(shape.aabb_radius) <= _JOINT_SIZE  # type: ignore[attr-defined]
    except (AttributeError, RuntimeError):
        return False


def _join(names: list[str]) -> str:
    """One line: the first names, then how many more."""
    if len(names) > 3:
        return ", ".join(names[:3]) + f" and {len(names) - 3} more"
    return ", ".join(names)
