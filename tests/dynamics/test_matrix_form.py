from __future__ import annotations

import numpy as np
import pytest

from exochain import load_model
from exochain.dynamics.matrix_form import matrix_form
from exochain.dynamics.terms import bias
from tests.conftest import random_states
from tests.dynamics.test_terms import CASES


@pytest.mark.parametrize("name", list(CASES))
def test_paper_models_have_the_exact_b_qdot_squared_form(
    name: str, rng: np.random.Generator
) -> None:
    params, reference_model = CASES[name]
    chain = load_model(name, **params)
    reference = reference_model(**params, g=9.81)
    for p, pv in random_states(rng, chain.nv, count=20):
        form = matrix_form(chain, p)
        assert form.exact and form.cross_terms() == []
        np.testing.assert_allclose(form.A, reference.mass_matrix(p), rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(form.G, reference.gravity(p), rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(
            form.B @ pv**2 + form.G, reference.bias(p, pv), rtol=1e-10, atol=1e-10
        )


def test_model1_b_matrix_reads_like_eq_6() -> None:
    params = CASES["model1"][0]
    p = np.array([0.2, 0.4, -0.7])
    form = matrix_form(load_model("model1", **params), p)
    expected = np.zeros((3, 3))
    expected[0, 1] = params["l1"] * params["m1"] * np.sin(p[1])
    expected[0, 2] = params["l2"] * params["m2"] * np.sin(p[2])
    np.testing.assert_allclose(form.B, expected, rtol=1e-12, atol=1e-12)


def test_two_link_legs_in_joint_coordinates_have_hip_knee_products(
    rng: np.random.Generator,
) -> None:
    chain = load_model("model2", **CASES["model2"][0])
    for q, v in random_states(rng, chain.nv, count=5):
        form = matrix_form(chain, q, coords="joint")
        assert not form.exact
        assert form.cross_terms() == [("hip_a", "knee_a"), ("hip_b", "knee_b")]
        np.testing.assert_allclose(form.bias(v), bias(chain, q, v), rtol=1e-11, atol=1e-10)
        np.testing.assert_allclose(
            form.B @ v**2 + form.G - bias(chain, q, v),
            -np.einsum("kij,i,j->k", form.cross, v, v),
            rtol=1e-9,
            atol=1e-9,
        )


def test_matrix_form_arrays_are_read_only() -> None:
    form = matrix_form(load_model("model1"), np.zeros(3))
    with pytest.raises(ValueError, match="read-only"):
        form.A[0, 0] = 1.0
