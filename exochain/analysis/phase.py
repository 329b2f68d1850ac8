"""The phase of an oscillating coordinate, and circular measures of a phase difference.

Phases are unwrapped, in rad, ``-pi/2`` at an upward mean crossing (``q = mean``, ``v > 0``)
of a sine: ``fundamental`` is the phase of q's first harmonic (the default of
`exochain.analysis.sync.analyze`), ``state`` is ``atan2(-v / omega, q - mean)``, ``marker``
adds ``2 pi`` per upward crossing and is linear in between, ``hilbert`` is the angle of the
analytic signal of the detrended q. `PHASES` maps each method's name to its function.

Only ``fundamental`` is blind to the waveform: a harmonic (``cos(wt) + a cos(2wt)``) makes the
state and Hilbert phases of a signal ripple within each cycle, so that two perfectly locked
signals of different shapes show a wobbling phase difference (state: R = 0.79 for a = 0.5, 0.71
for a = 0.6), and shifts its mean crossings, so that the marker phase of such a pair is offset
by a constant (21 deg for a = 0.5) though their fundamentals are in phase.
Crossings count only after q has left a band of half its standard deviation (0.35 of a sine's
amplitude), so noise up to a tenth of the amplitude rarely fakes a cycle, and are located by a
line fitted through the samples inside the band. The mean is taken over whole cycles: over N
cycles plus a part it is biased by up to ``A / (pi N)``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import cumulative_trapezoid, trapezoid
from scipy.signal import detrend, hilbert, savgol_filter

from exochain.errors import ParameterError

FloatArray = NDArray[np.float64]

_HYSTERESIS = 0.5  # crossing band half-width, in standard deviations of q
_MIN_CYCLES = 2  # full cycles a record must contain


def signal(t: ArrayLike, q: ArrayLike, name: str) -> tuple[FloatArray, FloatArray]:
    """Check a time vector and a signal sampled on it; return them as float arrays."""
    t_arr = np.asarray(t, dtype=float)
    q_arr = np.asarray(q, dtype=float)
    if t_arr.ndim != 1 or t_arr.size < 8:
        raise ParameterError(f"t has shape {t_arr.shape}; 1-D with 8+ samples accepted")
    if q_arr.shape != t_arr.shape:
        raise ParameterError(f"{name} has shape {q_arr.shape}; t's shape {t_arr.shape} accepted")
    for label, arr in (("t", t_arr), (name, q_arr)):
        if not np.all(np.isfinite(arr)):
            raise ParameterError(f"{label} has non-finite values; finite values accepted")
    if np.any(np.diff(t_arr) <= 0):
        raise ParameterError("t is not strictly increasing; strictly increasing times accepted")
    return t_arr, q_arr


def _uniform_step(t: FloatArray, user: str) -> float:
    """Return the sample step of t, which must be uniform (within 0.1 %)."""
    steps = np.diff(t)
    step = float(steps.mean())
    if np.max(np.abs(steps - step)) > 1e-3 * step:
        raise ParameterError(f"t is not uniformly sampled; {user} accepts uniform t only")
    return step


def _upward_crossings(t: FloatArray, x: FloatArray) -> FloatArray:
    """Times where the centred signal x rises through zero after having left a hysteresis band."""
    band = _HYSTERESIS * float(np.std(x))
    side = np.where(x > band, 1, np.where(x < -band, -1, 0))
    outside = np.flatnonzero(side)
    rises = np.flatnonzero((side[outside[:-1]] == -1) & (side[outside[1:]] == 1))
    crossings = []  # a line fit from the last sample below to the first above averages noise
    for lo, hi in zip(outside[rises], outside[rises + 1], strict=True):
        slope, intercept = np.polyfit(t[lo : hi + 1] - t[lo], x[lo : hi + 1], 1)
        crossings.append(t[lo] + np.clip(-intercept / slope, 0.0, t[hi] - t[lo]))
    return np.asarray(crossings, dtype=float)


def centred_crossings(t: FloatArray, q: FloatArray, name: str) -> tuple[FloatArray, FloatArray]:
    """Return q minus its mean over whole cycles, and its upward mean crossing times (s)."""
    x = q - q.mean()
    crossings = _upward_crossings(t, x)
    if crossings.size > _MIN_CYCLES:
        span = (t >= crossings[0]) & (t <= crossings[-1])
        x = q - trapezoid(q[span], t[span]) / (t[span][-1] - t[span][0])
        crossings = _upward_crossings(t, x)
    if crossings.size <= _MIN_CYCLES:
        cycles = max(crossings.size - 1, 0)
        raise ParameterError(f"{name} has {cycles} full cycle(s); at least {_MIN_CYCLES} accepted")
    return x, crossings


def wrap(angles: ArrayLike) -> FloatArray:
    """Wrap angles (rad) into (-pi, pi]."""
    wrapped = np.pi - np.mod(np.pi - np.asarray(angles, dtype=float), 2 * np.pi)
    # np.mod can round up to 2 pi for tiny negative arguments, which would give -pi.
    return np.where(wrapped <= -np.pi, np.pi, wrapped)


def state_phase(t: ArrayLike, q: ArrayLike, v: ArrayLike | None = None) -> FloatArray:
    """State-space phase ``atan2(-v / omega, q - mean)``, unwrapped, rad, shape (n_t,).

    Args:
        t: (n_t,) strictly increasing times, s.
        q: (n_t,) the oscillating coordinate (any unit), at least two full cycles.
        v: (n_t,) its rate, units of q per s. If None, a cubic Savitzky-Golay derivative over a
            quarter period (t must be uniform): it differentiates a sine to better than 0.1 % while
            averaging the noise that finite differences amplify by ``1 / dt``.

    Raises:
        ParameterError: Bad shapes or values, too short a record, non-uniform t without v.
    """
    t_arr, q_arr = signal(t, q, "q")
    x, crossings = centred_crossings(t_arr, q_arr, "q")
    period = float(np.diff(crossings).mean())
    if v is None:
        step = _uniform_step(t_arr, "state_phase without v")
        length = max(5, round(period / (4 * step)) | 1)
        v_arr = savgol_filter(q_arr, length, 3, deriv=1, delta=step)
    else:
        v_arr = signal(t_arr, v, "v")[1]
    return np.unwrap(np.arctan2(-v_arr * period / (2 * np.pi), x))


def fundamental_phase(t: ArrayLike, q: ArrayLike) -> FloatArray:
    """Phase of q's fundamental (first harmonic), unwrapped, rad, shape (n_t,).

    With ``omega = 2 pi / T`` from the mean period T between upward mean crossings, the phase
    is ``omega t + arg <(q - mean) exp(-i omega t)>``, the average taken over one period
    centred on t. Over exactly one period the average removes the mean and every harmonic of
    a T-periodic signal, so ``A cos(omega t + theta) + harmonics`` has phase ``omega t +
    theta`` whatever its shape. A frequency that wanders by a fraction eps from 1 / T leaks
    a ripple of order eps rad; noise is averaged over a period.

    Args:
        t: (n_t,) strictly increasing times, s (the average integrates by trapezoids, so t
            need not be uniform).
        q: (n_t,) the oscillating coordinate, at least two full cycles.

    Returns:
        (n_t,) phase, rad; NaN within half a period of either end.
    """
    t_arr, q_arr = signal(t, q, "q")
    x, crossings = centred_crossings(t_arr, q_arr, "q")
    period = float(np.diff(crossings).mean())
    omega = 2 * np.pi / period
    s = t_arr - t_arr[0]
    integral = cumulative_trapezoid(x * np.exp(-1j * omega * s), s, initial=0.0)
    lo, hi = s - period / 2, s + period / 2
    inside = (lo >= 0.0) & (hi <= s[-1])
    phase = np.full(t_arr.shape, np.nan)
    if np.count_nonzero(inside) >= 2:
        mean = _interp(hi[inside], s, integral) - _interp(lo[inside], s, integral)
        phase[inside] = np.unwrap(omega * s[inside] + np.angle(mean))
    return phase


def _interp(at: FloatArray, s: FloatArray, values: np.ndarray) -> np.ndarray:
    """Complex ``values`` sampled at ``s``, linearly interpolated at ``at``."""
    return np.interp(at, s, values.real) + 1j * np.interp(at, s, values.imag)


def marker_phase(t: ArrayLike, q: ArrayLike) -> FloatArray:
    """Marker phase, ``-pi/2 + 2 pi k`` at the k-th upward mean crossing, linear in between.

    Args:
        t: (n_t,) strictly increasing times, s.
        q: (n_t,) the oscillating coordinate, at least two full cycles.

    Returns:
        (n_t,) phase, rad; NaN before the first and after the last crossing.
    """
    t_arr, q_arr = signal(t, q, "q")
    crossings = centred_crossings(t_arr, q_arr, "q")[1]
    marks = -np.pi / 2 + 2 * np.pi * np.arange(crossings.size)
    return np.interp(t_arr, crossings, marks, left=np.nan, right=np.nan)


def hilbert_phase(t: ArrayLike, q: ArrayLike, *, trim: float = 0.1) -> FloatArray:
    """Hilbert phase, the angle of the analytic signal of the linearly detrended q, unwrapped.

    Args:
        t: (n_t,) uniformly sampled times, s.
        q: (n_t,) the oscillating coordinate.
        trim: Fraction of the record, in [0, 0.5), set to NaN at each end, where the periodic
            extension implied by the FFT distorts the phase for about a cycle.

    Returns:
        (n_t,) phase, rad; NaN over the trimmed edges.
    """
    t_arr, q_arr = signal(t, q, "q")
    if not 0 <= trim < 0.5:
        raise ParameterError(f"trim={trim!r} is out of range; a fraction in [0, 0.5) is accepted")
    _uniform_step(t_arr, "hilbert_phase")
    phase = np.unwrap(np.angle(hilbert(detrend(q_arr))))
    n_trim = round(trim * q_arr.size)
    phase[:n_trim] = phase[q_arr.size - n_trim :] = np.nan
    return phase


def _state(t: FloatArray, q: FloatArray, v: FloatArray | None, *, trim: float) -> FloatArray:
    return state_phase(t, q, v)


def _fundamental(t: FloatArray, q: FloatArray, v: FloatArray | None, *, trim: float) -> FloatArray:
    return fundamental_phase(t, q)


def _marker(t: FloatArray, q: FloatArray, v: FloatArray | None, *, trim: float) -> FloatArray:
    return marker_phase(t, q)


def _hilbert(t: FloatArray, q: FloatArray, v: FloatArray | None, *, trim: float) -> FloatArray:
    return hilbert_phase(t, q, trim=trim)


PHASES: dict[str, Callable[..., FloatArray]] = {
    "fundamental": _fundamental,
    "state": _state,
    "marker": _marker,
    "hilbert": _hilbert,
}
"""Each phase method by name, called as ``PHASES[method](t, q, v, trim=trim)`` (q's rate v,
or None, serves the state phase only; ``trim``, the Hilbert phase's edge fraction)."""


def phase_difference(phase1: ArrayLike, phase2: ArrayLike) -> FloatArray:
    """Return ``wrap(phase1 - phase2)`` into (-pi, pi], rad; NaN where either phase is NaN."""
    p1 = np.asarray(phase1, dtype=float)
    p2 = np.asarray(phase2, dtype=float)
    if p1.shape != p2.shape:
        raise ParameterError(f"phase2 has shape {p2.shape}; phase1's {p1.shape} accepted")
    return wrap(p1 - p2)


def _resultant(angles: ArrayLike) -> complex:
    """Mean of ``exp(i angle)`` over the finite angles."""
    a = np.asarray(angles, dtype=float).ravel()
    a = a[np.isfinite(a)]
    if a.size == 0:
        raise ParameterError("angles has no finite value; at least one finite angle accepted")
    return complex(np.mean(np.exp(1j * a)))


def circular_mean(angles: ArrayLike) -> float:
    """Circular mean (rad, in (-pi, pi]) of angles (rad, NaN ignored); arbitrary if R is near 0."""
    return float(wrap(np.angle(_resultant(angles))))


def locking_value(dphi: ArrayLike) -> float:
    """Phase-locking value ``|<exp(i dphi)>|`` in [0, 1] of phase differences (rad, NaN ignored)."""
    return abs(_resultant(dphi))


def frequency(t: ArrayLike, q: ArrayLike) -> float:
    """Mean frequency (Hz) from the upward mean crossings of q over times t (s)."""
    t_arr, q_arr = signal(t, q, "q")
    return 1.0 / float(np.diff(centred_crossings(t_arr, q_arr, "q")[1]).mean())


def amplitude(t: ArrayLike, q: ArrayLike) -> float:
    """Half peak-to-peak of q (units of q) over times t (s); noise inflates it by 2 to 3 sigma."""
    return float(np.ptp(signal(t, q, "q")[1])) / 2
