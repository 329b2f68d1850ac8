"""The `Chain`: coordinate maps, names and the extension elements it carries."""

from __future__ import annotations

import numpy as np
import pytest

from exochain import CoordinatesError, ParameterError, load_model
from tests.simulation.test_continuous_joints import CONTINUOUS_URDF

FREE_URDF = """<?xml version="1.0"?>
<robot name="floating">
  <link name="world"/>
  <joint name="free" type="floating"><parent link="world"/><child link="body"/></joint>
  <link name="body"><inertial><mass value="1"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
</robot>
"""


def test_paper_and_joint_maps_are_inverse(rng: np.random.Generator) -> None:
    chain = load_model("model2")
    p = rng.uniform(-1.0, 1.0, (4, chain.nv))
    np.testing.assert_allclose(chain.to_paper(chain.from_paper(p)), p, rtol=0, atol=1e-15)
    np.testing.assert_allclose(chain.to_joint(p, "paper"), chain.from_paper(p), rtol=0)
    np.testing.assert_array_equal(chain.to_joint(p, "joint"), p)
    # The knee's joint angle is the shank's absolute angle less the thigh's.
    q = chain.from_paper(p)
    names = chain.paper.names
    knee = chain.joint_names.index("knee_a")
    np.testing.assert_allclose(
        q[:, knee], p[:, names.index("phi2")] - p[:, names.index("phi1")], rtol=0, atol=1e-15
    )


def test_names_and_sizes() -> None:
    chain = load_model("model1")
    assert chain.joint_names == ("base_x", "hip_a", "hip_b")
    assert chain.coordinate_names("paper") == ("x", "phi1", "phi2")
    assert chain.coordinate_names("joint") == chain.joint_names
    assert (chain.nq, chain.nv, chain.g) == (3, 3, pytest.approx(9.81))
    assert not chain.is_exoskeleton and load_model("exo_strapped").is_exoskeleton
    assert repr(chain) == "Chain('model1', nv=3, joints=['base_x', 'hip_a', 'hip_b'])"
    with pytest.raises(ParameterError, match="unknown coords 'world'; accepted: joint, paper"):
        chain.coordinate_names("world")


def test_a_wrong_shape_names_the_coordinates() -> None:
    chain = load_model("model1")
    with pytest.raises(ParameterError, match=r"shape \(\.\.\., 3\) for model1 \(base_x, hip_a"):
        chain.to_paper(np.zeros(2))


def test_angles_of_a_revolute_chain_are_its_configuration() -> None:
    chain = load_model("model1")
    q = np.array([[0.1, 0.2, 0.3]])
    assert chain.angles(q) is not None
    np.testing.assert_array_equal(chain.angles(q), q)
    np.testing.assert_array_equal(chain.configuration(q), q)


def test_continuous_joints_have_angles_and_free_joints_do_not() -> None:
    continuous = load_model(CONTINUOUS_URDF)
    np.testing.assert_allclose(
        continuous.angles([0.5, 0.0, -1.0]), [0.5, -np.pi / 2], rtol=0, atol=1e-15
    )
    free = load_model(FREE_URDF)
    assert (free.nq, free.nv) == (7, 6) and not free.is_planar
    with pytest.raises(CoordinatesError, match="joint 'free' has 6 DOF; accepted: revolute"):
        free.angles(np.zeros(7))
    with pytest.raises(CoordinatesError, match="floating: joint 'free' has 6 DOF"):
        free.paper  # noqa: B018
