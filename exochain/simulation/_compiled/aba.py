"""Featherstone's articulated-body algorithm traced on symbols, the model's numbers folded in.

`trace_aba` runs the algorithm of ``pin.aba`` (local convention) once on `Sym` values: joint
placements, axes, masses, levers, inertias, armatures and gravity are the model's numbers, the
joint positions, velocities and torques are symbols. The result is the accelerations as nodes
of a `Graph`, the structural zeros of the chain folded away (a planar chain's out-of-plane
terms), ready for the C back end.

1. forward: joint transforms ``liMi``, velocities ``v_i``, bias accelerations
   ``c_i = v_i x S_i qd_i`` and bias forces ``p_i = v_i x* I_i v_i``;
2. backward: ``U = Ia S``, ``D = S^T U + armature``, ``u = tau - S^T p``; the articulated
   inertia ``Ia - U U^T / D`` and bias ``p + Ia' c + U u / D`` carried to the parent;
3. forward: ``a_i = X a_parent + c_i`` (``a_0 = -g``), ``qdd = (u - U^T a_i) / D``.

Revolute and prismatic joints about any fixed axis (``RX`` ... ``PZ``, ``RevoluteUnaligned``,
``PrismaticUnaligned``) in any tree are supported; `joint_axes` returns None for any other
(continuous, free, spherical, composite, mimic joints).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from exochain.simulation._compiled.tracer import Graph, Operand, Sym, cos, sin, total

Vec = list[Sym]
Mat = list[list[Sym]]

_ALIGNED = {"X": 0, "Y": 1, "Z": 2}


def joint_axes(model: pin.Model) -> list[tuple[bool, np.ndarray]] | None:
    """Return (revolute, unit axis) per joint of ``model``, or None if one is not supported."""
    found = []
    for i in range(1, model.njoints):
        joint = model.joints[i]
        if model.nqs[i] != 1 or model.nvs[i] != 1 or model.idx_qs[i] != model.idx_vs[i]:
            return None
        name = joint.shortname().removeprefix("JointModel")
        if name in ("RevoluteUnaligned", "PrismaticUnaligned"):
            axis = np.array(joint.extract().axis, dtype=float)
            found.append((name.startswith("Revolute"), axis / np.linalg.norm(axis)))
        elif len(name) == 2 and name[0] in "RP" and name[1] in _ALIGNED:
            axis = np.zeros(3)
            axis[_ALIGNED[name[1]]] = 1.0
            found.append((name[0] == "R", axis))
        else:
            return None
    return found


def _matvec(m: Sequence[Sequence[Operand]], x: Sequence[Operand], g: Graph) -> Vec:
    return [total((m[i][j] * x[j] for j in range(len(x))), g) for i in range(len(m))]


def _tmatvec(m: Sequence[Sequence[Operand]], x: Sequence[Operand], g: Graph) -> Vec:
    return [total((m[j][i] * x[j] for j in range(len(x))), g) for i in range(len(m[0]))]


def _cross(a: Sequence[Sym], b: Sequence[Sym]) -> Vec:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _dot(a: Sequence[Operand], b: Sequence[Operand], g: Graph) -> Sym:
    return total((x * y for x, y in zip(a, b, strict=True)), g)


def _const_matrix(values: np.ndarray, g: Graph) -> Mat:
    return [[g.const(x) for x in row] for row in np.asarray(values, dtype=float)]


class _Placement:
    """A joint's ``liMi`` (rotation R, translation p): child frame in the parent's."""

    def __init__(self, R: Mat, p: Vec, g: Graph) -> None:
        self.R, self.p, self.g = R, p, g

    def act_inv_motion(self, m: Vec) -> Vec:
        """A motion in the parent's frame, (linear, angular), in the child's."""
        g = self.g
        w = m[3:]
        lin = [x - y for x, y in zip(m[:3], _cross(self.p, w), strict=True)]
        return _tmatvec(self.R, lin, g) + _tmatvec(self.R, w, g)

    def act_force(self, f: Vec) -> Vec:
        """A force in the child's frame, (linear, angular), in the parent's."""
        g = self.g
        lin = _matvec(self.R, f[:3], g)
        ang = _matvec(self.R, f[3:], g)
        return lin + [x + y for x, y in zip(ang, _cross(self.p, lin), strict=True)]

    def act_inertia(self, Ia: Mat) -> Mat:
        """``X^T Ia X`` with ``X`` this placement's motion map parent -> child (symmetric)."""
        g = self.g
        # Columns of X: the child images of the parent's unit motions.
        unit = [[g.const(1.0 if k == j else 0.0) for k in range(6)] for j in range(6)]
        X_cols = [self.act_inv_motion(e) for e in unit]
        Ia_X = [_matvec(Ia, col, g) for col in X_cols]  # column j of Ia X
        out: Mat = [[g.const(0.0)] * 6 for _ in range(6)]
        for i in range(6):
            for j in range(i, 6):
                out[i][j] = out[j][i] = _dot(X_cols[i], Ia_X[j], g)
        return out


