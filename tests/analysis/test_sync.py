"""Sync measures on synthetic signals with known phases, frequencies and amplitudes."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from exochain.analysis.phase import (
    amplitude,
    frequency,
    phase_difference,
    state_phase,
)
from exochain.analysis.sync import METHODS, SyncMode, analyze
from exochain.errors import ParameterError

FS = 100.0  # Hz, sampling rate of the synthetic records


def times(duration: float = 30.0) -> np.ndarray:
    return np.arange(0.0, duration, 1.0 / FS)


def angle_error(a: np.ndarray | float, b: np.ndarray | float) -> np.ndarray:
    """Wrapped difference a - b of angles in rad, in [-pi, pi]."""
    return np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b))))


def expected_mode(dphi: float) -> SyncMode:
    if abs(angle_error(dphi, 0.0)) < math.radians(20.0):
        return SyncMode.IN_PHASE
    if abs(angle_error(dphi, math.pi)) < math.radians(20.0):
        return SyncMode.ANTI_PHASE
    return SyncMode.LOCKED


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize(
    ("dphi", "mode"),
    [
        (0.0, SyncMode.IN_PHASE),
        (math.pi, SyncMode.ANTI_PHASE),
        (math.pi / 3, SyncMode.LOCKED),
        (-math.pi / 3, SyncMode.LOCKED),
    ],
)
def test_known_phase_difference(method: str, dphi: float, mode: SyncMode) -> None:
    t = times()
    w = 2 * math.pi * 1.2
    # Offsets check that the mean is removed; the record is not a whole number of cycles.
    q1 = 0.1 + 0.4 * np.cos(w * t + dphi)
    q2 = -0.05 + 0.25 * np.cos(w * t)
    result = analyze(t, q1, q2, method=method)
    assert result.mode is mode
    assert result.method == method
    np.testing.assert_allclose(
        angle_error(math.radians(result.phase_difference_deg), dphi), 0.0, atol=math.radians(0.5)
    )
    np.testing.assert_allclose(result.locking_value, 1.0, atol=2e-3)
    np.testing.assert_allclose(result.frequency_hz, (1.2, 1.2), rtol=1e-3)
    np.testing.assert_allclose(result.amplitude, (0.4, 0.25), rtol=1e-3)
    np.testing.assert_allclose(result.amplitude_ratio, 1.6, rtol=2e-3)
    np.testing.assert_allclose(result.window, (t[-1] * 2 / 3, t[-1]), atol=1e-9)
    # Locked from the start: reported once the smoothed phases are defined (after the first
    # crossing, or the trimmed Hilbert edge, plus half a period).
    assert result.time_to_sync_s is not None
    assert result.time_to_sync_s <= 0.1 * t[-1] + 0.5 / 1.2 + 0.02


@pytest.mark.parametrize("method", METHODS)
def test_random_phase_differences(method: str) -> None:
    rng = np.random.default_rng(20240611)
    t = times()
    for _ in range(6):
        dphi = rng.uniform(-math.pi, math.pi)
        f = rng.uniform(0.5, 2.0)
        a1, a2 = rng.uniform(0.2, 1.5, size=2)
        offset = rng.uniform(0.0, 2 * math.pi)
        q1 = a1 * np.sin(2 * math.pi * f * t + offset + dphi)
        q2 = a2 * np.sin(2 * math.pi * f * t + offset)
        result = analyze(t, q1, q2, method=method)
        np.testing.assert_allclose(
            angle_error(math.radians(result.phase_difference_deg), dphi), 0.0, atol=math.radians(1)
        )
        assert -180.0 < result.phase_difference_deg <= 180.0
        assert result.mode is expected_mode(dphi)
        np.testing.assert_allclose(result.locking_value, 1.0, atol=5e-3)
        np.testing.assert_allclose(result.frequency_hz, (f, f), rtol=2e-3)
        np.testing.assert_allclose(result.amplitude, (a1, a2), rtol=2e-3)


@pytest.mark.parametrize(
    ("method", "atol_deg"), [("state", 1.0), ("marker", 1.5), ("hilbert", 1.0)]
)
@pytest.mark.parametrize("dphi", [math.pi, math.pi / 3])
def test_noisy_signals(method: str, atol_deg: float, dphi: float) -> None:
    rng = np.random.default_rng(5)
    t = times(40.0)
    w = 2 * math.pi * 0.9
    sigma = 0.05  # 5 % of the unit amplitude
    q1 = np.cos(w * t + dphi) + sigma * rng.standard_normal(t.size)
    q2 = np.cos(w * t) + sigma * rng.standard_normal(t.size)
    result = analyze(t, q1, q2, method=method)
    assert result.mode is expected_mode(dphi)
    np.testing.assert_allclose(
        angle_error(math.radians(result.phase_difference_deg), dphi),
        0.0,
        atol=math.radians(atol_deg),  # markers see the noise once per cycle only
    )
    assert result.locking_value > 0.98
    np.testing.assert_allclose(result.frequency_hz, (0.9, 0.9), rtol=3e-3)
    # Half peak-to-peak picks up the extreme noise samples: a bias of a few sigma.
    np.testing.assert_allclose(result.amplitude, (1.0, 1.0), rtol=0, atol=5 * sigma)
    np.testing.assert_allclose(frequency(t, q1), 0.9, rtol=3e-3)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize(("sigma", "atol"), [(0.0, 0.3), (0.05, 1.5)])
def test_time_to_sync_of_a_relaxing_transient(method: str, sigma: float, atol: float) -> None:
    rng = np.random.default_rng(11)
    t = times(40.0)
    tau = 3.0  # s, the phase difference relaxes from 90 deg to 180 deg
    dphi = math.pi - math.pi / 2 * np.exp(-t / tau)
    w = 2 * math.pi * 1.0
    q1 = np.cos(w * t + dphi) + sigma * rng.standard_normal(t.size)
    q2 = np.cos(w * t) + sigma * rng.standard_normal(t.size)
    result = analyze(t, q1, q2, method=method)
    assert result.mode is SyncMode.ANTI_PHASE
    np.testing.assert_allclose(abs(result.phase_difference_deg), 180.0, atol=1.0)
    # Last exit from the 10 deg band: 90 exp(-t / tau) = 10. Noise of a few deg on the
    # phase difference moves that exit by about tau * noise / 10 deg.
    assert result.time_to_sync_s is not None
    np.testing.assert_allclose(result.time_to_sync_s, tau * math.log(9.0), atol=atol)
    early = analyze(t, q1, q2, method=method, window=(4.0, 6.0))  # true dphi 156 to 168 deg
    np.testing.assert_allclose(abs(early.phase_difference_deg), 162.5, atol=3.0)
    assert early.window == (4.0, 6.0)


@pytest.mark.parametrize("method", METHODS)
def test_decaying_signals_are_decayed(method: str) -> None:
    t = times(40.0)
    w = 2 * math.pi * 1.0
    envelope = np.exp(-t / 4.0)
    result = analyze(t, envelope * np.cos(w * t), envelope * np.cos(w * t + 3.0), method=method)
    assert result.mode is SyncMode.DECAYED
    assert result.time_to_sync_s is None
    assert math.isnan(result.phase_difference_deg) and math.isnan(result.locking_value)
    np.testing.assert_allclose(result.amplitude, np.exp(-result.window[0] / 4.0), rtol=0.2)
    # One link at rest is enough: its phase is undefined.
    steady = analyze(t, np.cos(w * t), envelope * np.cos(w * t), method=method)
    assert steady.mode is SyncMode.DECAYED
    # A slow decay (to about half over the record) still shows the anti-phase lock, as in the
    # paper's damped oscillations (Fig. 4).
    slow = np.exp(-t / 40.0)
    damped = analyze(t, slow * np.cos(w * t), -slow * np.cos(w * t), method=method)
    assert damped.mode is SyncMode.ANTI_PHASE
    np.testing.assert_allclose(abs(damped.phase_difference_deg), 180.0, atol=1.0)


@pytest.mark.parametrize("method", METHODS)
def test_different_frequencies_are_not_synchronized(method: str) -> None:
    t = times(30.0)
    result = analyze(
        t, np.cos(2 * math.pi * 1.0 * t), np.cos(2 * math.pi * 1.37 * t), method=method
    )
    assert result.mode is SyncMode.NOT_SYNCHRONIZED
    assert result.locking_value < 0.3
    assert result.time_to_sync_s is None
    np.testing.assert_allclose(result.frequency_hz, (1.0, 1.37), rtol=2e-3)


@pytest.mark.parametrize("method", METHODS)
def test_slow_drift_is_not_synchronized(method: str) -> None:
    t = times(30.0)
    result = analyze(
        t, np.cos(2 * math.pi * 1.0 * t), np.cos(2 * math.pi * 1.01 * t), method=method
    )
    # The drift of 36 deg over the 10 s window keeps R high, the drift test catches it.
    assert result.locking_value > 0.9
    assert result.mode is SyncMode.NOT_SYNCHRONIZED


@pytest.mark.parametrize("method", METHODS)
def test_anti_phase_is_not_called_unsynchronized(method: str) -> None:
    t = times(30.0)
    q1 = 0.6 * np.sin(2 * math.pi * 0.7 * t)
    q2 = -q1
    dphi = phase_difference(state_phase(t, q1), state_phase(t, q2))
    kuramoto = np.abs(np.cos(dphi / 2))
    np.testing.assert_allclose(kuramoto, 0.0, atol=1e-3)  # the order parameter says "none"
    result = analyze(t, q1, q2, method=method)
    assert result.mode is SyncMode.ANTI_PHASE
    np.testing.assert_allclose(result.locking_value, 1.0, atol=1e-6)
    np.testing.assert_allclose(result.amplitude_ratio, 1.0, rtol=1e-9)


def test_amplitude_and_amplitude_ratio() -> None:
    t = times(20.0)
    w = 2 * math.pi * 1.5
    q1 = 1.0 + 2.0 * np.cos(w * t)
    q2 = 0.5 * np.cos(w * t + math.pi)
    np.testing.assert_allclose(amplitude(t, q1), 2.0, rtol=1e-3)
    np.testing.assert_allclose(amplitude(t, q2), 0.5, rtol=1e-3)
    result = analyze(t, q1, q2, method="marker")
    np.testing.assert_allclose(result.amplitude_ratio, 4.0, rtol=1e-3)
    np.testing.assert_allclose(frequency(t, q1), 1.5, rtol=1e-5)


def test_default_window_spans_at_least_the_slowest_period() -> None:
    t = times(2.9)  # 2 full cycles from t = 0.1 s: a third of the record is under a period
    q = np.sin(2 * math.pi * 1.0 * (t - 0.1))
    result = analyze(t, q, q)
    np.testing.assert_allclose(result.window[1] - result.window[0], 1.0, rtol=1e-3)
    assert result.mode is SyncMode.IN_PHASE


def test_time_to_sync_is_none_without_a_whole_defined_period() -> None:
    t = times(10.0)
    q = np.cos(2 * math.pi * t)
    # trim=0.45 leaves one period of Hilbert phase: too little to smooth over a period.
    result = analyze(t, q, -q, method="hilbert", trim=0.45, window=(4.5, 5.5))
    assert result.mode is SyncMode.ANTI_PHASE
    assert result.time_to_sync_s is None
    wider = analyze(t, q, -q, method="hilbert", trim=0.4, window=(4.5, 5.5))
    np.testing.assert_allclose(wider.time_to_sync_s, 4.0 + 0.5, atol=0.02)


def test_non_uniform_sampling() -> None:
    rng = np.random.default_rng(3)
    t = np.sort(rng.uniform(0.0, 20.0, 3000))
    w = 2 * math.pi * 1.0
    q1, q2 = np.cos(w * t), np.cos(w * t + 1.0)
    v1, v2 = -w * np.sin(w * t), -w * np.sin(w * t + 1.0)
    for result in (
        analyze(t, q1, q2, v1=v1, v2=v2, method="state"),
        analyze(t, q1, q2, method="marker"),
        analyze(t, q1, q2),  # the fundamental phase integrates by trapezoids: any sampling
    ):
        assert result.mode is SyncMode.LOCKED
        np.testing.assert_allclose(result.phase_difference_deg, -math.degrees(1.0), atol=0.5)
    with pytest.raises(ParameterError, match="uniform"):
        analyze(t, q1, q2, method="hilbert")
    with pytest.raises(ParameterError, match="uniform"):
        analyze(t, q1, q2, method="state")


def test_result_to_dict_is_json_ready() -> None:
    t = times(20.0)
    q = np.cos(2 * math.pi * t)
    locked = analyze(t, q, -q)
    data = json.loads(json.dumps(locked.to_dict(), allow_nan=False))
    assert data["mode"] == "anti-phase"
    assert data["method"] == "fundamental"
    assert isinstance(data["frequency_hz"], list) and len(data["window"]) == 2
    assert set(data) == {f.name for f in dataclasses.fields(locked)}
    decayed = analyze(t, q * np.exp(-t / 3.0), q)
    data = json.loads(json.dumps(decayed.to_dict(), allow_nan=False))
    assert data["mode"] == "decayed"
    assert data["phase_difference_deg"] is None and data["time_to_sync_s"] is None
    with pytest.raises(dataclasses.FrozenInstanceError):
        locked.mode = SyncMode.LOCKED  # type: ignore[misc]
    assert SyncMode("not synchronized") is SyncMode.NOT_SYNCHRONIZED


T = times(20.0)
Q = np.cos(2 * math.pi * T)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"q2": Q[:-1]}, "q2 has shape"),
        ({"q1": np.vstack([Q, Q])}, "q1 has shape"),
        ({"t": np.where(T > 5, np.nan, T)}, "t has non-finite"),
        ({"q1": np.where(T > 5, np.inf, Q)}, "q1 has non-finite"),
        ({"t": T[::-1]}, "t is not strictly increasing"),
        ({"t": T[:150], "q1": Q[:150], "q2": Q[:150]}, "full cycle"),
        ({"q2": np.zeros_like(Q)}, "q2 has 0 full cycle"),
        ({"method": "fourier"}, "method='fourier'"),
        ({"window": (15.0, 25.0)}, "window="),
        ({"window": (10.0, 10.5)}, "window="),
        ({"window": (12.0, 11.0)}, "window="),
        ({"tolerance_deg": 0.0}, "tolerance_deg"),
        ({"tolerance_deg": 120.0}, "tolerance_deg"),
        ({"min_locking": 1.5}, "min_locking"),
        ({"decay_fraction": 1.0}, "decay_fraction"),
        ({"sync_band_deg": 0.0}, "sync_band_deg"),
        ({"method": "hilbert", "trim": 0.6}, "trim"),
        ({"method": "hilbert", "trim": 0.45}, "no defined 'hilbert' phase"),
        ({"v1": Q[:10]}, "v1 has shape"),
    ],
)
def test_bad_inputs_raise_parameter_error(kwargs: dict, match: str) -> None:
    args = {"t": T, "q1": Q, "q2": Q, **kwargs}
    with pytest.raises(ParameterError, match=match) as info:
        analyze(args.pop("t"), args.pop("q1"), args.pop("q2"), **args)
    assert "\n" not in str(info.value)
    assert isinstance(info.value, ValueError)


@pytest.mark.parametrize("harmonic", [0.3, 0.5, 0.6, 1.0])
@pytest.mark.parametrize("dphi", [0.0, math.pi, 1.0])
def test_the_default_is_blind_to_the_waveform(harmonic: float, dphi: float) -> None:
    # q2 = the fundamental of q1 shifted by dphi, plus a second (and a third) harmonic: a
    # perfectly locked pair of different shapes. The phase of a signal is that of its
    # fundamental, so the pair is locked at dphi with R = 1 whatever the harmonics.
    t = times(30.0)
    w = 2 * math.pi * 0.8
    q1 = np.cos(w * t + dphi)
    q2 = 0.4 * (np.cos(w * t) + harmonic * np.cos(2 * w * t + 1.0) + 0.2 * np.sin(3 * w * t))
    result = analyze(t, q1, q2)
    assert result.method == "fundamental"
    assert result.mode is expected_mode(dphi)
    np.testing.assert_allclose(result.locking_value, 1.0, atol=1e-4)
    np.testing.assert_allclose(
        angle_error(math.radians(result.phase_difference_deg), dphi), 0.0, atol=math.radians(0.1)
    )
    np.testing.assert_allclose(result.frequency_hz, (0.8, 0.8), rtol=1e-4)


def test_the_state_phase_is_not_blind_to_the_waveform() -> None:
    # What the default avoids: the state phase of q2 ripples within each cycle, so the pair
    # of the test above (dphi = 0, harmonic 0.5) is called not synchronized.
    t = times(30.0)
    w = 2 * math.pi * 0.8
    q1 = np.cos(w * t)
    q2 = np.cos(w * t) + 0.5 * np.cos(2 * w * t + 1.0)
    result = analyze(t, q1, q2, method="state")
    assert result.mode is SyncMode.NOT_SYNCHRONIZED and result.locking_value < 0.9
    assert analyze(t, q1, q2).mode is SyncMode.IN_PHASE
