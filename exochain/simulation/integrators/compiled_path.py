"""`CompiledPath`: a fixed-step integrator that runs the whole run as compiled C where it can.

The compiled path (`exochain.simulation._compiled`) covers chains of revolute and prismatic
joints whose forces all have an elementwise or pairwise law; without a C compiler, or for
anything else, the integrator's own loop runs (`FixedStep.run`). ``meta["path"]`` says which.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from exochain.errors import ParameterError
from exochain.simulation._compiled import stepper as compiled_run
from exochain.simulation.integrators.base import FixedStep, Run
from exochain.simulation.system import System


class CompiledPath(FixedStep):
    """A `FixedStep` integrator with a compiled path.

    Attributes:
        implicit: Whether its steps take the linear dampers implicitly (`ImplicitDampingEuler`).
        compiled: None: the compiled path where it can run, else the integrator's own loop;
            False: never; True: required (`ParameterError` where it cannot run).
    """

    implicit: ClassVar[bool] = False
    compiled: bool | None = None

    def may_compile(self) -> bool:
        """Whether the options leave the compiled path open (``compiled`` aside)."""
        return True

    def run(self, run: Run, q: np.ndarray, v: np.ndarray) -> str:
        """Run the compiled path where it can (it records the final state too), else the loop."""
        stepper = self._compiled(run.system)
        if stepper is None:
            return super().run(run, q, v)
        options, records = run.options, run.records
        paper = None
        if stepper.writes_paper:
            paper = (np.empty_like(records.v), np.empty_like(records.v))
            records.q_paper, records.v_paper = paper
        _, _, dead_from = stepper.run(
            q,
            v,
            dt=options.dt,
            steps=options.steps,
            record_every=options.record_every,
            guard=run.guard,
            out=(records.q, records.v, records.tau),
            paper=paper,
        )
        records.diverged_from[:] = dead_from
        return "compiled"

    def _compiled(self, system: System) -> compiled_run.CompiledStepper | None:
        """The compiled run of ``system`` if this integrator takes it, else None."""
        if not self.may_compile() or self.compiled is False:
            return None
        stepper = None
        if compiled_run.supports(system):
            stepper = compiled_run.compiled_stepper(system, implicit=self.implicit)
        if stepper is None and self.compiled:
            raise ParameterError(
                f"{type(self).__name__}(compiled=True): the compiled path cannot run this "
                "system (it needs revolute and prismatic joints, forces with an elementwise or "
                "pairwise law, and a C compiler: $CC or cc)"
            )
        return stepper
