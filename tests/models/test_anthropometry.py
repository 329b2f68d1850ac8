"""Tests of exochain.models.anthropometry against de Leva (1996) Table 4 and Winter Table 4.1."""

from __future__ import annotations

import dataclasses
import math
import re
from typing import Any

import numpy as np
import pytest

from exochain.errors import ParameterError
from exochain.models.anthropometry import (
    MEASURED_LEG_SWING_HZ,
    MODELS,
    Segment,
    body_segments,
    distributed_preset,
    equivalent_point_mass,
    equivalent_preset,
    leg_swing_frequencies,
    natural_frequency_hz,
    paper_preset,
    shank_and_foot,
    whole_leg,
)

PRESETS = (paper_preset, distributed_preset, equivalent_preset)
SUBJECTS: tuple[dict[str, Any], ...] = (
    {"mass": 70.0, "height": 1.741, "sex": "male"},
    {"mass": 75.0, "height": 1.75, "sex": "male"},
    {"mass": 60.0, "height": 1.65, "sex": "female"},
    {"mass": 95.0, "height": 1.9, "sex": "female"},
)


def _seg(mass: float, length: float, com: float, gyr: float) -> Segment:
    return Segment(name="s", mass=mass, length=length, com_fraction=com, gyration_fraction=gyr)


def _link(params: dict[str, float], i: int) -> tuple[float, float, float, float]:
    """(mass, length, first moment m r, proximal inertia) of link i of a preset."""
    m, length = params[f"m{i}"], params[f"l{i}"]
    r, k = params[f"com{i}"] * length, params[f"gyr{i}"] * length
    return m, length, m * r, m * (k * k + r * r)


def test_segment_masses_and_lengths_of_the_reference_male() -> None:
    body = body_segments(mass=70.0, height=1.741, sex="male")
    got = [body.thigh.mass, body.shank.mass, body.foot.mass, body.trunk.mass]
    np.testing.assert_allclose(got, np.array([0.1416, 0.0433, 0.0137, 0.4346]) * 70, rtol=1e-12)
    lengths = [body.thigh.length, body.shank.length, body.foot.length, body.trunk.length]
    np.testing.assert_allclose(lengths, [0.4222, 0.4340, 0.2581, 0.5319], rtol=1e-12)
    np.testing.assert_allclose(body.thigh.com_fraction, 0.4095, rtol=1e-12)
    np.testing.assert_allclose(body.shank.gyration_fraction, 0.255, rtol=1e-12)
    np.testing.assert_allclose(body.hat_mass, 0.6028 * 70, rtol=1e-12)
    np.testing.assert_allclose(body.leg_mass, 0.1986 * 70, rtol=1e-12)
    np.testing.assert_allclose(body.ankle_height, 0.039 * 1.741, rtol=1e-12)


@pytest.mark.parametrize("subject", SUBJECTS)
def test_hat_and_two_legs_are_the_whole_body(subject: dict) -> None:
    body = body_segments(**subject)
    # de Leva's percentages are rounded to 0.01 %: the female rows add up to 99.99 %.
    np.testing.assert_allclose(body.hat_mass + 2 * body.leg_mass, subject["mass"], rtol=1.5e-4)


def test_female_reference_row() -> None:
    body = body_segments(mass=60.0, height=1.735, sex="female")
    np.testing.assert_allclose(body.thigh.mass, 0.1478 * 60, rtol=1e-12)
    np.testing.assert_allclose(body.thigh.length, 0.3685, rtol=1e-12)
    np.testing.assert_allclose(body.hat_mass, 0.5823 * 60, rtol=1e-12)


@pytest.mark.parametrize("sex", ["male", "female"])
def test_lengths_scale_with_height_and_masses_do_not(sex: str) -> None:
    short = body_segments(mass=70.0, height=1.5, sex=sex)
    tall = body_segments(mass=70.0, height=2.0, sex=sex)
    for name in ("thigh", "shank", "foot", "trunk"):
        a, b = getattr(short, name), getattr(tall, name)
        np.testing.assert_allclose(b.length / a.length, 2.0 / 1.5, rtol=1e-12)
        np.testing.assert_allclose(b.mass, a.mass, rtol=1e-12)
    np.testing.assert_allclose(whole_leg(tall).length / whole_leg(short).length, 2.0 / 1.5)


def test_segment_derived_properties() -> None:
    s = _seg(mass=3.0, length=0.5, com=0.4, gyr=0.3)
    np.testing.assert_allclose(s.com_distance, 0.2, rtol=1e-12)
    np.testing.assert_allclose(s.inertia_com, 3.0 * 0.15**2, rtol=1e-12)
    np.testing.assert_allclose(s.inertia_proximal, 3.0 * (0.15**2 + 0.2**2), rtol=1e-12)
    point = _seg(mass=2.0, length=0.9, com=1.0, gyr=0.0)
    assert point.inertia_com == 0.0
    np.testing.assert_allclose(point.inertia_proximal, 2.0 * 0.81, rtol=1e-12)
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.mass = 4.0  # type: ignore[misc]