def _joint_placement(
    model: pin.Model, i: int, revolute: bool, axis: np.ndarray, qi: Sym, g: Graph
) -> _Placement:
    placement = model.jointPlacements[i]
    R0 = _const_matrix(placement.rotation, g)
    p0 = [g.const(x) for x in placement.translation]
    if revolute:
        c, s = cos(qi), sin(qi)
        aligned = np.flatnonzero(np.abs(axis) == 1.0)
        ux = [[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]]
        RJ: Mat = []
        for r in range(3):
            row = []
            for k in range(3):
                if aligned.size and r == k == aligned[0]:
                    row.append(g.const(1.0))
                    continue
                entry = s * ux[r][k] + (c if r == k else 0.0)
                if not aligned.size:
                    entry = entry + (1.0 - c) * float(axis[r] * axis[k])
                row.append(entry)
            RJ.append(row)
        R = [_matvec(R0, [RJ[0][k], RJ[1][k], RJ[2][k]], g) for k in range(3)]
        R = [[R[k][r] for k in range(3)] for r in range(3)]  # R0 @ RJ, by columns
        return _Placement(R, p0, g)
    p = [x + y for x, y in zip(p0, _matvec(R0, [qi * float(a) for a in axis], g), strict=True)]
    return _Placement(R0, p, g)


def _motion_cross(a: Vec, b: Vec) -> Vec:
    """``a x b`` of motions (linear, angular)."""
    lin = [x + y for x, y in zip(_cross(a[3:], b[:3]), _cross(a[:3], b[3:]), strict=True)]
    return lin + _cross(a[3:], b[3:])


def _force_cross(m: Vec, f: Vec) -> Vec:
    """``m x* f``: a motion acting on a force (linear, angular)."""
    ang = [x + y for x, y in zip(_cross(m[3:], f[3:]), _cross(m[:3], f[:3]), strict=True)]
    return _cross(m[3:], f[:3]) + ang


def trace_aba(model: pin.Model, q: Vec, v: Vec, tau: Vec, g: Graph) -> Vec:
    """Return the accelerations of ``pin.aba(model, data, q, v, tau)`` as symbols.

    Args:
        model: A model whose joints `joint_axes` supports.
        q: The joint positions (nv symbols).
        v: The joint velocities (nv symbols).
        tau: The joint torques (nv symbols).
        g: Their graph.
    """
    axes = joint_axes(model)
    assert axes is not None, "the model has a joint the tracer does not support"
    n = model.njoints
    X: list[_Placement] = [None] * n  # type: ignore[list-item]
    S: list[Vec] = [[]] * n
    vel: list[Vec] = [[g.const(0.0)] * 6 for _ in range(n)]
    bias: list[Vec] = [[]] * n
    Y: list[Mat] = [[]] * n
    f: list[Vec] = [[]] * n
    for i in range(1, n):  # 1. forward: kinematics, bias terms
        revolute, axis = axes[i - 1]
        k = model.idx_vs[i]
        X[i] = _joint_placement(model, i, revolute, axis, q[k], g)
        unit = [g.const(x) for x in axis]
        zero = [g.const(0.0)] * 3
        S[i] = zero + unit if revolute else unit + zero
        vJ = [s * v[k] for s in S[i]]
        parent = model.parents[i]
        vel[i] = vJ
        if parent > 0:
            vel[i] = [a + b for a, b in zip(X[i].act_inv_motion(vel[parent]), vJ, strict=True)]
        bias[i] = _motion_cross(vel[i], vJ)
        Y[i] = _const_matrix(model.inertias[i].matrix(), g)
        f[i] = _force_cross(vel[i], _matvec(Y[i], vel[i], g))
    U: list[Vec] = [[]] * n
    Dinv: list[Sym] = [g.const(0.0)] * n
    u: list[Sym] = [g.const(0.0)] * n
    armature = np.asarray(model.armature, dtype=float)
    for i in range(n - 1, 0, -1):  # 2. backward: articulated inertias and biases
        k = model.idx_vs[i]
        U[i] = _matvec(Y[i], S[i], g)
        Dinv[i] = 1.0 / (_dot(S[i], U[i], g) + float(armature[k]))
        u[i] = tau[k] - _dot(S[i], f[i], g)
        parent = model.parents[i]
        if parent > 0:
            UD = [x * Dinv[i] for x in U[i]]
            Ia = [[Y[i][r][c] - UD[r] * U[i][c] for c in range(6)] for r in range(6)]
            for r in range(6):  # symmetric: one of each pair
                for c in range(r):
                    Ia[r][c] = Ia[c][r]
            pa = [
                fi + ia + w * u[i]
                for fi, ia, w in zip(f[i], _matvec(Ia, bias[i], g), UD, strict=True)
            ]
            carried = X[i].act_inertia(Ia)
            Y[parent] = [
                [a + b for a, b in zip(ra, rb, strict=True)]
                for ra, rb in zip(Y[parent], carried, strict=True)
            ]
            f[parent] = [a + b for a, b in zip(f[parent], X[i].act_force(pa), strict=True)]
    gravity = model.gravity
    acc: list[Vec] = [[g.const(-x) for x in [*gravity.linear, *gravity.angular]]] + [[]] * (n - 1)
    out: Vec = [g.const(0.0)] * model.nv
    for i in range(1, n):  # 3. forward: accelerations
        k = model.idx_vs[i]
        a_i = [
            x + c for x, c in zip(X[i].act_inv_motion(acc[model.parents[i]]), bias[i], strict=True)
        ]
        out[k] = (u[i] - _dot(U[i], a_i, g)) * Dinv[i]
        acc[i] = [x + s * out[k] for x, s in zip(a_i, S[i], strict=True)]
    return out


