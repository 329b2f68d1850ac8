"""The fused semi-implicit fast path against the general loop: the same numbers, bit for bit."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from exochain import (
    Relay,
    SimulationDiverged,
    Spring,
    Trajectory,
    UserForce,
    ViscousDamping,
    load_model,
    simulate,
    simulate_batch,
)
from exochain.simulation._fast import stepper as _fastpath
from exochain.simulation.integrators import SemiImplicitEuler
from exochain.simulation.system import System, parallel_aba, single_aba
from tests.conftest import DISTRIBUTED, PENDULUM_URDF

# A cart with a three-link arm: the last paper angle sums three joints (T has dense rows).
THREE_LINK_URDF = """<?xml version="1.0"?>
<robot name="three_link">
  <link name="world"/>
  <joint name="slide" type="prismatic">
    <parent link="world"/><child link="cart"/><axis xyz="-1 0 0"/>
    <limit lower="-5" upper="5" effort="1" velocity="1"/><dynamics damping="1.0"/>
  </joint>
  <link name="cart"><inertial><mass value="5"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="j1" type="revolute">
    <parent link="cart"/><child link="l1"/><axis xyz="0 -1 0"/>
    <limit lower="-6.3" upper="6.3" effort="1" velocity="1"/><dynamics damping="0.2"/>
  </joint>
  <link name="l1"><inertial><origin xyz="0 0 -0.2"/><mass value="2"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial></link>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/><origin xyz="0 0 -0.4"/><axis xyz="0 -1 0"/>
    <limit lower="-6.3" upper="6.3" effort="1" velocity="1"/>
  </joint>
  <link name="l2"><inertial><origin xyz="0 0 -0.2"/><mass value="1.5"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial></link>
  <joint name="j3" type="revolute">
    <parent link="l2"/><child link="l3"/><origin xyz="0 0 -0.4"/><axis xyz="0 -1 0"/>
    <limit lower="-6.3" upper="6.3" effort="1" velocity="1"/>
  </joint>
  <link name="l3"><inertial><origin xyz="0 0 -0.15"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial></link>
