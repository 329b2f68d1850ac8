"""Paper coordinates: base displacements and absolute link angles of a planar chain.

For a planar chain (all revolute axes parallel to one profile normal ``n``, prismatic joints
only in the base, along the profile plane) the paper's coordinates are a linear map of the
joint coordinates, ``p = T q`` and ``p' = T q'``:

- a prismatic joint along the horizontal ``h`` or the vertical ``u`` of the profile view gives
  the paper's ``x`` or ``y``, signed so that the base sits at ``(-x, -y)`` (eqs (1), (14));
- a revolute joint gives the absolute angle of its child link, the sum of the joint angles
  from the root, counterclockwise in the profile view (eqs (1), (14)), measured from the link's
  direction at ``q = 0`` (for the builtin models: hanging straight down).

The profile view looks along ``-n``; for axes along world ``y`` it is seen from ``-y`` (x to the
right, z up), as in the paper's Fig. 1a.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from exochain.errors import CoordinatesError

_TOL = 1e-9


@dataclass(frozen=True)
class PaperCoordinates:
    """The linear map between joint and paper coordinates of a planar chain.

    Attributes:
        names: Paper coordinate names, in velocity order.
        T: (n, n) ``p = T q``, lower triangular with +-1 diagonal.
        T_inv: (n, n) its exact inverse (integer entries).
        normal: (3,) the profile normal ``n`` (counterclockwise rotations are about it).
        horizontal: (3,) the profile view's horizontal axis ``h`` (world).
        vertical: (3,) the profile view's upward axis ``u`` (world).
        is_angle: Per coordinate, whether it is an angle (revolute) or a base translation.
    """

    names: tuple[str, ...]
    T: np.ndarray
    T_inv: np.ndarray
    normal: np.ndarray
    horizontal: np.ndarray
    vertical: np.ndarray
    is_angle: tuple[bool, ...]


def paper_coordinates(
    model: pin.Model, declared_names: dict[str, str] | None = None
) -> PaperCoordinates:
    """Build the paper-coordinate map of a planar chain.

    Args:
        model: A Pinocchio model whose joints all have one DOF: revolute, prismatic or
            continuous (whose angle, ``atan2(sin, cos)`` of its configuration, is its paper
            coordinate's joint part).
        declared_names: Coordinate names by joint name (from the model file), others default to
            ``x``/``y`` for base translations and ``phi_<joint>`` for angles.

    Raises:
        CoordinatesError: The chain is not planar in that sense; the message names the joint.
    """
    declared = declared_names or {}
    data = model.createData()
    q0 = pin.neutral(model)
    pin.computeJointJacobians(model, data, q0)
    # World frame: the angular part of a column is the axis of a revolute joint. eigenpy hands
    # a 6x1 matrix back as a vector, hence the reshape.
    jacobian = np.asarray(data.J).reshape(6, model.nv)

    joints = [(i, model.names[i]) for i in range(1, model.njoints)]
    for i, name in joints:
        if model.nvs[i] != 1:
            raise CoordinatesError(
                f"joint {name!r} has {model.nvs[i]} DOF; accepted: one-DOF revolute, prismatic "
                "or continuous joints"
            )
    revolute = {
        i: jacobian[3:, model.idx_vs[i]]
        for i, _ in joints
        if np.linalg.norm(jacobian[3:, model.idx_vs[i]]) > 0.5
    }
    normal = _profile_normal(model, revolute)
    horizontal, vertical = _profile_axes(normal)

    n = model.nv
    T = np.zeros((n, n))
    names: list[str] = []
    for i, name in joints:
        col = model.idx_vs[i]
        if i in revolute:
            axis = revolute[i]
            sign = float(np.dot(axis, normal))
            if abs(abs(sign) - 1.0) > 1e-7:
                raise CoordinatesError(
                    f"joint {name!r} turns about {np.round(axis, 6).tolist()}, not parallel to the "
                    f"profile normal {np.round(normal, 6).tolist()}: the chain is not planar"
                )
            # The absolute angle of the child link sums the angles of every revolute ancestor.
            ancestor = _revolute_ancestor(model, i, revolute)
            if ancestor:
                T[col] = T[model.idx_vs[ancestor]]
            T[col, col] = np.sign(sign)
            names.append(declared.get(name, f"phi_{name}"))
        else:
            default = _base_name(model, i, jacobian, revolute, h=horizontal, u=vertical)
            names.append(declared.get(name, default))
            T[col, col] = _base_sign(jacobian[:3, col], horizontal, vertical)
    if len(set(names)) != len(names):
        raise CoordinatesError(f"paper coordinate names are not unique: {names}")
    T_inv = np.linalg.inv(T)
    return PaperCoordinates(
        names=tuple(names),
        T=_frozen(T),
        T_inv=_frozen(np.round(T_inv)),
        normal=_frozen(normal),
        horizontal=_frozen(horizontal),
        vertical=_frozen(vertical),
        is_angle=tuple(model.idx_vs[i] in {model.idx_vs[j] for j in revolute} for i, _ in joints),
    )


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.array(array, dtype=float)
    array.setflags(write=False)
    return array


def _revolute_ancestor(model: pin.Model, joint: int, revolute: dict[int, np.ndarray]) -> int:
    """Return the nearest revolute joint above ``joint``, or 0 (the universe) if none."""
    ancestor = model.parents[joint]
    while ancestor > 0 and ancestor not in revolute:
        ancestor = model.parents[ancestor]
    return ancestor


def _profile_normal(model: pin.Model, revolute: dict[int, np.ndarray]) -> np.ndarray:
    if not revolute:
        return np.array([0.0, -1.0, 0.0])
    first = next(iter(revolute.values()))
    if abs(abs(first[1]) - 1.0) < 1e-7:
        return np.array([0.0, -1.0, 0.0])
    return first / np.linalg.norm(first)


def _profile_axes(normal: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    up = np.array([0.0, 0.0, 1.0])
    horizontal = np.cross(up, normal)
    if np.linalg.norm(horizontal) < _TOL:  # the chain moves in the horizontal plane
        horizontal = np.array([1.0, 0.0, 0.0])
    horizontal /= np.linalg.norm(horizontal)
    return horizontal, np.cross(normal, horizontal)


def _base_name(
    model: pin.Model,
    joint: int,
    jacobian: np.ndarray,
    revolute: dict[int, np.ndarray],
    *,
    h: np.ndarray,
    u: np.ndarray,
) -> str:
    name = model.names[joint]
    ancestor = model.parents[joint]
    while ancestor > 0:
        if ancestor in revolute:
            raise CoordinatesError(
                f"prismatic joint {name!r} lies below revolute joint {model.names[ancestor]!r}; "
                "accepted: prismatic joints only in the base, above every revolute joint"
            )
        ancestor = model.parents[ancestor]
    axis = jacobian[:3, model.idx_vs[joint]]
    if abs(abs(np.dot(axis, h)) - 1.0) < 1e-7:
        return "x"
    if abs(abs(np.dot(axis, u)) - 1.0) < 1e-7:
        return "y"
    raise CoordinatesError(
        f"prismatic joint {name!r} slides along {np.round(axis, 6).tolist()}; accepted: the "
        f"profile view's horizontal {np.round(h, 6).tolist()} or vertical {np.round(u, 6).tolist()}"
    )


def _base_sign(axis: np.ndarray, h: np.ndarray, u: np.ndarray) -> float:
    # The paper's base sits at (-x, -y): a joint value s along axis a moves it by s a.
    along = np.dot(axis, h) if abs(np.dot(axis, h)) > 0.5 else np.dot(axis, u)
    return -float(np.sign(along))
