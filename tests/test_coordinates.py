from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from exochain import CoordinatesError, ParameterError, load_model
from tests.conftest import NON_PLANAR_URDF, PENDULUM_URDF, SLIDER_ON_PENDULUM_URDF, random_states

PARAMS = {"m0": 40.0, "m1": 9.0, "m2": 6.0, "l1": 0.45, "l2": 0.52, "J": 1.7}


def _world_xz(chain, q_joint: np.ndarray, link: str, offset: np.ndarray) -> np.ndarray:
    """Return the world (x, z) of a point fixed in ``link`` at ``offset``."""
    data = chain.model.createData()
    pin.forwardKinematics(chain.model, data, q_joint)
    pin.updateFramePlacements(chain.model, data)
    placement = data.oMf[chain.model.getFrameId(link)]
    point = placement.act(offset)
    return point[[0, 2]]


def test_model1_positions_follow_eq_1(rng: np.random.Generator) -> None:
    chain = load_model("model1", **{k: PARAMS[k] for k in ("m0", "m1", "m2", "l1", "l2")})
    for p, _ in random_states(rng, 3):
        x, phi1, phi2 = p
        q = chain.from_paper(p)
        l1, l2 = PARAMS["l1"], PARAMS["l2"]
        np.testing.assert_allclose(_world_xz(chain, q, "hip", np.zeros(3)), [-x, 0], atol=1e-14)
        np.testing.assert_allclose(
            _world_xz(chain, q, "leg_a", np.array([0, 0, -l1])),
            [-x + l1 * np.sin(phi1), -l1 * np.cos(phi1)],
            atol=1e-14,
        )
        np.testing.assert_allclose(
            _world_xz(chain, q, "leg_b", np.array([0, 0, -l2])),
            [-x + l2 * np.sin(phi2), -l2 * np.cos(phi2)],
            atol=1e-14,
        )


def test_model2_angles_are_absolute(rng: np.random.Generator) -> None:
    chain = load_model("model2", **{k: PARAMS[k] for k in ("m0", "m1", "m2", "l1", "l2")})
    l1, l2 = PARAMS["l1"], PARAMS["l2"]
    for p, _ in random_states(rng, 5):
        x, phi1, phi2, phi3, phi4 = p
        q = chain.from_paper(p)
        for thigh, shank, a, b in (
            ("thigh_a", "shank_a", phi1, phi2),
            ("thigh_b", "shank_b", phi3, phi4),
        ):
            knee = np.array([-x + l1 * np.sin(a), -l1 * np.cos(a)])
            foot = knee + l2 * np.array([np.sin(b), -np.cos(b)])
            np.testing.assert_allclose(
                _world_xz(chain, q, thigh, np.array([0, 0, -l1])), knee, atol=1e-14
            )
            np.testing.assert_allclose(
                _world_xz(chain, q, shank, np.array([0, 0, -l2])), foot, atol=1e-14
            )


def test_model3_positions_follow_eq_14(rng: np.random.Generator) -> None:
    chain = load_model("model3", **PARAMS)
    l1 = PARAMS["l1"]
    for p, _ in random_states(rng, 5):
        x, y, _phi, phi1, _ = p
        q = chain.from_paper(p)
        np.testing.assert_allclose(_world_xz(chain, q, "hip", np.zeros(3)), [-x, -y], atol=1e-14)
        np.testing.assert_allclose(
            _world_xz(chain, q, "leg_a", np.array([0, 0, -l1])),
            [-x + l1 * np.sin(phi1), -y - l1 * np.cos(phi1)],
            atol=1e-14,
        )


def test_maps_are_exact_inverses_and_name_the_coordinates(rng: np.random.Generator) -> None:
    expected = {
        "model1": ("x", "phi1", "phi2"),
        "model2": ("x", "phi1", "phi2", "phi3", "phi4"),
        "model3": ("x", "y", "phi", "phi1", "phi2"),
    }
    for name, names in expected.items():
        chain = load_model(name)
        assert chain.paper.names == names
        assert chain.coordinate_names("paper") == names
        np.testing.assert_array_equal(chain.paper.T @ chain.paper.T_inv, np.eye(chain.nv))
        batch = rng.normal(size=(4, 7, chain.nv))
        np.testing.assert_allclose(chain.from_paper(chain.to_paper(batch)), batch, atol=1e-15)


def test_model2_knee_is_the_difference_of_absolute_angles() -> None:
    chain = load_model("model2")
    p = np.array([0.1, 0.3, -0.2, -0.4, 0.5])
    np.testing.assert_allclose(chain.from_paper(p), [0.1, 0.3, -0.5, -0.4, 0.9], atol=1e-15)


def test_generic_planar_urdf_gets_default_names() -> None:
    chain = load_model(PENDULUM_URDF)
    assert chain.paper.names == ("phi_pivot",)
    np.testing.assert_array_equal(chain.paper.T, [[1.0]])
    flipped = load_model(PENDULUM_URDF.replace('axis xyz="0 -1 0"', 'axis xyz="0 1 0"'))
    np.testing.assert_array_equal(flipped.paper.T, [[-1.0]])


@pytest.mark.parametrize(
    ("urdf", "fragment"),
    [
        (NON_PLANAR_URDF, r"joint .pitch. turns about \[0.0, 1.0, 0.0\], not parallel"),
        (SLIDER_ON_PENDULUM_URDF, "prismatic joint 'slide' lies below revolute joint 'swing'"),
    ],
)
def test_non_planar_chains_get_a_clear_error(urdf: str, fragment: str) -> None:
    chain = load_model(urdf)
    assert not chain.is_planar
    with pytest.raises(CoordinatesError, match=fragment):
        chain.to_paper(np.zeros(chain.nv))


def test_wrong_shape_is_a_parameter_error() -> None:
    chain = load_model("model1")
    with pytest.raises(ParameterError, match=r"shape \(\.\.\., 3\).*got shape \(4,\)"):
        chain.to_paper(np.zeros(4))
    with pytest.raises(ParameterError, match="unknown coords 'world'; accepted: joint, paper"):
        chain.coordinate_names("world")
