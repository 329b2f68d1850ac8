"""Human-plus-exoskeleton chains: segment pairs, straps, the exoskeleton's actuators, presets.

A model file declares its exoskeleton in an ``<exoskeleton>`` element (other URDF parsers, and
exochain's ``<exochain>`` reader, ignore it)::

    <exoskeleton>
      <pair human="hip_a" exo="hip_a_exo" stiffness="300" damping="3"/>
      <actuator joint="hip_a_exo"/>
    </exoskeleton>

A ``pair`` names the joints whose child links are a human segment and the exoskeleton segment
strapped to it. Its strap is a torsional spring-damper on the difference of their absolute
angles (`exochain.forces.Strap`; stiffness N m/rad, damping N m s/rad, both 0: no strap, the
pair only matters to `exochain.analysis.comfort`); `exochain.forces.model_forces` adds the straps to
every simulation of the chain. An ``actuator`` names a joint the exoskeleton drives.

The builtin models: ``exo_paper`` (the paper's configuration, a human leg and an exoskeleton leg
on the common hip) and ``exo_strapped`` (an exoskeleton strapped to each leg of model 2, or
bolted to it with ``attach="rigid"``). The exoskeleton legs have their own hip and knee joints
coaxial with the human's, so with zero straps the exoskeleton is a leg of its own (it shares
only the hip) and with very stiff straps it moves as if bolted on. A strap between two joint
axes that are not the same joint could not be a URDF joint: the knee strap closes the loop
human thigh - knee - shank - cuff - exoskeleton shank - knee - thigh - cuff, hence a force.

Energy: ``Trajectory.potential`` leaves the strap springs out (it counts `Spring` forces only);
`exochain.analysis.comfort` reports the strap torques and the work of the actuators.
"""

from __future__ import annotations

import functools
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from exochain.chain import Chain
from exochain.errors import ModelError, ParameterError
from exochain.forces import Force, Relay
from exochain.forces.strap import Strap
from exochain.models import anthropometry

MODELS = ("exo_paper", "exo_strapped")
RULES = ("paper", "distributed", "equivalent")
_PRESETS = {
    "paper": anthropometry.paper_preset,
    "distributed": anthropometry.distributed_preset,
    "equivalent": anthropometry.equivalent_preset,
}


@dataclass(frozen=True)
class SegmentPair:
    """A human segment and the exoskeleton segment beside it.

    Attributes:
        human_joint: The joint whose child is the human segment.
        exo_joint: The joint whose child is the exoskeleton segment.
        human: The human segment's paper coordinate (absolute angle).
        exo: The exoskeleton segment's paper coordinate.
        stiffness: Strap stiffness on ``exo - human``, N m/rad (0: no strap spring).
        damping: Strap damping, N m s/rad.
    """

    human_joint: str
    exo_joint: str
    human: str
    exo: str
    stiffness: float
    damping: float

    @property
    def strapped(self) -> bool:
        """Whether a strap couples the two segments."""
        return self.stiffness > 0 or self.damping > 0


@dataclass(frozen=True)
class ExoskeletonSpec:
    """The ``<exoskeleton>`` element of a chain.

    Attributes:
        pairs: The human/exoskeleton segment pairs, in document order.
        actuators: The joints the exoskeleton drives.
    """

    pairs: tuple[SegmentPair, ...]
    actuators: tuple[str, ...]


def spec(chain: Chain) -> ExoskeletonSpec:
    """Return the chain's exoskeleton (empty if it declares none).

    Raises:
        ModelError: An element names a joint the chain does not have, or a bad number.
        CoordinatesError: The chain declares pairs but has no paper coordinates.
    """
    return _spec(chain.urdf, chain.joint_names, chain)


def is_exoskeleton(chain: Chain) -> bool:
    """Whether the chain declares human/exoskeleton segment pairs."""
    return bool(spec(chain).pairs)


def strap_forces(chain: Chain) -> list[Force]:
    """Return the chain's straps as one `Strap` force (an empty list if it has none)."""
    if "<exoskeleton" not in chain.urdf:
        return []
    pairs = [(p.human, p.exo, p.stiffness, p.damping) for p in spec(chain).pairs if p.strapped]
    return [Strap(pairs)] if pairs else []


