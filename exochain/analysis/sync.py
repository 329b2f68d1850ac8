"""Phase synchronization of two oscillating coordinates, e.g. two legs on a common moving base.

The phases come from `exochain.analysis.phase`, by default the phase of each signal's
fundamental, which two locked signals of different waveforms share (a relay-driven leg is not
a sine; its harmonics make the state, Hilbert and marker phases call such a pair unlocked or
offset). :func:`analyze` classifies a pair over a
window (default: the last third of the record, or the last period of the slower link if
longer) from ``dphi = wrap(phase1 - phase2)``:

- ``decayed`` if either link's half peak-to-peak in the window is below ``decay_fraction`` (5 %)
  of that in an equally long window at the start (relative, so it suits rad, deg or m);
- ``not synchronized`` if ``R = |<exp(i dphi)>|`` is below ``min_locking`` (0.9: a circular
  spread of about 26 deg), or if the phase rates drift apart by more than ``tolerance_deg``
  over the window (a slow drift keeps R high over a short window);
- else ``in-phase``, ``anti-phase`` or ``locked`` (at another angle) by the circular mean of
  dphi, within ``tolerance_deg`` (20 deg) of 0 or pi. R of the difference is used, never the
  Kuramoto order parameter ``|cos(dphi / 2)|``, which is 0 for a perfect anti-phase lock.

The time to synchronization is the last time dphi, smoothed over one period (against noise and
the ripple of non-sinusoidal motion), leaves ``sync_band_deg`` (10 deg) of its final mean.
"""

from __future__ import annotations

import enum
import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from exochain.analysis.phase import (
    PHASES,
    FloatArray,
    centred_crossings,
    circular_mean,
    locking_value,
    phase_difference,
    signal,
    wrap,
)
from exochain.errors import ParameterError

METHODS = tuple(PHASES)  # the default, "fundamental", first


class SyncMode(enum.StrEnum):
    """The synchronization mode of two oscillating coordinates."""

    IN_PHASE = "in-phase"
    ANTI_PHASE = "anti-phase"
    LOCKED = "locked"
    NOT_SYNCHRONIZED = "not synchronized"
    DECAYED = "decayed"


@dataclass(frozen=True)
class SyncResult:
    """The synchronization of two coordinates over an analysis window.

    Attributes:
        mode: The classification (see the module notes).
        phase_difference_deg: Circular mean of ``phase1 - phase2`` in the window, deg, in
            (-180, 180]; NaN (as are the locking value and frequencies) if decayed.
        locking_value: ``R = |<exp(i dphi)>|`` over the window, in [0, 1].
        time_to_sync_s: Seconds from ``t[0]`` until the smoothed phase difference stays in the
            band around its final mean (or is first defined); None if not locked at the end.
        frequency_hz: Mean phase rate of each link over the window, Hz.
        amplitude: Half peak-to-peak of each link over the window, units of ``q``.
        amplitude_ratio: ``amplitude[0] / amplitude[1]`` (NaN if link 2 is at rest).
        method: The phase method, one of :data:`METHODS`.
        window: (start, end) of the analysis window, s.
    """

    mode: SyncMode
    phase_difference_deg: float
    locking_value: float
    time_to_sync_s: float | None
    frequency_hz: tuple[float, float]
    amplitude: tuple[float, float]
    amplitude_ratio: float
    method: str
    window: tuple[float, float]

    def to_dict(self) -> dict[str, Any]:
        """Return the result as JSON-ready plain types: mode as its value, NaN as None."""

        def plain(value: Any) -> Any:
            if isinstance(value, tuple):
                return [plain(item) for item in value]
            return None if isinstance(value, float) and math.isnan(value) else value

        return {**{k: plain(v) for k, v in asdict(self).items()}, "mode": self.mode.value}


