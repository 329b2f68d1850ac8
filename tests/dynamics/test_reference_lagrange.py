"""Self-test of the independent sympy Lagrange reference in tests/reference/lagrange.py.

Every model's equations are written here by hand, as residual = A a + bias - spring_force, i.e.
the left-hand side of the paper's equations (springs included, nonconservative forces excluded).
Model 1 and model 3 (except eq 20) match the paper as printed. Model 2 is compared with the
corrected forms of eqs (9)-(13) (see the module docstring of tests/reference/lagrange.py):
printed (10) lacks the factor l1 in its cos(phi1 - phi2) phi2'' and sin(phi1 - phi2) phi2'^2
terms, and the phi1'^2 term of (11) is -l1 l2 m2 sin(phi1 - phi2) phi1'^2. Eq (20) as printed
has the wrong sign on its phi_i'^2 cos(phi_i) terms (erratum).
"""

import numpy as np
import pytest

from tests.reference.lagrange import model1, model2, model3

TOL = {"rtol": 1e-10, "atol": 1e-9}
P = {"m0": 30.0, "m1": 9.0, "m2": 4.0, "l1": 0.45, "l2": 0.55, "g": 9.81, "c_x": 150.0}
P3 = P | {"J": 2.5, "c_y": 900.0, "c_phi": 40.0}
DIST = {"com1": 0.43, "com2": 0.6, "gyr1": 0.32, "gyr2": 0.3}
FACTORIES = {1: (model1, P, 3), 2: (model2, P, 5), 3: (model3, P3, 5)}


def states(n, count=12):
    rng = np.random.default_rng(7)
    for _ in range(count):
        yield rng.uniform(-2, 2, n), rng.uniform(-3, 3, n), rng.uniform(-5, 5, n)


def residual(model, q, v, a):
    return model.mass_matrix(q) @ a + model.bias(q, v) - model.spring_force(q)


def test_model1_matches_printed_eqs_6_to_8():
    m0, m1, m2, l1, l2, g, cx = P.values()
    model = model1(**P)
    assert model.coords == ("x", "phi1", "phi2")
    for (x, f1, f2), (_, v1, v2), (ax, a1, a2) in states(3):
        e6 = (m1 + m2 + m0) * ax - a1 * l1 * m1 * np.cos(f1) - a2 * l2 * m2 * np.cos(f2)
        e6 += v1**2 * l1 * m1 * np.sin(f1) + v2**2 * l2 * m2 * np.sin(f2) + cx * x
        e7 = m1 * l1**2 * a1 - ax * l1 * m1 * np.cos(f1) + l1 * m1 * g * np.sin(f1)
        e8 = m2 * l2**2 * a2 - ax * l2 * m2 * np.cos(f2) + l2 * m2 * g * np.sin(f2)
        q, v, a = np.array([x, f1, f2]), np.array([0.3, v1, v2]), np.array([ax, a1, a2])
        np.testing.assert_allclose(residual(model, q, v, a), [e6, e7, e8], **TOL)


