"""numpy scalars are accepted wherever Python floats and ints are."""

from __future__ import annotations

import numpy as np

import exochain
from exochain.models.people import load_person


def test_numpy_scalars_everywhere() -> None:
    chain = exochain.load_model("model1", m1=np.float32(12.5), c_x=np.float64(300.0))
    assert chain.params["m1"] == "12.5"
    relay = exochain.Relay([np.float32(0.0), np.float32(1.5), np.float64(1.5)], eps=np.float32(0.1))
    traj = exochain.simulate(
        chain,
        np.array([0, 0.3, -0.2], dtype=np.float32),
        [np.float32(0)] * 3,
        forces=[relay, exochain.ViscousDamping(np.float32(0.2))],
        t_end=np.float32(0.5),
        dt=np.float64(1e-3),
        record_every=np.int64(2),
    )
    assert traj.q.shape == (251, 3)
    batch = exochain.simulate_batch(
        chain,
        np.zeros((2, 3)),
        np.zeros((2, 3)),
        t_end=np.float32(0.1),
        dt=np.float32(0.01),
        threads=np.int64(1),
    )
    assert batch.q.shape == (2, 11, 3)
    person = load_person("exo_strapped", mass=np.float64(70.0), height=np.float32(1.75))
    assert person.is_exoskeleton
