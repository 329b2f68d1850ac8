"""The exact equivalent point-mass leg swings as the distributed leg; the paper's rule does not.

`anthropometry.equivalent_point_mass` keeps a segment's mass times COM distance ``m r``
and its joint inertia ``I``; the rest of the mass goes to the joint, so the total is kept. A
rigid link's kinetic energy on a moving joint is ``m v_j^2 / 2 + m r (v_j x w) + I w^2 / 2`` and
its potential ``m g r cos``: exactly these three numbers, so the equivalence holds on a fixed hip
and on the sliding and planar hips too (where the remainder rides the base).
"""

from __future__ import annotations

import numpy as np
import pytest

from exochain import load_model, simulate
from exochain.analysis import phase
from exochain.models.anthropometry import (
    distributed_preset,
    equivalent_preset,
    leg_swing_frequencies,
    paper_preset,
)
from exochain.models.reduction import reduce_chain

BODY = {"mass": 75.0, "height": 1.75, "sex": "male"}
RUN = {"t_end": 8.0, "dt": 1e-3, "integrator": "rk4"}
CASES = {  # model, base locked?, springs, initial paper coordinates by name
    "model1-fixed": ("model1", True, {}, {"phi1": 0.3, "phi2": -0.25}),
    "model1-slider": ("model1", False, {"c_x": 400.0}, {"phi1": 0.3, "phi2": -0.25}),
    "model2-slider": ("model2", False, {}, {"phi1": 0.3, "phi2": 0.5, "phi3": -0.25}),
    "model3-planar": (
        "model3",
        False,
        {"c_x": 500.0, "c_y": 20000.0, "c_phi": 300.0},
        {"x": 0.01, "phi": 0.05, "phi1": 0.3, "phi2": -0.25},
    ),
}


def _chain(model: str, preset, fixed: bool, springs: dict[str, float]):  # type: ignore[no-untyped-def]
    chain = load_model(model, **preset(model, **BODY).params, **springs)
    if fixed:
        chain = reduce_chain(chain, [j for j in chain.joint_names if not j.startswith("base")])
    return chain


def _swing(chain, start: dict[str, float]):  # type: ignore[no-untyped-def]
    p0 = [start.get(name, 0.0) for name in chain.paper.names]
    return simulate(chain, p0, np.zeros(chain.nv), **RUN)


@pytest.mark.parametrize("case", list(CASES))
def test_equivalent_point_masses_swing_exactly_as_the_distributed_leg(case: str) -> None:
    model, fixed, springs, start = CASES[case]
    distributed = _chain(model, distributed_preset, fixed, springs)
    equivalent = _chain(model, equivalent_preset, fixed, springs)
    assert all(equivalent.params[k] == "0.0" for k in equivalent.params if k.startswith("gyr"))
    a, b = _swing(distributed, start), _swing(equivalent, start)
    # Measured: 1e-15 to 1e-14 rad over 8 s.
    np.testing.assert_allclose(b.q_paper, a.q_paper, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.v_paper, a.v_paper, rtol=0, atol=1e-9)
    i = distributed.paper.names.index("phi1")
    period = 1 / phase.frequency(a.t, a.q_paper[:, i])
    np.testing.assert_allclose(1 / phase.frequency(b.t, b.q_paper[:, i]), period, rtol=0, atol=1e-9)
    if not fixed:  # the total mass is kept: the base carries what the point masses drop
        masses = [
            sum(c.model.inertias[j].mass for j in range(c.model.njoints))
            for c in (distributed, equivalent)
        ]
        np.testing.assert_allclose(masses[1], masses[0], rtol=1e-14)


def test_the_paper_rule_swings_too_slowly() -> None:
    distributed = _chain("model1", distributed_preset, True, {})
    paper = _chain("model1", paper_preset, True, {})
    small = {"phi1": 0.05, "phi2": -0.04}  # small amplitude: the linear frequency
    a, p = _swing(distributed, small), _swing(paper, small)
    f_distributed, f_paper = (phase.frequency(x.t, x.q_paper[:, 0]) for x in (a, p))
    error = f_paper / f_distributed - 1
    expected = leg_swing_frequencies(**BODY)
    np.testing.assert_allclose(error, expected["paper_error"], atol=1e-3)  # measured -22.9 %
    assert error < -0.2
    np.testing.assert_allclose(f_distributed, expected["distributed"], rtol=1e-3)  # 0.67 Hz
    big = {"phi1": 0.3, "phi2": -0.25}
    deviation = np.max(np.abs(_swing(paper, big).q_paper - _swing(distributed, big).q_paper))
    assert deviation > 0.3  # rad: out of phase within the 8 s
