"""The integrators: orders, energy behaviour, stiff damping, the reference relay rest rule."""

from __future__ import annotations

import numpy as np
import pytest

import exochain
from exochain import (
    Relay,
    SimulationDiverged,
    Spring,
    ViscousDamping,
    load_model,
    simulate,
)
from exochain.simulation.integrators import SemiImplicitEuler
from tests.conftest import PENDULUM_URDF
from tests.simulation.test_api import PENDULUM_OMEGA, _smooth_case


@pytest.mark.parametrize("name", ["model1", "model2"])
def test_reference_run_balances_energy_exactly(name: str) -> None:
    chain = load_model(name, c_x=600.0, k0=15.0, k1=0.3, k2=0.2)
    n = chain.nv
    q0 = np.r_[0.01, np.linspace(0.35, -0.3, n - 1)]
    gains = np.r_[0.0, np.full(n - 1, 1.2)]
    traj = simulate(
        chain, q0, np.zeros(n), forces=[Relay(gains)], t_end=6.0, dt=0.01, integrator="reference"
    )
    H = traj.energy
    assert traj.work is not None
    scale = float(np.max(np.abs(H - H[0])))
    assert scale > 1.0  # the relay and the dampers really exchange energy
    np.testing.assert_allclose(H - H[0], traj.work, rtol=0, atol=1e-7 * scale)


def test_semi_implicit_euler_keeps_energy_bounded_over_1000_periods() -> None:
    chain = load_model(PENDULUM_URDF)
    period = 2 * np.pi / PENDULUM_OMEGA
    traj = simulate(
        chain,
        [0.4],
        [0.0],
        t_end=1000 * period,
        dt=0.01,
        coords="joint",
        model_forces=False,
        record_every=5,
    )
    deviation = np.abs(traj.energy - traj.energy[0])
    per_period = round(period / (5 * 0.01))
    early = deviation[: 10 * per_period].max()
    late = deviation[-10 * per_period :].max()
    assert deviation.max() < 0.02 * abs(
        traj.potential[0] - (-2.0 * 9.81 * 0.8)
    )  # < 2 % of swing energy
    np.testing.assert_allclose(late, early, rtol=0.1)  # no drift: the bound does not grow


def test_semi_implicit_energy_error_is_first_order() -> None:
    chain = load_model(PENDULUM_URDF)
    errors = []
    for dt in (0.004, 0.002, 0.001):
        traj = simulate(chain, [0.5], [0.0], t_end=10.0, dt=dt, coords="joint", model_forces=False)
        errors.append(np.max(np.abs(traj.energy - traj.energy[0])))
    order = np.polyfit(np.log([0.004, 0.002, 0.001]), np.log(errors), 1)[0]
    np.testing.assert_allclose(order, 1.0, atol=0.1)


@pytest.mark.parametrize(
    ("integrator", "steps", "expected"),
    [("semi-implicit", (0.004, 0.002, 0.001), 1.0), ("rk4", (0.02, 0.01, 0.005), 4.0)],
)
def test_convergence_order_against_the_reference(integrator: str, steps, expected: float) -> None:
    chain, forces, q0, v0 = _smooth_case()
    grid = 0.02
    reference = simulate(
        chain,
        q0,
        v0,
        forces=forces,
        t_end=2.0,
        dt=grid,
        integrator="reference",
        rtol=1e-12,
        atol=1e-14,
    )
    errors = []
    for dt in steps:
        traj = simulate(
            chain,
            q0,
            v0,
            forces=forces,
            t_end=2.0,
            dt=dt,
            integrator=integrator,
            record_every=round(grid / dt),
        )
        np.testing.assert_allclose(traj.t, reference.t, rtol=0, atol=1e-12)
        errors.append(np.max(np.abs(traj.q - reference.q)))
    order = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    np.testing.assert_allclose(order, expected, atol=0.15 * expected)


def test_stiff_damping_diverges_explicitly_and_not_implicitly() -> None:
    chain = load_model(PENDULUM_URDF)
    damper = [ViscousDamping([2000.0])]  # explicit Euler needs dt < 2 I / k = 1.3e-3 s
    with pytest.raises(
        SimulationDiverged, match=r"at t=.* s: coordinate 'pivot'.*smaller dt \(now 0.01 s\)"
    ):
        simulate(chain, [0.5], [0.0], forces=damper, t_end=5.0, dt=0.01, model_forces=False)
    traj = simulate(
        chain,
        [0.5],
        [0.0],
        forces=damper,
        t_end=5.0,
        dt=0.01,
        integrator="implicit-damping",
        model_forces=False,
    )
    assert np.all(np.isfinite(traj.q)) and 0 < traj.q[-1, 0] < 0.5  # creeps down, overdamped


def test_reference_starts_coupled_relays_at_rest_consistently() -> None:
    # All four legs' relays start at zero velocity; leg B's shank has no free acceleration of
    # its own (a straight leg), the others' relays decide its direction. The reference once
    # restarted at t = 0 for ever here; fixed-step runs must converge to it. Both shanks' free
    # accelerations are zero up to rounding (+-9e-16), whose sign the relays take: Pinocchio's
    # rounding (the reference's) decides, so the fixed-step runs use Pinocchio's ABA too.
    chain = load_model("model2")
    forces = [
        Relay([0, 0.5, 0.2, 0.5, 0.2]),
        ViscousDamping([30, 1, 0.4, 1, 0.4]),
        Spring([3000, 0, 0, 0, 0]),
    ]
    q0, v0 = [0, 0.2, 0.2, -0.18, -0.18], np.zeros(5)
    kwargs = {"forces": forces, "t_end": 4.0, "model_forces": False}
    reference = simulate(chain, q0, v0, dt=0.01, integrator="reference", **kwargs)
    errors = [
        np.max(
            np.abs(
                simulate(
                    chain,
                    q0,
                    v0,
                    dt=dt,
                    record_every=round(0.01 / dt),
                    integrator=SemiImplicitEuler(compiled=False),
                    **kwargs,
                ).q
                - reference.q
            )
        )
        for dt in (1e-3, 2.5e-4)
    ]
    assert errors[0] < 2e-3
    np.testing.assert_allclose(errors[0] / errors[1], 4.0, rtol=0.3)  # first order


def test_the_registry_lists_each_integrator_once() -> None:
    from exochain.simulation.integrators import REGISTRY, integrator_for

    assert exochain.INTEGRATORS == ("semi-implicit", "implicit-damping", "rk4", "reference")
    for name, cls in REGISTRY.items():
        integrator = integrator_for(name)
        assert type(integrator) is cls and integrator.name == name
    orders = {name: cls.order for name, cls in REGISTRY.items()}
    assert orders == {"semi-implicit": 1, "implicit-damping": 1, "rk4": 4, "reference": 8}
    assert [n for n, c in REGISTRY.items() if c.locates_events] == ["reference"]
    with pytest.raises(exochain.ParameterError, match="unknown integrator 'euler'; accepted: "):
        integrator_for("euler")


def test_an_integrator_object_is_taken_as_it_is() -> None:

    chain = exochain.load_model("model1")

    def run(integrator: SemiImplicitEuler) -> exochain.Trajectory:
        return exochain.simulate(
            chain, [0, 0.3, 0], [0, 0, 0], t_end=0.5, dt=1e-3, integrator=integrator
        )

    fused = run(SemiImplicitEuler(compiled=False))
    general = run(SemiImplicitEuler(fused=False))
    assert (fused.meta["path"], general.meta["path"]) == ("fused", "general")
    np.testing.assert_array_equal(fused.q, general.q)
