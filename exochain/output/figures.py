"""Figures laid out like the paper's: (a) angles, (b) angular velocities, (c) phase difference.

The paper's figures plot the two links' angle (a) and angular velocity (b) against time, the
first link dashed, and name the driven links. exochain adds (c), the phase difference of the
pair (and of any further pair, dashed on top of it), with one convention everywhere: the
number in the title, the table and the JSON is the circular mean over the analysis window,
wrapped to (-180, 180] deg; the panel draws the phase difference unwrapped (no jumps), shifted
by whole turns so that it ends at that number. Labelled on the figure: the in- and anti-phase
bands (+-20 deg, the classification tolerance), the sync band (+-10 deg around the final mean)
and the time to sync (a marked line: from there on the one-period mean stays in the sync band),
the analysis window, and R, the locking value. Everything is drawn on matplotlib ``Figure``
objects with the Agg canvas (no pyplot, no global state, no display) and returned as PNG bytes.
A run is anything with the attributes of `RunLike` (a `ScenarioRun` has them), so that this
layer needs nothing from the scenarios.
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MultipleLocator

from exochain.analysis.phase import PHASES, phase_difference
from exochain.analysis.sync import SyncMode, SyncResult
from exochain.simulation.trajectory import Trajectory

FIRST, SECOND, OTHER = "#1f4e9c", "#d9622b", "#2a9d5c"
_BAND = 20.0  # deg, exochain.analysis.sync's default tolerance
_SYNC_BAND = 10.0  # deg, exochain.analysis.sync's default sync band
_IN, _ANTI, _SYNC = "#3060c0", "#c03060", "#f0b000"
CAPTION = (
    "Bands: +-20 deg around in-phase (0) and anti-phase (+-180), the classification tolerance; "
    "hatched: +-10 deg around the final mean, the sync band. Time to sync: from t = 0 until the "
    "one-period mean of the phase\ndifference stays in the sync band. R (locking value) = "
    "|mean of exp(i Δφ)| over the analysis window: 1 = a fixed phase difference, 0 = none. "
    "Δφ is quoted in (-180, 180] deg; c) draws it unwrapped."
)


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
    def coords(self) -> tuple[str, ...]:
        """The paper coordinates, in the order of `relay`."""
        ...

    @property
    def relay(self) -> tuple[float, ...]:
        """The relay moment on each paper coordinate (non-zero: the link is driven)."""
        ...

    @property
    def pair(self) -> tuple[str, str]:
        """The two coordinates drawn in (a) and (b) and compared in (c)."""
        ...

    @property
    def also(self) -> tuple[tuple[str, str], ...]:
        """More pairs whose phase difference (c) shows dashed."""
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
    def also(self) -> tuple[tuple[tuple[str, str], SyncResult], ...]:
        """``(pair, result)`` for each further pair."""
        ...

    @property
    def agrees(self) -> bool:
        """Whether the claim holds."""
        ...

    def series(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """The coordinate ``name`` and its rate over time."""
        ...


@dataclass(frozen=True)
class PhasePlot:
    """A phase-difference PNG and where its time axis lies, for a cursor drawn over it.

    Attributes:
        png: The PNG file's bytes.
        left: The time axis' left end, as a fraction of the image's width from its left.
        right: The time axis' right end, as a fraction of the image's width.
        t0: The time at ``left``, s.
        t1: The time at ``right``, s.
    """

    png: bytes
    left: float
    right: float
    t0: float
    t1: float


def png_bytes(figure: Figure, *, dpi: float = 100.0) -> bytes:
    """Render a figure with the Agg canvas and return the PNG file's bytes."""
    FigureCanvasAgg(figure)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=dpi, metadata={"Software": "exochain"})
    return buffer.getvalue()


def unwrapped(dphi: np.ndarray, window: np.ndarray, mean_deg: float) -> np.ndarray:
    """Unwrap a phase difference (rad, NaN where undefined) into deg without jumps.

    Undefined samples stay NaN; the defined ones are unwrapped in order across the gaps. The
    result is shifted by whole turns so that its mean over the ``window`` mask is within half
    a turn of ``mean_deg`` (the wrapped circular mean quoted elsewhere), or so that it ends in
    (-180, 180] if ``mean_deg`` is NaN.
    """
    out = np.full(np.shape(dphi), np.nan)
    ok = np.isfinite(dphi)
    if not ok.any():
        return out
    out[ok] = np.degrees(np.unwrap(np.asarray(dphi)[ok]))
    inside = ok & window
    if math.isfinite(mean_deg) and inside.any():
        turns = round((mean_deg - float(np.mean(out[inside]))) / 360.0)
    else:  # the last defined value into (-180, 180]
        turns = math.floor((180.0 - float(out[ok][-1])) / 360.0)
    return out + 360.0 * turns


