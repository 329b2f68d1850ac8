"""Figures laid out like the paper's: (a) angles, (b) angular velocities, (c) phase difference.

The paper's figures plot the two links' angle (a) and angular velocity (b) against time, the
first link dashed. exochain adds (c), the phase difference of the pair (and of any further
pair, dotted), wrapped into [-90, 270) deg so that both in-phase (0) and anti-phase (180)
states draw as continuous lines; the in- and anti-phase bands and the analysis window are
shaded. Everything is drawn on matplotlib ``Figure`` objects with the Agg canvas (no pyplot,
no global state, no display) and returned as PNG bytes. A run is anything with the attributes
of `RunLike` (a `ScenarioRun` has them), so that this layer needs nothing from the scenarios.
"""

from __future__ import annotations

import io
import math
from typing import Protocol

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from exochain.analysis.phase import PHASES, phase_difference
from exochain.analysis.sync import SyncMode, SyncResult
from exochain.simulation.trajectory import Trajectory

FIRST, SECOND, OTHER = "#1f4e9c", "#d9622b", "#555555"
_BAND = 20.0  # deg, exochain.analysis.sync's default tolerance


class ClaimLike(Protocol):
    """What the figures read of a claim: the claimed mode."""

    @property
    def mode(self) -> SyncMode:
        """The claimed mode."""
        ...


class ScenarioLike(Protocol):
    """What the figures read of a scenario (an `exochain.scenarios.scenario.Scenario`)."""

    @property
    def label(self) -> str:
        """The figure's label, e.g. ``"Fig. 2"``."""
        ...

    @property
    def title(self) -> str:
        """What the figure shows."""
        ...

    @property
    def model(self) -> str:
        """The builtin model (``model2``'s links are thighs)."""
        ...

    @property
    def method(self) -> str:
        """The phase method: a name of `exochain.analysis.phase.PHASES`."""
        ...

    @property
    def pair(self) -> tuple[str, str]:
        """The two coordinates drawn in (a) and (b) and compared in (c)."""
        ...

    @property
    def also(self) -> tuple[tuple[str, str], ...]:
        """More pairs whose phase difference (c) shows dotted."""
        ...

    @property
    def claim(self) -> ClaimLike:
        """The claim the title compares with."""
        ...


class RunLike(Protocol):
    """What the figures draw: a scenario run (`exochain.scenarios.scenario_run.ScenarioRun`)."""

    @property
    def scenario(self) -> ScenarioLike:
        """The scenario."""
        ...

    @property
    def trajectory(self) -> Trajectory:
        """The trajectory; the figures read its times ``t``."""
        ...

    @property
    def sync(self) -> SyncResult:
        """The pair's synchronization: its window, mode and measures."""
        ...

    @property
    def agrees(self) -> bool:
        """Whether the claim holds."""
        ...

    def series(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """The coordinate ``name`` and its rate over time."""
        ...


def png_bytes(figure: Figure, *, dpi: float = 100.0) -> bytes:
    """Render a figure with the Agg canvas and return the PNG file's bytes."""
    FigureCanvasAgg(figure)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi, metadata={"Software": "exochain"})
    return buffer.getvalue()


def phase_series(run: RunLike, pair: tuple[str, str]) -> np.ndarray:
    """Phase difference of a pair over the record, deg, wrapped into [-90, 270), (n_t,).

    Uses the scenario's phase method (`exochain.analysis.phase.PHASES`); NaN where the
    method leaves the phase undefined.
    """
    t = np.asarray(run.trajectory.t)
    phases = []
    for name in pair:
        q, v = run.series(name)
        phases.append(PHASES[run.scenario.method](t, q, v, trim=0.1))
    dphi = np.degrees(phase_difference(*phases))
    return np.where(dphi < -90.0, dphi + 360.0, dphi)


def _broken(dphi: np.ndarray) -> np.ndarray:
    """Insert NaN where the wrapped phase difference jumps, so that no line crosses the plot."""
    out = np.array(dphi, dtype=float)
    out[1:][np.abs(np.diff(dphi)) > 180.0] = np.nan
    return out


