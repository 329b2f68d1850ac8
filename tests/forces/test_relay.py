"""Relay control E sign(v), and its smoothed variants."""

from __future__ import annotations

import numpy as np
import pytest

from exochain import Relay, load_model


def test_relay_is_gain_times_sign() -> None:
    chain = load_model("model1")
    relay = Relay([0.0, 2.0, 3.0]).bind(chain, 2)
    v = np.array([[1.0, -0.5, 0.0], [-2.0, 0.2, -1e-9]])
    np.testing.assert_array_equal(relay(0.0, v, v), [[0.0, -2.0, 0.0], [0.0, 2.0, -3.0]])


@pytest.mark.parametrize(
    ("smoothing", "expected"),
    [("tanh", np.tanh(0.5)), ("saturation", 0.5)],
)
def test_smoothed_relay(smoothing: str, expected: float) -> None:
    chain = load_model("model1")
    relay = Relay([0.0, 2.0, 2.0], smoothing=smoothing, eps=0.1).bind(chain, 1)
    v = np.array([[0.0, 0.05, 1.0]])
    np.testing.assert_allclose(
        relay(0.0, v, v),
        [[0.0, 2.0 * expected, 2.0 * (1.0 if smoothing == "saturation" else np.tanh(10.0))]],
        rtol=1e-15,
    )
    law = relay.elementwise()  # a smooth relay needs no rest rule: its law says it is smooth
    assert law is not None and law.smoothing == smoothing