def phase_series(run: RunLike, pair: tuple[str, str], result: SyncResult) -> np.ndarray:
    """Phase difference of a pair over the record, deg, unwrapped (see `unwrapped`), (n_t,).

    Uses the scenario's phase method (`exochain.analysis.phase.PHASES`); NaN where the
    method leaves the phase undefined. ``result`` is the pair's `SyncResult`: the curve ends
    at its mean phase difference.
    """
    t = np.asarray(run.trajectory.t)
    phases = []
    for name in pair:
        q, v = run.series(name)
        phases.append(PHASES[run.scenario.method](t, q, v, trim=0.1))
    w0, w1 = result.window
    return unwrapped(phase_difference(*phases), (t >= w0) & (t <= w1), result.phase_difference_deg)


def _links(run: RunLike) -> tuple[str, str]:
    if run.scenario.model == "model2":
        return "thigh 1", "thigh 2"
    return "first link", "second link"


def _driven(run: RunLike, name: str) -> bool:
    scenario = run.scenario
    return name in scenario.coords and scenario.relay[scenario.coords.index(name)] != 0.0


def _time_axes(ax: Axes, t: np.ndarray, label: str, letter: str) -> None:
    ax.set_xlim(float(t[0]), float(t[-1]))
    ax.set_ylabel(label)
    ax.grid(True, color="#dddddd", linewidth=0.6)
    ax.set_title(letter, loc="left", fontweight="bold", fontsize=10)  # above the axes


def _bands(ax: Axes, low: float, high: float) -> None:
    """Shade the in- and anti-phase bands at every multiple of 180 deg in [low, high]."""
    labelled = set()
    for k in range(math.ceil((low - _BAND) / 180.0), math.floor((high + _BAND) / 180.0) + 1):
        anti = k % 2 == 1
        name = "anti-phase band (+-20 deg)" if anti else "in-phase band (+-20 deg)"
        label = None if name in labelled else name
        labelled.add(name)
        color = _ANTI if anti else _IN
        ax.axhspan(
            180.0 * k - _BAND, 180.0 * k + _BAND, color=color, alpha=0.12, zorder=0, label=label
        )


