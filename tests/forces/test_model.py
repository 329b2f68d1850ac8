"""The forces a model file declares."""

from __future__ import annotations

from exochain import load_model
from exochain.forces import model_forces


def test_model_forces_come_from_the_model_file() -> None:
    chain = load_model("model2", c_x=500.0, k0=4.0, k1=1.0, k2=0.5)
    forces = model_forces(chain)
    kinds = [(type(f).__name__, f.coords) for f in forces]
    assert kinds == [
        ("ViscousDamping", "joint"),
        ("ViscousDamping", "paper"),
        ("Spring", "joint"),
    ]
    assert model_forces(load_model("model2")) == []
