"""exochain: dynamics and synchronization of human-plus-exoskeleton kinematic chains."""

from exochain._resources import BUILTIN_MODELS
from exochain.chain import Chain
from exochain.coordinates import PaperCoordinates
from exochain.errors import (
    CoordinatesError,
    ExochainError,
    ModelError,
    ParameterError,
    PlaybackError,
    SimulationDiverged,
)
from exochain.loading import load_model
from exochain.passive import Passive

__version__ = "0.1.0"

__all__ = [
    "BUILTIN_MODELS",
    "Chain",
    "CoordinatesError",
    "ExochainError",
    "ModelError",
    "PaperCoordinates",
    "ParameterError",
    "Passive",
    "PlaybackError",
    "SimulationDiverged",
    "__version__",
    "load_model",
]