def exo_relay(
    chain: Chain, gains: float | Mapping[str, float], *, coords: str = "joint", **options: object
) -> Relay:
    """Relay torques ``E sign(q')`` at the exoskeleton's actuated joints.

    Args:
        chain: A chain with an ``<exoskeleton>`` element.
        gains: One gain for every actuator (N m), or gains by actuated joint name.
        coords: ``"joint"`` (default): a torque at each actuated joint, between the bodies it
            joins, on its joint rate (for a knee, ``phi_shank' - phi_thigh'``); ``"paper"``: the
            paper's law (4) on the child segment's absolute angle.
        **options: `Relay` options (``smoothing``, ``eps``).

    Raises:
        ParameterError: A gain for a joint the exoskeleton does not actuate.
    """
    actuators = spec(chain).actuators
    if not actuators:
        raise ParameterError(f"{chain.name} declares no exoskeleton actuators")
    if isinstance(gains, Mapping):
        unknown = sorted(set(gains) - set(actuators))
        if unknown:
            raise ParameterError(
                f"gain for joint {unknown[0]!r}, which the exoskeleton of {chain.name} does not "
                f"actuate; accepted: {', '.join(actuators)}"
            )
        by_joint = {j: float(gains.get(j, 0.0)) for j in actuators}
    else:
        by_joint = dict.fromkeys(actuators, float(gains))
    if coords == "paper":
        names = dict(zip(chain.joint_names, chain.coordinate_names("paper"), strict=True))
        by_joint = {names[j]: e for j, e in by_joint.items()}
    return Relay(by_joint, coords=coords, **options)  # type: ignore[arg-type]


def person_params(
    model: str, *, mass: float, height: float, sex: str = "male", rule: str = "distributed"
) -> dict[str, float]:
    """The human part of ``exo_paper`` / ``exo_strapped`` for a subject (model 2's preset).

    Args:
        model: ``"exo_paper"`` or ``"exo_strapped"``.
        mass: Body mass, kg.
        height: Stature, m.
        sex: ``"male"`` or ``"female"``.
        rule: ``"paper"``, ``"distributed"`` or ``"equivalent"``.

    Returns:
        xacro arguments ``m0 m1 m2 l1 l2 com1 com2 gyr1 gyr2``; the exoskeleton's bars take the
        human segments' lengths.
    """
    if model not in MODELS:
        raise ParameterError(f"model={model!r}: accepted: {', '.join(MODELS)}")
    if rule not in RULES:
        raise ParameterError(f"rule={rule!r}: accepted: {', '.join(RULES)}")
    return dict(_PRESETS[rule]("model2", mass=mass, height=height, sex=sex).params)


def load_person(
    model: str,
    *,
    mass: float,
    height: float,
    sex: str = "male",
    rule: str = "distributed",
    **params: object,
) -> Chain:
    """Load ``exo_paper`` or ``exo_strapped`` for a subject; ``params`` set the exoskeleton."""
    from exochain.models.loading import load_model

    arguments: dict[str, Any] = {
        **person_params(model, mass=mass, height=height, sex=sex, rule=rule),
        **params,
    }
    return load_model(model, **arguments)


@functools.lru_cache(maxsize=64)
def _parsed(urdf: str) -> tuple[tuple[str, ...], tuple[tuple[str, str, float, float], ...]]:
    root = ET.fromstring(urdf)
    pairs: list[tuple[str, str, float, float]] = []
    actuators: list[str] = []
    for element in root.findall("exoskeleton"):
        for child in element:
            if child.tag == "pair":
                pairs.append(
                    (
                        child.get("human", ""),
                        child.get("exo", ""),
                        _number(child, "stiffness"),
                        _number(child, "damping"),
                    )
                )
            elif child.tag == "actuator":
                actuators.append(child.get("joint", ""))
            else:
                raise ModelError(
                    f"unknown element <{child.tag}> in <exoskeleton>; accepted: pair, actuator"
                )
    return tuple(actuators), tuple(pairs)


def _spec(urdf: str, joints: tuple[str, ...], chain: Chain) -> ExoskeletonSpec:
    if "<exoskeleton" not in urdf:
        return ExoskeletonSpec(pairs=(), actuators=())
    actuators, raw = _parsed(urdf)
    for name in [*actuators, *(j for p in raw for j in p[:2])]:
        if name not in joints:
            raise ModelError(
                f"<exoskeleton> names joint {name!r}, which is not in {chain.name}; "
                f"joints: {', '.join(joints)}"
            )
    pairs = []
    if raw:
        names = dict(zip(joints, chain.coordinate_names("paper"), strict=True))
        for human, exo, stiffness, damping in raw:
            pairs.append(SegmentPair(human, exo, names[human], names[exo], stiffness, damping))
    return ExoskeletonSpec(pairs=tuple(pairs), actuators=actuators)


def _number(element: ET.Element, attribute: str) -> float:
    text = element.get(attribute, "0")
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (value >= 0 and value < float("inf")):
        raise ModelError(f"<{element.tag} {attribute}={text!r}>: accepted: a finite value >= 0")
    return value
