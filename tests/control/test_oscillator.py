"""The adaptive oscillator alone, fed known signals, against what it must learn and Adler's law.

Signals are integrated with the oscillator's rates by scipy's DOP853 (rtol 1e-9): the errors
below are the oscillator's, not the integration's.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from exochain.control import AdaptiveOscillator
from exochain.errors import ParameterError

OMEGA = 2 * np.pi * 1.0  # rad/s, the signals' fundamental


def learn(osc, theta, t_end, x0=None):
    """Integrate the oscillator fed theta(t) from x0 (default: its initial state)."""
    x0 = osc.initial(()) if x0 is None else x0
    return solve_ivp(
        lambda t, x: osc.rates(x, np.asarray(theta(t))),
        (0.0, t_end),
        x0,
        method="DOP853",
        rtol=1e-9,
        atol=1e-11,
        dense_output=True,
    ).sol


def last_cycle_mean(solution, t, omega, row):
    """Mean of state ``row`` over the cycle ending at t (the harmonics' ripple averages out)."""
    times = np.linspace(t - 2 * np.pi / omega, t, 400)
    return float(np.mean(solution(times)[row]))


def test_sine_frequency_and_amplitude_after_ten_cycles():
    # From omega0 = 0.8 Omega: within 1 % (frequency) and 2 % (amplitude) after 10 cycles.
    osc = AdaptiveOscillator(harmonics=3, omega0=0.8 * OMEGA)
    solution = learn(osc, lambda t: 0.4 * np.sin(OMEGA * t), 10.0)
    omega = last_cycle_mean(solution, 10.0, OMEGA, 3)
    assert abs(omega / OMEGA - 1) < 0.01
    _, _, alpha0, alpha = osc.split(solution(10.0))
    assert abs(alpha[0] / 0.4 - 1) < 0.02
    assert abs(alpha0) < 0.02 * 0.4
    assert np.all(np.abs(alpha[1:]) < 0.02 * 0.4)  # harmonics the signal does not have


def test_sum_of_harmonics_after_forty_cycles():
    # The slowest term, the 3rd harmonic at 1/8 of the fundamental, needs ~40 cycles for 2 %.
    amplitudes = (0.4, 0.15, 0.05)
    offsets = (0.0, 0.7, -1.2)

    def theta(t):
        return 0.1 + sum(
            a * np.sin(i * OMEGA * t + d)
            for i, (a, d) in enumerate(zip(amplitudes, offsets, strict=True), 1)
        )

    osc = AdaptiveOscillator(harmonics=3, omega0=0.8 * OMEGA)
    solution = learn(osc, theta, 40.0)
    assert abs(last_cycle_mean(solution, 40.0, OMEGA, 3) / OMEGA - 1) < 0.01
    _, _, alpha0, alpha = osc.split(solution(40.0))
    np.testing.assert_allclose(alpha, amplitudes, rtol=0.02)
    np.testing.assert_allclose(alpha0, 0.1, rtol=0.02)
    # The estimate reproduces the signal over the last cycle to 2 % of its amplitude.
    times = np.linspace(39.0, 40.0, 200)
    estimate = osc.estimate(solution(times).T)[0]
    assert np.max(np.abs(estimate - theta(times))) < 0.02 * 0.6


def test_frequency_step_is_followed_within_fifteen_cycles():
    # 1 Hz for 20 s, then 1.25 Hz (phase-continuous): within 1 % 15 new cycles later.
    step, fast = 20.0, 1.25 * OMEGA

    def theta(t):
        phase = OMEGA * t if t < step else OMEGA * step + fast * (t - step)
        return 0.4 * np.sin(phase)

    osc = AdaptiveOscillator(harmonics=2, omega0=0.8 * OMEGA)
    t_end = step + 15 * 2 * np.pi / fast
    solution = learn(osc, theta, t_end)
    assert abs(last_cycle_mean(solution, step, OMEGA, 2) / OMEGA - 1) < 0.01
    assert abs(last_cycle_mean(solution, t_end, fast, 2) / fast - 1) < 0.01
    assert abs(osc.split(solution(t_end))[3][0] / 0.4 - 1) < 0.02


def frozen(nu_phi, omega, amplitude_estimate):
    """An oscillator with fixed frequency and amplitudes: its phase alone moves."""
    osc = AdaptiveOscillator(harmonics=1, nu_phi=nu_phi, nu_omega=0.0, eta=0.0, omega0=omega)
    return osc, amplitude_estimate


def psi(solution, times):
    """psi = phi_1 - Omega t (unwrapped)."""
    return solution(times)[0] - OMEGA * times


def decay_rate(nu_phi, A, a, psi0=2.5):
    """The fitted rate of tan(psi / 2) ~ exp(-rate t), psi averaged over each cycle."""
    osc, _ = frozen(nu_phi, OMEGA, a)
    k = nu_phi * A / (2 * a)
    t_end = round(2.0 / k)
    solution = learn(osc, lambda t: A * np.sin(OMEGA * t), t_end, np.array([psi0, OMEGA, 0.0, a]))
    starts = np.arange(0.0, t_end - 1.0)
    mean = [np.mean(psi(solution, np.linspace(t, t + 1.0, 200, endpoint=False))) for t in starts]
    return -np.polyfit(starts + 0.5, np.log(np.tan(np.array(mean) / 2)), 1)[0], k


def test_phase_converges_as_adlers_closed_form_at_zero_detuning():
    # Averaged: psi' = -k sin(psi), k = nu_phi A / (2 a), so tan(psi/2) = tan(psi0/2) exp(-k t).
    # Averaging is exact to first order in eps = nu_phi / (a Omega): the fitted rate must
    # match k to within eps / 2, and its error must halve with nu_phi.
    A, a = 0.4, 0.5
    errors = []
    for nu_phi in (0.5, 0.25, 0.125):
        rate, k = decay_rate(nu_phi, A, a)
        errors.append(abs(rate / k - 1))
        assert errors[-1] < 0.5 * nu_phi / (a * OMEGA)
    assert 1.8 < errors[0] / errors[1] < 2.2 and 1.8 < errors[1] / errors[2] < 2.2


def test_detuned_oscillator_locks_at_adlers_offset():
    # |omega - Omega| < k: sin(psi*) = (omega - Omega) / k.
    A, a, nu_phi = 0.4, 0.4, 1.2
    k = nu_phi * A / (2 * a)
    detuning = 0.5 * k
    osc, _ = frozen(nu_phi, OMEGA + detuning, a)
    solution = learn(
        osc, lambda t: A * np.sin(OMEGA * t), 30.0, np.array([0.0, OMEGA + detuning, 0.0, a])
    )
    times = np.linspace(28.0, 30.0, 400)
    assert abs(np.mean(psi(solution, times)) - np.arcsin(detuning / k)) < 0.02


def test_beyond_the_locking_range_the_phase_slips_at_adlers_beat_rate():
    # |omega - Omega| > k: psi slips by 2 pi every 2 pi / sqrt((omega - Omega)^2 - k^2).
    A, a, nu_phi = 0.4, 0.4, 0.4
    k = nu_phi * A / (2 * a)
    detuning = 2.0 * k
    osc, _ = frozen(nu_phi, OMEGA + detuning, a)
    x0 = np.array([0.0, OMEGA + detuning, 0.0, a])
    solution = learn(osc, lambda t: A * np.sin(OMEGA * t), 120.0, x0)
    times = np.linspace(0.0, 120.0, 120_001)
    slips = np.floor(psi(solution, times) / (2 * np.pi))
    crossings = times[1:][np.diff(slips) > 0]  # psi passes 2 pi m
    period = (crossings[-1] - crossings[0]) / (crossings.size - 1)
    assert np.min(np.diff(crossings)) > 0.9 * period  # one crossing a slip: no ripple recrossing
    beat = np.sqrt(detuning**2 - k**2)
    assert crossings.size >= 4
    assert abs(2 * np.pi / period / beat - 1) < 0.02


def test_estimate_reads_ahead_by_the_phase_advance():
    osc = AdaptiveOscillator(harmonics=2)
    x = np.array([0.3, 0.6, 5.0, 0.1, 0.4, 0.2])
    angle, rate, acceleration = osc.estimate(x, 0.25)
    np.testing.assert_allclose(angle, 0.1 + 0.4 * np.sin(0.55) + 0.2 * np.sin(1.1), rtol=1e-14)
    np.testing.assert_allclose(rate, 0.4 * 5 * np.cos(0.55) + 0.2 * 10 * np.cos(1.1), rtol=1e-14)
    np.testing.assert_allclose(
        acceleration, -0.4 * 25 * np.sin(0.55) - 0.2 * 100 * np.sin(1.1), rtol=1e-14
    )


@pytest.mark.parametrize(
    "options", [{"harmonics": 0}, {"harmonics": True}, {"nu_phi": -1.0}, {"eta": float("nan")}]
)
def test_bad_parameters_are_refused(options):
    with pytest.raises(ParameterError):
        AdaptiveOscillator(**options)
