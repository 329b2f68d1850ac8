"""A divergence's message tells energy pumping (a physics problem) from integrator instability."""

from __future__ import annotations

import pytest

import exochain
from exochain.errors import SimulationDiverged
from exochain.forces import Relay, Spring
from tests.conftest import PENDULUM_URDF


@pytest.fixture(scope="module")
def pendulum():
    return exochain.load_model(PENDULUM_URDF)


def test_a_relay_without_damping_is_energy_pumping(pendulum):
    # E sign(phi') puts in E |phi'| dt with nothing taking it out: the swing grows until the
    # pendulum goes over the top and winds past its limit. Exact energy bookkeeping of the
    # recorded steps says the forces did it, at any dt.
    for dt in (1e-3, 5e-4):
        with pytest.raises(SimulationDiverged) as caught:
            exochain.simulate(
                pendulum, [0.3], [0.0], forces=[Relay([8.0])], t_end=60.0, dt=dt, model_forces=False
            )
        message = str(caught.value)
        assert "energy pumping" in message and "not the time step" in message
        assert "smaller dt" not in message


def test_an_unstable_step_is_integrator_instability(pendulum):
    # omega dt = 2.93 > 2.83, rk4's stability limit on the imaginary axis: the energy grows with
    # no work done (a spring is conservative).
    with pytest.raises(SimulationDiverged) as caught:
        exochain.simulate(
            pendulum,
            [0.3],
            [0.0],
            forces=[Spring([1.1e5], coords="joint")],
            t_end=5.0,
            dt=0.01,
            integrator="rk4",
            model_forces=False,
        )
    message = str(caught.value)
    assert "integrator instability" in message and "try a smaller dt (now 0.01 s)" in message
