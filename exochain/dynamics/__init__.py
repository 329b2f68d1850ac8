"""Dynamics: the terms of the equations of motion of any chain, from Pinocchio.

Owns the mass matrix, bias, gravity and Coriolis terms in joint or paper coordinates
(`terms`), the paper's matrix form (24) (`matrix_form`) and the closed-form equations
identified from them (`closed_form`). Imports the chain and the models; the forces and the
simulation do not need it, the CLI and the user do.
"""

from exochain.dynamics.closed_form import ClosedForm, closed_form
from exochain.dynamics.matrix_form import MatrixForm, matrix_form
from exochain.dynamics.terms import bias, coriolis_matrix, gravity, mass_matrix

__all__ = [
    "ClosedForm",
    "MatrixForm",
    "bias",
    "closed_form",
    "coriolis_matrix",
    "gravity",
    "mass_matrix",
    "matrix_form",
]