def test_model2_matches_corrected_eqs_9_to_13():
    m0, m1, m2, l1, l2, g, cx = P.values()
    model, m12 = model2(**P), m1 + m2
    for q, v, a in states(5):
        x, (f1, f2, f3, f4), (v1, v2, v3, v4), (ax, *acc) = q[0], q[1:], v[1:], a
        e9 = (m0 + 2 * m12) * ax + cx * x
        for f, vel, acc_, coef in zip(q[1:], v[1:], acc, [m12 * l1, m2 * l2] * 2, strict=True):
            e9 += coef * (vel**2 * np.sin(f) - acc_ * np.cos(f))
        eqs = [e9]
        for (ft, fs), (vt, vs), (at, as_) in [
            ((f1, f2), (v1, v2), acc[:2]),
            ((f3, f4), (v3, v4), acc[2:]),
        ]:
            c, s = np.cos(ft - fs), np.sin(ft - fs)
            thigh = m12 * l1**2 * at - ax * l1 * m12 * np.cos(ft) + l1 * l2 * m2 * c * as_
            thigh += l1 * l2 * m2 * s * vs**2 + l1 * m12 * g * np.sin(ft)
            shank = m2 * l2**2 * as_ - ax * l2 * m2 * np.cos(fs) + l1 * l2 * m2 * c * at
            shank += -l1 * l2 * m2 * s * vt**2 + l2 * m2 * g * np.sin(fs)
            eqs += [thigh, shank]
        derived = residual(model, q, v, a)
        np.testing.assert_allclose(derived, eqs, **TOL)
        printed10 = eqs[1] - (l1 - 1) * l2 * m2 * (
            np.cos(f1 - f2) * acc[1] + np.sin(f1 - f2) * v2**2
        )
        assert abs(derived[1] - printed10) > 1e-6  # the printed (10) is wrong unless l1 = 1


def test_model3_matches_printed_eqs_19_21_to_23_and_eq_20_erratum():
    m0, m1, m2, l1, l2, g, cx = P.values()
    J, cy, cphi, mt = P3["J"], P3["c_y"], P3["c_phi"], m0 + m1 + m2
    model = model3(**P3)
    assert model.coords == ("x", "y", "phi", "phi1", "phi2")
    for q, v, a in states(5):
        (x, y, phi, f1, f2), (_, _, _, v1, v2), (ax, ay, aphi, a1, a2) = q, v, a
        e19 = mt * ax - a1 * l1 * m1 * np.cos(f1) - a2 * l2 * m2 * np.cos(f2)
        e19 += v1**2 * l1 * m1 * np.sin(f1) + v2**2 * l2 * m2 * np.sin(f2) + cx * x
        cos_terms = v1**2 * l1 * m1 * np.cos(f1) + v2**2 * l2 * m2 * np.cos(f2)
        e20_base = mt * ay - a1 * l1 * m1 * np.sin(f1) - a2 * l2 * m2 * np.sin(f2) + cy * y - mt * g
        e21 = J * aphi + cphi * phi
        e22 = m1 * l1**2 * a1 - ax * l1 * m1 * np.cos(f1) - ay * l1 * m1 * np.sin(f1)
        e22 += l1 * m1 * g * np.sin(f1)
        e23 = m2 * l2**2 * a2 - ax * l2 * m2 * np.cos(f2) - ay * l2 * m2 * np.sin(f2)
        e23 += l2 * m2 * g * np.sin(f2)
        derived = residual(model, q, v, a)
        np.testing.assert_allclose(derived[[0, 2, 3, 4]], [e19, e21, e22, e23], **TOL)
        np.testing.assert_allclose(derived[1], e20_base - cos_terms, **TOL)  # derived
        np.testing.assert_allclose(derived[1] - (e20_base + cos_terms), -2 * cos_terms, **TOL)


