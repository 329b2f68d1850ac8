"""`simulate` and `simulate_batch`: run a chain under generalized forces, record a `Trajectory`."""

from __future__ import annotations

import math
import os
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from exochain.chain import Chain, check_coords
from exochain.errors import ParameterError, SimulationDiverged
from exochain.forces import Force
from exochain.simulation._fast import stepper as _fastpath
from exochain.simulation.integrators.fixed_step import STEPS
from exochain.simulation.integrators.reference import integrate_reference
from exochain.simulation.system import System, parallel_aba, single_aba
from exochain.simulation.trajectory import Trajectory

INTEGRATORS = (*STEPS, "reference")
DIVERGENCE = ("raise", "nan")


def _check_options(
    chain: Chain, *, t_end: float, dt: float, integrator: str, record_every: int
) -> int:
    """Validate the run options; return the number of steps."""
    if integrator not in INTEGRATORS:
        raise ParameterError(
            f"unknown integrator {integrator!r}; accepted: {', '.join(INTEGRATORS)}"
        )
    if not (isinstance(dt, int | float) and math.isfinite(dt) and dt > 0):
        raise ParameterError(f"dt={dt!r}: accepted: a finite time step > 0 (s)")
    if not (isinstance(t_end, int | float) and math.isfinite(t_end) and t_end > 0):
        raise ParameterError(f"t_end={t_end!r}: accepted: a finite duration > 0 (s)")
    if not (isinstance(record_every, int) and record_every >= 1):
        raise ParameterError(f"record_every={record_every!r}: accepted: an integer >= 1")
    if integrator in ("rk4", "reference") and chain.nq != chain.nv:
        raise ParameterError(
            f"integrator {integrator!r} needs a vector-space configuration (nq == nv); "
            f"{chain.name} has nq={chain.nq}, nv={chain.nv}: use 'semi-implicit'"
        )
    steps = round(t_end / dt)
    if steps < 1:
        raise ParameterError(f"t_end={t_end} is shorter than one step dt={dt}")
    return int(steps)


def _initial_state(
    chain: Chain, q0: npt.ArrayLike, v0: npt.ArrayLike, coords: str, batch: int | None
) -> tuple[np.ndarray, np.ndarray]:
    """Return q0, v0 as joint-coordinate arrays of shape (B, n)."""
    check_coords(coords)
    names = ", ".join(chain.coordinate_names(coords))
    shape = (chain.nv,) if batch is None else (batch, chain.nv)
    arrays = []
    for label, value in (("q0", q0), ("v0", v0)):
        array = np.asarray(value, dtype=float)
        if array.shape != shape:
            raise ParameterError(
                f"{label} has shape {array.shape}; accepted: {shape} in {coords} "
                f"coordinates ({names})"
            )
        if not np.all(np.isfinite(array)):
            raise ParameterError(f"{label} has non-finite values; accepted: finite numbers")
        arrays.append(np.atleast_2d(chain.to_joint(array, coords)).copy())
    q, v = arrays
    if chain.nq != chain.nv and coords == "joint":
        raise ParameterError(f"{chain.name} has nq != nv; give q0 as a configuration of size nq")
    return q, v


