"""exochain: dynamics and synchronization of human-plus-exoskeleton kinematic chains.

The public API, imported on first use (`lazy_loader` reads this stub): ``import exochain`` and
the command line start without loading Pinocchio, matplotlib or meshcat until they are needed.
"""

from .analysis.modes import Mode, ModeAnalysis, normal_modes
from .analysis.sync import SyncMode, SyncResult, analyze
from .chain import Chain
from .coordinates import PaperCoordinates
from .dynamics.closed_form import ClosedForm, closed_form
from .dynamics.matrix_form import MatrixForm, matrix_form
from .dynamics.terms import bias, coriolis_matrix, gravity, mass_matrix
from .elements import ExoskeletonSpec, Passive, SegmentPair
from .errors import (
    CoordinatesError,
    ExochainError,
    ModelError,
    OutputError,
    ParameterError,
    PlaybackError,
    ScenarioError,
    SimulationDiverged,
)
from .forces import (
    Force,
    Relay,
    Spring,
    Strap,
    UserForce,
    ViscousDamping,
    model_forces,
)
from .models import BUILTIN_MODELS, example_robot_data_robots
from .models.loading import load_model
from .output.notebook import InlinePlayback, show
from .output.video import write_video
from .scenarios.scenario import Scenario, available_scenarios, load_scenario
from .scenarios.scenario_run import ScenarioRun, run_scenario
from .simulation import INTEGRATORS, Integrator, SimulationOptions, simulate, simulate_batch
from .simulation.trajectory import Trajectory

__version__: str

__all__ = [
    "BUILTIN_MODELS",
    "INTEGRATORS",
    "Chain",
    "ClosedForm",
    "CoordinatesError",
    "ExochainError",
    "ExoskeletonSpec",
    "Force",
    "InlinePlayback",
    "Integrator",
    "MatrixForm",
    "Mode",
    "ModeAnalysis",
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
    "normal_modes",
    "run_scenario",
    "show",
    "simulate",
    "simulate_batch",
    "write_video",
]
