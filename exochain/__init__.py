"""exochain: dynamics and synchronization of human-plus-exoskeleton kinematic chains."""

from importlib.metadata import PackageNotFoundError, version

from exochain.analysis.sync import SyncMode, SyncResult, analyze
from exochain.chain import Chain
from exochain.coordinates import PaperCoordinates
from exochain.dynamics.closed_form import ClosedForm, closed_form
from exochain.dynamics.matrix_form import MatrixForm, matrix_form
from exochain.dynamics.terms import bias, coriolis_matrix, gravity, mass_matrix
from exochain.elements import ExoskeletonSpec, Passive, SegmentPair
from exochain.errors import (
    CoordinatesError,
    ExochainError,
    ModelError,
    OutputError,
    ParameterError,
    PlaybackError,
    ScenarioError,
    SimulationDiverged,
)
from exochain.forces import (
    Force,
    Relay,
    Spring,
    Strap,
    UserForce,
    ViscousDamping,
    model_forces,
)
from exochain.models import BUILTIN_MODELS, example_robot_data_robots
from exochain.models.loading import load_model
from exochain.scenarios.scenario import Scenario, available_scenarios, load_scenario
from exochain.scenarios.scenario_run import ScenarioRun, run_scenario
from exochain.simulation import INTEGRATORS, Integrator, SimulationOptions, simulate, simulate_batch
from exochain.simulation.trajectory import Trajectory

try:
    __version__ = version("exochain")  # written once, in pyproject.toml
except PackageNotFoundError:  # a source tree that was never installed
    __version__ = "0+unknown"

__all__ = [
    "BUILTIN_MODELS",
    "INTEGRATORS",
    "Chain",
    "ClosedForm",
    "CoordinatesError",
    "ExochainError",
    "ExoskeletonSpec",
    "Force",
    "Integrator",
    "MatrixForm",
    "ModelError",
    "OutputError",
    "PaperCoordinates",
    "ParameterError",
    "Passive",
    "PlaybackError",
    "Relay",
    "Scenario",
    "ScenarioError",
    "ScenarioRun",
    "SegmentPair",
    "SimulationDiverged",
    "SimulationOptions",
    "Spring",
    "Strap",
    "SyncMode",
    "SyncResult",
    "Trajectory",
    "UserForce",
    "ViscousDamping",
    "__version__",
    "analyze",
    "available_scenarios",
    "bias",
    "closed_form",
    "coriolis_matrix",
    "example_robot_data_robots",
    "gravity",
    "load_model",
    "load_scenario",
    "mass_matrix",
    "matrix_form",
    "model_forces",
    "run_scenario",
    "simulate",
    "simulate_batch",
]