def test_distributed_segments_reduce_to_point_masses_and_match_hand_formulas():
    point = {"com1": 1.0, "com2": 1.0, "gyr1": 0.0, "gyr2": 0.0}
    for k, (factory, params, n) in FACTORIES.items():
        ref, explicit = factory(**params), factory(**params, **point)
        for q, v, _ in states(n, 5):
            np.testing.assert_allclose(explicit.mass_matrix(q), ref.mass_matrix(q), **TOL)
            np.testing.assert_allclose(explicit.bias(q, v), ref.bias(q, v), **TOL, err_msg=str(k))
    m0, m1, m2, l1, l2, g, _ = P.values()
    c1, c2, r1, r2 = DIST.values()
    d1, d2 = model1(**P, **DIST), model2(**P, **DIST)
    for q, _, _ in states(5, 5):
        f1, f2 = q[1:3]
        a1 = np.array([
            [m0 + m1 + m2, -m1 * c1 * l1 * np.cos(f1), -m2 * c2 * l2 * np.cos(f2)],
            [-m1 * c1 * l1 * np.cos(f1), m1 * (c1**2 + r1**2) * l1**2, 0.0],
            [-m2 * c2 * l2 * np.cos(f2), 0.0, m2 * (c2**2 + r2**2) * l2**2],
        ])  # fmt: skip
        np.testing.assert_allclose(d1.mass_matrix(q[:3]), a1, **TOL)
        grav1 = [0.0, g * l1 * m1 * c1 * np.sin(f1), g * l2 * m2 * c2 * np.sin(f2)]
        np.testing.assert_allclose(d1.gravity(q[:3]), grav1, **TOL)
        a2 = d2.mass_matrix(q)
        np.testing.assert_allclose(a2[1, 1], (m1 * (c1**2 + r1**2) + m2) * l1**2, **TOL)
        np.testing.assert_allclose(a2[1, 2], m2 * c2 * l1 * l2 * np.cos(f1 - f2), **TOL)
        np.testing.assert_allclose(a2[2, 2], m2 * (c2**2 + r2**2) * l2**2, **TOL)
        np.testing.assert_allclose(a2[0, 1], -(m1 * c1 + m2) * l1 * np.cos(f1), **TOL)
        np.testing.assert_allclose(d2.gravity(q)[1], g * l1 * (m1 * c1 + m2) * np.sin(f1), **TOL)


@pytest.mark.parametrize("k", [1, 2, 3])
@pytest.mark.parametrize("dist", [False, True])
def test_mass_matrix_spd_and_energy_identity(k, dist):
    factory, params, n = FACTORIES[k]
    model, h = factory(**params, **(DIST if dist else {})), 1e-6
    eye = np.eye(n)
    for q, v, force in states(n):
        A = model.mass_matrix(q)
        np.testing.assert_allclose(A, A.T, rtol=0, atol=1e-12)
        assert np.linalg.eigvalsh(A).min() > 1e-6
        np.testing.assert_allclose(model.kinetic(q, v), 0.5 * v @ A @ v, **TOL)
        acc = model.acceleration(q, v, force)
        energy = model.kinetic(q, v) + model.potential(q)
        grad_q = [(model.kinetic(q + h * d, v) + model.potential(q + h * d)
                   - model.kinetic(q - h * d, v) - model.potential(q - h * d)) / (2 * h)
                  for d in eye]  # fmt: skip
        grad_v = [
            (model.kinetic(q, v + h * d) - model.kinetic(q, v - h * d)) / (2 * h) for d in eye
        ]
        d_energy = np.dot(grad_q, v) + np.dot(grad_v, acc)  # chain rule, finite differences
        np.testing.assert_allclose(d_energy, v @ force, rtol=1e-6, atol=1e-5 * (1 + abs(energy)))
        grad_pot = [
            (model.potential(q + h * d) - model.potential(q - h * d)) / (2 * h) for d in eye
        ]
        dv_dq = model.gravity(q) - model.spring_force(q)
        np.testing.assert_allclose(grad_pot, dv_dq, rtol=1e-6, atol=1e-5)


def test_positions_and_decoupled_base_rotation():
    model = model2(**P)
    q = np.array([0.2, 0.3, -0.4, -0.1, 0.5])
    knee = np.array([-0.2 + 0.45 * np.sin(0.3), -0.45 * np.cos(0.3)])
    foot = knee + 0.55 * np.array([np.sin(-0.4), -np.cos(-0.4)])
    assert model.body_names == ("base", "thighA", "shankA", "thighB", "shankB")
    np.testing.assert_allclose(model.com_positions(q)[:3], [[-0.2, 0.0], knee, foot], **TOL)
    m3 = model3(**P3)
    np.testing.assert_allclose(m3.mass_matrix(q)[2], [0, 0, P3["J"], 0, 0], **TOL)
    np.testing.assert_allclose(m3.bias(q, q)[2], 0.0, atol=1e-12)
