from __future__ import annotations

import numpy as np
import pytest

from exochain import load_model
from exochain.dynamics.terms import bias, coriolis_matrix, gravity, mass_matrix
from tests.conftest import DISTRIBUTED, mujoco_dynamics, random_states
from tests.reference import lagrange

MODEL1 = {"m0": 41.0, "m1": 11.0, "m2": 8.5, "l1": 0.83, "l2": 0.97}
MODEL2 = {"m0": 43.0, "m1": 9.5, "m2": 4.1, "l1": 0.43, "l2": 0.51}
MODEL3 = {"m0": 44.0, "J": 1.9, "m1": 12.0, "m2": 10.0, "l1": 0.88, "l2": 0.91}
CASES = {
    "model1": (MODEL1, lagrange.model1),
    "model2": (MODEL2, lagrange.model2),
    "model3": (MODEL3, lagrange.model3),
}


@pytest.mark.parametrize("segments", ["point", "distributed"])
@pytest.mark.parametrize("name", list(CASES))
def test_paper_coordinates_match_the_sympy_lagrange_derivation(
    name: str, segments: str, rng: np.random.Generator
) -> None:
    params, reference_model = CASES[name]
    extra = (
        {k: v for k, v in DISTRIBUTED.items() if k != "gyr_long"}
        if segments == "distributed"
        else {}
    )
    chain = load_model(name, **params, **extra)
    reference = reference_model(**params, **extra, g=9.81)
    for p, pv in random_states(rng, chain.nv, count=20):
        A = mass_matrix(chain, p, coords="paper")
        np.testing.assert_allclose(A, reference.mass_matrix(p), rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(
            bias(chain, p, pv, coords="paper"), reference.bias(p, pv), rtol=1e-10, atol=1e-10
        )
        np.testing.assert_allclose(
            gravity(chain, p, coords="paper"), reference.gravity(p), rtol=1e-10, atol=1e-10
        )


@pytest.mark.parametrize("name", list(CASES))
def test_distributed_models_match_mujoco_on_the_same_urdf(
    name: str, rng: np.random.Generator
) -> None:
    extra = {"carriage_mass": 0.7} if name == "model3" else {}
    chain = load_model(name, **CASES[name][0], **DISTRIBUTED, **extra)
    model, evaluate = mujoco_dynamics(chain.urdf, chain.joint_names)
    assert tuple(model.joint(i).name for i in range(model.njnt)) == chain.joint_names
    for q, v in random_states(rng, chain.nv, count=20):
        M, h = evaluate(q, v)
        np.testing.assert_allclose(mass_matrix(chain, q), M, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(bias(chain, q, v), h, rtol=1e-10, atol=1e-10)


@pytest.mark.parametrize("coords", ["joint", "paper"])
@pytest.mark.parametrize("name", list(CASES))
def test_mechanics_identities(name: str, coords: str, rng: np.random.Generator) -> None:
    chain = load_model(name, **CASES[name][0], **DISTRIBUTED)
    for q, v in random_states(rng, chain.nv, count=10):
        A = mass_matrix(chain, q, coords=coords)
        np.testing.assert_allclose(A, A.T, rtol=0, atol=1e-13)
        assert np.linalg.eigvalsh(A)[0] > 0
        C = coriolis_matrix(chain, q, v, coords=coords)
        np.testing.assert_allclose(
            C @ v + gravity(chain, q, coords=coords),
            bias(chain, q, v, coords=coords),
            rtol=1e-12,
            atol=1e-11,
        )
        # dA/dt along the flow by a central difference: independent of Pinocchio's C.
        eps = 1e-6
        dA = (
            mass_matrix(chain, q + eps * v, coords=coords)
            - mass_matrix(chain, q - eps * v, coords=coords)
        ) / (2 * eps)
        skew = dA - 2 * C
        np.testing.assert_allclose(skew, -skew.T, rtol=0, atol=1e-7)


@pytest.mark.parametrize("name", list(CASES))
def test_paper_terms_are_the_exact_transform_of_joint_terms(
    name: str, rng: np.random.Generator
) -> None:
    chain = load_model(name, **CASES[name][0])
    T_inv = chain.paper.T_inv
    for p, pv in random_states(rng, chain.nv, count=5):
        q, v = chain.from_paper(p), chain.from_paper(pv)
        a = rng.normal(size=chain.nv)
        # Same virtual power: Q_p . p' = Q . q' for Q = M a + h.
        Q = mass_matrix(chain, q) @ a + bias(chain, q, v)
        Q_p = mass_matrix(chain, p, coords="paper") @ chain.to_paper(a) + bias(
            chain, p, pv, coords="paper"
        )
        np.testing.assert_allclose(Q_p @ pv, Q @ v, rtol=1e-12, atol=1e-10)
        np.testing.assert_allclose(Q_p, T_inv.T @ Q, rtol=1e-12, atol=1e-10)