def _links(run: RunLike) -> tuple[str, str]:
    if run.scenario.model == "model2":
        return "thigh 1", "thigh 2"
    return "first link", "second link"


def _time_axes(ax: Axes, t: np.ndarray, label: str, letter: str) -> None:
    ax.set_xlim(float(t[0]), float(t[-1]))
    ax.set_ylabel(label)
    ax.grid(True, color="#dddddd", linewidth=0.6)
    ax.text(
        0.005,
        0.96,
        letter,
        transform=ax.transAxes,
        va="top",
        fontweight="bold",
        bbox={"facecolor": "white", "edgecolor": "none", "pad": 1.0},
    )


def _phase_axes(ax: Axes, run: RunLike) -> None:
    t = np.asarray(run.trajectory.t)
    w0, w1 = run.sync.window
    ax.axvspan(w0, w1, color="#000000", alpha=0.06, zorder=0, label="analysis window")
    for centre in (0.0, 180.0):
        ax.axhspan(centre - _BAND, centre + _BAND, color="#3060c0", alpha=0.1, zorder=0)
    pairs = [run.scenario.pair, *run.scenario.also]
    for k, pair in enumerate(pairs):
        style = {"color": "black", "linewidth": 1.2} if k == 0 else {"color": OTHER, "ls": ":"}
        ax.plot(t, _broken(phase_series(run, pair)), label=f"{pair[0]} - {pair[1]}", **style)
    ax.set_ylim(-90.0, 270.0)
    ax.set_yticks([-90, 0, 90, 180, 270])
    ax.set_ylabel("phase difference (deg)")
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)


def _summary(run: RunLike) -> str:
    s = run.sync
    parts = [s.mode.value]
    if not math.isnan(s.phase_difference_deg):
        parts.append(f"{s.phase_difference_deg:.1f} deg, R = {s.locking_value:.3f}")
    if s.time_to_sync_s is not None:
        parts.append(f"sync after {s.time_to_sync_s:.1f} s")
    verdict = "agrees" if run.agrees else "DISAGREES"
    return f"measured: {'; '.join(parts)} (claim: {run.scenario.claim.mode.value}, {verdict})"


def scenario_figure(run: RunLike) -> Figure:
    """The paper-like figure of a scenario run: angles, angular velocities, phase difference."""
    scenario = run.scenario
    t = np.asarray(run.trajectory.t)
    figure = Figure(figsize=(10.0, 7.6), layout="constrained")
    a, b, c = figure.subplots(3, 1, sharex=True, height_ratios=(1.0, 1.0, 0.8))
    names = _links(run)
    for k, (name, style) in enumerate(zip(scenario.pair, ("--", "-"), strict=True)):
        q, v = run.series(name)
        color = FIRST if k == 0 else SECOND
        label = f"{name} ({names[k]})"
        a.plot(t, q, ls=style, color=color, linewidth=1.1, label=label)
        b.plot(t, v, ls=style, color=color, linewidth=1.1, label=label)
    _time_axes(a, t, "angle (rad)", "a)")
    _time_axes(b, t, "angular velocity (rad/s)", "b)")
    _time_axes(c, t, "", "c)")
    _phase_axes(c, run)
    a.legend(loc="upper right", fontsize=8, framealpha=0.9)
    c.set_xlabel("time (s)")
    figure.suptitle(f"{scenario.label} (exochain, {scenario.model}): {scenario.title}", fontsize=11)
    a.set_title(_summary(run), fontsize=9)
    return figure


def scenario_png(run: RunLike) -> bytes:
    """PNG bytes of `scenario_figure`."""
    return png_bytes(scenario_figure(run))


def phase_png(run: RunLike) -> bytes:
    """A small PNG of the phase difference alone, e.g. the overlay of an HTML playback."""
    figure = Figure(figsize=(5.0, 2.2), layout="constrained")
    ax = figure.subplots()
    _phase_axes(ax, run)
    ax.set_xlim(float(run.trajectory.t[0]), float(run.trajectory.t[-1]))
    ax.set_xlabel("time (s)")
    ax.set_title(f"{run.scenario.label}: {run.sync.mode.value}", fontsize=9)
    return png_bytes(figure, dpi=90.0)
