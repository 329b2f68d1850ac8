"""Assistance measures on a driven leg whose answers are known: rate feedback leads by 90 deg."""

from __future__ import annotations

import numpy as np
import pytest

import exochain
from exochain.analysis.assistance import assistance, effort
from exochain.control import AdaptiveOscillatorController, Impedance, IntrinsicOscillator
from tests.control.test_base import LEG_URDF

FREQUENCY = 0.9  # Hz, the person's rhythm


@pytest.fixture(scope="module")
def leg():
    return exochain.load_model(LEG_URDF)


def run(leg, controller):
    person = IntrinsicOscillator(joints=["hip"], amplitude=0.3, frequency=FREQUENCY, stiffness=80.0)
    traj = exochain.simulate(
        leg,
        [0.0, 0.0],
        [0.0, 0.0],
        forces=[person, controller],
        t_end=24.0,
        dt=2e-3,
        record_every=5,
        coords="joint",
        energy=False,
    )
    return traj


def test_rate_feedback_leads_the_angle_by_ninety_degrees(leg):
    # tau = 0.5 theta' is in phase with the rate: +90 deg ahead of the angle at the fundamental.
    exo = Impedance(damping=-0.5, joints=["hip"])
    traj = run(leg, exo)
    unassisted = run(leg, Impedance(joints=["hip"]))
    m = assistance(leg, traj, exo, name="impedance", unassisted=unassisted)
    assert abs(m.phase_lag_deg - 90.0) < 1.0
    np.testing.assert_allclose(m.measured_frequency_hz, FREQUENCY, rtol=2e-3)  # entrained
    assert m.learned_frequency_hz is None and m.time_to_lock_s is not None and m.synchronized
    assert m.exo_positive_work_J > 0 and m.exo_net_work_J > 0  # negative damping puts energy in
    # The effort reduction is the ratio of the person's positive work over the window.
    window = m.window
    before = effort(unassisted, "human", window, 1).positive_work
    np.testing.assert_allclose(m.effort_reduction, 1 - m.human_positive_work_J / before, rtol=1e-12)
    assert m.strap_torque_rms is None  # no straps on this leg


def test_adaptive_oscillator_locks_onto_the_persons_rhythm(leg):
    exo = AdaptiveOscillatorController(assist=0.3, joints=["hip"])
    m = assistance(leg, run(leg, exo), exo, name="adaptive-oscillator")
    assert m.time_to_lock_s is not None and m.time_to_lock_s < 16.0
    np.testing.assert_allclose(m.learned_frequency_hz, FREQUENCY, rtol=0.01)
    assert m.synchronized and m.effort_reduction is None
