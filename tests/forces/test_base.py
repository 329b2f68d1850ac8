from __future__ import annotations

import numpy as np
import pytest

from exochain import ParameterError, Relay, Spring, UserForce, ViscousDamping, load_model


def test_gains_by_coordinate_name_and_per_batch_member() -> None:
    chain = load_model("model1")
    by_name = Relay({"phi2": 4.0}).bind(chain, 3)
    np.testing.assert_array_equal(by_name.gains, np.tile([0.0, 0.0, 4.0], (3, 1)))
    per_member = ViscousDamping(np.arange(6.0).reshape(2, 3)).bind(chain, 2)
    np.testing.assert_array_equal(per_member.coefficients, [[0, 1, 2], [3, 4, 5]])


def test_binding_leaves_the_users_force_unchanged() -> None:
    chain = load_model("model1")
    relay = Relay([0.0, 1.0, 1.0])
    bound = relay.bind(chain, 4)
    assert bound is not relay and bound.gains.shape == (4, 3)
    assert relay.gains.shape == (0, 0)


def test_spring_and_damper_values() -> None:
    chain = load_model("model1")
    q = np.array([[0.1, 0.2, -0.3]])
    v = np.array([[1.0, -2.0, 0.5]])
    spring = Spring([100.0, 0.0, 5.0], rest=[0.0, 0.0, 0.1]).bind(chain, 1)
    np.testing.assert_allclose(spring(0.0, q, v), [[-10.0, 0.0, 2.0]], rtol=1e-15)
    damper = ViscousDamping([3.0, 1.0, 0.0]).bind(chain, 1)
    np.testing.assert_allclose(damper(0.0, q, v), [[-3.0, 2.0, 0.0]], rtol=1e-15)


@pytest.mark.parametrize(
    ("make", "fragment"),
    [
        (
            lambda: Relay([1.0, 2.0]),
            r"relay gains has shape \(2,\); accepted: \(3,\) for \(x, phi1, phi2\)",
        ),
        (
            lambda: Relay({"phi3": 1.0}),
            "relay gains name coordinate 'phi3', which model1 does not have",
        ),
        (
            lambda: Relay([0, 1, 1], smoothing="cubic"),
            "smoothing='cubic'; accepted: None, 'tanh', 'saturation'",
        ),
        (
            lambda: Relay([0, 1, 1], smoothing="tanh", eps=0.0),
            "eps=0.0; accepted: a finite number > 0",
        ),
        (lambda: ViscousDamping({"knee_a": 1.0}, coords="joint"), "name coordinate 'knee_a'"),
        (lambda: Spring([np.nan, 0, 0]), "spring stiffness has non-finite values"),
        (lambda: UserForce(3.0), "force 3.0 is not callable"),
        (
            lambda: Relay([0, 1, 1], coords="world"),
            "unknown coords 'world'; accepted: joint, paper",
        ),
    ],
)
def test_bad_force_input(make, fragment: str) -> None:
    chain = load_model("model1")
    with pytest.raises(ParameterError, match=fragment):
        make().bind(chain, 1)


def test_user_force_shape_is_checked() -> None:
    chain = load_model("model1")
    force = UserForce(lambda t, q, v: np.zeros(5)).bind(chain, 1)
    with pytest.raises(ParameterError, match=r"returned shape \(5,\)"):
        force(0.0, np.zeros((1, 3)), np.zeros((1, 3)))
    scalar_per_member = UserForce(lambda t, q, v: -2.0 * q, vectorized=False).bind(chain, 2)
    q = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])
    np.testing.assert_array_equal(scalar_per_member(0.0, q, q), -2.0 * q)
