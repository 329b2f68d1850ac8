"""The exochain exception hierarchy: one base class, one subclass per kind of failure."""

from __future__ import annotations


class ExochainError(Exception):
    """Base class of every error exochain raises on purpose.

    The message is one line that names the bad value and what is accepted.
    """


class ModelError(ExochainError):
    """A model source cannot be found, parsed or rendered, or has non-physical values."""


class ParameterError(ExochainError, ValueError):
    """An argument has a bad value, shape or name."""


class CoordinatesError(ExochainError):
    """Paper coordinates were asked for a chain that has none (not planar)."""


class SimulationDiverged(ExochainError):
    """The state became non-finite or left the joint limits during a simulation."""


class ScenarioError(ExochainError):
    """A scenario cannot be found, parsed or run; the message names the file and the key."""


class PlaybackError(ExochainError):
    """A trajectory cannot be played back for this chain."""


class OutputError(ExochainError):
    """An output file or folder cannot be written; the message names the path and the reason."""


class LimitError(ExochainError):
    """Work that cannot fit (memory) was refused before it allocated; the message says how much."""


class OrbitError(ExochainError):
    """A periodic orbit cannot be found or followed (no convergence, no return, sliding)."""
