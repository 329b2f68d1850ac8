"""Exoskeleton controllers: stateful forces that see only what a device measures.

Owns the `Controller` interface (`base`: internal state integrated with the chain, sensing,
saturation, work meters), what it measures (`sensing`), the limb's inverse model (`limb`), the
controllers (`oscillator`: adaptive oscillators; `phase`: phase-based; `impedance`: a virtual
spring-damper and the relay), the person's drive (`person`) and the names the scenarios and the
CLI build them by (`catalog`). Imports the chain, the forces and the errors; the simulation
integrates its state.
"""

from exochain.control.base import METERS, Controller
from exochain.control.catalog import CONTROLLER_NAMES, build_controller
from exochain.control.impedance import Impedance, RelayController
from exochain.control.limb import LimbModel, limb_model
from exochain.control.oscillator import AdaptiveOscillator, AdaptiveOscillatorController
from exochain.control.person import IntrinsicOscillator, human_joints, relay_person
from exochain.control.phase import PhaseController
from exochain.control.sensing import Sensing

__all__ = [
    "CONTROLLER_NAMES",
    "METERS",
    "AdaptiveOscillator",
    "AdaptiveOscillatorController",
    "Controller",
    "Impedance",
    "IntrinsicOscillator",
    "LimbModel",
    "PhaseController",
    "RelayController",
    "Sensing",
    "build_controller",
    "human_joints",
    "limb_model",
    "relay_person",
]
