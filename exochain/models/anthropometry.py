"""Anthropometric link parameters for the exochain models, from published segment tables.

Sources:
    de Leva P. (1996), "Adjustments to Zatsiorsky-Seluyanov's segment inertia parameters",
    J. Biomech. 29(9):1223-1230, Table 4 (segment masses, COM positions, sagittal radii of
    gyration and lengths, by sex).
    Winter D. A., "Biomechanics and Motor Control of Human Movement", Table 4.1 (ankle height
    0.039 H, hip height 0.530 H).
    Doke J., Donelan J. M., Kuo A. D. (2005), J. Exp. Biol. 208:439 (measured natural leg
    swing about 0.64 Hz).

Presets (the paper's symbols): ``paper_preset`` (the paper's rule: whole-leg mass as a point
at the whole-leg length, base = head + arms + trunk, HAT), ``distributed_preset`` (the same
links as distributed de Leva segments) and ``equivalent_preset`` (exact equivalent point
masses keeping ``m r`` and ``I_hip``, the dropped mass moved to the base).

Leg geometry: a leg is hip joint centre -> knee -> lateral malleolus (de Leva's thigh and
shank) plus the ankle height 0.039 H (Winter) down to the sole. The foot itself lies
horizontal, so its heel-to-toe length (de Leva's foot row) adds nothing to the hip-to-floor
length; the foot's mass is placed on the leg axis at mid ankle height and its sagittal inertia
about its own COM is kept. Its forward offset from the leg axis (a few cm, < 0.1 % of I_hip)
is neglected. For the 1741 mm male reference, thigh + shank + ankle height = 924 mm, against
Winter's hip height 0.530 H = 923 mm.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from exochain.errors import ParameterError

G = 9.81  # gravitational acceleration, m/s^2
MEASURED_LEG_SWING_HZ = 0.64  # natural leg swing, Hz (Doke, Donelan & Kuo 2005)
ANKLE_HEIGHT_FRACTION = 0.039  # malleolus height / stature (Winter, Table 4.1)
REFERENCE_STATURE = {"male": 1.741, "female": 1.735}  # de Leva (1996), m
MASS_RANGE = (20.0, 300.0)  # kg
HEIGHT_RANGE = (1.0, 2.5)  # m
MODELS = ("model1", "model2", "model3")

# de Leva (1996) Table 4: mass %, COM % from the proximal end, length mm, sagittal gyration %.
_DE_LEVA: dict[str, dict[str, tuple[float, float, float, float]]] = {
    "male": {
        "thigh": (14.16, 40.95, 422.2, 32.9),
        "shank": (4.33, 44.59, 434.0, 25.5),
        "foot": (1.37, 44.15, 258.1, 25.7),
        "trunk": (43.46, 44.86, 531.9, 37.2),
    },
    "female": {
        "thigh": (14.78, 36.12, 368.5, 36.9),
        "shank": (4.81, 44.16, 432.3, 27.1),
        "foot": (1.29, 40.14, 228.3, 29.9),
        "trunk": (42.57, 41.51, 529.3, 35.7),
    },
}
# de Leva (1996) Table 4, mass % only: head; one arm = upper arm + forearm + hand.
_DE_LEVA_MASS_ONLY = {
    "male": {"head": 6.94, "arm": 2.71 + 1.62 + 0.61},
    "female": {"head": 6.68, "arm": 2.55 + 1.38 + 0.56},
}
_SOURCE = "de Leva 1996 Table 4; Winter Table 4.1 (ankle height 0.039 H)"


def _check_range(name: str, value: float, bounds: tuple[float, float], unit: str) -> float:
    try:
        ok = math.isfinite(float(value)) and bounds[0] <= float(value) <= bounds[1]
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise ParameterError(
            f"{name} must be in [{bounds[0]:g}, {bounds[1]:g}] {unit}, got {value!r}"
        )
    return float(value)


def _check_choice(name: str, value: str, accepted: Sequence[str]) -> str:
    if value not in accepted:
        raise ParameterError(f"{name} must be one of {', '.join(accepted)}, got {value!r}")
    return value


@dataclass(frozen=True, kw_only=True)
class Segment:
    """A rigid planar segment swinging about its proximal joint (sagittal plane).

    Attributes:
        name: Segment name.
        mass: Mass, kg.
        length: Proximal joint to distal end, m.
        com_fraction: COM distance from the proximal joint as a fraction of ``length``.
        gyration_fraction: Sagittal radius of gyration about the COM as a fraction of
            ``length``. A point mass at the distal end is ``com_fraction=1``,
            ``gyration_fraction=0``.
    """

    name: str
    mass: float
    length: float
    com_fraction: float
    gyration_fraction: float

    def __post_init__(self) -> None:
        for field in ("mass", "length", "com_fraction", "gyration_fraction"):
            value, positive = getattr(self, field), field in ("mass", "length")
            if not (math.isfinite(value) and (value > 0 if positive else value >= 0)):
                accepted = "> 0" if positive else ">= 0"
                raise ParameterError(
                    f"segment {self.name!r}: {field} must be finite and {accepted}, got {value!r}"
                )

    @property
    def com_distance(self) -> float:
        """COM distance ``r`` from the proximal joint, m."""
        return self.com_fraction * self.length

    @property
    def inertia_com(self) -> float:
        """Sagittal moment of inertia about the COM, ``m (gyr L)^2``, kg m^2."""
        return self.mass * (self.gyration_fraction * self.length) ** 2

    @property
    def inertia_proximal(self) -> float:
        """Moment of inertia about the proximal joint, ``I_com + m r^2``, kg m^2."""
        return self.inertia_com + self.mass * self.com_distance**2


@dataclass(frozen=True, kw_only=True)
class Body:
    """Segment parameters of one subject (de Leva 1996 Table 4; sides are identical).

    Attributes:
        mass: Body mass, kg.
        height: Stature, m.
        sex: ``"male"`` or ``"female"``.
        thigh: Hip joint centre -> knee joint centre.
        shank: Knee joint centre -> lateral malleolus.
        foot: Heel -> toe tip (horizontal when standing).
        trunk: Suprasternale -> mid-hip.
        hat_mass: Head + two arms (upper arm, forearm, hand) + trunk, 60.28 % (male) or
            58.23 % (female) of the body mass, kg.
        ankle_height: Malleolus height above the sole, 0.039 H (Winter), m.
    """

    mass: float
    height: float
    sex: str
    thigh: Segment
    shank: Segment
    foot: Segment
    trunk: Segment
    hat_mass: float
    ankle_height: float

    @property
    def leg_mass(self) -> float:
        """One leg, thigh + shank + foot (19.86 % male, 20.88 % female), kg."""
        return self.thigh.mass + self.shank.mass + self.foot.mass

    @property
    def hat_inertia(self) -> float:
        """Approximate HAT sagittal inertia about its COM, kg m^2.

        The whole HAT mass is given the trunk's sagittal radius of gyration (de Leva's trunk
        row). Head and arms sit farther from the COM than the trunk average, so this is an
        underestimate; it is the base inertia ``J`` of model3.
        """
        return self.hat_mass * (self.trunk.gyration_fraction * self.trunk.length) ** 2


def _seg(name: str, mass: float, length: float, com: float, gyr: float) -> Segment:
    return Segment(name=name, mass=mass, length=length, com_fraction=com, gyration_fraction=gyr)


def _point(name: str, mass: float, length: float, com: float = 1.0) -> Segment:
    return _seg(name, mass, length, com, 0.0)


def body_segments(*, mass: float, height: float, sex: str) -> Body:
    """Segment parameters scaled to a subject (de Leva 1996 Table 4).

    Args:
        mass: Body mass, kg, in [20, 300].
        height: Stature, m, in [1.0, 2.5]; lengths scale by height / reference stature
            (1.741 m male, 1.735 m female).
        sex: ``"male"`` or ``"female"``.

    Returns:
        The subject's Body.

    Raises:
        ParameterError: A value is out of range.
    """
    mass = _check_range("mass", mass, MASS_RANGE, "kg")
    height = _check_range("height", height, HEIGHT_RANGE, "m")
    sex = _check_choice("sex", sex, tuple(REFERENCE_STATURE))
    scale = height / REFERENCE_STATURE[sex]
    seg = {
        name: _seg(name, mass * m / 100.0, scale * length_mm / 1000.0, com / 100.0, gyr / 100.0)
        for name, (m, com, length_mm, gyr) in _DE_LEVA[sex].items()
    }
    hat = _DE_LEVA_MASS_ONLY[sex]
    return Body(
        mass=mass,
        height=height,
        sex=sex,
        thigh=seg["thigh"],
        shank=seg["shank"],
        foot=seg["foot"],
        trunk=seg["trunk"],
        hat_mass=seg["trunk"].mass + mass * (hat["head"] + 2.0 * hat["arm"]) / 100.0,
        ankle_height=ANKLE_HEIGHT_FRACTION * height,
    )


def _composite(name: str, parts: Sequence[tuple[float, float, float]], length: float) -> Segment:
    """Rigid union of parts given as (mass kg, COM distance from the joint m, I_com kg m^2)."""
    mass = sum(m for m, _, _ in parts)
    first = sum(m * d for m, d, _ in parts)
    inertia = sum(i + m * d * d for m, d, i in parts)  # parallel axis theorem, about the joint
    r = first / mass
    i_com = inertia - mass * r * r
    gyr = math.sqrt(max(i_com, 0.0) / mass) / length
    return _seg(name, mass, length, r / length, gyr)


def _foot_part(body: Body, offset: float) -> tuple[float, float, float]:
    """The foot on the leg axis at mid ankle height, ``offset`` below the joint to the ankle."""
    return (body.foot.mass, offset + 0.5 * body.ankle_height, body.foot.inertia_com)


def whole_leg(body: Body) -> Segment:
    """Extended leg (thigh + shank + foot) as one rigid segment about the hip.

    The length is thigh + shank + ankle height (hip to sole); see the module docstring for
    the foot placement.
    """
    t, s = body.thigh, body.shank
    parts = [
        (t.mass, t.com_distance, t.inertia_com),
        (s.mass, t.length + s.com_distance, s.inertia_com),
        _foot_part(body, t.length + s.length),
    ]
    return _composite("leg", parts, t.length + s.length + body.ankle_height)


def shank_and_foot(body: Body) -> Segment:
    """Shank + foot as one rigid segment about the knee, length shank + ankle height."""
    s = body.shank
    parts = [(s.mass, s.com_distance, s.inertia_com), _foot_part(body, s.length)]
    return _composite("shank+foot", parts, s.length + body.ankle_height)


@dataclass(frozen=True, kw_only=True)
class EquivalentPointMass:
    """Point mass dynamically equivalent to a rigid segment swinging about its joint.

    Attributes:
        mass: ``m' = (m r)^2 / I``, kg.
        distance: ``l' = I / (m r)``, m, from the joint.
        remainder: ``m - m'``, kg, to be put at the joint (the base) so the total is kept.
    """

    mass: float
    distance: float
    remainder: float


def equivalent_point_mass(segment: Segment) -> EquivalentPointMass:
    """Exact equivalent point mass: keeps ``m r`` and ``I_prox``; ``m - m'`` goes to the joint.

    Mass, first moment and joint inertia fix a rigid link's energy on a moving joint. Raises
    ParameterError if the COM is at the joint (``r = 0``).
    """
    first = segment.mass * segment.com_distance
    if first <= 0:
        raise ParameterError(f"segment {segment.name!r}: COM distance must be > 0, got 0")
    inertia = segment.inertia_proximal
    m_eq = first * first / inertia
    return EquivalentPointMass(mass=m_eq, distance=inertia / first, remainder=segment.mass - m_eq)


def natural_frequency_hz(segment: Segment, *, g: float = G) -> float:
    """Small-amplitude free swing about a fixed joint, ``sqrt(m g r / I_prox) / (2 pi)``, Hz."""
    omega = math.sqrt(segment.mass * g * segment.com_distance / segment.inertia_proximal)
    return omega / (2.0 * math.pi)


@dataclass(frozen=True, kw_only=True)
class Preset:
    """Model parameters with the rule and sources they come from.

    Attributes:
        model: ``"model1"``, ``"model2"`` or ``"model3"``.
        params: The model's parameters: masses kg, lengths m, ``J`` kg m^2, com/gyr fractions.
        rule: ``"paper"``, ``"distributed"`` or ``"equivalent"``.
        source: Tables used.
    """

    model: str
    params: dict[str, float]
    rule: str
    source: str


_RULE_SOURCE = {
    "paper": "paper rule (point masses)",
    "distributed": "distributed segments",
    "equivalent": "exact equivalent point masses",
}


def _start(model: str, mass: float, height: float, sex: str) -> tuple[str, Body]:
    return _check_choice("model", model, MODELS), body_segments(mass=mass, height=height, sex=sex)


def _preset(model: str, rule: str, body: Body, m0: float, links: tuple[Segment, Segment]) -> Preset:
    params = {"m0": m0} | ({"J": body.hat_inertia} if model == "model3" else {})
    for i, link in enumerate(links, start=1):
        params |= {f"m{i}": link.mass, f"l{i}": link.length}
        params |= {f"com{i}": link.com_fraction, f"gyr{i}": link.gyration_fraction}
    return Preset(model=model, params=params, rule=rule, source=f"{_RULE_SOURCE[rule]}; {_SOURCE}")


def paper_preset(model: str, *, mass: float, height: float, sex: str) -> Preset:
    """The paper's rule: point-mass links (``com=1``, ``gyr=0``), base = HAT mass.

    model1/model3: each leg is the whole-leg mass at thigh + shank + ankle height (the
    paper sums the link lengths; the foot is horizontal, so its length is replaced by the
    ankle height). model2: thigh mass at the knee, shank + foot mass at shank + ankle height.
    model3: ``J`` is ``Body.hat_inertia``.
    """
    model, body = _start(model, mass, height, sex)
    if model == "model2":
        sf = shank_and_foot(body)
        link1 = _point("thigh", body.thigh.mass, body.thigh.length)
        link2 = _point("shank+foot", sf.mass, sf.length)
    else:
        leg = whole_leg(body)
        link1 = link2 = _point("leg", leg.mass, leg.length)
    return _preset(model, "paper", body, body.hat_mass, (link1, link2))


def distributed_preset(model: str, *, mass: float, height: float, sex: str) -> Preset:
    """The paper's links as distributed rigid segments (de Leva COM and gyration), base = HAT."""
    model, body = _start(model, mass, height, sex)
    if model == "model2":
        link1, link2 = body.thigh, shank_and_foot(body)
    else:
        link1 = link2 = whole_leg(body)
    return _preset(model, "distributed", body, body.hat_mass, (link1, link2))


