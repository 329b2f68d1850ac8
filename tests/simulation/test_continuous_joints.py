"""Chains with nq != nv: a continuous hip, integrated on its (cos, sin) configuration."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from exochain import ParameterError, Spring, ViscousDamping, load_model, simulate, simulate_batch

# A cart on a rail with a pendulum on a continuous (unlimited) hip: nq = 3, nv = 2.
CONTINUOUS_URDF = """<?xml version="1.0"?>
<robot name="continuous_hip">
  <link name="world"/>
  <joint name="slide" type="prismatic">
    <parent link="world"/><child link="cart"/><axis xyz="-1 0 0"/>
    <limit lower="-10" upper="10" effort="1" velocity="1"/>
  </joint>
  <link name="cart"><inertial><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="hip" type="continuous">
    <parent link="cart"/><child link="leg"/><axis xyz="0 -1 0"/>
  </joint>
  <link name="leg"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.001"/></inertial></link>
</robot>
"""


def test_configuration_and_angles_are_inverse() -> None:
    chain = load_model(CONTINUOUS_URDF)
    assert (chain.nq, chain.nv) == (3, 2)
    angles = np.array([[0.2, 0.5], [-1.0, 3.0], [0.0, -2.5]])
    q = chain.configuration(angles)
    np.testing.assert_allclose(
        q,
        np.column_stack([angles[:, 0], np.cos(angles[:, 1]), np.sin(angles[:, 1])]),
        rtol=0,
        atol=1e-15,
    )
    np.testing.assert_allclose(chain.angles(q), angles, rtol=0, atol=1e-15)


def test_paper_coordinates_use_the_angle_of_the_continuous_joint() -> None:
    chain = load_model(CONTINUOUS_URDF)
    assert chain.paper.names == ("x", "phi_hip")
    traj = simulate(chain, [0.0, 0.4], [0.0, 0.0], t_end=0.5, dt=1e-3)
    assert traj.q.shape == (501, 3) and traj.q_paper is not None
    np.testing.assert_allclose(traj.q_paper[0], [0.0, 0.4], rtol=0, atol=1e-15)
    np.testing.assert_allclose(
        traj.q_paper[:, 1], np.arctan2(traj.q[:, 2], traj.q[:, 1]), rtol=0, atol=1e-15
    )
    assert traj.meta["path"] == "general"  # the fused path needs nq == nv


def test_continuous_hip_matches_mujoco_step_for_step() -> None:
    """MuJoCo's hinge without range, Euler with its implicit damping off, on the same URDF."""
    dt, steps = 1e-3, 3000
    chain = load_model(CONTINUOUS_URDF)
    model = mujoco.MjModel.from_xml_string(CONTINUOUS_URDF)
    assert not model.jnt_limited[1]
    model.opt.timestep = dt
    model.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_EULERDAMP
    data = mujoco.MjData(model)
    # Fast enough to go over the top: the angle passes pi, where atan2 wraps.
    q0, v0 = np.array([0.05, 2.0]), np.array([0.3, 7.0])
    data.qpos[:], data.qvel[:] = q0, v0
    qs = [data.qpos.copy()]
    for _ in range(steps):
        mujoco.mj_step(model, data)
        qs.append(data.qpos.copy())
    reference = np.array(qs)
    assert reference[:, 1].max() > np.pi  # it went over the top
    traj = simulate(chain, chain.configuration(q0), v0, t_end=steps * dt, dt=dt, coords="joint")
    angles = chain.angles(traj.q)
    np.testing.assert_allclose(angles[:, 0], reference[:, 0], rtol=0, atol=1e-10)
    wrapped = np.angle(np.exp(1j * (angles[:, 1] - reference[:, 1])))
    np.testing.assert_allclose(wrapped, 0.0, rtol=0, atol=1e-10)
    np.testing.assert_allclose(traj.v[-1], data.qvel, rtol=0, atol=1e-9)


def test_forces_see_angles_and_energy_is_kept() -> None:
    chain = load_model(CONTINUOUS_URDF)
    spring = Spring([50.0, 0.0])
    traj = simulate(chain, [0.1, 0.3], [0.0, 0.0], forces=[spring], t_end=2.0, dt=1e-4)
    energy = traj.energy
    # Symplectic Euler: the energy error stays bounded at O(dt).
    np.testing.assert_allclose(energy, energy[0], rtol=0, atol=2e-3 * abs(energy[0]) + 1e-3)
    batch = simulate_batch(
        chain,
        [[0.1, 0.3], [0.0, -0.2]],
        np.zeros((2, 2)),
        forces=[spring, ViscousDamping([0.0, 0.5])],
        t_end=1.0,
        dt=1e-3,
        integrator="implicit-damping",
    )
    assert batch.q.shape == (2, 1001, 3)
    np.testing.assert_allclose(np.hypot(batch.q[..., 1], batch.q[..., 2]), 1.0, rtol=1e-12)


@pytest.mark.parametrize("integrator", ["rk4", "reference"])
def test_vector_space_integrators_refuse_a_continuous_joint(integrator: str) -> None:
    chain = load_model(CONTINUOUS_URDF)
    with pytest.raises(ParameterError, match=r"nq == nv.*use 'semi-implicit'"):
        simulate(chain, [0.0, 0.3], [0.0, 0.0], t_end=0.1, dt=1e-3, integrator=integrator)


def test_joint_coordinates_take_a_configuration_of_size_nq() -> None:
    chain = load_model(CONTINUOUS_URDF)
    with pytest.raises(ParameterError, match=r"q0 has shape \(2,\); accepted: \(3,\)"):
        simulate(chain, [0.0, 0.3], [0.0, 0.0], t_end=0.1, dt=1e-3, coords="joint")