def _window(
    t: FloatArray, window: tuple[float, float] | None, period: float
) -> tuple[float, float]:
    """The analysis window (s): as given (checked), or the default."""
    start, end = float(t[0]), float(t[-1])
    if window is None:
        return end - max((end - start) / 3, period), end
    w0, w1 = (float(w) for w in window)
    if not (start <= w0 < w1 <= end and w1 - w0 >= period):
        accepted = f"(start, end) in [{start:.6g}, {end:.6g}] s, at least {period:.6g} s long"
        raise ParameterError(f"window={window!r} is invalid; {accepted} accepted")
    return w0, w1


def _time_to_sync(
    t: FloatArray, dphi: FloatArray, mean: float, period: float, band: float
) -> float | None:
    """Seconds from t[0] until the one-period moving circular mean of dphi stays in the band."""
    valid = np.isfinite(dphi)
    z = np.where(valid, np.exp(1j * np.where(valid, dphi, 0.0)), 0.0)
    z_sum = np.concatenate(([0.0], np.cumsum(z)))
    n_invalid = np.concatenate(([0], np.cumsum(~valid)))
    lo = np.searchsorted(t, t - period / 2, side="left")
    hi = np.searchsorted(t, t + period / 2, side="right")
    deviation = np.abs(wrap(np.angle(z_sum[hi] - z_sum[lo]) - mean))
    deviation[n_invalid[hi] > n_invalid[lo]] = np.nan
    defined = np.flatnonzero(np.isfinite(deviation))
    outside = np.flatnonzero(deviation > band)
    if defined.size == 0 or (outside.size and outside[-1] >= defined[-1]):
        return None  # never defined over a whole period, or still outside at the end
    return float(t[outside[-1] + 1 if outside.size else defined[0]] - t[0])


def _mode(
    mean: float, locking: float, drift_deg: float, tolerance_deg: float, min_locking: float
) -> SyncMode:
    """Classify a non-decayed pair from its mean phase difference (rad) and locking value."""
    tolerance = math.radians(tolerance_deg)
    if locking < min_locking or drift_deg > tolerance_deg:
        return SyncMode.NOT_SYNCHRONIZED
    if abs(mean) < tolerance:
        return SyncMode.IN_PHASE
    if abs(float(wrap(mean - np.pi))) < tolerance:
        return SyncMode.ANTI_PHASE
    return SyncMode.LOCKED


def _check_options(
    method: str,
    tolerance_deg: float,
    min_locking: float,
    decay_fraction: float,
    sync_band_deg: float,
) -> None:
    if method not in METHODS:
        raise ParameterError(f"method={method!r} is unknown; one of {', '.join(METHODS)} accepted")
    for name, value, ok, accepted in (
        ("tolerance_deg", tolerance_deg, 0 < tolerance_deg <= 90, "(0, 90]"),
        ("min_locking", min_locking, 0 < min_locking <= 1, "(0, 1]"),
        ("decay_fraction", decay_fraction, 0 <= decay_fraction < 1, "[0, 1)"),
        ("sync_band_deg", sync_band_deg, 0 < sync_band_deg <= 180, "(0, 180]"),
    ):
        if not ok:
            raise ParameterError(f"{name}={value!r} is out of range; {accepted} accepted")


def _signals(
    t: ArrayLike, q1: ArrayLike, q2: ArrayLike, v1: ArrayLike | None, v2: ArrayLike | None
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray | None, FloatArray | None]:
    """The checked time vector, the two coordinates and their rates (None: estimated)."""
    t_arr, x1 = signal(t, q1, "q1")
    x2 = signal(t_arr, q2, "q2")[1]
    v1_arr = None if v1 is None else signal(t_arr, v1, "v1")[1]
    v2_arr = None if v2 is None else signal(t_arr, v2, "v2")[1]
    return t_arr, x1, x2, v1_arr, v2_arr


