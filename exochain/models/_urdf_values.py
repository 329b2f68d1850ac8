"""A URDF's tree and every number in it, checked before Pinocchio reads it.

Malformed numbers are errors, and a malformed tree (`check_tree`) is one line; urdfdom would
print its complaint on stderr.

Pinocchio's URDF parser (urdfdom) drops an ``<inertial>`` whose mass or inertia it cannot parse
(``nan``, ``inf``, ``1e400``, ``0x10``, ``1 2``), which leaves the body silently massless; it
takes a negative mass, ``lower > upper`` and a zero axis as they are. `check_values` refuses
all of these, naming the link or joint, the attribute, the text and what is accepted:

- numbers are decimal literals (``[+-]digits[.digits][e[+-]digits]``) and finite;
- origins (``xyz``, ``rpy``), axes, box sizes and mesh scales are three numbers; an axis is
  not zero;
- a mass is >= 0; an inertia has all six entries, is positive semi-definite and each principal
  moment is at most the sum of the others (exochain's point-mass segments have exactly zero
  inertia: legal). That every joint moves some mass is checked on the built model
  (`exochain.models.loading`): a zero mass is legal on a link between joints (model 3's
  carriages, human.urdf's massless links), not on everything a joint moves;
- limits ``lower <= upper``, effort, velocity, damping, friction and geometry sizes >= 0.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET

import numpy as np

from exochain.errors import ModelError

_DECIMAL = re.compile(r"\s*[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?\s*")
_INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
_TOLERANCE = 1e-12
_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")


def check_values(root: ET.Element, label: str) -> None:
    """Check the tree and every number of a URDF ``<robot>``.

    Raises:
        ModelError: A malformed tree (see `check_tree`), a malformed, non-finite or non-physical
            number, naming the link or joint.
    """
    check_tree(root, label)
    for material in root.findall("material"):
        _check_material(material, f"{label}: material {material.get('name')!r}")
    for link in root.findall("link"):
        where = f"{label}: link {link.get('name')!r}"
        for origin in link.iter("origin"):
            _origin(origin, where)
        inertial = link.find("inertial")
        if inertial is not None:
            _check_inertial(inertial, where)
        for geometry in link.iter("geometry"):
            _check_geometry(geometry, where)
        for material in link.iter("material"):
            _check_material(material, where)
    for joint in root.findall("joint"):
        _check_joint(joint, f"{label}: joint {joint.get('name')!r}")


def check_tree(root: ET.Element, label: str) -> None:
    """Check what urdfdom would otherwise report on stderr before failing: the kinematic tree.

    Raises:
        ModelError: A link or joint without a name or named twice, an unknown joint type, a
            joint whose parent or child is not a link, a revolute or prismatic joint without a
            ``<limit effort velocity>``, a link with two parent joints, not exactly one root,
            or a cycle.
    """
    links = [link.get("name") or "" for link in root.findall("link")]
    joints = [joint.get("name") or "" for joint in root.findall("joint")]
    for kind, names in (("link", links), ("joint", joints)):
        seen: set[str] = set()
        for name in names:
            if not name or name in seen:
                problem = "without a name" if not name else f"named {name!r} twice"
                raise ModelError(f"{label}: a {kind} {problem}; accepted: unique names")
            seen.add(name)
    parents: dict[str, str] = {}
    defined = set(links)
    for joint in root.findall("joint"):
        where = f"{label}: joint {joint.get('name')!r}"
        if joint.get("type") not in _JOINT_TYPES:
            accepted = ", ".join(_JOINT_TYPES)
            raise ModelError(f"{where} has type {joint.get('type')!r}; accepted: {accepted}")
        ends = [joint.find(end) for end in ("parent", "child")]
        parent, child = (None if e is None else e.get("link") for e in ends)
        if parent not in defined or child not in defined:
            raise ModelError(f"{where} joins {parent!r} to {child!r}; accepted: links it defines")
        if child in parents:
            raise ModelError(f"{where}: link {child!r} has two parent joints; accepted: one")
        parents[str(child)] = str(parent)
        limit = joint.find("limit")
        if joint.get("type") in ("revolute", "prismatic") and (
            limit is None or limit.get("effort") is None or limit.get("velocity") is None
        ):
            raise ModelError(f"{where} needs <limit effort=... velocity=...>; accepted: with both")
    roots = [name for name in links if name not in parents]
    if len(roots) != 1:
        raise ModelError(f"{label}: {len(roots)} root links {roots[:5]}; accepted: exactly one")
    rooted = {roots[0]}
    for name in links:
        path: set[str] = set()
        while name not in rooted:  # walk up to a link known to hang from the root
            if name in path:
                raise ModelError(f"{label}: the joints around link {name!r} form a cycle")
            path.add(name)
            name = parents[name]
        rooted |= path


def number(
    element: ET.Element, attribute: str, where: str, *, minimum: float | None = None
) -> float:
    """Return an attribute as a finite decimal number (>= ``minimum`` if given).

    Raises:
        ModelError: Missing, malformed, non-finite or below ``minimum``.
    """
    text = element.get(attribute)
    bound = "" if minimum is None else f" >= {minimum:g}"
    value = _decimal(text)
    if value is None or (minimum is not None and not value >= minimum):
        raise ModelError(
            f"{where} <{element.tag} {attribute}={text!r}>: accepted: a finite decimal "
            f"number{bound}"
        )
    return value


def _decimal(text: str | None) -> float | None:
    if text is None or not _DECIMAL.fullmatch(text):
        return None
    value = float(text)
    return value if math.isfinite(value) else None


def _vector(element: ET.Element, attribute: str, where: str, size: int = 3) -> np.ndarray | None:
    text = element.get(attribute)
    if text is None:
        return None
    parts = text.split()
    values = [_decimal(p) for p in parts]
    if len(parts) != size or any(v is None for v in values):
        raise ModelError(
            f"{where} <{element.tag} {attribute}={text!r}>: accepted: {size} finite decimal numbers"
        )
    return np.array(values, dtype=float)


def _origin(origin: ET.Element, where: str) -> None:
    _vector(origin, "xyz", where)
    _vector(origin, "rpy", where)


def _check_inertial(inertial: ET.Element, where: str) -> None:
    mass = inertial.find("mass")
    if mass is None:
        raise ModelError(f"{where} <inertial> has no <mass>; accepted: <mass value=...>")
    number(mass, "value", where, minimum=0.0)
    inertia = inertial.find("inertia")
    if inertia is None:
        raise ModelError(f"{where} <inertial> has no <inertia>; accepted: <inertia ixx=...>")
    xx, xy, xz, yy, yz, zz = (number(inertia, name, where) for name in _INERTIA)
    matrix = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    eig = np.linalg.eigvalsh(matrix)
    scale = max(1.0, float(np.max(np.abs(eig))))
    if eig[0] < -_TOLERANCE * scale or eig[2] > eig[0] + eig[1] + _TOLERANCE * scale:
        raise ModelError(
            f"{where} has a non-physical inertia, principal moments {np.round(eig, 9).tolist()}; "
            "accepted: each >= 0 and <= the sum of the others"
        )


def _check_geometry(geometry: ET.Element, where: str) -> None:
    for shape in geometry:
        if shape.tag == "box":
            size = _vector(shape, "size", where)
            if size is not None and np.any(size < 0):
                raise ModelError(f"{where} <box size={shape.get('size')!r}>: accepted: sizes >= 0")
        elif shape.tag in ("cylinder", "capsule", "sphere"):
            for attribute in ("radius", "length"):
                if shape.get(attribute) is not None:
                    number(shape, attribute, where, minimum=0.0)
        elif shape.tag == "mesh":
            _vector(shape, "scale", where)


def _check_material(material: ET.Element, where: str) -> None:
    color = material.find("color")
    if color is not None:
        _vector(color, "rgba", where, size=4)


def _check_joint(joint: ET.Element, where: str) -> None:
    origin = joint.find("origin")
    if origin is not None:
        _origin(origin, where)
    axis = joint.find("axis")
    if axis is not None:
        xyz = _vector(axis, "xyz", where)
        if xyz is not None and not np.linalg.norm(xyz) > _TOLERANCE:
            raise ModelError(
                f"{where} <axis xyz={axis.get('xyz')!r}>: accepted: a non-zero direction"
            )
    limit = joint.find("limit")
    if limit is not None:
        bounds = [
            number(limit, side, where) if limit.get(side) is not None else None
            for side in ("lower", "upper")
        ]
        for attribute in ("effort", "velocity"):
            if limit.get(attribute) is not None:
                number(limit, attribute, where, minimum=0.0)
        lower, upper = bounds
        if lower is not None and upper is not None and lower > upper:
            raise ModelError(
                f"{where} <limit lower={limit.get('lower')!r} upper={limit.get('upper')!r}>: "
                "accepted: lower <= upper"
            )
    _optional_numbers(joint.find("dynamics"), ("damping", "friction"), where, minimum=0.0)
    _optional_numbers(joint.find("mimic"), ("multiplier", "offset"), where)
    _optional_numbers(
        joint.find("safety_controller"),
        ("soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"),
        where,
    )
    _optional_numbers(joint.find("calibration"), ("rising", "falling"), where)


def _optional_numbers(
    element: ET.Element | None,
    attributes: tuple[str, ...],
    where: str,
    *,
    minimum: float | None = None,
) -> None:
    if element is None:
        return
    for attribute in attributes:
        if element.get(attribute) is not None:
            number(element, attribute, where, minimum=minimum)
