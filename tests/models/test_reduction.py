"""Locking joints of any chain (exochain.models.reduction), by Pinocchio and at the URDF level."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from exochain import load_model
from exochain.dynamics.terms import bias, mass_matrix
from exochain.models.limbs import mount
from exochain.models.reduction import locked_urdf, movable_joints, reduce_chain
from tests.conftest import random_states
from tests.models.test_limbs import HUMAN, LEGS, POSTURE


@pytest.mark.parametrize("posture", [{}, POSTURE], ids=["neutral", "posture"])
def test_build_reduced_model_equals_the_xml_level_reduction(
    posture: dict[str, float], rng: np.random.Generator
) -> None:
    chain = mount(HUMAN, LEGS, base="planar", posture=posture, carriage_mass=0.7)
    from_xml = load_model(chain.urdf)
    assert from_xml.joint_names == chain.joint_names
    for joint in range(1, chain.model.njoints):
        a, b = chain.model.inertias[joint], from_xml.model.inertias[joint]
        np.testing.assert_allclose(a.mass, b.mass, rtol=1e-14)
        np.testing.assert_allclose(a.lever, b.lever, atol=1e-14)
        np.testing.assert_allclose(a.inertia, b.inertia, atol=1e-14)
        placement = (
            chain.model.jointPlacements[joint].inverse() * from_xml.model.jointPlacements[joint]
        )
        np.testing.assert_allclose(pin.log6(placement).vector, np.zeros(6), atol=1e-14)
    for q, v in random_states(rng, chain.nv, count=5):
        np.testing.assert_allclose(mass_matrix(chain, q), mass_matrix(from_xml, q), atol=1e-12)
        np.testing.assert_allclose(bias(chain, q, v), bias(from_xml, q, v), atol=1e-11)


def test_reduce_chain_fixes_a_sliding_hip() -> None:
    chain = load_model("model2", c_x=300.0, k1=0.5)
    fixed = reduce_chain(chain, ["hip_a", "knee_a", "hip_b", "knee_b"])
    assert fixed.joint_names == ("hip_a", "knee_a", "hip_b", "knee_b")
    assert fixed.paper.names == ("phi1", "phi2", "phi3", "phi4")
    np.testing.assert_allclose(fixed.passive.stiffness, np.zeros(4), atol=0)  # c_x is gone
    np.testing.assert_allclose(fixed.passive.absolute_damping, [0.5, 0.0, 0.5, 0.0], atol=0)
    q = np.array([0.3, 0.2, -0.1, -0.4])
    full = mass_matrix(chain, np.concatenate([[0.0], q]))
    np.testing.assert_allclose(mass_matrix(fixed, q), full[1:, 1:], atol=1e-14)
    assert "base_x" not in locked_urdf(chain.urdf, {"base_x": 0.0}).split("<exochain>")[1]


def test_movable_joints_of_the_human() -> None:
    joints = movable_joints(HUMAN.read_text(encoding="utf-8"))
    assert len(joints) == 36 and joints[:2] == ("left_hip_Z", "left_hip_X")
