"""Phase estimators and circular measures (exochain.analysis.phase) on synthetic signals."""

from __future__ import annotations

import math

import numpy as np
import pytest

from exochain.analysis.phase import (
    circular_mean,
    frequency,
    fundamental_phase,
    hilbert_phase,
    locking_value,
    marker_phase,
    phase_difference,
    state_phase,
)
from exochain.errors import ParameterError
from tests.analysis.test_sync import FS, Q, T, angle_error, times


def test_state_phase_matches_the_true_phase() -> None:
    t = times(20.37)
    w = 2 * math.pi * 1.0
    true = w * t + 0.7
    q = 2.0 + 0.5 * np.cos(true)
    v = -0.5 * w * np.sin(true)
    np.testing.assert_allclose(angle_error(state_phase(t, q, v), true), 0.0, atol=1e-3)
    estimated = state_phase(t, q)
    # The Savitzky-Golay derivative is exact to 0.1 % inside; its edge fits are cruder.
    np.testing.assert_allclose(angle_error(estimated[50:-50], true[50:-50]), 0.0, atol=2e-3)
    np.testing.assert_allclose(angle_error(estimated, true), 0.0, atol=0.05)
    np.testing.assert_allclose(np.diff(estimated).min(), w / FS, rtol=0.05)  # unwrapped


def test_fundamental_phase_is_the_first_harmonics() -> None:
    t = times(20.37)  # not a whole number of cycles
    w = 2 * math.pi * 1.3
    true = w * t + 0.7
    shapes = (
        np.cos(true),
        np.cos(true) + 0.6 * np.cos(2 * true - 0.4),  # 60 % second harmonic
        np.cos(true) + 0.5 * np.sin(3 * true) + 0.3 * np.cos(5 * true),  # odd harmonics
    )
    half = round(0.5 / 1.3 * FS)
    for q in shapes:
        phase = fundamental_phase(t, 0.2 + q)
        assert np.isnan(phase[: half - 1]).all() and np.isnan(phase[-half + 1 :]).all()
        inside = np.isfinite(phase)
        assert inside.sum() >= t.size - 2 * (half + 1)
        # -pi/2 at the fundamental's upward crossing; one-period average by trapezoids.
        np.testing.assert_allclose(angle_error(phase[inside], true[inside]), 0.0, atol=1e-3)
        np.testing.assert_allclose(np.diff(phase[inside]).min(), w / FS, rtol=1e-2)
    rng = np.random.default_rng(12)
    noisy = fundamental_phase(t, np.cos(true) + 0.1 * rng.standard_normal(t.size))
    inside = np.isfinite(noisy)
    error = angle_error(noisy[inside], true[inside])
    # Averaging N = 77 samples a period leaves a phase noise of sigma / (A sqrt(N / 2)) =
    # 0.016 rad rms (a sample-by-sample estimate would see about 0.1).
    assert np.sqrt(np.mean(error**2)) < 1.5 * 0.1 / np.sqrt(77 / 2)
    assert np.abs(error).max() < 5 * 0.1 / np.sqrt(77 / 2)


def test_marker_phase_is_linear_between_crossings() -> None:
    t = times(10.5)
    w = 2 * math.pi * 0.8
    true = w * t - 1.0
    phase = marker_phase(t, np.cos(true))
    defined = np.isfinite(phase)
    assert not defined[0] and not defined[-1]
    assert defined.sum() > 0.7 * t.size
    np.testing.assert_allclose(angle_error(phase[defined], true[defined]), 0.0, atol=1e-3)
    np.testing.assert_allclose(np.diff(phase[defined]), w / FS, rtol=1e-4)


def test_hilbert_phase_trims_the_edges() -> None:
    t = times(30.0)
    w = 2 * math.pi * 1.1
    true = w * t + 0.3
    phase = hilbert_phase(t, 0.3 * t / 30.0 + np.cos(true), trim=0.2)  # with a linear drift
    n_trim = round(0.2 * t.size)
    assert np.all(np.isnan(phase[:n_trim])) and np.all(np.isnan(phase[-n_trim:]))
    inside = phase[n_trim:-n_trim]
    assert np.all(np.isfinite(inside))
    np.testing.assert_allclose(angle_error(inside, true[n_trim:-n_trim]), 0.0, atol=0.02)
    assert np.isfinite(hilbert_phase(t, np.cos(true), trim=0.0)).all()


def test_phase_difference_wraps_into_half_open_interval() -> None:
    got = phase_difference([math.pi, -math.pi, 3 * math.pi, 0.5 + 4 * math.pi], [0, 0, 0, 0.5])
    np.testing.assert_allclose(got, [math.pi, math.pi, math.pi, 0.0], atol=1e-12)
    rng = np.random.default_rng(9)
    a, b = rng.uniform(-50, 50, size=(2, 1000))
    d = phase_difference(a, b)
    assert np.all(d > -math.pi) and np.all(d <= math.pi)
    np.testing.assert_allclose(np.exp(1j * d), np.exp(1j * (a - b)), atol=1e-12)
    assert np.isnan(phase_difference([np.nan, 1.0], [0.0, 0.0])[0])


def test_circular_mean_and_locking_value() -> None:
    np.testing.assert_allclose(
        angle_error(circular_mean([math.pi - 0.1, 0.1 - math.pi]), math.pi), 0, atol=1e-12
    )
    np.testing.assert_allclose(circular_mean([0.2, np.nan, 0.4]), 0.3, atol=1e-12)
    spread = np.linspace(0, 2 * math.pi, 100, endpoint=False)
    np.testing.assert_allclose(locking_value(spread), 0.0, atol=1e-12)
    np.testing.assert_allclose(locking_value(np.full(10, 2.5)), 1.0, atol=1e-12)
    rng = np.random.default_rng(1)
    jitter = rng.normal(0.0, 0.2, 100_000)  # R = exp(-sigma^2 / 2) for wrapped normal jitter
    np.testing.assert_allclose(locking_value(1.0 + jitter), math.exp(-0.02), atol=5e-3)
    np.testing.assert_allclose(circular_mean(1.0 + jitter), 1.0, atol=5e-3)


def test_bad_inputs_of_the_phase_functions() -> None:
    with pytest.raises(ParameterError, match="phase2 has shape"):
        phase_difference(np.zeros(3), np.zeros(4))
    with pytest.raises(ParameterError, match="no finite value"):
        circular_mean([np.nan, np.nan])
    with pytest.raises(ParameterError, match="t has shape"):
        frequency(T[:5], Q[:5])
    with pytest.raises(ParameterError, match="full cycle"):
        marker_phase(T[:150], Q[:150])
    with pytest.raises(ParameterError, match="trim"):
        hilbert_phase(T, Q, trim=-0.1)