class _Guard:
    """Detects states that are non-finite or outside the joint limits."""

    def __init__(self, chain: Chain, dt: float, on_divergence: str) -> None:
        if on_divergence not in DIVERGENCE:
            raise ParameterError(f"on_divergence={on_divergence!r}; accepted: 'raise', 'nan'")
        model = chain.model
        self.lower = np.array(model.lowerPositionLimit)
        self.upper = np.array(model.upperPositionLimit)
        self.names = chain.joint_names
        self.dt = dt
        self.raise_ = on_divergence == "raise"

    def outside(self, q: np.ndarray) -> np.ndarray:
        """Return the (B,) mask of rows of q outside the joint limits."""
        return np.asarray(((q < self.lower) | (q > self.upper)).any(axis=1))

    def diverged(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Return the (B,) mask of rows that are non-finite or outside the joint limits."""
        return ~(np.isfinite(q).all(axis=1) & np.isfinite(v).all(axis=1)) | self.outside(q)

    def worst(self, q: np.ndarray) -> int:
        """Return the coordinate of one state q (n,) farthest outside its limits."""
        return int(np.argmax(np.maximum(self.lower - q, q - self.upper)))

    def check(self, t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray | None:
        """Return the mask of diverged members, or None; raise in ``"raise"`` mode."""
        bad = self.diverged(q, v)
        if not bad.any():
            return None
        if self.raise_:
            b = int(np.flatnonzero(bad)[0])
            raise SimulationDiverged(self._message(t, q[b], v[b]))
        return bad

    def _message(self, t: float, q: np.ndarray, v: np.ndarray) -> str:
        hint = f"try a smaller dt (now {self.dt:g} s) or check the forces"
        for i, name in enumerate(self.names):
            if not (np.isfinite(q[i]) and np.isfinite(v[i])):
                return (
                    f"simulation diverged at t={t:.6g} s: coordinate {name!r} is not finite; {hint}"
                )
        i = self.worst(q)
        return (
            f"simulation diverged at t={t:.6g} s: coordinate {self.names[i]!r} = {q[i]:.6g} left "
            f"its limits [{self.lower[i]:.6g}, {self.upper[i]:.6g}]; {hint}"
        )


def _check_inside(guard: _Guard, q: np.ndarray, v: np.ndarray) -> None:
    outside = guard.outside(q)
    if outside.any():
        b = int(np.flatnonzero(outside)[0])
        i = guard.worst(q[b])
        raise ParameterError(
            f"initial state {b}: coordinate {guard.names[i]!r} = {q[b, i]:.6g} is outside its "
            f"limits [{guard.lower[i]:.6g}, {guard.upper[i]:.6g}]"
        )


def _run(
    system: System,
    q: np.ndarray,
    v: np.ndarray,
    *,
    steps: int,
    dt: float,
    integrator: str,
    record_every: int,
    guard: _Guard,
    rtol: float,
    atol: float,
) -> dict[str, np.ndarray | None]:
    records = steps // record_every + 1
    times = np.arange(records) * (record_every * dt)
    B, n = v.shape
    Q = np.empty((B, records, q.shape[1]))
    V = np.empty((B, records, n))
    TAU = np.empty((B, records, n))
    work: np.ndarray | None = None
    if integrator == "reference":
        work = np.empty((B, records))
        for b in range(B):
            Q[b], V[b], work[b] = integrate_reference(
                system, q[b], v[b], times, rtol=rtol, atol=atol
            )
            guard.check(float(times[-1]), Q[b], V[b])
        for r in range(records):
            TAU[:, r] = system.accelerations(float(times[r]), Q[:, r], V[:, r])[1]
        return {"t": times, "q": Q, "v": V, "tau": TAU, "work": work}
    if integrator == "semi-implicit" and _fastpath.ENABLED and _fastpath.supports(system):
        q, v, dead_from = _fastpath.FastStepper(system, dt).run(
            q, v, steps=steps, record_every=record_every, guard=guard, out=(Q, V, TAU)
        )
    else:
        q, v, dead_from = _loop(
            system,
            q,
            v,
            steps=steps,
            dt=dt,
            integrator=integrator,
            record_every=record_every,
            guard=guard,
            out=(Q, V, TAU),
        )
    if steps % record_every == 0:
        Q[:, -1], V[:, -1] = q, v
        TAU[:, -1] = system.accelerations(steps * dt, q, v)[1]
    dead = dead_from < records
    for member in np.flatnonzero(dead):
        start = int(dead_from[member])
        Q[member, start:] = V[member, start:] = TAU[member, start:] = np.nan
    return {"t": times, "q": Q, "v": V, "tau": TAU, "work": work, "diverged": dead}


def _loop(
    system: System,
    q: np.ndarray,
    v: np.ndarray,
    *,
    steps: int,
    dt: float,
    integrator: str,
    record_every: int,
    guard: _Guard,
    out: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The general step loop: any forces, any fixed-step integrator.

    Returns:
        The final q, v (B, n) and each member's first diverged record index (``records`` for
        none).
    """
    Q, V, TAU = out
    records = Q.shape[1]
    step = STEPS[integrator]
    dead_from = np.full(q.shape[0], records)  # first record index of a diverged member
    safe_q = np.array(q)
    for i in range(steps):
        t = i * dt
        q_next, v_next, tau = step(system, t, q, v, dt)
        if i % record_every == 0:
            r = i // record_every
            Q[:, r], V[:, r], TAU[:, r] = q, v, tau
        bad = guard.check(t + dt, q_next, v_next)
        if bad is not None:
            new = bad & (dead_from == records)
            dead_from[new] = -(-(i + 1) // record_every)
            # Diverged members of a batch are parked at rest; their records become NaN below.
            q_next[bad], v_next[bad] = safe_q[bad], 0.0
        q, v = q_next, v_next
    return q, v, dead_from


def _energies(system: System, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Kinetic and potential (gravity + springs) energy, each (B, n_t), J."""
    model, data = system.chain.model, system.chain.data
    B, records = q.shape[:2]
    kinetic = np.full((B, records), np.nan)
    gravity = np.full((B, records), np.nan)
    finite = np.isfinite(q).all(axis=-1) & np.isfinite(v).all(axis=-1)
    for b, r in zip(*np.nonzero(finite), strict=True):
        qr, vr = q[b, r], v[b, r]
        kinetic[b, r] = pin.computeKineticEnergy(model, data, qr, vr)
        gravity[b, r] = pin.computePotentialEnergy(model, data, qr)
    return kinetic, gravity + system.spring_energy(q)


def _trajectory(
    chain: Chain,
    system: System,
    result: dict[str, np.ndarray | None],
    *,
    single: bool,
    energy: bool,
    meta: dict[str, object],
) -> Trajectory:
    q, v, tau = result["q"], result["v"], result["tau"]
    assert q is not None and v is not None and tau is not None
    kinetic = potential = None
    if energy:
        kinetic, potential = _energies(system, q, v)
    q_paper = chain.to_paper(q) if chain.is_planar else None
    v_paper = chain.to_paper(v) if chain.is_planar else None
    work = result.get("work")
    diverged = result.get("diverged")
    if diverged is not None:
        meta = {**meta, "diverged": diverged.tolist()}

    def pick(array: np.ndarray | None) -> np.ndarray | None:
        return None if array is None else (array[0] if single else array)

    t = result["t"]
    assert t is not None
    return Trajectory(
        t=t,
        q=pick(q),  # type: ignore[arg-type]
        v=pick(v),  # type: ignore[arg-type]
        tau=pick(tau),  # type: ignore[arg-type]
        q_paper=pick(q_paper),
        v_paper=pick(v_paper),
        kinetic=pick(kinetic),
        potential=pick(potential),
        work=pick(work),
        joint_names=chain.joint_names,
        paper_names=chain.paper.names if chain.is_planar else (),
        meta=meta,
    )


def _meta(chain: Chain, forces: Sequence[Force], **options: object) -> dict[str, object]:
    return {
        "chain": chain.name,
        "source": chain.source,
        "params": dict(chain.params),
        "forces": [repr(f) for f in forces],
        **options,
    }


def _execute(
    chain: Chain,
    system: System,
    q: np.ndarray,
    v: np.ndarray,
    *,
    guard: _Guard,
    steps: int,
    dt: float,
    integrator: str,
    record_every: int,
    rtol: float,
    atol: float,
    energy: bool,
    single: bool,
    **meta: object,
) -> Trajectory:
    """Run a prepared system from (q, v) of shape (B, n) and package the `Trajectory`."""
    _check_inside(guard, q, v)
    result = _run(
        system,
        q,
        v,
        steps=steps,
        dt=dt,
        integrator=integrator,
        record_every=record_every,
        guard=guard,
        rtol=rtol,
        atol=atol,
    )
    info = _meta(
        chain,
        system.forces,
        integrator=integrator,
        dt=dt,
        t_end=steps * dt,
        record_every=record_every,
        **meta,
    )
    return _trajectory(chain, system, result, single=single, energy=energy, meta=info)


def simulate(
    chain: Chain,
    q0: npt.ArrayLike,
    v0: npt.ArrayLike,
    *,
    forces: Sequence[Force] = (),
    t_end: float,
    dt: float,
    integrator: str = "semi-implicit",
    coords: str = "paper",
    model_forces: bool = True,
    record_every: int = 1,
    energy: bool = True,
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> Trajectory:
    """Simulate one trajectory.

    Args:
        chain: The chain.
        q0: (n,) initial coordinates in ``coords`` (m, rad).
        v0: (n,) initial velocities in ``coords``.
        forces: Generalized forces (`Relay`, `ViscousDamping`, `Spring`, `UserForce`, ...).
        t_end: Duration, s; the run takes ``round(t_end / dt)`` steps.
        dt: Time step, s (for ``"reference"``: the recording interval).
        integrator: ``"semi-implicit"`` (symplectic Euler, default), ``"implicit-damping"``,
            ``"rk4"`` or ``"reference"`` (DOP853 with relay-switch events).
        coords: ``"paper"`` or ``"joint"``: the coordinates of ``q0`` and ``v0``.
        model_forces: Add the model file's dampers and springs (default True).
        record_every: Record every k-th step (``t`` then has ``steps // k + 1`` samples).
        energy: Record kinetic and potential energy.
        rtol: Relative tolerance of the ``"reference"`` integrator.
        atol: Absolute tolerance of the ``"reference"`` integrator.

    Returns:
        The `Trajectory` (arrays of shape (n_t, n)).

    Raises:
        ParameterError: Bad options or shapes.
        SimulationDiverged: The state became non-finite or left the joint limits.
    """
    steps = _check_options(
        chain, t_end=t_end, dt=dt, integrator=integrator, record_every=record_every
    )
    q, v = _initial_state(chain, q0, v0, coords, None)
    system = System(chain, forces, batch=1, aba=single_aba(chain), include_model=model_forces)
    return _execute(
        chain,
        system,
        q,
        v,
        guard=_Guard(chain, dt, "raise"),
        steps=steps,
        dt=dt,
        integrator=integrator,
        record_every=record_every,
        rtol=rtol,
        atol=atol,
        energy=energy,
        single=True,
    )


def simulate_batch(
    chain: Chain,
    q0s: npt.ArrayLike,
    v0s: npt.ArrayLike,
    *,
    forces: Sequence[Force] = (),
    t_end: float,
    dt: float,
    integrator: str = "semi-implicit",
    coords: str = "paper",
    model_forces: bool = True,
    record_every: int = 1,
    energy: bool = False,
    threads: int | None = None,
    on_divergence: str = "raise",
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> Trajectory:
    """Simulate B trajectories at once with ``pin.abaInParallel`` on a ``pin.ModelPool``.

    Forces are evaluated vectorised over the batch; their parameters may differ per member
    (pass (B, n) gains, coefficients or stiffnesses). Masses cannot: Pinocchio's pool shares
    one model. Each member equals a single `simulate` run of the same integrator (1e-12).

    Args:
        chain: The chain.
        q0s: (B, n) initial coordinates in ``coords``.
        v0s: (B, n) initial velocities.
        forces: Generalized forces, their parameters (n,) or (B, n).
        t_end: Duration, s.
        dt: Time step, s.
        integrator: As in `simulate`.
        coords: ``"paper"`` or ``"joint"``.
        model_forces: Add the model file's dampers and springs.
        record_every: Record every k-th step.
        energy: Record energies (off by default: it costs a Pinocchio call per sample).
        threads: Worker threads (default: the machine's cores).
        on_divergence: ``"raise"`` or ``"nan"`` (a diverged member is recorded as NaN from the
            step it diverged and ``meta["diverged"]`` flags it; the others go on).
        rtol: Relative tolerance of the ``"reference"`` integrator.
        atol: Absolute tolerance of the ``"reference"`` integrator.

    Returns:
        The `Trajectory` with arrays of shape (B, n_t, n).
    """
    steps = _check_options(
        chain, t_end=t_end, dt=dt, integrator=integrator, record_every=record_every
    )
    batch = np.asarray(q0s).shape[0] if np.ndim(q0s) == 2 else -1
    if batch < 1:
        raise ParameterError(
            f"q0s has shape {np.shape(q0s)}; accepted: (B, {chain.nv}) with B >= 1"
        )
    q, v = _initial_state(chain, q0s, v0s, coords, batch)
    threads = threads or os.cpu_count() or 1
    if not (isinstance(threads, int) and threads >= 1):
        raise ParameterError(f"threads={threads!r}: accepted: an integer >= 1")
    aba = parallel_aba(chain, batch, threads)
    system = System(chain, forces, batch=batch, aba=aba, include_model=model_forces)
    return _execute(
        chain,
        system,
        q,
        v,
        guard=_Guard(chain, dt, on_divergence),
        steps=steps,
        dt=dt,
        integrator=integrator,
        record_every=record_every,
        rtol=rtol,
        atol=atol,
        energy=energy,
        single=False,
        batch=batch,
        threads=threads,
    )
