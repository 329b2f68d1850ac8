"""Sweeps: the final synchronization mode of a scenario over a grid of one or two parameters.

An axis is ``NAME=START:STOP:NUM`` (``:log`` for geometric spacing) or ``NAME=V1,V2,...``.
NAME is a paper coordinate (its initial value, e.g. ``phi1``; ``v0.phi2`` for a rate), a
paper symbol of a force entry (``c_x``, ``k0``, ``E1``, ``k_y`` ... see
`scenario.SYMBOLS`), or ``relay.NAME``, ``damping.NAME``, ``stiffness.NAME``; join
names with ``+`` to set several to the same value (``E1+E2``). Masses cannot vary in a batch.

The grid runs as batches of `exochain.simulate_batch` (members that diverge are recorded as
``diverged``), each member is classified by `exochain.analyze` over the scenario's window
(``unclassified`` when it has fewer than two cycles), and `save` writes a heatmap PNG and the
grid as ``.npz`` and ``.csv``.
"""

from __future__ import annotations

import csv
import io
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from exochain._io import make_folder, remove_stale, to_json, write_bytes
from exochain.analysis.sync import SyncMode, analyze
from exochain.errors import ExochainError, ScenarioError
from exochain.forces import Relay, Spring, ViscousDamping
from exochain.output.figures import png_bytes
from exochain.scenarios.scenario import FORCE_KINDS, SYMBOLS, Scenario
from exochain.scenarios.scenario_run import load_chain
from exochain.simulation.api import simulate_batch

