"""The ``reference`` integrator: scipy's DOP853 with event location at every relay switch.

Between switches the right-hand side is smooth (each relay's sign is held fixed), so the
adaptive eighth-order method keeps its accuracy; a terminal event at each zero of a driven
coordinate's velocity restarts it with the new sign. The work of the non-conservative forces
is integrated beside the state, so ``H(t) - H(0) = W(t)`` can be checked to the tolerance;
so is the internal state of stateful forces (controllers: the augmented state) and, with
``force_work``, the work of each force on its own.

The integrated vector is ``y = (q, v, W, z, W_1 ... W_F)``: n, n, 1, m (`System.state_size`)
and F (`System.forces`, only with ``force_work``) entries.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.integrate import solve_ivp

from exochain.errors import ParameterError, SimulationDiverged
from exochain.simulation.guard import Guard
from exochain.simulation.integrators.base import Integrator, Run
from exochain.simulation.system import HardRelay, System

# Zero-length segments in a row after which the integrator gives up (relays that chatter).
_STUCK = 20


def _segment_signs(
    system: System, t: float, y: np.ndarray, at_zero: set[tuple[int, int]]
) -> list[np.ndarray]:
    """Return the hard relays' signs for the next smooth segment, starting at state ``y``.

    A driven coordinate at zero velocity (at an event, or exactly zero) needs a direction that
    is consistent once every relay pushes: with the pattern ``s`` applied, each resting
    coordinate must accelerate the way its ``s_i`` says. With coupled legs the free direction
    (the relays at rest contributing nothing) can be wrong, and the event at the start of the
    segment would then fire again at once.
    """
    n = system.chain.nv
    q, v = y[None, :n], y[None, n : 2 * n]
    z = y[None, 2 * n + 1 : 2 * n + 1 + system.state_size]
    relays = system.hard_relays
    signs = []
    for k, relay in enumerate(relays):
        sign = np.sign(system.own(relay.coords, v))
        for kk, i in at_zero:
            if kk == k:
                sign[0, i] = 0.0
        signs.append(sign)
    resting = [
        (k, int(i))
        for k, (relay, sign) in enumerate(zip(relays, signs, strict=True))
        for i in np.flatnonzero((sign[0] == 0.0) & (relay.gains[0] != 0.0))
    ]
    if not resting:
        return signs

    def accelerations(pattern: tuple[float, ...]) -> list[float]:
        for (k, i), s in zip(resting, pattern, strict=True):
            signs[k][0, i] = s
        a = system.aba(q, v, system.generalized_force(t, q, v, relay_signs=signs, state=z))
        own = [system.own(r.coords, a) for r in relays]
        return [float(own[k][0, i]) for k, i in resting]

    # The limit of a smoothed relay, and of the fixed-step integrators as dt -> 0: start from
    # the free directions, apply them, and move each resting coordinate the way it then
    # accelerates, until the pattern reproduces itself.
    pattern = tuple(float(np.sign(a)) for a in accelerations((0.0,) * len(resting)))
    seen = {pattern}
    while True:
        following = tuple(float(np.sign(a)) for a in accelerations(pattern))
        if following == pattern or following in seen:
            break
        seen.add(following)
        pattern = following
    accelerations(pattern)
    return signs


def _rhs(
    system: System, signs: list[np.ndarray], force_work: bool
) -> Callable[[float, np.ndarray], np.ndarray]:
    """The smooth right-hand side ``(q', v', W', z', W_f')`` of one segment, signs fixed."""
    n, m = system.chain.nv, system.state_size

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        q, v = y[None, :n], y[None, n : 2 * n]
        z = y[None, 2 * n + 1 : 2 * n + 1 + m]
        terms: list[np.ndarray] | None = [] if force_work else None
        tau, rates = system.evaluate(t, q, v, relay_signs=signs, state=z, terms=terms)
        a = system.aba(q, v, tau)[0]
        power = float((tau[0] - system.conservative_force(q)[0]) @ v[0])
        parts = [v[0], a, [power], rates[0]]
        if terms is not None:
            stored = system.conservative_terms(q)
            parts.append([float((f[0] - c[0]) @ v[0]) for f, c in zip(terms, stored, strict=True)])
        return np.concatenate(parts)

    return rhs


def _events(
    system: System, signs: list[np.ndarray]
) -> tuple[list[Callable[..., float]], list[tuple[int, int]]]:
    """Terminal events at the next zero of each driven coordinate's velocity, and their keys."""
    n = system.chain.nv
    events: list[Callable[..., float]] = []
    keys = []
    for k, (relay, sign) in enumerate(zip(system.hard_relays, signs, strict=True)):
        for i in (int(j) for j in np.flatnonzero(relay.gains[0])):

            def event(t: float, y: np.ndarray, i: int = i, relay: HardRelay = relay) -> float:
                return float(system.own(relay.coords, y[None, n : 2 * n])[0, i])

            event.terminal = True  # type: ignore[attr-defined]
            # Moving with sign s, the next switch is a crossing in the direction -s.
            event.direction = -float(sign[0, i])  # type: ignore[attr-defined]
            events.append(event)
            keys.append((k, i))
    return events, keys


class _OverBudget(Exception):
    """The right-hand side was evaluated more often than the run's budget allows."""


def _counted(
    rhs: Callable[[float, np.ndarray], np.ndarray], budget: list[int]
) -> Callable[[float, np.ndarray], np.ndarray]:
    def counted(t: float, y: np.ndarray) -> np.ndarray:
        budget[0] -= 1
        if budget[0] < 0:
            raise _OverBudget
        return rhs(t, y)

    return counted


def _leaving(guard: Guard, n: int) -> Callable[..., float] | None:
    """A terminal event where a coordinate reaches its joint limits (None: no finite limit)."""
    finite = np.isfinite(guard.lower) | np.isfinite(guard.upper)
    if not finite.any():
        return None
    lower = np.where(np.isfinite(guard.lower), guard.lower, -np.inf)
    upper = np.where(np.isfinite(guard.upper), guard.upper, np.inf)

    def leaving(t: float, y: np.ndarray) -> float:
        q = y[:n]
        return float(np.min(np.minimum(q - lower, upper - q)))

    leaving.terminal = True  # type: ignore[attr-defined]
    leaving.direction = -1.0  # type: ignore[attr-defined]
    return leaving


def integrate_reference(
    system: System,
    q0: np.ndarray,
    v0: np.ndarray,
    times: np.ndarray,
    *,
    rtol: float,
    atol: float,
    guard: Guard,
    max_evaluations: int,
    out: np.ndarray,
    force_work: bool = False,
) -> str | None:
    """Integrate one trajectory into ``out`` (n_t, len(y)): y (the module docstring) at ``times``.

    The run stops where a coordinate reaches its joint limits (the divergence guard of the
    fixed-step loop, located exactly) or after ``max_evaluations`` right-hand sides.

    Returns:
        None, or why the integration stopped early (the state left its limits, scipy failed,
        the budget ran out, the relays chatter); the rows of ``out`` past the last time
        reached are then NaN.
    """
    n = q0.size
    z0 = system.initial_state()[0] if system.state_size else np.zeros(0)
    y = np.concatenate([q0, v0, [0.0], z0, np.zeros(len(system.forces) if force_work else 0)])
    t = float(times[0])
    out[:] = np.nan
    out[0] = y
    done = 1
    at_zero: set[tuple[int, int]] = set()
    stuck = 0
    budget = [max_evaluations]
    leaving = _leaving(guard, n)
    while done < times.size:
        signs = _segment_signs(system, t, y, at_zero)
        events, keys = _events(system, signs)
        try:
            solution = solve_ivp(
                _counted(_rhs(system, signs, force_work), budget),
                (t, float(times[-1])),
                y,
                method="DOP853",
                t_eval=times[done:],
                events=[*events, *([leaving] if leaving else [])] or None,
                rtol=rtol,
                atol=atol,
            )
        except _OverBudget:
            return (
                f"reference integrator stopped after t={t:.6g} s: {max_evaluations:,} "
                "right-hand sides (ReferenceIntegrator(max_evaluations=...)) were not enough; "
                "the relays switch very often or the motion is very fast"
            )
        if solution.status == -1:
            return (
                f"reference integrator failed after t={t:.6g} s: {solution.message}; "
                "try a tighter tolerance or check the forces"
            )
        count = np.asarray(solution.t).size
        if count:
            out[done : done + count] = np.asarray(solution.y).reshape(y.size, count).T
        done += count
        if solution.status != 1:
            break
        hits = [j for j, te in enumerate(solution.t_events) if te.size]
        t_event = float(solution.t_events[hits[0]][0])
        y = solution.y_events[hits[0]][0].copy()
        if leaving is not None and len(events) in hits:  # the limit event is the last one
            return guard.message(t_event, y[:n], y[n : 2 * n])
        stuck = stuck + 1 if t_event == t else 0
        if stuck > _STUCK:
            return (
                f"reference integrator stuck at t={t:.6g} s: the relays switch without "
                "moving (chattering); use a smoothed Relay or a fixed-step integrator"
            )
        t = t_event
        at_zero = {keys[j] for j in hits}
    return None


class ReferenceIntegrator(Integrator):
    """scipy's DOP853 with a terminal event at every relay switch (see the module docstring).

    A batch runs member by member, each on its own forces' parameters.

    Args:
        max_evaluations: Right-hand sides one member may take (default: 1,000 per record
            plus 100,000), a budget against runs that would not end in reasonable time.
        force_work: Integrate the work of each force on its own too (``Trajectory.meta``
            ``"force_work"``: the energy bookkeeping per actuator and damper).
    """

    name = "reference"
    order = 8
    locates_events = True
    integrates_work = True
    integrates_state = True
    vector_space_only = True

    def __init__(self, *, max_evaluations: int | None = None, force_work: bool = False) -> None:
        self.force_work = bool(force_work)
        if max_evaluations is not None and not (
            isinstance(max_evaluations, int | np.integer) and max_evaluations >= 1
        ):
            raise ParameterError(f"max_evaluations={max_evaluations!r}: accepted: an integer >= 1")
        self.max_evaluations = max_evaluations

    def run(self, run: Run, q: np.ndarray, v: np.ndarray) -> str:
        """Integrate each member to its records; the forces at the records afterwards."""
        system, options, guard, records = run.system, run.options, run.guard, run.records
        assert records.work is not None
        n, m, times = q.shape[1], system.state_size, records.t
        budget = self.max_evaluations or 1000 * times.size + 100_000
        width = 2 * n + 1 + m + (len(system.forces) if self.force_work else 0)
        out = np.empty((times.size, width))
        for b in range(q.shape[0]):
            failure = integrate_reference(
                system.member(b),
                q[b],
                v[b],
                times,
                rtol=options.rtol,
                atol=options.atol,
                guard=guard,
                max_evaluations=int(budget),
                out=out,
                force_work=self.force_work,
            )
            records.q[b], records.v[b] = out[:, :n], out[:, n : 2 * n]
            records.work[b] = out[:, 2 * n]
            if records.state is not None:
                records.state[b] = out[:, 2 * n + 1 : 2 * n + 1 + m]
            if records.force_work is not None:
                records.force_work[b] = out[:, 2 * n + 1 + m :]
            bad = guard.diverged(records.q[b], records.v[b])
            if failure is None and not bad.any():
                continue
            first = int(np.argmax(bad)) if bad.any() else times.size
            if guard.raise_:
                if failure is not None:
                    raise SimulationDiverged(failure)
                raise SimulationDiverged(
                    guard.message(float(times[first]), records.q[b, first], records.v[b, first])
                )
            records.diverged_from[b] = first
        for r in range(times.size):
            state = np.nan_to_num(records.q[:, r]), np.nan_to_num(records.v[:, r])
            z = None if records.state is None else np.nan_to_num(records.state[:, r])
            records.tau[:, r] = system.accelerations(float(times[r]), *state, state=z)[1]
        return "events"

    def __repr__(self) -> str:
        extra = ", force_work=True" if self.force_work else ""
        return f"ReferenceIntegrator(max_evaluations={self.max_evaluations}{extra})"
