"""People in the exoskeleton models: the human part of ``exo_paper`` and ``exo_strapped``.

The builtin exoskeleton models are ``exo_paper`` (the paper's configuration, a human leg and an
exoskeleton leg on the common hip) and ``exo_strapped`` (an exoskeleton strapped to each leg of
model 2, or bolted to it with ``attach="rigid"``). The exoskeleton legs have their own hip and
knee joints coaxial with the human's, so with zero straps the exoskeleton is a leg of its own
(it shares only the hip) and with very stiff straps it moves as if bolted on. A strap between
two joint axes could not be a URDF joint: the knee strap would close the loop human thigh -
knee - shank - cuff - exoskeleton shank - knee - thigh - cuff, hence a force
(`exochain.forces.Strap`, whose stored energy ``Trajectory.potential`` counts).

`person_params` gives a subject's human segments by model 2's anthropometric presets
(`exochain.models.anthropometry`), `load_person` loads the model with them.
"""

from __future__ import annotations

from typing import Any

from exochain.chain import Chain
from exochain.errors import ParameterError
from exochain.models import anthropometry
from exochain.models.loading import load_model

MODELS = ("exo_paper", "exo_strapped")
RULES = ("paper", "distributed", "equivalent")
_PRESETS = {
    "paper": anthropometry.paper_preset,
    "distributed": anthropometry.distributed_preset,
    "equivalent": anthropometry.equivalent_preset,
}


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
    arguments: dict[str, Any] = {
        **person_params(model, mass=mass, height=height, sex=sex, rule=rule),
        **params,
    }
    return load_model(model, **arguments)