def analyze(
    t: ArrayLike,
    q1: ArrayLike,
    q2: ArrayLike,
    *,
    v1: ArrayLike | None = None,
    v2: ArrayLike | None = None,
    method: str = "fundamental",
    window: tuple[float, float] | None = None,
    tolerance_deg: float = 20.0,
    min_locking: float = 0.9,
    decay_fraction: float = 0.05,
    sync_band_deg: float = 10.0,
    trim: float = 0.1,
) -> SyncResult:
    """Classify the synchronization of two coordinates (see the module notes for the rules).

    Args:
        t: (n_t,) strictly increasing times, s; uniform for ``hilbert`` and for ``state``
            without velocities.
        q1: (n_t,) coordinate of link 1 (e.g. an angle, rad), at least two full cycles.
        q2: (n_t,) coordinate of link 2.
        v1: (n_t,) rate of q1, used by ``state`` only; estimated if None.
        v2: (n_t,) rate of q2, used by ``state`` only; estimated if None.
        method: Phase method, one of :data:`METHODS`: ``fundamental`` (the default) is the
            only one blind to the waveform (see `exochain.analysis.phase`).
        window: (start, end) analysis window, s, at least one period of the slower link.
        tolerance_deg: Half-width of the in- and anti-phase bands and largest drift, deg, (0, 90].
        min_locking: Smallest locking value of any locked mode, (0, 1].
        decay_fraction: Amplitude fraction, [0, 1), below which a link has decayed.
        sync_band_deg: Band around the final mean for the time to synchronization, deg.
        trim: Edge fraction dropped by the ``hilbert`` method.

    Raises:
        ParameterError: Bad shapes or values, too short a record, an unknown method or option.
    """
    _check_options(method, tolerance_deg, min_locking, decay_fraction, sync_band_deg)
    t_arr, x1, x2, v1_arr, v2_arr = _signals(t, q1, q2, v1, v2)
    # The slower link's period sets the shortest window and the smoothing of dphi.
    cycles = [np.diff(centred_crossings(t_arr, x, n)[1]) for n, x in (("q1", x1), ("q2", x2))]
    period = max(float(c.mean()) for c in cycles)
    w0, w1 = _window(t_arr, window, period)
    in_window = (t_arr >= w0) & (t_arr <= w1)
    start = t_arr <= t_arr[0] + (w1 - w0)
    amps = [float(np.ptp(x[in_window])) / 2 for x in (x1, x2)]
    initial = [float(np.ptp(x[start])) / 2 for x in (x1, x2)]
    mean = locking = math.nan
    rates_hz = [math.nan, math.nan]
    time_to_sync = None
    if any(a < decay_fraction * a0 for a, a0 in zip(amps, initial, strict=True)):
        # A link at rest has no phase (nor crossings, hence marker phases, late in the record).
        mode = SyncMode.DECAYED
    else:
        phase = PHASES[method]
        phases = [phase(t_arr, x, v, trim=trim) for x, v in ((x1, v1_arr), (x2, v2_arr))]
        dphi = phase_difference(*phases)
        selected = in_window & np.isfinite(dphi)
        if np.count_nonzero(selected) < 2:
            msg = f"window=({w0:.6g}, {w1:.6g}) s has no defined {method!r} phase"
            raise ParameterError(f"{msg}; a window away from the undefined edges accepted")
        mean = circular_mean(dphi[selected])
        locking = locking_value(dphi[selected])
        rates_hz = [np.polyfit(t_arr[selected], p[selected], 1)[0] / (2 * np.pi) for p in phases]
        drift_deg = 360.0 * abs(rates_hz[0] - rates_hz[1]) * (w1 - w0)
        mode = _mode(mean, locking, drift_deg, tolerance_deg, min_locking)
        if mode is not SyncMode.NOT_SYNCHRONIZED:
            time_to_sync = _time_to_sync(t_arr, dphi, mean, period, math.radians(sync_band_deg))
    return SyncResult(
        mode=mode,
        phase_difference_deg=math.degrees(mean),
        locking_value=locking,
        time_to_sync_s=time_to_sync,
        frequency_hz=(float(rates_hz[0]), float(rates_hz[1])),
        amplitude=(amps[0], amps[1]),
        amplitude_ratio=amps[0] / amps[1] if amps[1] > 0 else math.nan,
        method=method,
        window=(w0, w1),
    )
