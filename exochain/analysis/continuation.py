"""Continuation of a periodic orbit over one parameter, and where its multipliers cross.

Natural-parameter continuation with a secant predictor and step control: from the orbits at
the last two parameters the next start is extrapolated linearly, `find_orbit` corrects it,
and a step that fails (no convergence, or an orbit whose phase difference jumps by more than
`PHASE_JUMP`: another branch) is halved, down to `MIN_STEP` of the grid's spacing, before the
branch is declared ended there. Every converged point is kept.

Between two neighbouring points where the number of non-trivial multipliers outside the unit
circle changes, the crossing is bracketed by bisection (`BISECTIONS` orbits) and placed by
linear interpolation of the critical modulus ``|mu| - 1`` over the final bracket. Its kind
comes from the critical multiplier at the crossing: ``+1`` a fold (for a symmetric orbit of two
identical legs, where the symmetric branch goes on, the symmetry-breaking pitchfork), ``-1`` a
period doubling, a complex pair a torus (Neimark-Sacker).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from exochain.analysis.floquet import Floquet, floquet
from exochain.analysis.flow import Flow
from exochain.analysis.orbits import PeriodicOrbit, find_orbit
from exochain.errors import OrbitError

PHASE_JUMP = 45.0  # deg: a larger change of phase difference between neighbours is a jump
MIN_STEP = 1.0 / 64  # smallest step, as a fraction of the grid's spacing
BISECTIONS = 8  # bisection steps that bracket a crossing
COMPLEX = 1e-6  # |Im mu| above which the critical multiplier is a complex pair
KINDS = ("fold", "period-doubling", "torus")


@dataclass(frozen=True, eq=False)
class BranchPoint:
    """One orbit of a branch.

    Attributes:
        param: The parameter's value.
        orbit: The periodic orbit.
        floquet: Its multipliers.
    """

    param: float
    orbit: PeriodicOrbit
    floquet: Floquet

    @property
    def outside(self) -> int:
        """Non-trivial multipliers outside the unit circle."""
        return int(np.sum(np.abs(self.floquet.nontrivial) > 1.0))

    def to_dict(self) -> dict[str, Any]:
        """Return the point's summary (the section leg's amplitude, rad or m)."""
        flow = self.orbit.flow
        leg = flow.chain.paper.names.index(self.orbit.pair[0])
        return {
            "param": self.param,
            "period_s": self.orbit.period_s,
            "amplitude": float(self.orbit.amplitudes[leg]),
            "phase_difference_deg": self.orbit.phase_difference_deg,
            "max_nontrivial_modulus": self.floquet.max_nontrivial_modulus,
            "stable": self.floquet.stable,
        }


@dataclass(frozen=True)
class Bifurcation:
    """A multiplier crossing the unit circle.

    Attributes:
        param: Where (interpolated), in the parameter's unit.
        kind: ``"fold"``, ``"period-doubling"`` or ``"torus"``.
        multiplier: The critical multiplier at the bracket's end nearest the crossing.
    """

    param: float
    kind: str
    multiplier: complex

    def to_dict(self) -> dict[str, Any]:
        """Return the crossing as JSON-ready plain types."""
        z = self.multiplier
        return {"param": self.param, "kind": self.kind, "multiplier": [z.real, z.imag]}


@dataclass(frozen=True, eq=False)
class Branch:
    """A continued branch.

    Attributes:
        name: The parameter's name.
        points: The converged orbits in the order they were found.
        bifurcations: The crossings between them.
        stopped: Why the branch ended before the last value (None: it reached it).
    """

    name: str
    points: tuple[BranchPoint, ...]
    bifurcations: tuple[Bifurcation, ...]
    stopped: str | None = field(default=None)

    def to_dict(self) -> dict[str, Any]:
        """Return ``branch`` and ``bifurcations`` lists, JSON-ready."""
        return {
            "name": self.name,
            "branch": [p.to_dict() for p in self.points],
            "bifurcations": [b.to_dict() for b in self.bifurcations],
            "stopped": self.stopped,
        }


def kind_of(multiplier: complex) -> str:
    """Return the kind of a crossing by its critical multiplier (see the module notes)."""
    if abs(multiplier.imag) > COMPLEX:
        return "torus"
    return "fold" if multiplier.real > 0 else "period-doubling"


class _Follower:
    """Solves orbits at parameters, starting from the nearest points found so far."""

    def __init__(
        self,
        flow_at: Callable[[float], Flow],
        pair: tuple[str, str],
        tol: float,
    ) -> None:
        self.flow_at = flow_at
        self.pair = pair
        self.tol = tol

    def solve(self, param: float, start: np.ndarray, phase: float | None) -> BranchPoint:
        orbit = find_orbit(self.flow_at(param), start, pair=self.pair, tol=self.tol)
        if phase is not None and _phase_jump(orbit.phase_difference_deg, phase) > PHASE_JUMP:
            raise OrbitError(
                f"at {param:g} the orbit jumped to phase difference "
                f"{orbit.phase_difference_deg:.0f} deg from {phase:.0f} deg (another branch)"
            )
        return BranchPoint(param, orbit, floquet(orbit))


def _phase_jump(a: float, b: float) -> float:
    return abs((a - b + 180.0) % 360.0 - 180.0)


def _predict(points: Sequence[BranchPoint], param: float) -> np.ndarray:
    last = points[-1]
    if len(points) < 2 or points[-2].param == last.param:
        return last.orbit.state
    prev = points[-2]
    slope = (last.orbit.state - prev.orbit.state) / (last.param - prev.param)
    return last.orbit.state + slope * (param - last.param)


def continue_orbit(
    flow_at: Callable[[float], Flow],
    start: PeriodicOrbit,
    values: Sequence[float],
    *,
    name: str = "param",
    tol: float = 1e-9,
    progress: Callable[[int, int], None] | None = None,
) -> Branch:
    """Follow ``start`` (the orbit at ``values[0]``) over ``values``; see the module notes.

    Args:
        flow_at: The chain's flow at a parameter value.
        start: The orbit at ``values[0]``.
        values: The parameter's values, monotone.
        name: The parameter's name (for the branch).
        tol: Newton's residual.
        progress: Called with (values done, values) after each grid value.
    """
    follower = _Follower(flow_at, start.pair, tol)
    points = [BranchPoint(float(values[0]), start, floquet(start))]
    stopped = None
    for index in range(1, len(values)):
        target = float(values[index])
        spacing = target - float(values[index - 1])
        param = points[-1].param
        step = spacing
        while param != target and stopped is None:
            trial = target if abs(target - param) <= abs(step) else param + step
            try:
                point = follower.solve(
                    trial, _predict(points, trial), points[-1].orbit.phase_difference_deg
                )
            except OrbitError as exc:
                step /= 2
                if abs(step) < MIN_STEP * abs(spacing):
                    stopped = f"no orbit beyond {param:g} (towards {trial:g}): {exc}"
                continue
            points.append(point)
            param = trial
            step = min(abs(step) * 2, abs(spacing)) * math.copysign(1.0, spacing)
        if stopped is not None:
            break
        if progress is not None:
            progress(index + 1, len(values))
    bifurcations = [
        _locate(follower, a, b) for a, b in itertools.pairwise(points) if a.outside != b.outside
    ]
    return Branch(name, tuple(points), tuple(bifurcations), stopped)


def _locate(follower: _Follower, a: BranchPoint, b: BranchPoint) -> Bifurcation:
    """Bracket the change of `BranchPoint.outside` between ``a`` and ``b``; interpolate."""
    for _ in range(BISECTIONS):
        middle = 0.5 * (a.param + b.param)
        near = a if abs(middle - a.param) <= abs(middle - b.param) else b
        try:
            point = follower.solve(middle, near.orbit.state, near.orbit.phase_difference_deg)
        except OrbitError:
            break
        if point.outside == a.outside:
            a = point
        else:
            b = point
    ma, mb = a.floquet.max_nontrivial_modulus - 1.0, b.floquet.max_nontrivial_modulus - 1.0
    weight = ma / (ma - mb) if ma != mb and ma * mb <= 0 else 0.5
    where = a.param + weight * (b.param - a.param)
    critical = (a if abs(ma) <= abs(mb) else b).floquet.critical()
    return Bifurcation(float(where), kind_of(critical), critical)
