"""Analysis: what a recorded `Trajectory` says.

Owns the synchronization measures (`sync`: phases, phase difference, locking value, modes)
and the comfort measures of a human-plus-exoskeleton run (`comfort`). Imports the chain, the
forces and the simulation's `Trajectory`; the output, the scenarios and the CLI import it.
"""

from exochain.analysis.comfort import Comfort, comfort
from exochain.analysis.sync import SyncMode, SyncResult, analyze

__all__ = ["Comfort", "SyncMode", "SyncResult", "analyze", "comfort"]