def test_whole_leg_composite_by_the_parallel_axis_theorem() -> None:
    body = body_segments(mass=70.0, height=1.741, sex="male")
    t, s, f, h = body.thigh, body.shank, body.foot, body.ankle_height
    leg = whole_leg(body)
    d_shank, d_foot = t.length + s.com_distance, t.length + s.length + h / 2
    first = t.mass * t.com_distance + s.mass * d_shank + f.mass * d_foot
    inertia = (
        t.inertia_proximal
        + s.inertia_com
        + s.mass * d_shank**2
        + f.inertia_com
        + f.mass * d_foot**2
    )
    np.testing.assert_allclose(leg.mass, body.leg_mass, rtol=1e-12)
    np.testing.assert_allclose(leg.length, t.length + s.length + h, rtol=1e-12)
    np.testing.assert_allclose(leg.mass * leg.com_distance, first, rtol=1e-12)
    np.testing.assert_allclose(leg.inertia_proximal, inertia, rtol=1e-12)
    # hip -> sole agrees with Winter's hip height 0.530 H to well under 1 %
    np.testing.assert_allclose(leg.length, 0.530 * 1.741, rtol=5e-3)
    sf = shank_and_foot(body)
    np.testing.assert_allclose(sf.mass, s.mass + f.mass, rtol=1e-12)
    np.testing.assert_allclose(sf.length, s.length + h, rtol=1e-12)


@pytest.mark.parametrize("subject", SUBJECTS)
def test_equivalent_point_mass_keeps_first_moment_inertia_and_total_mass(subject: dict) -> None:
    body = body_segments(**subject)
    for seg in (whole_leg(body), shank_and_foot(body), body.thigh):
        eq = equivalent_point_mass(seg)
        np.testing.assert_allclose(eq.mass * eq.distance, seg.mass * seg.com_distance, rtol=1e-12)
        np.testing.assert_allclose(eq.mass * eq.distance**2, seg.inertia_proximal, rtol=1e-12)
        np.testing.assert_allclose(eq.mass + eq.remainder, seg.mass, rtol=1e-12)
        assert 0 < eq.mass < seg.mass
        assert seg.com_distance < eq.distance < seg.length


def test_equivalent_point_mass_of_a_point_mass_is_itself() -> None:
    eq = equivalent_point_mass(_seg(mass=5.0, length=0.8, com=1.0, gyr=0.0))
    np.testing.assert_allclose([eq.mass, eq.distance, eq.remainder], [5.0, 0.8, 0.0], atol=1e-12)


@pytest.mark.parametrize("model", MODELS)
def test_paper_rule_uses_end_point_masses(model: str) -> None:
    subject = SUBJECTS[1]
    body = body_segments(**subject)
    preset = paper_preset(model, **subject)
    p = preset.params
    assert (preset.model, preset.rule) == (model, "paper")
    assert "de Leva" in preset.source
    assert [p["com1"], p["com2"], p["gyr1"], p["gyr2"]] == [1.0, 1.0, 0.0, 0.0]
    np.testing.assert_allclose(p["m0"], body.hat_mass, rtol=1e-12)
    if model == "model2":
        np.testing.assert_allclose([p["m1"], p["l1"]], [body.thigh.mass, body.thigh.length])
        sf = shank_and_foot(body)
        np.testing.assert_allclose([p["m2"], p["l2"]], [sf.mass, sf.length], rtol=1e-12)
    else:
        leg = whole_leg(body)
        np.testing.assert_allclose([p["m1"], p["m2"]], [leg.mass] * 2, rtol=1e-12)
        np.testing.assert_allclose([p["l1"], p["l2"]], [leg.length] * 2, rtol=1e-12)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("preset", PRESETS)
@pytest.mark.parametrize("subject", SUBJECTS)
def test_presets_keep_the_total_mass(model: str, preset, subject: dict) -> None:
    p = preset(model, **subject).params
    legs = 2 * (p["m1"] + p["m2"]) if model == "model2" else p["m1"] + p["m2"]
    body = body_segments(**subject)
    np.testing.assert_allclose(p["m0"] + legs, body.hat_mass + 2 * body.leg_mass, rtol=1e-12)
    keys = {"m0", "m1", "m2", "l1", "l2", "com1", "com2", "gyr1", "gyr2"}
    assert set(p) == (keys | {"J"} if model == "model3" else keys)
    assert all(isinstance(v, float) and math.isfinite(v) for v in p.values())


@pytest.mark.parametrize("model", ["model1", "model3"])
def test_equivalent_one_link_legs_match_the_distributed_legs(model: str) -> None:
    dist, eq = (f(model, **SUBJECTS[1]).params for f in (distributed_preset, equivalent_preset))
    assert [eq["com1"], eq["gyr1"]] == [1.0, 0.0]
    for i in (1, 2):
        np.testing.assert_allclose(_link(eq, i)[2:], _link(dist, i)[2:], rtol=1e-12)
    if model == "model3":
        np.testing.assert_allclose(eq["J"], dist["J"], rtol=1e-12)
        assert dist["J"] > 0


