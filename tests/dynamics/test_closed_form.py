from __future__ import annotations

import numpy as np
import pytest

from exochain import load_model
from exochain.dynamics.closed_form import Basis, closed_form, format_equations
from tests.conftest import NON_PLANAR_URDF
from tests.dynamics.test_terms import MODEL1, MODEL2, MODEL3

G = 9.81


def _coefficient(form, matrix: str, index: tuple[int, ...], basis: Basis) -> float:
    return float(getattr(form, matrix)[index][form.basis.index(basis)])


def cos(*angles: tuple[int, int]) -> Basis:
    return Basis("cos", angles)


def sin(*angles: tuple[int, int]) -> Basis:
    return Basis("sin", angles)


ONE = Basis("1")


def test_model1_closed_form_is_eqs_6_to_8() -> None:
    p = MODEL1
    form = closed_form(load_model("model1", **p))
    assert form.exact and form.exact_b_form
    m = p["m0"] + p["m1"] + p["m2"]
    np.testing.assert_allclose(_coefficient(form, "A", (0, 0), ONE), m, rtol=1e-12)
    np.testing.assert_allclose(
        _coefficient(form, "A", (0, 1), cos((1, 1))), -p["l1"] * p["m1"], rtol=1e-12
    )
    np.testing.assert_allclose(
        _coefficient(form, "B", (0, 2), sin((2, 1))), p["l2"] * p["m2"], rtol=1e-12
    )
    np.testing.assert_allclose(
        _coefficient(form, "A", (1, 1), ONE), p["m1"] * p["l1"] ** 2, rtol=1e-12
    )
    np.testing.assert_allclose(
        _coefficient(form, "G", (1,), sin((1, 1))), p["l1"] * p["m1"] * G, rtol=1e-12
    )
    # Nothing else: every entry has exactly the paper's terms.
    assert np.count_nonzero(form.A) == 7 and np.count_nonzero(form.B) == 2
    assert np.count_nonzero(form.G) == 2


def test_model2_closed_form_gives_the_corrected_eqs_10_and_11() -> None:
    p = MODEL2
    form = closed_form(load_model("model2", **p))
    assert form.exact and form.exact_b_form
    coupling = p["l1"] * p["l2"] * p["m2"]  # the paper prints l2 m2 in eq (10)
    difference = ((1, 1), (2, -1))
    np.testing.assert_allclose(
        _coefficient(form, "A", (1, 2), cos(*difference)), coupling, rtol=1e-12
    )
    np.testing.assert_allclose(
        _coefficient(form, "B", (1, 2), sin(*difference)), coupling, rtol=1e-12
    )
    np.testing.assert_allclose(
        _coefficient(form, "B", (2, 1), sin(*difference)), -coupling, rtol=1e-12
    )
    np.testing.assert_allclose(
        _coefficient(form, "A", (0, 0), ONE), p["m0"] + 2 * (p["m1"] + p["m2"]), rtol=1e-12
    )
    np.testing.assert_allclose(
        _coefficient(form, "G", (1,), sin((1, 1))), p["l1"] * (p["m1"] + p["m2"]) * G, rtol=1e-12
    )


def test_model3_closed_form_has_the_corrected_sign_of_eq_20() -> None:
    p = MODEL3
    form = closed_form(load_model("model3", **p))
    assert form.exact and form.exact_b_form
    m = p["m0"] + p["m1"] + p["m2"]
    np.testing.assert_allclose(
        _coefficient(form, "B", (1, 3), cos((3, 1))), -p["l1"] * p["m1"], rtol=1e-12
    )
    np.testing.assert_allclose(_coefficient(form, "G", (1,), ONE), -m * G, rtol=1e-12)
    np.testing.assert_allclose(_coefficient(form, "A", (2, 2), ONE), p["J"], rtol=1e-12)
    assert np.count_nonzero(form.A[2]) == 1  # eq (21): the base rotation is decoupled


def test_joint_coordinates_of_two_link_legs_need_cross_terms() -> None:
    form = closed_form(load_model("model2"), coords="joint")
    assert form.exact and not form.exact_b_form
    assert "hip_a' knee_a'" in format_equations(form)


def test_springs_and_dampers_are_written_out() -> None:
    text = format_equations(closed_form(load_model("model1", c_x=120.0, k0=3.0, k1=0.5)))
    lines = text.splitlines()
    assert lines[0].endswith("+ 120 x = Q_x - 3 x'")
    assert lines[1].endswith("= Q_phi1 - 0.5 phi1'")


def test_latex_output_is_an_aligned_block() -> None:
    text = format_equations(closed_form(load_model("model2")), latex=True)
    assert text.startswith("\\begin{aligned}") and text.endswith("\\end{aligned}")
    assert r"\cos(\varphi_{1} - \varphi_{2}) \ddot{\varphi_{2}}" in text


def test_non_planar_chain_is_refused() -> None:
    from exochain import CoordinatesError

    with pytest.raises(CoordinatesError, match="not planar"):
        closed_form(load_model(NON_PLANAR_URDF))
