"""Analysis: what a recorded `Trajectory` says.

Owns the synchronization measures (`sync`: phases, phase difference, locking value, modes),
the comfort measures of a human-plus-exoskeleton run (`comfort`), and the linear stability of
an equilibrium (`linear`: linearization and equilibrium; `modes`: normal modes and the initial
state's projection on them). Imports the chain, the dynamics, the forces and the simulation;
the output, the scenarios and the CLI import it.
"""

from exochain.analysis.comfort import Comfort, comfort
from exochain.analysis.linear import Linearization, equilibrium, linearize
from exochain.analysis.modes import Mode, ModeAnalysis, normal_modes
from exochain.analysis.sync import SyncMode, SyncResult, analyze

__all__ = [
    "Comfort",
    "Linearization",
    "Mode",
    "ModeAnalysis",
    "SyncMode",
    "SyncResult",
    "analyze",
    "comfort",
    "equilibrium",
    "linearize",
    "normal_modes",
]
