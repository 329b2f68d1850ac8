"""The figure of an assistance run: angles, torques, the learned frequency and the effort bars."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from matplotlib.figure import Figure

from exochain.output.figures import png_bytes


def assist_png(
    t: np.ndarray,
    angles: Mapping[str, np.ndarray],
    torques: Mapping[str, np.ndarray],
    learned_hz: np.ndarray | None,
    measured_hz: float,
    efforts: Mapping[str, float],
    *,
    title: str,
) -> bytes:
    """Return the PNG: a) angles (rad), b) torques (N m), c) frequency (Hz), d) work (J).

    Args:
        t: (n_t,) times, s.
        angles: Angle series (n_t,) by label.
        torques: Torque series (n_t,) by label.
        learned_hz: (n_t,) the controller's frequency estimate, or None (it has none).
        measured_hz: The motion's frequency over the analysis window.
        efforts: Bar heights by label (positive work over the window, J).
        title: The figure's title.
    """
    figure = Figure(figsize=(8.0, 8.0), layout="constrained")
    axes = figure.subplots(4, 1)
    for label, series in angles.items():
        axes[0].plot(t, series, label=label, linewidth=1.0)
    for label, series in torques.items():
        axes[1].plot(t, series, label=label, linewidth=1.0)
    if learned_hz is not None:
        axes[2].plot(t, learned_hz, label="learned", linewidth=1.2)
    axes[2].axhline(measured_hz, color="k", linestyle=":", label="measured (window)")
    labels = list(efforts)
    axes[3].bar(labels, [efforts[k] for k in labels], color=["C0", "C1", "C2"][: len(labels)])
    for axis, ylabel in zip(
        axes, ("angle (rad)", "torque (N m)", "frequency (Hz)", "positive work (J)"), strict=True
    ):
        axis.set_ylabel(ylabel)
        axis.grid(alpha=0.3)
    for axis in axes[:3]:
        axis.set_xlabel("t (s)")
        axis.legend(loc="upper right", fontsize="small")
    axes[0].set_title(f"{title}: a) angles b) torques c) frequency d) effort (window)")
    return png_bytes(figure, dpi=100)