MODES = (*(m.value for m in SyncMode), "diverged", "unclassified")
COLORS = ("#2b6cb0", "#e07b39", "#6aa84f", "#bbbbbb", "#f1e6b8", "#222222", "#ffffff")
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
        integrator: A fixed-step integrator of `exochain.simulate_batch`.
        chunk: Members per `simulate_batch` call (the progress bar's step).
        threads: Worker threads of `simulate_batch`. One is the default: Pinocchio's parallel
            ABA gains little on two cores and slows down many-fold when they are shared.
        progress: Show a progress bar on stderr.
    """
    from tqdm import tqdm

    t_end = scenario.t_end if t_end is None else float(t_end)
    window = scenario.window if scenario.window and scenario.window[1] <= t_end else None
    ys = y.values if y else (math.nan,)
    grid = [(xv, yv) for yv in ys for xv in x.values]
    base = {
        k: np.array(scenario.force_vector(k) if k in FORCE_KINDS else getattr(scenario, k))
        for k in _TARGETS
    }
    arrays = {k: np.tile(v, (len(grid), 1)) for k, v in base.items()}
    for b, (xv, yv) in enumerate(grid):
        for axis, value in ((x, xv), (y, yv)):
            for kind, i in axis.targets if axis else ():
                arrays[kind][b, i] = value
    chain = load_chain(scenario)
    i, j = (scenario.coords.index(n) for n in scenario.pair)
    out: dict[str, list[object]] = {"modes": [], "phase": [], "locking": [], "sync": []}
    record_every = max(1, round(0.01 / dt))
    bar = tqdm(
        total=len(grid),
        desc=f"sweep {scenario.name}",
        unit="run",
        file=sys.stderr,
        disable=not progress,
    )
    for lo in range(0, len(grid), chunk):
        part = slice(lo, min(lo + chunk, len(grid)))
        traj = simulate_batch(
            chain,
            arrays["q0"][part],
            arrays["v0"][part],
            forces=[
                Relay(arrays["relay"][part]),
                ViscousDamping(arrays["damping"][part]),
                Spring(arrays["stiffness"][part]),
            ],
            t_end=t_end,
            dt=dt,
            integrator=integrator,
            model_forces=False,
            record_every=record_every,
            on_divergence="nan",
            threads=threads,
        )
        assert traj.q_paper is not None and traj.v_paper is not None
        for q, v in zip(traj.q_paper, traj.v_paper, strict=True):
            mode: str = "diverged"
            phase = locking = ts = math.nan
            if np.isfinite(q).all():
                try:
                    r = analyze(
                        traj.t,
                        q[:, i],
                        q[:, j],
                        v1=v[:, i],
                        v2=v[:, j],
                        method=scenario.method,
                        window=window,
                    )
                    mode, phase, locking = r.mode.value, r.phase_difference_deg, r.locking_value
                    ts = math.nan if r.time_to_sync_s is None else r.time_to_sync_s
                except ExochainError:
                    mode = "unclassified"
            for key, item in zip(out, (mode, phase, locking, ts), strict=True):
                out[key].append(item)
        bar.update(part.stop - part.start)
    bar.close()
    shape = (len(ys), len(x.values))
    return SweepResult(
        scenario=scenario,
        x=x,
        y=y,
        modes=np.array(out["modes"]).reshape(shape),
        phase_difference_deg=np.array(out["phase"], dtype=float).reshape(shape),
        locking_value=np.array(out["locking"], dtype=float).reshape(shape),
        time_to_sync_s=np.array(out["sync"], dtype=float).reshape(shape),
        t_end=t_end,
        dt=dt,
        integrator=integrator,
    )


def _edges(axis: Axis) -> np.ndarray:
    values = np.log(axis.values) if axis.log else np.array(axis.values)
    if values.size == 1:
        edges = values + np.array([-0.5, 0.5])
    else:
        mid = (values[1:] + values[:-1]) / 2
        edges = np.concatenate([[2 * values[0] - mid[0]], mid, [2 * values[-1] - mid[-1]]])
    return np.exp(edges) if axis.log else edges


def _scenario_value(result: SweepResult, axis: Axis) -> float:
    kind, i = axis.targets[0]
    values = (
        result.scenario.force_vector(kind)
        if kind in FORCE_KINDS
        else getattr(result.scenario, kind)
    )
    return float(values[i])


def heatmap_png(result: SweepResult) -> bytes:
    """The final mode over the grid as a categorical heatmap, PNG bytes.

    A star marks the scenario's own point when it lies inside the grid.
    """
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    codes = np.vectorize(MODES.index)(result.modes)
    figure = Figure(figsize=(7.2, 5.6 if result.y else 2.6), layout="constrained")
    ax = figure.subplots()
    x_edges = _edges(result.x)
    y_edges = _edges(result.y) if result.y else np.array([0.0, 1.0])
    cmap = ListedColormap(COLORS)
    norm = BoundaryNorm(np.arange(len(MODES) + 1) - 0.5, len(MODES))
    ax.pcolormesh(
        x_edges, y_edges, codes, cmap=cmap, norm=norm, edgecolors="#ffffff", linewidth=0.3
    )
    if result.x.log:
        ax.set_xscale("log")
    ax.set_xlabel(result.x.name)
    point = [
        _scenario_value(result, result.x),
        _scenario_value(result, result.y) if result.y else 0.5,
    ]
    if result.y:
        if result.y.log:
            ax.set_yscale("log")
        ax.set_ylabel(result.y.name)
    else:
        ax.set_yticks([])
    inside = (
        x_edges.min() <= point[0] <= x_edges.max() and y_edges.min() <= point[1] <= y_edges.max()
    )
    if inside:
        ax.plot(*point, marker="*", markersize=14, color="white", markeredgecolor="black")
    present = [m for m in MODES if m in set(result.modes.ravel())]
    handles = [
        Patch(facecolor=COLORS[MODES.index(m)], edgecolor="#888888", label=m) for m in present
    ]
    if inside:
        handles.append(
            Patch(facecolor="white", edgecolor="black", label=f"{result.scenario.name} (star)")
        )
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    pair = " vs ".join(result.scenario.pair)
    ax.set_title(
        f"{result.scenario.label} ({result.scenario.model}): final mode of {pair}, "
        f"{result.t_end:g} s runs",
        fontsize=9,
    )
    return png_bytes(figure)


def save(result: SweepResult, out: str | Path) -> dict[str, Path]:
    """Write ``STEM.png`` (heatmap), ``STEM.npz`` and ``STEM.csv`` (the grid) into ``out``.

    Raises:
        OutputError: The folder or a file cannot be written.
    """
    folder = make_folder(out)
    y_values = np.array(result.y.values if result.y else [math.nan])
    meta = {
        "scenario": result.scenario.name,
        "model": result.scenario.model,
        "x": result.x.name,
        "y": result.y.name if result.y else None,
        "x_targets": result.x.targets,
        "y_targets": result.y.targets if result.y else None,
        "pair": result.scenario.pair,
        "t_end": result.t_end,
        "dt": result.dt,
        "integrator": result.integrator,
        "modes": MODES,
    }
    buffer = io.BytesIO()
    np.savez_compressed(
        buffer,
        x=np.array(result.x.values),
        y=y_values,
        modes=result.modes.astype(str),
        phase_difference_deg=result.phase_difference_deg,
        locking_value=result.locking_value,
        time_to_sync_s=result.time_to_sync_s,
        meta=np.array(to_json(meta)),
    )
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(
        [
            result.x.name,
            result.y.name if result.y else "y",
            "mode",
            "phase_difference_deg",
            "locking_value",
            "time_to_sync_s",
        ]
    )
    for iy, yv in enumerate(y_values):
        for ix, xv in enumerate(result.x.values):
            cells = (result.phase_difference_deg, result.locking_value, result.time_to_sync_s)
            writer.writerow(
                [
                    repr(xv),
                    "" if math.isnan(yv) else repr(float(yv)),
                    result.modes[iy, ix],
                    *("" if math.isnan(c[iy, ix]) else f"{c[iy, ix]:.6g}" for c in cells),
                ]
            )
    paths = {
        "png": folder / f"{result.stem}.png",
        "npz": folder / f"{result.stem}.npz",
        "csv": folder / f"{result.stem}.csv",
    }
    data = {"png": heatmap_png(result), "npz": buffer.getvalue(), "csv": text.getvalue().encode()}
    for kind, path in paths.items():
        remove_stale(path)
        write_bytes(path, data[kind])
    return paths
