"""Closed-form equations of motion of a planar chain, identified from Pinocchio.

Every entry of ``A``, ``B`` and ``G`` of a planar chain of revolute legs on a translating base is
a combination of ``1``, ``cos`` and ``sin`` of the angles and of their pairwise differences (in
absolute angles) or sums (in joint angles). The coefficients are found by least squares on
random configurations and the fit is verified on fresh ones: the residual is reported, so an
identification that is not exact says so instead of printing a wrong equation.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from exochain.chain import Chain, check_coords
from exochain.dynamics.matrix_form import matrix_form
from exochain.errors import ExochainError

# Relative size under which an identified coefficient is round-off, not a term.
_ZERO = 1e-9
# Identification is exact when the verification residual is below this (relative).
EXACT_RESIDUAL = 1e-9


@dataclass(frozen=True)
class Basis:
    """One basis function: ``kind`` of a signed sum of angles (``kind`` is 1, cos or sin)."""

    kind: str
    angles: tuple[tuple[int, int], ...] = ()  # (coordinate index, +1 or -1)

    def __call__(self, q: np.ndarray) -> np.ndarray:
        """Evaluate on configurations of shape (N, n)."""
        if self.kind == "1":
            return np.ones(q.shape[0])
        argument = sum(sign * q[:, i] for i, sign in self.angles)
        return np.cos(argument) if self.kind == "cos" else np.sin(argument)

    def render(self, names: tuple[str, ...], *, latex: bool) -> str:
        """Return the function as text, e.g. ``cos(phi1 - phi2)``."""
        if self.kind == "1":
            return ""
        parts = []
        for k, (i, sign) in enumerate(self.angles):
            name = _latex_name(names[i]) if latex else names[i]
            parts.append(
                ("" if sign > 0 else "-") + name
                if k == 0
                else (" + " if sign > 0 else " - ") + name
            )
        argument = "".join(parts)
        if latex:
            return (
                rf"\{self.kind}({argument})" if len(self.angles) > 1 else rf"\{self.kind}{argument}"
            )
        return f"{self.kind}({argument})"


@dataclass(frozen=True)
class ClosedForm:
    """Identified equations ``A q'' + B q'^2 + G = F`` (plus cross terms where they exist).

    Attributes:
        coords: ``"paper"`` or ``"joint"``.
        names: Coordinate names.
        basis: The basis functions the coefficients refer to.
        A: (n, n, K) coefficients of each entry of A on the basis.
        B: (n, n, K) the same for B.
        G: (n, K) the same for G.
        pairs: The coordinate index pairs (i, j), i < j, of the velocity products.
        cross: (n, P, K) coefficients of ``q_i' q_j'`` for each pair (zero where B form holds).
        stiffness: (n, n) the model's springs as ``-stiffness @ q`` on the right-hand side.
        damping: (n, n) the model's dampers as ``-damping @ q'`` on the right-hand side.
        exact_b_form: Whether the chain has no velocity-product terms in these coordinates.
        residual: Largest relative error of the identified A, B, G on fresh configurations.
    """

    coords: str
    names: tuple[str, ...]
    basis: tuple[Basis, ...]
    A: np.ndarray
    B: np.ndarray
    G: np.ndarray
    pairs: tuple[tuple[int, int], ...]
    cross: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    exact_b_form: bool
    residual: float

    @property
    def exact(self) -> bool:
        """Whether the identification reproduces Pinocchio to ``EXACT_RESIDUAL``."""
        return self.residual < EXACT_RESIDUAL


def _basis(coords: str, angles: list[int]) -> tuple[Basis, ...]:
    functions = [Basis("1")]
    for i in angles:
        functions += [Basis("cos", ((i, 1),)), Basis("sin", ((i, 1),))]
    signs = (-1,) if coords == "paper" else (-1, 1)
    for (i, j), sign in itertools.product(itertools.combinations(angles, 2), signs):
        functions += [Basis("cos", ((i, 1), (j, sign))), Basis("sin", ((i, 1), (j, sign)))]
    return tuple(functions)


def _samples(
    chain: Chain, coords: str, count: int, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray]:
    q = rng.uniform(-np.pi, np.pi, size=(count, chain.nv))
    upper = np.triu_indices(chain.nv, k=1)
    rows = []
    for sample in q:
        form = matrix_form(chain, sample, coords=coords)
        cross = form.cross[:, upper[0], upper[1]]
        rows.append(np.concatenate([form.A.ravel(), form.B.ravel(), form.G, cross.ravel()]))
    return q, np.array(rows)


def closed_form(chain: Chain, *, coords: str = "paper", seed: int = 0) -> ClosedForm:
    """Identify the closed-form equations of motion of a planar chain.

    Args:
        chain: A planar chain (it must have paper coordinates, also for ``coords="joint"``).
        coords: ``"paper"`` (absolute angles) or ``"joint"``.
        seed: Seed of the random configurations used to fit and to verify.

    Returns:
        The `ClosedForm`, with the verification residual.
    """
    coords = check_coords(coords)
    paper = chain.paper  # raises CoordinatesError for a non-planar chain
    n = chain.nv
    angles = [i for i in range(n) if paper.is_angle[i]]
    basis = _basis(coords, angles)
    rng = np.random.default_rng(seed)
    fit_q, fit_y = _samples(chain, coords, 4 * len(basis), rng)
    phi = np.stack([f(fit_q) for f in basis], axis=1)
    scale = max(1.0, float(np.max(np.abs(fit_y))))
    coefficients, *_ = np.linalg.lstsq(phi, fit_y, rcond=None)
    # Refit each entry on its own non-zero terms, so round-off does not leak into the zeros.
    for column in range(fit_y.shape[1]):
        keep = np.abs(coefficients[:, column]) > _ZERO * scale
        coefficients[:, column] = 0.0
        if keep.any():
            coefficients[keep, column] = np.linalg.lstsq(
                phi[:, keep], fit_y[:, column], rcond=None
            )[0]
    check_q, check_y = _samples(chain, coords, 2 * len(basis), rng)
    predicted = np.stack([f(check_q) for f in basis], axis=1) @ coefficients
    residual = float(np.max(np.abs(predicted - check_y)) / scale)
    K = len(basis)
    A = coefficients[:, : n * n].T.reshape(n, n, K)
    B = coefficients[:, n * n : 2 * n * n].T.reshape(n, n, K)
    G = coefficients[:, 2 * n * n : 2 * n * n + n].T
    pairs = tuple(zip(*(index.tolist() for index in np.triu_indices(n, k=1)), strict=True))
    cross = coefficients[:, 2 * n * n + n :].T.reshape(n, len(pairs), K)
    stiffness, damping = _passive_matrices(chain, coords)
    return ClosedForm(
        coords=coords,
        names=chain.coordinate_names(coords),
        basis=basis,
        A=A,
        B=B,
        G=G,
        pairs=pairs,
        cross=cross,
        stiffness=stiffness,
        damping=damping,
        exact_b_form=not np.any(cross),
        residual=residual,
    )


def _passive_matrices(chain: Chain, coords: str) -> tuple[np.ndarray, np.ndarray]:
    passive = chain.passive
    K = np.diag(passive.stiffness)
    D_joint = np.diag(passive.joint_damping)
    T = chain.paper.T
    # The absolute dampers act on p' = T q': in joint space their matrix is T^T D T.
    D = D_joint + T.T @ np.diag(passive.absolute_damping) @ T
    # Straps: on s = p_exo - p_human = (T^T d) . q.
    names = chain.paper.names
    for pair in chain.exoskeleton.pairs:
        d = np.zeros(len(names))
        d[names.index(pair.exo)], d[names.index(pair.human)] = 1.0, -1.0
        s = T.T @ d
        K = K + pair.stiffness * np.outer(s, s)
        D = D + pair.damping * np.outer(s, s)
    if coords == "joint":
        return K, D
    T_inv = chain.paper.T_inv
    return T_inv.T @ K @ T_inv, T_inv.T @ D @ T_inv


def _latex_name(name: str) -> str:
    if name.startswith("phi"):
        rest = name[3:].lstrip("_")
        return r"\varphi" + (f"_{{{rest}}}" if rest else "")
    return name.replace("_", r"\_")


def _term(coefficient: float, function: str, variable: str, first: bool) -> str:
    sign = "-" if coefficient < 0 else "+"
    magnitude = f"{abs(coefficient):.6g}"
    if magnitude == "1" and (function or variable):
        magnitude = ""
    body = " ".join(part for part in (magnitude, function, variable) if part)
    return (("-" if sign == "-" else "") + body) if first else f" {sign} {body}"


def format_equations(form: ClosedForm, *, latex: bool = False) -> str:
    """Render the identified equations, one per coordinate, like the paper's eqs (6)-(23)."""
    n = len(form.names)
    names = form.names
    sym = [_latex_name(s) for s in names] if latex else list(names)
    acc = [rf"\ddot{{{s}}}" for s in sym] if latex else [f"{s}''" for s in sym]
    vel = [rf"\dot{{{s}}}" for s in sym] if latex else [f"{s}'" for s in sym]
    sq = [rf"\dot{{{s}}}^2" for s in sym] if latex else [f"{s}'^2" for s in sym]
    lines = []
    for i in range(n):
        terms: list[tuple[float, str, str]] = []
        for matrix, variables in ((form.A, acc), (form.B, sq)):
            for j in range(n):
                for k, f in enumerate(form.basis):
                    if matrix[i, j, k]:
                        terms.append((matrix[i, j, k], f.render(names, latex=latex), variables[j]))
        for pair, (a, b) in enumerate(form.pairs):
            for k, f in enumerate(form.basis):
                if form.cross[i, pair, k]:
                    terms.append(
                        (form.cross[i, pair, k], f.render(names, latex=latex), f"{vel[a]} {vel[b]}")
                    )
        for k, f in enumerate(form.basis):
            if form.G[i, k]:
                terms.append((form.G[i, k], f.render(names, latex=latex), ""))
        for j in range(n):
            if form.stiffness[i, j]:
                terms.append((form.stiffness[i, j], "", sym[j]))
        left = "".join(_term(c, f, v, first=t == 0) for t, (c, f, v) in enumerate(terms)) or "0"
        right = [rf"Q_{{{sym[i]}}}" if latex else f"Q_{names[i]}"]
        right += [
            _term(-form.damping[i, j], "", vel[j], first=False)
            for j in range(n)
            if form.damping[i, j]
        ]
        line = f"{left} = {''.join(right)}"
        lines.append(line + r" \\" if latex else line)
    if latex:
        return "\\begin{aligned}\n" + "\n".join(lines) + "\n\\end{aligned}"
    return "\n".join(lines)


def describe(form: ClosedForm) -> str:
    """Return the header lines that say what the equations are and how exact they are."""
    status = "exact" if form.exact else "NOT exact (a term outside the basis)"
    b_form = "holds" if form.exact_b_form else "does not hold: velocity products q_i' q_j' appear"
    return (
        f"coordinates ({form.coords}): {', '.join(form.names)}\n"
        f"identification residual on fresh samples: {form.residual:.2e} ({status})\n"
        f"the form A q'' + B q'^2 + G = F {b_form}\n"
        "Q: actuation (relay torques); springs and dampers of the model file are written out"
    )


def require_exact(form: ClosedForm) -> None:
    """Raise if the identification is not exact (used by the CLI to exit non-zero)."""
    if not form.exact:
        raise ExochainError(
            f"closed form not exact: residual {form.residual:.2e} >= {EXACT_RESIDUAL:.0e}; the "
            "chain has terms outside 1, cos, sin of angle sums and differences"
        )