def equivalent_preset(model: str, *, mass: float, height: float, sex: str) -> Preset:
    """Exact equivalent point masses (``gyr=0``); the mass they drop is added to ``m0``.

    model1/model3: each leg is ``m'`` at ``l'`` (``com=1``). model2: the shank + foot's
    ``m'`` sits at ``l'`` along the shank (``com2 = l'/l2``), its remainder at the knee joins
    the thigh, and the loaded thigh's ``m'`` sits at ``com1 = l'/l1`` so the knee stays at
    the thigh length; the thigh's remainder goes to the base. The dynamics equal those of
    ``distributed_preset`` exactly; the total mass is kept.
    """
    model, body = _start(model, mass, height, sex)
    if model == "model2":
        t, sf = body.thigh, shank_and_foot(body)
        eq2 = equivalent_point_mass(sf)
        knee_load = (eq2.remainder, t.length, 0.0)
        loaded = _composite("thigh", [(t.mass, t.com_distance, t.inertia_com), knee_load], t.length)
        eq1 = equivalent_point_mass(loaded)
        link1 = _point("thigh", eq1.mass, t.length, eq1.distance / t.length)
        link2 = _point("shank+foot", eq2.mass, sf.length, eq2.distance / sf.length)
        remainder = eq1.remainder
    else:
        eq = equivalent_point_mass(whole_leg(body))
        link1 = link2 = _point("leg", eq.mass, eq.distance)
        remainder = eq.remainder
    return _preset(model, "equivalent", body, body.hat_mass + 2.0 * remainder, (link1, link2))


def leg_swing_frequencies(*, mass: float, height: float, sex: str) -> dict[str, float]:
    """Free leg-swing frequencies about a fixed hip (model1 legs), Hz, and the paper's error.

    Returns:
        ``paper``, ``distributed`` and ``equivalent`` frequencies in Hz, ``measured``
        (0.64 Hz, Doke et al. 2005) and ``paper_error``, the paper rule's relative error
        ``f_paper / f_distributed - 1``.
    """
    body = body_segments(mass=mass, height=height, sex=sex)
    leg = whole_leg(body)
    eq = equivalent_point_mass(leg)
    f_paper = natural_frequency_hz(_point("leg", leg.mass, leg.length))
    f_dist = natural_frequency_hz(leg)
    return {
        "paper": f_paper,
        "distributed": f_dist,
        "equivalent": natural_frequency_hz(_point("leg", eq.mass, eq.distance)),
        "measured": MEASURED_LEG_SWING_HZ,
        "paper_error": f_paper / f_dist - 1.0,
    }
