"""Independent sympy Lagrange derivation of the paper's three models (test reference only).

Paper coordinates: profile plane with horizontal X and vertical Z (up); gravity ``g`` points
down; all angles are absolute, counterclockwise from the downward vertical. Nothing here imports
exochain. The equations are derived from T and V with the Lagrange equations of the second kind,

    d/dt dT/dv - dT/dq + dV/dq = Q_nonconservative,

written as ``A(q) a + bias(q, v) = Q - dV_spring/dq``, where ``bias`` holds the velocity terms
and gravity (``dV_gravity/dq``) but not the springs.

Models:
    1 (eqs 1-8): q = (x, phi1, phi2), base m0 at (-x, 0), two one-link legs.
    2 (eqs 9-13): q = (x, phi1, phi2, phi3, phi4), two identical thigh/shank legs.
    3 (eqs 14-23): q = (x, y, phi, phi1, phi2), base m0 at (-x, -y) with inertia J about phi.

Segments are point masses at their distal end by default (com=1, gyr=0). Otherwise segment i
has its COM at fraction ``com_i`` of its length from the proximal joint and inertia
``m_i (gyr_i l_i)^2`` about the COM.

Corrected forms of the OCR-damaged eqs (9)-(13), point masses, as derived here
(M = m0 + 2 (m1 + m2), m12 = m1 + m2, s_ij = sin(phi_i - phi_j), c_ij = cos(phi_i - phi_j)):

    (9)  M x'' - m12 l1 cos(phi1) phi1'' - m2 l2 cos(phi2) phi2'' - m12 l1 cos(phi3) phi3''
         - m2 l2 cos(phi4) phi4'' + m12 l1 sin(phi1) phi1'^2 + m2 l2 sin(phi2) phi2'^2
         + m12 l1 sin(phi3) phi3'^2 + m2 l2 sin(phi4) phi4'^2 + c_x x = -k0 x'
    (10) m12 l1^2 phi1'' - m12 l1 cos(phi1) x'' + l1 l2 m2 c12 phi2''
         + l1 l2 m2 s12 phi2'^2 + m12 l1 g sin(phi1) = E1 sign(phi1') - k1 phi1'
    (11) m2 l2^2 phi2'' - m2 l2 cos(phi2) x'' + l1 l2 m2 c12 phi1''
         - l1 l2 m2 s12 phi1'^2 + m2 l2 g sin(phi2) = E2 sign(phi2') - k2 phi2'
    (12) = (10) and (13) = (11) with (phi1, phi2) -> (phi3, phi4) (torques/dampers of leg B).

Printed (9) and the first printed (11) are right (up to the "+ +" typo). Printed (10) lacks the
factor l1 in both the c12 phi2'' and the s12 phi2'^2 coefficients; the second printed "(11)" is
garbage. The phi1'^2 term in (11) has a MINUS sign (the phi2'^2 term in (10) a plus sign).

Erratum in eq (20) (y equation of model 3): the derived centripetal terms are
``- m1 l1 cos(phi1) phi1'^2 - m2 l2 cos(phi2) phi2'^2`` (the paper prints ``+``):

    (20) (m0+m1+m2) y'' - m1 l1 sin(phi1) phi1'' - m2 l2 sin(phi2) phi2''
         - m1 l1 cos(phi1) phi1'^2 - m2 l2 cos(phi2) phi2'^2 + c_y y - (m0+m1+m2) g = -k_y y'

Its gravity term requires the base/leg heights -y in V, which the printed eq (16) omits.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import numpy as np
import sympy as sp

_LEG_PARAMS = ("m1", "m2", "l1", "l2", "g", "com1", "com2", "gyr1", "gyr2")
_PARAMS = {
    1: ("m0", *_LEG_PARAMS, "c_x"),
    2: ("m0", *_LEG_PARAMS, "c_x"),
    3: ("m0", "J", *_LEG_PARAMS, "c_x", "c_y", "c_phi"),
}
_COORDS = {
    1: ("x", "phi1", "phi2"),
    2: ("x", "phi1", "phi2", "phi3", "phi4"),
    3: ("x", "y", "phi", "phi1", "phi2"),
}


def _down(angle: sp.Expr) -> sp.Matrix:
    """Return the unit vector (X, Z) at ``angle`` counterclockwise from the downward vertical."""
    return sp.Matrix([sp.sin(angle), -sp.cos(angle)])


def _bodies(model: int, q: tuple[sp.Symbol, ...], p: dict[str, sp.Symbol]) -> list[tuple]:
    """Return ``(name, mass, com_xz, inertia_about_com, absolute_angle)`` for every body."""

    def seg(name: str, i: int, joint: sp.Matrix, angle: sp.Expr) -> tuple:
        m, length = p[f"m{i}"], p[f"l{i}"]
        com = joint + p[f"com{i}"] * length * _down(angle)
        return (name, m, com, m * (p[f"gyr{i}"] * length) ** 2, angle)

    if model == 3:
        base = sp.Matrix([-q[0], -q[1]])
        bodies = [("base", p["m0"], base, p["J"], q[2])]
        return [*bodies, seg("leg1", 1, base, q[3]), seg("leg2", 2, base, q[4])]
    base = sp.Matrix([-q[0], 0])
    bodies = [("base", p["m0"], base, sp.S.Zero, sp.S.Zero)]
    if model == 1:
        return [*bodies, seg("leg1", 1, base, q[1]), seg("leg2", 2, base, q[2])]
    for leg, (thigh, shank) in (("A", q[1:3]), ("B", q[3:5])):
        knee = base + p["l1"] * _down(thigh)
        bodies += [seg(f"thigh{leg}", 1, base, thigh), seg(f"shank{leg}", 2, knee, shank)]
    return bodies


@functools.cache
def _derive(model: int) -> dict[str, Any]:
    """Parameter-free symbolic derivation of one model (cached), plus lambdified callables."""
    names = _COORDS[model]
    q = sp.symbols(names, real=True)
    v = sp.symbols([f"d{n}" for n in names], real=True)
    p = {n: sp.Symbol(n, real=True) for n in _PARAMS[model]}
    qm, vm = sp.Matrix(q), sp.Matrix(v)
    bodies = _bodies(model, q, p)
    T, V_grav = sp.S.Zero, sp.S.Zero
    for _, m, com, inertia, angle in bodies:
        com_vel = com.jacobian(qm) * vm
        omega = (sp.Matrix([angle]).jacobian(qm) * vm)[0]
        T += m * com_vel.dot(com_vel) / 2 + inertia * omega**2 / 2
        V_grav += m * p["g"] * com[1]
    springs = [("c_x", q[0])] + ([("c_y", q[1]), ("c_phi", q[2])] if model == 3 else [])
    V_spring = sum(p[c] * s**2 for c, s in springs) / 2
    T, V_grav = sp.trigsimp(sp.expand(T)), sp.expand(V_grav)
    momentum = sp.Matrix([T.diff(vi) for vi in v])
    grad = sp.Matrix([V_grav]).jacobian(qm).T
    A = momentum.jacobian(vm).applyfunc(sp.simplify)
    dT_dq = sp.Matrix([T]).jacobian(qm).T
    bias = (momentum.jacobian(qm) * vm - dT_dq + grad).applyfunc(sp.simplify)
    spring = -sp.Matrix([V_spring]).jacobian(qm).T
    points = sp.Matrix([[*b[2]] for b in bodies])
    exprs = {"A": A, "bias": bias, "gravity": grad, "spring": spring}
    exprs |= {"T": T, "V": V_grav + V_spring, "points": points}
    args = (q, v, tuple(p.values()))
    funcs = {k: sp.lambdify(args, e, modules="numpy", cse=True) for k, e in exprs.items()}
    return {
        "coords": names,
        "q": q,
        "v": v,
        "p": p,
        "bodies": tuple(b[0] for b in bodies),
        "sym": exprs,
        "funcs": funcs,
    }


@dataclass(frozen=True)
class LagrangeModel:
    """Numeric Lagrange model: ``mass_matrix(q) a + bias(q, v) = Q + spring_force(q)``.

    Attributes:
        coords: Names of the generalized coordinates, in order.
        params: Numeric parameter values (name -> float).
        symbols: Sympy symbols: ``"q"``/``"v"`` tuples and every parameter name.
        A_sym: Symbolic mass matrix (parameters left symbolic; substitute ``subs``).
        bias_sym: Symbolic Coriolis/centrifugal + gravity column.
        gravity_sym: Symbolic ``dV_gravity/dq`` column.
        spring_sym: Symbolic ``-dV_spring/dq`` column.
        T_sym: Symbolic kinetic energy.
        V_sym: Symbolic potential energy (gravity + base springs).
        body_names: Names of the bodies, in the row order of ``com_positions``.
    """

    coords: tuple[str, ...]
    params: dict[str, float]
    symbols: dict[str, Any]
    A_sym: sp.Matrix
    bias_sym: sp.Matrix
    gravity_sym: sp.Matrix
    spring_sym: sp.Matrix
    T_sym: sp.Expr
    V_sym: sp.Expr
    body_names: tuple[str, ...]
    _funcs: dict[str, Any]

    @property
    def subs(self) -> dict[sp.Symbol, float]:
        """Substitution dict mapping parameter symbols to the numeric values."""
        return {self.symbols[k]: val for k, val in self.params.items()}

    def _call(self, key: str, q: Any, v: Any = None) -> Any:
        n = len(self.coords)
        qa = np.asarray(q, dtype=float).reshape(n)
        va = np.zeros(n) if v is None else np.asarray(v, dtype=float).reshape(n)
        return self._funcs[key](qa, va, tuple(self.params.values()))

    def mass_matrix(self, q: Any) -> np.ndarray:
        """Return the (n, n) mass matrix A(q)."""
        return np.asarray(self._call("A", q), dtype=float)

    def bias(self, q: Any, v: Any) -> np.ndarray:
        """Return the (n,) Coriolis/centrifugal + gravity terms (no springs)."""
        return np.asarray(self._call("bias", q, v), dtype=float).reshape(-1)

    def gravity(self, q: Any) -> np.ndarray:
        """Return the (n,) gravity term dV_gravity/dq (as it appears on the left-hand side)."""
        return np.asarray(self._call("gravity", q), dtype=float).reshape(-1)

    def spring_force(self, q: Any) -> np.ndarray:
        """Return the (n,) generalized base-spring force -dV_spring/dq."""
        return np.asarray(self._call("spring", q), dtype=float).reshape(-1)

    def kinetic(self, q: Any, v: Any) -> float:
        """Return the kinetic energy T(q, v)."""
        return float(self._call("T", q, v))

    def potential(self, q: Any) -> float:
        """Return the potential energy V(q) (gravity + base springs)."""
        return float(self._call("V", q))

    def com_positions(self, q: Any) -> np.ndarray:
        """Return the (n_bodies, 2) COM positions (X, Z), rows ordered as ``body_names``."""
        return np.asarray(self._call("points", q), dtype=float)

    def acceleration(self, q: Any, v: Any, force: Any = None) -> np.ndarray:
        """Return a solving ``A a = force + spring_force(q) - bias(q, v)``.

        Args:
            q: Generalized coordinates.
            v: Generalized velocities.
            force: Nonconservative generalized force Q (controls, damping); zero if None.
        """
        rhs = self.spring_force(q) - self.bias(q, v)
        if force is not None:
            rhs = rhs + np.asarray(force, dtype=float)
        return np.linalg.solve(self.mass_matrix(q), rhs)


def _build(model: int, values: dict[str, float]) -> LagrangeModel:
    d = _derive(model)
    symbols = {"q": d["q"], "v": d["v"], **d["p"]}
    s = d["sym"]
    return LagrangeModel(
        coords=d["coords"],
        params={k: float(values[k]) for k in _PARAMS[model]},
        symbols=symbols,
        A_sym=s["A"],
        bias_sym=s["bias"],
        gravity_sym=s["gravity"],
        spring_sym=s["spring"],
        T_sym=s["T"],
        V_sym=s["V"],
        body_names=d["bodies"],
        _funcs=d["funcs"],
    )


def model1(
    *, m0, m1, m2, l1, l2, g=9.81, com1=1.0, com2=1.0, gyr1=0.0, gyr2=0.0, c_x=0.0
) -> LagrangeModel:
    """Model 1 (eqs 1-8): base sliding in x, two one-link legs; q = (x, phi1, phi2).

    Args:
        m0: Base mass.
        m1: Leg-1 mass.
        m2: Leg-2 mass.
        l1: Leg-1 length.
        l2: Leg-2 length.
        g: Gravitational acceleration.
        com1: Thigh/leg-1 COM as a fraction of its length from the proximal joint.
        com2: Shank/leg-2 COM as a fraction of its length from the proximal joint.
        gyr1: Segment-1 radius of gyration about its COM, as a fraction of its length.
        gyr2: Segment-2 radius of gyration about its COM, as a fraction of its length.
        c_x: Base spring stiffness.

    Returns:
        The numeric `LagrangeModel`.
    """
    return _build(1, locals())


def model2(
    *, m0, m1, m2, l1, l2, g=9.81, com1=1.0, com2=1.0, gyr1=0.0, gyr2=0.0, c_x=0.0
) -> LagrangeModel:
    """Model 2 (eqs 9-13): two thigh+shank legs, absolute angles; q = (x, phi1..phi4).

    Args:
        m0: Base (hip) mass.
        m1: Thigh mass (each leg).
        m2: Shank mass (each leg).
        l1: Thigh length (hip to knee).
        l2: Shank length (knee to foot).
        g: Gravitational acceleration.
        com1: Thigh/leg-1 COM as a fraction of its length from the proximal joint.
        com2: Shank/leg-2 COM as a fraction of its length from the proximal joint.
        gyr1: Segment-1 radius of gyration about its COM, as a fraction of its length.
        gyr2: Segment-2 radius of gyration about its COM, as a fraction of its length.
        c_x: Base spring stiffness.

    Returns:
        The numeric `LagrangeModel`.
    """
    return _build(2, locals())


def model3(
    *,
    m0,
    J,
    m1,
    m2,
    l1,
    l2,
    g=9.81,
    c_x=0.0,
    c_y=0.0,
    c_phi=0.0,
    com1=1.0,
    com2=1.0,
    gyr1=0.0,
    gyr2=0.0,
) -> LagrangeModel:
    """Model 3 (eqs 14-23): base free in x, y, phi, two one-link legs; q = (x, y, phi, phi1, phi2).

    Args:
        m0: Base mass.
        J: Base rotational inertia about its rotation centre (the legs' suspension point).
        m1: Leg-1 mass.
        m2: Leg-2 mass.
        l1: Leg-1 length.
        l2: Leg-2 length.
        g: Gravitational acceleration.
        c_x: Base spring stiffness in x.
        c_y: Base spring stiffness in y.
        c_phi: Base torsional spring stiffness in phi.
        com1: Thigh/leg-1 COM as a fraction of its length from the proximal joint.
        com2: Shank/leg-2 COM as a fraction of its length from the proximal joint.
        gyr1: Segment-1 radius of gyration about its COM, as a fraction of its length.
        gyr2: Segment-2 radius of gyration about its COM, as a fraction of its length.

    Returns:
        The numeric `LagrangeModel`.
    """
    return _build(3, locals())