def trace_crba(model: pin.Model, q: Vec, g: Graph) -> Mat:
    """Return the joint-space inertia of ``pin.crba(model, data, q)`` as symbols (full, n x n).

    The composite-rigid-body algorithm in the local convention: the composite inertia of each
    subtree carried to its parent (``X^T Ic X``), a joint's column from its subtree's force
    ``Ic S`` carried up through its ancestors; the armature on the diagonal.
    """
    axes = joint_axes(model)
    assert axes is not None, "the model has a joint the tracer does not support"
    n = model.njoints
    X: list[_Placement] = [None] * n  # type: ignore[list-item]
    S: list[Vec] = [[]] * n
    Ic: list[Mat] = [[]] * n
    for i in range(1, n):
        revolute, axis = axes[i - 1]
        X[i] = _joint_placement(model, i, revolute, axis, q[model.idx_vs[i]], g)
        unit, zero = [g.const(x) for x in axis], [g.const(0.0)] * 3
        S[i] = zero + unit if revolute else unit + zero
        Ic[i] = _const_matrix(model.inertias[i].matrix(), g)
    M: Mat = [[g.const(0.0)] * model.nv for _ in range(model.nv)]
    armature = np.asarray(model.armature, dtype=float)
    for i in range(n - 1, 0, -1):
        k = model.idx_vs[i]
        F = _matvec(Ic[i], S[i], g)
        M[k][k] = _dot(S[i], F, g) + float(armature[k])
        j = i
        while model.parents[j] > 0:
            F = X[j].act_force(F)
            j = model.parents[j]
            M[k][model.idx_vs[j]] = M[model.idx_vs[j]][k] = _dot(S[j], F, g)
        parent = model.parents[i]
        if parent > 0:
            carried = X[i].act_inertia(Ic[i])
            Ic[parent] = [
                [a + b for a, b in zip(ra, rb, strict=True)]
                for ra, rb in zip(Ic[parent], carried, strict=True)
            ]
    return M


def solve_spd(A: Mat, b: Vec, g: Graph) -> Vec:
    """Return ``A^-1 b`` for a symmetric positive definite ``A``: elimination, no pivoting."""
    n = len(b)
    A = [list(row) for row in A]
    b = list(b)
    for k in range(n):
        for i in range(k + 1, n):
            if A[i][k].is_zero():
                continue
            f = A[i][k] / A[k][k]
            for j in range(k + 1, n):
                A[i][j] = A[i][j] - f * A[k][j]
            b[i] = b[i] - f * b[k]
    x: Vec = [g.const(0.0)] * n
    for i in range(n - 1, -1, -1):
        x[i] = (b[i] - total((A[i][j] * x[j] for j in range(i + 1, n)), g)) / A[i][i]
    return x