def _phase_axes(ax: Axes, run: RunLike) -> None:
    t = np.asarray(run.trajectory.t)
    s = run.sync
    w0, w1 = s.window
    ax.axvspan(
        w0, w1, color="#000000", alpha=0.06, zorder=0, label=f"analysis window {w0:.4g}-{w1:.4g} s"
    )
    curves = []
    results = [(run.scenario.pair, s), *run.also]
    for k, (pair, result) in enumerate(results):
        dphi = phase_series(run, pair, result)
        curves.append(dphi)
        where = (
            ""
            if math.isnan(result.phase_difference_deg)
            else (f": {result.phase_difference_deg:.1f} deg, R = {result.locking_value:.3f}")
        )
        # The main pair wide and pale, further pairs narrow and dashed on top: both show.
        style: dict[str, Any] = (
            {"color": "black", "linewidth": 2.4, "alpha": 0.55, "zorder": 2}
            if k == 0
            else {"color": OTHER, "ls": (0, (4, 2)), "linewidth": 1.2, "zorder": 3}
        )
        ax.plot(t, dphi, label=f"{pair[0]} - {pair[1]}{where}", **style)
    values = np.concatenate([c[np.isfinite(c)] for c in curves] + [np.zeros(0)])
    low = float(values.min()) if values.size else -90.0
    high = float(values.max()) if values.size else 90.0
    low, high = math.floor((low - 25.0) / 90.0) * 90.0, math.ceil((high + 25.0) / 90.0) * 90.0
    _bands(ax, low, high)
    if not math.isnan(s.phase_difference_deg) and s.time_to_sync_s is not None:
        mean = s.phase_difference_deg
        ax.axhspan(
            mean - _SYNC_BAND,
            mean + _SYNC_BAND,
            facecolor="none",
            edgecolor=_SYNC,
            hatch="////",
            linewidth=0.0,
            zorder=1,
            label=f"sync band {mean:.1f} +- {_SYNC_BAND:g} deg",
        )
        ax.axvline(
            float(t[0]) + s.time_to_sync_s,
            color="#b07000",
            linewidth=1.4,
            ls="--",
            label=f"time to sync: {s.time_to_sync_s:.1f} s",
            zorder=4,
        )
    ax.set_ylim(low, high)
    ax.yaxis.set_major_locator(MultipleLocator(90.0 * max(1, math.ceil((high - low) / 720.0))))
    ax.set_ylabel("phase difference (deg)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), fontsize=8, framealpha=0.9)


def _summary(run: RunLike) -> str:
    s = run.sync
    w0, w1 = s.window
    parts = [s.mode.value]
    if not math.isnan(s.phase_difference_deg):
        parts.append(f"Δφ = {s.phase_difference_deg:.1f} deg, R = {s.locking_value:.3f}")
    if s.time_to_sync_s is not None:
        parts.append(f"sync after {s.time_to_sync_s:.1f} s")
    elif not math.isnan(s.phase_difference_deg) and s.mode is not SyncMode.NOT_SYNCHRONIZED:
        parts.append(f"no time to sync: outside +-{_SYNC_BAND:g} deg of its mean at the end")
    verdict = "agrees" if run.agrees else "DISAGREES"
    measured = f"measured over {w0:.4g}-{w1:.4g} s: {'; '.join(parts)}"
    return f"{measured} (claim: {run.scenario.claim.mode.value}, {verdict})"


def scenario_figure(run: RunLike) -> Figure:
    """The paper-like figure of a scenario run: angles, angular velocities, phase difference."""
    scenario = run.scenario
    t = np.asarray(run.trajectory.t)
    figure = Figure(figsize=(12.0, 8.4), layout="constrained")
    a, b, c = figure.subplots(3, 1, sharex=True, height_ratios=(1.0, 1.0, 1.0))
    names = _links(run)
    for k, (name, style) in enumerate(zip(scenario.pair, ("--", "-"), strict=True)):
        q, v = run.series(name)
        color = FIRST if k == 0 else SECOND
        label = f"{name} ({names[k]}, {'driven' if _driven(run, name) else 'passive'})"
        a.plot(t, q, ls=style, color=color, linewidth=1.1, label=label)
        b.plot(t, v, ls=style, color=color, linewidth=1.1, label=label)
    _time_axes(a, t, "angle (rad)", "a)")
    _time_axes(b, t, "angular velocity (rad/s)", "b)")
    _time_axes(c, t, "", "c)")
    _phase_axes(c, run)
    for ax in (a, b):
        ax.axvspan(*run.sync.window, color="#000000", alpha=0.06, zorder=0)
    a.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), fontsize=8, framealpha=0.9)
    c.set_xlabel("time (s)")
    driven = [n for n in scenario.coords if _driven(run, n)]
    figure.suptitle(
        f"{scenario.label} (exochain, {scenario.model}): {scenario.title}\n"
        f"{_summary(run)}; driven: {', '.join(driven) or 'none'}",
        fontsize=10,
    )
    figure.supxlabel(CAPTION, fontsize=7.5, color="#333333")
    return figure


def scenario_png(run: RunLike) -> bytes:
    """PNG bytes of `scenario_figure`."""
    return png_bytes(scenario_figure(run))


def phase_plot(run: RunLike) -> PhasePlot:
    """A small PNG of the phase difference alone (a playback's overlay), with its time axis."""
    figure = Figure(figsize=(6.4, 2.4), layout="constrained")
    ax = figure.subplots()
    _phase_axes(ax, run)
    t0, t1 = float(run.trajectory.t[0]), float(run.trajectory.t[-1])
    ax.set_xlim(t0, t1)
    ax.set_xlabel("time (s)")
    ax.grid(True, color="#dddddd", linewidth=0.6)
    s = run.sync
    measured = f"{s.mode.value} over {s.window[0]:.4g}-{s.window[1]:.4g} s"
    ax.set_title(
        f"{run.scenario.label}: {measured} (claim: {run.scenario.claim.mode.value})", fontsize=8
    )
    png = png_bytes(figure, dpi=90.0)  # draws: the layout is final from here on
    box = ax.get_position()
    return PhasePlot(png, float(box.x0), float(box.x1), t0, t1)


def phase_png(run: RunLike) -> bytes:
    """The PNG of `phase_plot` alone."""
    return phase_plot(run).png