</robot>
"""

# name -> (chain kwargs for load_model, forces, q0 in paper coordinates)
CASES: dict[str, tuple[Callable[[], object], list, list[float]]] = {
    "model1 hard relays from rest": (
        lambda: load_model("model1", c_x=800.0, k0=20.0, k1=0.4, k2=0.4),
        [Relay([0.0, 1.5, 1.5])],
        [0.0, 0.3, -0.2],
    ),
    "model1 saturated joint relays": (
        lambda: load_model(
            "model1", **DISTRIBUTED, c_x=300.0, k0=2.0, k1=0.4, k2=0.3, link_damping="relative"
        ),
        [Relay([0.0, 1.5, 1.5], coords="joint", smoothing="saturation", eps=0.05)],
        [0.01, 0.3, -0.2],
    ),
    "model1 three terms on one angle": (  # the joint and paper sums stay apart
        lambda: load_model("model1", k1=0.4, k2=0.4),
        [Relay([0.0, 1.5, 1.5]), ViscousDamping({"hip_a": 0.2}, coords="joint")],
        [0.0, 0.3, -0.2],
    ),
    "model1 overlapping dampers": (  # one sum, the two dampers not merged
        lambda: load_model("model1", k1=0.4),
        [ViscousDamping({"hip_a": 0.2}, coords="joint"), Spring({"x": 50.0, "phi2": 3.0})],
        [0.01, 0.3, -0.2],
    ),
    "model2 mixed": (
        lambda: load_model("model2", c_x=500.0, k0=4.0, k1=1.0, k2=0.5),
        [
            Relay([0.0, 1.2, 0.4, 1.2, 0.4]),
            Spring([0.0, 2.0, 1.0, 2.0, 1.0], rest=[0.0, 0.1, 0.0, -0.1, 0.05]),
            ViscousDamping({"knee_a": 0.3}, coords="joint"),
        ],
        [0.01, 0.3, 0.1, -0.3, -0.4],
    ),
    "model2 tanh relays only": (
        lambda: load_model("model2"),
        [Relay([0.0, 1.2, 0.0, 1.2, 0.0], smoothing="tanh", eps=0.1)],
        [0.0, 0.3, 0.1, -0.3, -0.4],
    ),
    "model3 paper forces": (
        lambda: load_model("model3", c_x=600, c_y=900, c_phi=40, k_x=5, k_phi=2, k1=0.3),
        [Relay({"phi1": 1.0, "phi2": 1.0}), ViscousDamping([0.5, 0.5, 0.7, 0.2, 0.3])],
        [0.01, 0.02, 0.05, 0.3, -0.2],
    ),
    "three-link dense paper map": (
        lambda: load_model(THREE_LINK_URDF),
        [
            Relay([0.0, 0.8, 0.5, 0.3]),
            ViscousDamping([0.1, 0.3, 0.2, 0.25]),
            Spring([10.0, 1.0, 2.0, 3.0], rest=[0.0, 0.1, 0.2, 0.3]),
        ],
        [0.0, 0.4, -0.3, 0.5],
    ),
    "pendulum hanging at rest": (
        lambda: load_model(PENDULUM_URDF),
        [Relay([1.0])],
        [0.0],
    ),
    "pendulum without forces": (lambda: load_model(PENDULUM_URDF), [], [0.3]),
}


def _both(run: Callable[..., Trajectory]) -> list[Trajectory]:
    """The run through the general loop, then through the fused path."""
    general = run(integrator=SemiImplicitEuler(fused=False))
    fast = run(integrator=SemiImplicitEuler(compiled=False))
    assert (general.meta["path"], fast.meta["path"]) == ("general", "fused")
    return [general, fast]


def _assert_same(general: Trajectory, fast: Trajectory) -> None:
    for name in ("t", "q", "v", "tau", "q_paper", "v_paper", "kinetic", "potential"):
        expected, actual = getattr(general, name), getattr(fast, name)
        if expected is None:
            assert actual is None
        else:
            np.testing.assert_array_equal(actual, expected, err_msg=name)
    assert {**fast.meta, "path": ""} == {**general.meta, "path": ""}


@pytest.mark.parametrize("record_every", [1, 3])
@pytest.mark.parametrize("case", sorted(CASES))
def test_single_run_is_the_general_run(case: str, record_every: int) -> None:
    make, forces, q0 = CASES[case]
    chain = make()
    assert _fastpath.supports(System(chain, forces, batch=1, aba=single_aba(chain)))
    general, fast = _both(
        lambda **kw: simulate(
            chain,
            q0,
            np.zeros(len(q0)),
            forces=forces,
            t_end=1.5,
            dt=1e-3,
            record_every=record_every,
            **kw,
        ),
    )
    _assert_same(general, fast)


@pytest.mark.parametrize("record_every", [1, 4])
@pytest.mark.parametrize("case", sorted(CASES))
def test_batch_is_the_general_batch(case: str, record_every: int, rng: np.random.Generator) -> None:
    make, forces, q0 = CASES[case]
    chain = make()
    B, n = 6, len(q0)
    q0s = np.asarray(q0) + rng.uniform(-0.2, 0.2, (B, n)) * (np.arange(n) > 0)
    v0s = rng.uniform(-1.0, 1.0, (B, n))
    v0s[::2] = 0.0  # half the members start at rest: hard relays resolve their signs
    general, fast = _both(
        lambda **kw: simulate_batch(
            chain,
            q0s,
            v0s,
            forces=forces,
            t_end=1.0,
            dt=1e-3,
            record_every=record_every,
            **kw,
        ),
    )
    _assert_same(general, fast)


@pytest.mark.parametrize("members", [5, 1])
def test_per_member_parameters(members: int, rng: np.random.Generator) -> None:
    chain = load_model("model1", c_x=800.0, k0=20.0, k1=0.4, k2=0.4)
    q0s = np.column_stack([np.zeros(members), rng.uniform(-0.5, 0.5, (members, 2))])
    gains = np.column_stack([np.zeros(members), rng.uniform(0.5, 2.0, (members, 2))])
    forces = [Relay(gains), Spring(rng.uniform(0.0, 200.0, (members, 3)))]
    general, fast = _both(
        lambda **kw: simulate_batch(
            chain,
            q0s,
            np.zeros((members, 3)),
            forces=forces,
            t_end=1.0,
            dt=1e-3,
            energy=True,
            **kw,
        ),
    )
    _assert_same(general, fast)


def test_diverged_members_are_marked_the_same(monkeypatch: pytest.MonkeyPatch) -> None:
    chain = load_model("model1")
    q0s = np.zeros((4, 3))
    v0s = np.array([[0, 0.5, 0], [0, 30.0, 0], [0, 0, 0], [0, 0, -25.0]])
    for relay in (Relay([0, 0.5, 0.5]), Relay([0, 0.5, 0.5], smoothing="saturation")):
        general, fast = _both(
            lambda relay=relay, **kw: simulate_batch(
                chain,
                q0s,
                v0s,
                forces=[relay],
                t_end=2.0,
                dt=1e-3,
                on_divergence="nan",
                record_every=3,
                **kw,
            ),
        )
        _assert_same(general, fast)
        assert fast.meta["diverged"] == [False, True, False, True]


@pytest.mark.parametrize(
    ("source", "q0", "v0", "options"),
    [
        (PENDULUM_URDF, [0.5], [0.0], {"forces": [ViscousDamping([2000.0])], "dt": 0.01}),
        (PENDULUM_URDF, [0.5], [0.0], {"forces": [ViscousDamping([2e5])], "dt": 0.01}),
        ("model1", [0.0, 0.0, 0.0], [0.0, 30.0, 0.0], {}),
        ("model1", [0.0, 0.0, 0.0], [0.0, 30.0, 0.0], {"record_every": 10, "forces": [Relay(1.0)]}),
    ],
)
def test_divergence_is_reported_at_the_same_step(
    source: str, q0: list, v0: list, options: dict
) -> None:
    chain = load_model(source)
    messages = []
    for integrator in (SemiImplicitEuler(fused=False), SemiImplicitEuler(compiled=False)):
        with pytest.raises(SimulationDiverged, match="simulation diverged at t=") as error:
            simulate(chain, q0, v0, t_end=3.0, integrator=integrator, **{"dt": 1e-3, **options})
        messages.append(str(error.value))
    assert messages[0] == messages[1]


def test_other_forces_take_the_general_path() -> None:
    chain = load_model("model1")
    user = [UserForce(lambda t, q, v: -0.5 * v)]
    assert not _fastpath.supports(System(chain, user, batch=1, aba=single_aba(chain)))

    class Doubled(ViscousDamping):
        def __call__(self, t: float, q: np.ndarray, v: np.ndarray) -> np.ndarray:
            return 2.0 * super().__call__(t, q, v)

    subclass = [Doubled([0.0, 1.0, 1.0])]
    assert not _fastpath.supports(System(chain, subclass, batch=3, aba=parallel_aba(chain, 3, 1)))
