"""Generalized forces: relay control, viscous resistance, springs, straps, user callables."""

from exochain.forces.base import Force
from exochain.forces.passive import Spring, ViscousDamping, model_forces
from exochain.forces.relay import Relay
from exochain.forces.strap import Strap
from exochain.forces.user import UserForce

__all__ = ["Force", "Relay", "Spring", "Strap", "UserForce", "ViscousDamping", "model_forces"]
