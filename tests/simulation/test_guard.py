"""The divergence guard: non-finite states, joint limits, messages that name the coordinate."""

from __future__ import annotations

import numpy as np
import pytest

from exochain import ParameterError, SimulationDiverged, load_model
from exochain.simulation.guard import Guard


def test_the_mask_finds_nan_inf_and_limits() -> None:
    guard = Guard(load_model("model1"), 1e-3, "nan")
    q = np.array([[0.0, 0.1, 0.2], [np.nan, 0, 0], [0, 7.0, 0], [0, 0, 0]])
    v = np.array([[0.0, 0, 0], [0, 0, 0], [0, 0, 0], [0, np.inf, 0]])
    np.testing.assert_array_equal(guard.diverged(q, v), [False, True, True, True])
    np.testing.assert_array_equal(guard.check(1.0, q, v), [False, True, True, True])
    assert guard.check(1.0, q[:1], v[:1]) is None


def test_raise_mode_names_time_coordinate_and_limits() -> None:
    guard = Guard(load_model("model1"), 1e-3, "raise")
    with pytest.raises(SimulationDiverged) as info:
        guard.check(2.5, np.array([[0.0, 7.0, 0.0]]), np.zeros((1, 3)))
    message = str(info.value)
    assert message.startswith("simulation diverged at t=2.5 s: coordinate 'hip_a' = 7")
    assert "[-6.28319, 6.28319]" in message and "try a smaller dt (now 0.001 s)" in message
    with pytest.raises(SimulationDiverged, match="coordinate 'hip_b' is not finite"):
        guard.check(0.1, np.zeros((1, 3)), np.array([[0.0, 0.0, np.nan]]))


def test_an_initial_state_outside_the_limits_is_a_parameter_error() -> None:
    guard = Guard(load_model("model1"), 1e-3, "raise")
    with pytest.raises(ParameterError, match=r"initial state 1: coordinate 'base_x' = 6"):
        guard.check_inside(np.array([[0.0, 0, 0], [6.0, 0, 0]]))
