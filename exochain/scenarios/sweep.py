"""Sweeps: the final synchronization mode of a scenario over a grid of one or two parameters.

An axis is ``NAME=START:STOP:NUM`` (``:log`` for geometric spacing) or ``NAME=V1,V2,...``.
NAME is a paper coordinate (its initial value, e.g. ``phi1``; ``v0.phi2`` for a rate), a
paper symbol of a force entry (``c_x``, ``k0``, ``E1``, ``k_y`` ... see
`scenario.SYMBOLS`), or ``relay.NAME``, ``damping.NAME``, ``stiffness.NAME``; join
names with ``+`` to set several to the same value (``E1+E2``). Masses cannot vary in a batch.

The grid runs as batches of `exochain.simulate_batch` (members that diverge are recorded as
``diverged``), each member is classified by `exochain.analyze` over the scenario's window
(``unclassified`` when it has fewer than two cycles). `exochain.scenarios.sweep_files.save`
writes a heatmap PNG and the grid as ``.npz`` and ``.csv``.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np

from exochain.analysis.sync import SyncMode, analyze
from exochain.errors import ExochainError, ScenarioError, did_you_mean
from exochain.forces import Relay, Spring, ViscousDamping
from exochain.limits import check_memory
from exochain.scenarios.scenario import FORCE_KINDS, SYMBOLS, Scenario
from exochain.scenarios.scenario_run import load_chain
from exochain.simulation import INTEGRATORS, SimulationOptions, simulate_batch

MODES = (*(m.value for m in SyncMode), "diverged", "unclassified")
_TARGETS = ("q0", "v0", *FORCE_KINDS)


@dataclass(frozen=True, kw_only=True)
class Axis:
    """One sweep axis.

    Attributes:
        name: The axis as written, e.g. ``"c_x"`` or ``"E1+E2"``.
        targets: ``(kind, index)`` of each scenario entry it sets, kind one of ``q0``, ``v0``,
            ``relay``, ``damping``, ``stiffness``.
        values: The values, in the unit of the entries.
        log: Geometric spacing (drawn on a log axis).
    """

    name: str
    targets: tuple[tuple[str, int], ...]
    values: tuple[float, ...]
    log: bool = False


def resolve(scenario: Scenario, name: str) -> tuple[tuple[str, int], ...]:
    """The scenario entries a sweep NAME sets (see the module notes)."""
    targets = []
    for part in name.split("+"):
        kind, _, coord = part.rpartition(".")
        if kind in _TARGETS and coord in scenario.coords:
            targets.append((kind, scenario.coords.index(coord)))
        elif not kind and part in scenario.coords:
            targets.append(("q0", scenario.coords.index(part)))
        elif not kind and any(part in SYMBOLS[scenario.model][k] for k in FORCE_KINDS):
            kind = next(k for k in FORCE_KINDS if part in SYMBOLS[scenario.model][k])
            targets.append((kind, SYMBOLS[scenario.model][kind].index(part)))
        else:
            symbols = [s for k in FORCE_KINDS for s in SYMBOLS[scenario.model][k] if s]
            raise ScenarioError(
                f"sweep parameter {part!r} is unknown for {scenario.model}; accepted: a "
                f"coordinate ({', '.join(scenario.coords)}), v0.COORD, a symbol "
                f"({', '.join(symbols)}) or relay|damping|stiffness.COORD; join with '+'"
                + did_you_mean(part, [*scenario.coords, *symbols])
            )
    return tuple(targets)


def parse_axis(scenario: Scenario, spec: str) -> Axis:
    """Parse ``NAME=START:STOP:NUM[:log]`` or ``NAME=V1,V2,...`` into an `Axis`."""
    name, sep, grid = spec.partition("=")
    accepted = "accepted: NAME=START:STOP:NUM[:log] or NAME=V1,V2,..., e.g. c_x=10:1e4:13:log"
    if not sep or not name or not grid:
        raise ScenarioError(f"sweep axis {spec!r}: {accepted}")
    targets = resolve(scenario, name)
    parts = grid.split(":")
    log = parts[-1] == "log"
    try:
        if ":" in grid:
            if len(parts) != 3 + log:
                raise ValueError
            start, stop, num = float(parts[0]), float(parts[1]), int(parts[2])
            if num < 1 or (log and not (start > 0 and stop > 0)):
                raise ValueError
            check_memory(num * 40.0, what=f"sweep axis {spec!r}", remedy="fewer values (NUM)")
            values = np.geomspace(start, stop, num) if log else np.linspace(start, stop, num)
        else:
            values = np.array([float(v) for v in grid.split(",")])
    except ValueError:
        raise ScenarioError(
            f"sweep axis {spec!r}: {accepted} (log needs START, STOP > 0)"
        ) from None
    if not np.all(np.isfinite(values)):
        raise ScenarioError(f"sweep axis {spec!r}: non-finite values")

    return Axis(name=name, targets=targets, values=tuple(float(v) for v in values), log=log)


@dataclass(frozen=True, kw_only=True, eq=False)
class SweepResult:
    """The final mode over a grid; arrays have shape (ny, nx) (ny = 1 for one axis).

    Attributes:
        scenario: The swept scenario.
        x: The first axis (columns).
        y: The second axis (rows), or None.
        modes: Mode names (`MODES`) per grid point.
        phase_difference_deg: Mean phase difference, deg (NaN where not defined).
        locking_value: Locking value R (NaN where not defined).
        time_to_sync_s: Time to synchronization, s (NaN where None).
        t_end: Duration of each run, s.
        dt: Time step, s.
        integrator: The integrator.
    """

    scenario: Scenario
    x: Axis
    y: Axis | None
    modes: np.ndarray
    phase_difference_deg: np.ndarray
    locking_value: np.ndarray
    time_to_sync_s: np.ndarray
    t_end: float
    dt: float
    integrator: str

    @property
    def stem(self) -> str:
        """File stem of the outputs, e.g. ``fig3-sweep-c_x-k0``."""
        axes = [self.x.name] + ([self.y.name] if self.y else [])
        return "-".join([self.scenario.name, "sweep", *(a.replace("+", "_") for a in axes)])

    def counts(self) -> dict[str, int]:
        """Number of grid points per mode, modes that occur only."""
        names, counts = np.unique(self.modes, return_counts=True)
        return {str(n): int(c) for n, c in zip(names, counts, strict=True)}


def sweep(
    scenario: Scenario,
    x: Axis,
    y: Axis | None = None,
    *,
    t_end: float | None = None,
    dt: float = 2e-3,
    integrator: str = "semi-implicit",
    chunk: int = 64,
    threads: int = 1,
    progress: bool = True,
) -> SweepResult:
    """Map the final mode of ``scenario`` over the grid of ``x`` (and ``y``).

    Args:
        scenario: The scenario: its model, forces, initial state and analysis.
        x: The first axis.
        y: An optional second axis.
        t_end: Duration of each run, s (default: the scenario's). The scenario's window is
            used only if it fits; else analyze's default (the last third).
        dt: Time step, s; records are kept about every 0.01 s.
        integrator: An integrator of `exochain.simulate_batch` (`exochain.INTEGRATORS`).
        chunk: Members per `simulate_batch` call (the progress bar's step).
        threads: Worker threads of `simulate_batch`. One is the default: Pinocchio's parallel
            ABA gains little on two cores and slows down many-fold when they are shared.
        progress: Show a progress bar on stderr.
    """
    from tqdm import tqdm

    t_end = scenario.t_end if t_end is None else t_end
    size = _check(x, y, integrator=integrator, t_end=t_end, dt=dt, threads=threads)
    window = scenario.window if scenario.window and scenario.window[1] <= t_end else None
    chain = load_chain(scenario)
    out: list[tuple[str, float, float, float]] = []
    bar = tqdm(
        total=size, desc=f"sweep {scenario.name}", unit="run", file=sys.stderr, disable=not progress
    )
    for lo in range(0, size, chunk):
        part = range(lo, min(lo + chunk, size))
        arrays = _member_arrays(scenario, x, y, part)
        traj = simulate_batch(
            chain,
            arrays["q0"],
            arrays["v0"],
            forces=[
                Relay(arrays["relay"], coords=scenario.relay_coords),
                ViscousDamping(arrays["damping"]),
                Spring(arrays["stiffness"]),
            ],
            t_end=t_end,
            dt=dt,
            integrator=integrator,
            model_forces=False,
            record_every=max(1, round(0.01 / dt)),
            on_divergence="nan",
            threads=threads,
        )
        assert traj.q_paper is not None and traj.v_paper is not None
        members = zip(traj.q_paper, traj.v_paper, strict=True)
        out.extend(_member(traj.t, q, v, scenario, window) for q, v in members)
        bar.update(part.stop - part.start)
    bar.close()
    modes, phase, locking, ts = zip(*out, strict=True)
    shape = (len(y.values) if y else 1, len(x.values))
    return SweepResult(
        scenario=scenario,
        x=x,
        y=y,
        modes=np.array(modes).reshape(shape),
        phase_difference_deg=np.array(phase, dtype=float).reshape(shape),
        locking_value=np.array(locking, dtype=float).reshape(shape),
        time_to_sync_s=np.array(ts, dtype=float).reshape(shape),
        t_end=t_end,
        dt=dt,
        integrator=integrator,
    )


def _check(
    x: Axis, y: Axis | None, *, integrator: str, t_end: float, dt: float, threads: int
) -> int:
    """Check a sweep's options before any work; return its number of members."""
    if integrator not in INTEGRATORS:
        raise ScenarioError(f"sweep integrator {integrator!r}: accepted: {', '.join(INTEGRATORS)}")
    SimulationOptions(t_end=t_end, dt=dt)  # raises on a bad duration or step
    if isinstance(threads, bool) or not isinstance(threads, int | np.integer) or threads < 1:
        raise ScenarioError(f"threads={threads!r}: accepted: an integer >= 1")
    if y is not None and set(x.targets) & set(y.targets):
        raise ScenarioError(
            f"sweep axes {x.name!r} and {y.name!r} set the same parameter; accepted: two axes "
            "over different parameters"
        )
    size = len(x.values) * (len(y.values) if y else 1)
    # Per member: its mode (a short text in a list), three floats, the grid's share.
    check_memory(
        size * 160.0,
        what=f"a sweep of {size:,} members",
        remedy="fewer values per axis (NUM), or a coarser grid",
    )
    return size


def _member_arrays(
    scenario: Scenario, x: Axis, y: Axis | None, members: range
) -> dict[str, np.ndarray]:
    """The scenario's q0, v0 and force vectors of some grid points, (B, n) each.

    Grid point ``b`` is ``x.values[b % nx]``, ``y.values[b // nx]``: x varies fastest.
    """
    ys = y.values if y else (math.nan,)
    nx = len(x.values)
    grid = [(x.values[b % nx], ys[b // nx]) for b in members]
    base = {
        k: np.array(scenario.force_vector(k) if k in FORCE_KINDS else getattr(scenario, k))
        for k in _TARGETS
    }
    arrays = {k: np.tile(v, (len(grid), 1)) for k, v in base.items()}
    for b, (xv, yv) in enumerate(grid):
        for axis, value in ((x, xv), (y, yv)):
            for kind, i in axis.targets if axis else ():
                arrays[kind][b, i] = value
    return arrays


def _member(
    t: np.ndarray,
    q: np.ndarray,
    v: np.ndarray,
    scenario: Scenario,
    window: tuple[float, float] | None,
) -> tuple[str, float, float, float]:
    """Mode, phase difference, locking value and time to sync (NaN: none) of one member."""
    if not np.isfinite(q).all():
        return "diverged", math.nan, math.nan, math.nan
    i, j = (scenario.coords.index(n) for n in scenario.pair)
    method = scenario.method
    try:
        r = analyze(t, q[:, i], q[:, j], v1=v[:, i], v2=v[:, j], method=method, window=window)
    except ExochainError:
        return "unclassified", math.nan, math.nan, math.nan
    ts = math.nan if r.time_to_sync_s is None else r.time_to_sync_s
    return r.mode.value, r.phase_difference_deg, r.locking_value, ts