@pytest.mark.parametrize("subject", SUBJECTS)
def test_equivalent_two_link_legs_have_the_distributed_dynamics(subject: dict) -> None:
    """Hip-fixed double pendulum: M11, M12 / cos, M22 and the gravity terms all agree."""
    terms = []
    for f in (distributed_preset, equivalent_preset):
        p = f("model2", **subject).params
        m1, l1, s1, i1 = _link(p, 1)
        m2, _, s2, i2 = _link(p, 2)
        terms.append([i1 + m2 * l1**2, l1 * s2, i2, s1 + m2 * l1, s2, 2 * (m1 + m2) + p["m0"]])
    np.testing.assert_allclose(terms[1], terms[0], rtol=1e-12)
    eq = equivalent_preset("model2", **subject).params
    np.testing.assert_allclose(eq["l1"], body_segments(**subject).thigh.length, rtol=1e-12)
    assert eq["gyr1"] == eq["gyr2"] == 0.0
    assert 0 < eq["com1"] <= 1 and 0 < eq["com2"] <= 1


@pytest.mark.parametrize("subject", SUBJECTS)
def test_leg_swing_frequency_and_paper_rule_error(subject: dict) -> None:
    f = leg_swing_frequencies(**subject)
    assert 0.55 < f["distributed"] < 0.95  # measured ~0.64 Hz (Doke, Donelan & Kuo 2005)
    np.testing.assert_allclose(f["equivalent"], f["distributed"], rtol=1e-12)
    assert f["paper"] < f["distributed"]
    # the paper rule's point mass at the sole is about 22-23 % too slow
    assert -0.30 < f["paper_error"] < -0.15
    np.testing.assert_allclose(f["paper_error"], f["paper"] / f["distributed"] - 1, rtol=1e-12)
    assert f["measured"] == MEASURED_LEG_SWING_HZ == 0.64


def test_natural_frequency_of_a_simple_pendulum() -> None:
    point = _seg(mass=3.0, length=0.9, com=1.0, gyr=0.0)
    expected = math.sqrt(9.81 / 0.9) / (2 * math.pi)
    np.testing.assert_allclose(natural_frequency_hz(point), expected, rtol=1e-12)
    np.testing.assert_allclose(
        natural_frequency_hz(point, g=1.62), expected * math.sqrt(1.62 / 9.81)
    )
    rod = _seg(mass=3.0, length=0.9, com=0.5, gyr=1 / math.sqrt(12))  # uniform rod: 3g / 2L
    np.testing.assert_allclose(
        natural_frequency_hz(rod), math.sqrt(1.5 * 9.81 / 0.9) / (2 * math.pi), rtol=1e-12
    )


@pytest.mark.parametrize(
    ("kwargs", "shown"),
    [
        ({"mass": 500.0, "height": 1.75, "sex": "male"}, "500.0"),
        ({"mass": 10.0, "height": 1.75, "sex": "male"}, "10.0"),
        ({"mass": float("nan"), "height": 1.75, "sex": "male"}, "nan"),
        ({"mass": "heavy", "height": 1.75, "sex": "male"}, "'heavy'"),
        ({"mass": 75.0, "height": 3.0, "sex": "male"}, "3.0"),
        ({"mass": 75.0, "height": 0.5, "sex": "female"}, "0.5"),
        ({"mass": 75.0, "height": 1.75, "sex": "M"}, "'M'"),
    ],
)
def test_bad_subjects_raise_parameter_error_naming_the_value(kwargs: dict, shown: str) -> None:
    with pytest.raises(ParameterError, match=re.escape(shown)):
        body_segments(**kwargs)
    with pytest.raises(ValueError, match=re.escape(shown)):
        paper_preset("model1", **kwargs)


def test_range_is_in_the_message() -> None:
    with pytest.raises(ParameterError, match=re.escape("[20, 300] kg")):
        body_segments(mass=301.0, height=1.75, sex="male")
    with pytest.raises(ParameterError, match=re.escape("[1, 2.5] m")):
        body_segments(mass=75.0, height=2.6, sex="male")


@pytest.mark.parametrize("preset", PRESETS)
def test_unknown_model_raises(preset) -> None:
    with pytest.raises(ParameterError, match="'model4'"):
        preset("model4", mass=75.0, height=1.75, sex="male")


def test_bad_segments_raise() -> None:
    with pytest.raises(ParameterError, match=re.escape("-1.0")):
        _seg(mass=-1.0, length=0.5, com=0.5, gyr=0.3)
    with pytest.raises(ParameterError, match="length"):
        _seg(mass=1.0, length=0.0, com=0.5, gyr=0.3)
    with pytest.raises(ParameterError, match="inf"):
        _seg(mass=1.0, length=0.5, com=math.inf, gyr=0.3)
    with pytest.raises(ParameterError, match="COM distance"):
        equivalent_point_mass(_seg(mass=1.0, length=0.5, com=0.0, gyr=0.3))
