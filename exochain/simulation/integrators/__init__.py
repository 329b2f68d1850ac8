"""The integrators, one module each, and the registry that lists their names once.

`Integrator` (in `base`) is the interface; `FixedStep` the base of the fixed-step ones. A new
integrator is a module here with a subclass, added to `REGISTRY`; `exochain.simulate`, the
scenarios and the CLI read the names from `INTEGRATORS`.
"""

from __future__ import annotations

from exochain.errors import ParameterError
from exochain.simulation.integrators.base import FixedStep, Integrator, Records, Run
from exochain.simulation.integrators.implicit_damping import ImplicitDampingEuler
from exochain.simulation.integrators.reference import ReferenceIntegrator
from exochain.simulation.integrators.rk4 import RungeKutta4
from exochain.simulation.integrators.semi_implicit import SemiImplicitEuler

REGISTRY: dict[str, type[Integrator]] = {
    cls.name: cls
    for cls in (SemiImplicitEuler, ImplicitDampingEuler, RungeKutta4, ReferenceIntegrator)
}
INTEGRATORS = tuple(REGISTRY)


def integrator_for(integrator: str | Integrator) -> Integrator:
    """Return the integrator named ``integrator`` (a registry name), or ``integrator`` itself."""
    if isinstance(integrator, Integrator):
        return integrator
    if isinstance(integrator, str) and integrator in REGISTRY:
        return REGISTRY[integrator]()
    raise ParameterError(
        f"unknown integrator {integrator!r}; accepted: {', '.join(INTEGRATORS)}, or an Integrator"
    )


__all__ = [
    "INTEGRATORS",
    "REGISTRY",
    "FixedStep",
    "ImplicitDampingEuler",
    "Integrator",
    "Records",
    "ReferenceIntegrator",
    "Run",
    "RungeKutta4",
    "SemiImplicitEuler",
    "integrator_for",
]
